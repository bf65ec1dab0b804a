"""``asymgear stiffness CASE [--json]``: periodic mesh-stiffness function (secant and tangent), its fit error, ISO 6336."""

from __future__ import annotations

import argparse

from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import stiffness as stage


def _run(args: argparse.Namespace) -> int:
    case = common.load(args)
    return common.report(args, stage.run_stage(case, common.context(args)), lambda out: (
        f"{case.name}: K_m mean {out['mean_N_per_m']:.4g} N/m, peak-to-peak {out['peak_to_peak_N_per_m']:.4g} N/m; "
        f"fit vs {out['fit_error']['dense_positions']}-position LTCA: max {out['fit_error']['max_rel']:.2%}, "
        f"rms {out['fit_error']['rms_rel']:.2%}; tangent/secant {out['tangent_to_secant_mean']:.4f}; "
        f"transverse K_m / ISO c_gamma_alpha b {out['iso6336']['ratio_K_m_transverse_to_c_gamma_alpha']:.3f}"
    ))


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("stiffness", help="periodic mesh-stiffness fit (Fourier), its error vs a dense LTCA, ISO 6336 comparison")
    common.add_case_arguments(p)
    p.set_defaults(func=_run)
