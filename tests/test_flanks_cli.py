"""The coast flanks through the whole chain (issue 14), on the paper's symmetric pair with a
mirror-consistent synthetic FE compliance (the coast flank's record is the drive flank's
seen in the mirror, as the physics of a symmetric tooth demands; the FE's own coast block
is checked against the mirror in tests/test_fem_flanks.py): ltca, stiffness, impact and
dynamics on the coast flanks equal the drive ones; bad flank input is one line, exit 2."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from pipelines import cli
from pipelines.commands import ltca as ltca_stage
from test_ltca_cli import synthetic_compliances
from test_mesh_phase import gear_route_phase, spec_of

CASE = "cases/paper_symmetric_20.toml"
FAST = ["--set", "ltca.axial_points=12", "--set", "ltca.dense_positions=64"]


@pytest.fixture()
def run(tmp_path: Path, capsys: pytest.CaptureFixture, monkeypatch: pytest.MonkeyPatch):
    monkeypatch.setattr(ltca_stage, "compliances", synthetic_compliances)

    def call(*argv: str) -> dict:
        capsys.readouterr()
        code = cli.main([*argv, "--runs", str(tmp_path / "runs"), "--cache", str(tmp_path / "c.sqlite"), "--json", *FAST])
        assert code == 0, capsys.readouterr().err
        return json.loads(capsys.readouterr().out)

    return call


def _close(a, b, rtol: float = 1e-6) -> None:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape and np.abs(a - b).max() <= rtol * np.abs(b).max()


def test_symmetric_pair_coast_equals_drive_through_the_chain(run) -> None:
    coast = ["--set", "operating.loaded_flank=coast"]
    drive_ltca, coast_ltca = run("ltca", CASE), run("ltca", CASE, *coast)
    assert set(drive_ltca) == set(coast_ltca)
    for key in ("K_m_N_per_m", "te_loaded_um", "te_unloaded_um", "load_share", "deformation_um"):
        _close(coast_ltca[key], drive_ltca[key])
    st = run("stiffness", CASE)
    assert st["coast"]["mean_N_per_m"] == pytest.approx(st["mean_N_per_m"], rel=1e-6)
    assert st["coast"]["peak_to_peak_N_per_m"] == pytest.approx(st["peak_to_peak_N_per_m"], rel=1e-6)
    st_c = run("stiffness", CASE, *coast)
    assert "coast" not in st_c and st_c["loaded_flank"] == "coast"
    _close(st_c["fourier"]["sin"], st["fourier"]["sin"])
    imp_d, imp_c = run("impact", CASE), run("impact", CASE, *coast)
    for key in ("impact_force_N", "impact_duration_s", "impact_velocity_m_per_s", "q_s_m_per_N", "theta_deg"):
        assert imp_c[key] == pytest.approx(imp_d[key], rel=1e-6)
    dyn = ["--periods", "120"]
    dyn_d, dyn_c = run("dynamics", CASE, *dyn), run("dynamics", CASE, *dyn, *coast)
    for key in ("displacement_pp_um", "dynamic_load_max_N", "dynamic_load_mean_N"):
        assert dyn_c[key] == pytest.approx(dyn_d[key], rel=1e-6)


def test_the_mirror_matters_on_an_unsymmetric_compliance(run, monkeypatch: pytest.MonkeyPatch) -> None:
    """Handing the coast view the coast record unmirrored (a wrong frame) changes the result:
    the check above is not trivially met."""
    def unmirrored(case, ctx, flank="drive"):
        drive = synthetic_compliances(case, ctx, "drive")
        return drive if flank == "drive" else tuple(replace(c, flank="coast") for c in drive)

    monkeypatch.setattr(ltca_stage, "compliances", unmirrored)
    drive, coast = run("ltca", CASE), run("ltca", CASE, "--set", "operating.loaded_flank=coast")
    diff = np.abs(np.subtract(coast["K_m_N_per_m"], drive["K_m_N_per_m"])).max() / np.abs(drive["K_m_N_per_m"]).max()
    assert diff > 1e-3


def test_dynamics_with_backlash_has_a_back_mesh_and_a_torque_history(run) -> None:
    out = run("dynamics", CASE, "--periods", "120", "--set", "dynamics.backlash_um=10",
              "--set", 'dynamics.torque_history="step"', "--set", "dynamics.torque_step_time_s=0.004")
    back, hist = out["model"]["back_mesh"], out["model"]["torque_history"]
    assert back["stiffness_mean_N_per_m"] > 0 and len(back["mesh_vector"]) == 7
    # the back mesh's phase offset went from both stiffness records to the model: the gear route's
    assert back["phase_periods"] == pytest.approx(gear_route_phase(spec_of("paper_symmetric_20.toml")), abs=1e-9)
    assert hist == {"before": 1.0, "after": -1.0, "at_s": 0.004, "amplitude": 0.0, "frequency_Hz": 0.0}
    # after the reversal (4 ms of 28 ms) the back flanks carry the torque: the steady mean load is -W
    assert out["dynamic_load_max_N"] < 0
    assert out["dynamic_load_mean_N"] == pytest.approx(-out["model"]["static_normal_load_N"], rel=0.02)


@pytest.mark.parametrize("sets, key", [
    (["operating.pinion_torque_Nm=-100"], "operating.pinion_torque_Nm"),
    (['operating.loaded_flank="back"'], "operating.loaded_flank"),
    (["dynamics.torque_amplitude_Nm=10"], "dynamics.torque_amplitude_Nm"),
    (['dynamics.torque_history="step"'], "dynamics.backlash_um"),
    (['dynamics.torque_history="sine"', "dynamics.torque_amplitude_Nm=10", "dynamics.backlash_um=5"], "dynamics.torque_frequency_Hz"),
])
def test_bad_flank_or_torque_input_is_one_line_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture, sets: list[str], key: str) -> None:
    argv = ["dynamics", CASE, "--runs", str(tmp_path), "--cache", str(tmp_path / "c.sqlite")]
    for s in sets:
        argv += ["--set", s]
    capsys.readouterr()
    code = cli.main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and key in err[0], err


RELIEFS = {"pinion_tip_relief_um": 6.0, "pinion_tip_relief_length_mm": 1.2, "gear_root_relief_um": 3.0,
           "gear_root_relief_length_mm": 0.8, "crowning_um": 4.0}


def _sets(prefix: str) -> list[str]:
    return [a for k, v in RELIEFS.items() for a in ("--set", f"ltca.{prefix}{k}={v}")]


def test_equal_modifications_on_both_flanks_give_coast_equal_drive(run) -> None:
    """Symmetric pair: the drive reliefs and crowning on the drive run equal the same coast_
    ones on the coast run; the coast run does not take the drive keys (unmodified otherwise)."""
    coast = ["--set", "operating.loaded_flank=coast"]
    drive = run("ltca", CASE, *_sets(""))
    _close(run("ltca", CASE, *coast, *_sets("coast_"))["K_m_N_per_m"], drive["K_m_N_per_m"])
    _close(run("ltca", CASE, *coast, *_sets("coast_"))["te_loaded_um"], drive["te_loaded_um"])
    plain = run("ltca", CASE, *coast, *_sets(""))
    _close(plain["K_m_N_per_m"], run("ltca", CASE, *coast)["K_m_N_per_m"])
    assert np.abs(np.subtract(plain["te_loaded_um"], drive["te_loaded_um"])).max() > 0.05


def test_a_coast_relief_changes_the_coast_run_not_the_drive_run(run) -> None:
    """A coast relief leaves the drive LTCA as it was (its cache entry too) and changes the coast one."""
    coast = ["--set", "operating.loaded_flank=coast"]
    before_d, before_c = run("ltca", CASE), run("ltca", CASE, *coast)
    after_d, after_c = run("ltca", CASE, *_sets("coast_")), run("ltca", CASE, *coast, *_sets("coast_"))
    assert after_d["source"] == "cache" and after_d["K_m_N_per_m"] == before_d["K_m_N_per_m"]
    assert after_c["source"] == "computed"
    assert np.abs(np.subtract(after_c["te_loaded_um"], before_c["te_loaded_um"])).max() > 0.05


def test_a_bad_coast_relief_names_its_key(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    """An amount without a length: one line naming the coast key, on a drive run too."""
    capsys.readouterr()
    code = cli.main(["ltca", CASE, "--runs", str(tmp_path), "--cache", str(tmp_path / "c.sqlite"),
                     "--set", "ltca.coast_gear_tip_relief_um=5"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and "ltca.coast_gear_tip_relief_length_mm" in err[0], err
