"""Dynamics benchmark: compiled RK4 against solve_ivp, and a batched speed sweep.

    .venv/bin/python benchmarks/bench_dynamics.py [--periods N] [--speeds M] [--sweep-periods P]

The pair is dynamics.synthetic (paper-sized, synthetic stiffness, meshing-in impact on).
Figures, measured side by side in this run:
1. One simulation of N (1000) mesh periods: steady peak-to-peak displacement (last half)
   against a truth (RK4 at 8x the default resolution, itself 4th-order convergent and
   checked against solve_ivp in tests). Baseline: solve_ivp(RK45, rtol=1e-8, atol=1e-8
   on the scaled state), restarted at the pulse kinks. The RK4 is timed at the coarsest
   resolution of a ladder whose pp error is <= the baseline's, and at the default.
2. Sweep of M (1000) speeds x P (300) periods, batched and parallel (numba prange) on all
   cores, and the same batch on one thread; the batch's CPU time shows what it costs when
   other jobs share the cores.
3. New (bounded pulse, classifier with Floquet multipliers) beside old (Eq. 9 half sine,
   settling + periodicity only), on one impact record of a paper-like pair: mean deflection
   and load with and without impact, contact-loss and class counts over a sweep, cost.
Compile time is excluded (a warm-up run first; the compile is cached on disk anyway).
"""

from __future__ import annotations

import argparse
import os
import resource
import time

import numba
import numpy as np

from asymgear.dynamics import analysis
from timing import median_time
from asymgear.dynamics.discretize import Numerics, discretize
from asymgear.dynamics.model import reduce
from asymgear.dynamics.simulate import reference, simulate, sweep
from asymgear.dynamics.stability import floquet_max
from asymgear.dynamics.synthetic import SPEED, pair

DEFAULT = Numerics()


def scaled(factor: float) -> Numerics:
    """Default resolution times ``factor`` (steps per natural period, pulse and harmonic)."""
    return Numerics(
        steps_per_natural_period=DEFAULT.steps_per_natural_period * factor,
        steps_per_pulse=max(2, round(DEFAULT.steps_per_pulse * factor)),
        steps_per_harmonic=max(2, round(DEFAULT.steps_per_harmonic * factor)),
    )


def steady_pp(r) -> float:
    """Peak-to-peak displacement over the last half of the run, m."""
    st = r.stats[r.stats.shape[0] // 2 :]
    return float(st[:, 1].max() - st[:, 0].min())


def single(periods: int) -> None:
    system = reduce(pair())
    simulate(system, SPEED, 4)  # compile / load the cache
    truth = steady_pp(simulate(system, SPEED, periods, scaled(8.0)))
    t_ivp, ivp = median_time(lambda: reference(system, SPEED, periods, scaled(8.0), method="RK45", rtol=1e-8, atol=1e-8), 1)
    e_ivp = abs(steady_pp(ivp) - truth)
    print(f"1. one simulation, {periods} mesh periods, 10000 rpm, impact on; steady pp (truth) {truth * 1e6:.6f} um")
    print(f"   baseline solve_ivp RK45 rtol 1e-8: {t_ivp:8.3f} s   pp error {e_ivp:.2e} m")
    chosen = None
    for factor in (0.25, 0.5, 1.0, 2.0, 2.8, 4.0, 5.6):
        num = scaled(factor)
        t, r = median_time(lambda: simulate(system, SPEED, periods, num), 5)
        err = abs(steady_pp(r) - truth)
        mark = ""
        if chosen is None and err <= e_ivp:
            chosen, mark = (factor, t, err), "  <- coarsest with error <= baseline"
        print(f"   RK4 x{factor:<4} ({r.discrete.grid.steps:4d} steps/period): {t * 1e3:8.2f} ms   pp error {err:.2e} m   "
              f"speed-up {t_ivp / t:8.0f}x{mark}")
    if chosen is None:
        print("   no RK4 resolution of the ladder reached the baseline's accuracy")
    else:
        print(f"   => at equal accuracy: {t_ivp / chosen[1]:.0f}x faster than solve_ivp (target >= 200x)")


def sweep_bench(n_speeds: int, periods: int) -> None:
    system = reduce(pair())
    rpm = np.linspace(1000.0, 21000.0, n_speeds)
    speeds = rpm * np.pi / 30
    sweep(system, speeds[:4], 8)  # compile / load the cache
    t_disc, _ = median_time(lambda: [discretize(system, w, DEFAULT) for w in speeds], 1)
    threads = numba.get_num_threads()
    cpu0 = time.process_time()
    t_all, sw = median_time(lambda: sweep(system, speeds, periods), 3)
    cpu = (time.process_time() - cpu0) / 3
    t_an, _ = median_time(lambda: [analysis.steady(sw.poincare[i], sw.stats[i], sw.periods_s[i], system.static_load, 1e-6, 1e-3,
                                                   float(sw.floquet[i]), True) for i in range(n_speeds)], 1)
    numba.set_num_threads(1)
    t_one, _ = median_time(lambda: sweep(system, speeds, periods), 1)
    numba.set_num_threads(threads)
    steps = int(sw.steps.sum()) * periods
    print(f"2. sweep {n_speeds} speeds ({rpm[0]:.0f}-{rpm[-1]:.0f} rpm) x {periods} periods = {steps / 1e6:.1f} M RK4 steps")
    print(f"   batch on {threads} threads: {t_all:6.2f} s (median of 3; of which tables/grids {t_disc:.2f} s)   target <= 10 s")
    print(f"   CPU time of that batch, all threads: {cpu:6.2f} s (mean of 3) -> {cpu / threads:.2f} s wall on {threads} idle cores")
    print(f"   same batch on 1 thread:    {t_one:6.2f} s   parallel speed-up {t_one / t_all:.2f}x")
    print(f"   steady analysis of all speeds (settling, metrics, periodicity): {t_an:.2f} s")
    print(f"   load average after: {os.getloadavg()[0]:.2f}")


def _record(model: str):
    """One impact record of a paper-like 25/20 pair (9 um approach, FE-like q_s, q_q) in ``model``."""
    from asymgear.ltca.impact import meshing_in_impact

    mn, beta, alpha_n = 2e-3, np.radians(21.5), np.radians(25.0)
    alpha_t = np.arctan(np.tan(alpha_n) / np.cos(beta))
    r1, r2 = 26 * mn / np.cos(beta) / 2, 75 * mn / np.cos(beta) / 2
    rb1, rb2 = r1 * np.cos(alpha_t), r2 * np.cos(alpha_t)
    return meshing_in_impact(r_b1=rb1, r_b2=rb2, r_a2=r2 + mn, centre_distance=r1 + r2,
                             base_helix_angle=float(np.arctan(np.tan(beta) * np.cos(alpha_t))), base_pitch=2 * np.pi * rb1 / 26,
                             approach=9e-6, pinion_speed=SPEED, q_s=8e-9, q_q=2e-9, inertia=(2.2e-4, 1.5e-2), tau=0.0, model=model)


def new_vs_old(n_speeds: int, periods: int) -> None:
    from asymgear.dynamics.impact import from_result

    rpm = np.linspace(1000.0, 21000.0, n_speeds)
    speeds = rpm * np.pi / 30
    print(f"3. new (bounded) vs old (Eq. 9 half sine), same impact record, {n_speeds} speeds x {periods} periods, 10000 rpm single runs")
    bare = reduce(pair(impact=None))
    ref = analysis.steady(*(lambda r: (r.poincare, r.stats, r.period))(simulate(bare, SPEED, 400)), bare.static_load, 1e-6, 1e-3)
    for label, model in (("old", "paper"), ("new", "bounded")):
        rec = _record(model)
        system = reduce(pair(impact=from_result(rec)))
        r = simulate(system, SPEED, 400)
        one = analysis.steady(r.poincare, r.stats, r.period, system.static_load, 1e-6, 1e-3, floquet_max(r.discrete), True)
        t_sw, sw = median_time(lambda: sweep(system, speeds, periods), 1)
        t_disc, _ = median_time(lambda: [discretize(system, w, DEFAULT) for w in speeds], 1)
        new = [analysis.steady(sw.poincare[i], sw.stats[i], sw.periods_s[i], system.static_load, 1e-6, 1e-3, float(sw.floquet[i]), True)
               for i in range(n_speeds)]
        old = [analysis.periodicity(sw.poincare[i, analysis.settle(sw.poincare[i, :, 0], sw.stats[i], 1e-6).first:], (1e-6, 1.0), 1e-3)
               for i in range(n_speeds)]
        counts = lambda kinds: ", ".join(f"{k} {kinds.count(k)}" for k in sorted(set(kinds)))  # noqa: E731
        print(f"   {label} ({model}): F_s {rec.impact_force:7.1f} N over {rec.impact_duration / rec.mesh_period:.3f} mesh periods; "
              f"mean deflection {one['displacement_mean'] * 1e6:.3f} um (without impact {ref['displacement_mean'] * 1e6:.3f}); "
              f"F_max {one['dynamic_load_max']:.0f} N; contact loss at {sum(m['contact_loss'] for m in new)} of {n_speeds} speeds")
        print(f"      classes, new classifier: {counts([m['periodicity'] for m in new])}; old (settle + periodicity): {counts(old)}")
        print(f"      sweep {t_sw:.2f} s, of which tables/grids (pulse per speed) {t_disc:.2f} s")
    print(f"   peak RSS of this process {resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3:.0f} MB")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--periods", type=int, default=1000)
    parser.add_argument("--speeds", type=int, default=1000)
    parser.add_argument("--sweep-periods", type=int, default=300)
    args = parser.parse_args()
    print(f"machine: {numba.config.NUMBA_NUM_THREADS} numba threads, load average {os.getloadavg()[0]:.2f} (other jobs)")
    single(args.periods)
    sweep_bench(args.speeds, args.sweep_periods)
    new_vs_old(min(args.speeds, 200), args.sweep_periods)


if __name__ == "__main__":
    main()
