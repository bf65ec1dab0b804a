"""``asymgear check`` and ``asymgear geometry``: output keys, files, and one-line errors (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from asymgear.geometry.errors import GeometricLimitError, InputError
from asymgear.pipelines.cli import main
from asymgear.pipelines.stages import geometry as geometry_stage
from asymgear.pipelines.case import load_case

CASES = Path(__file__).resolve().parents[1] / "cases"
CASE = str(CASES / "paper_asymmetric_25.toml")


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_check_json_keys(capsys) -> None:
    info = _json(capsys, ["check", CASE, "--json"])
    for key in ("transverse_contact_ratio", "total_contact_ratio"):
        assert set(info[key]) == {"drive", "coast"}
    for key in ("overlap_ratio", "base_helix_angle_deg", "centre_distance_mm"):
        assert isinstance(info[key], float)
    for name in ("pinion", "gear"):
        g = info[name]
        for key in ("tip_thickness_mm", "mass_kg", "polar_inertia_kg_m2"):
            assert isinstance(g[key], float) and g[key] > 0
        for key in ("base_radius_mm", "form_radius_mm"):
            assert set(g[key]) == {"drive", "coast"}
    assert info["centre_distance_mm"] == pytest.approx((26 + 75) * 2 / 0.930417568 / 2, rel=1e-6)


def test_check_prints_quantities(capsys) -> None:
    assert main(["check", CASE]) == 0
    out = capsys.readouterr().out
    assert "transverse contact ratio" in out and "mm" in out and "kg m^2" in out and "{" not in out


def test_geometry_writes_files(tmp_path: Path, capsys) -> None:
    import gmsh
    import trimesh

    out = tmp_path / "geo"
    info = _json(capsys, ["geometry", CASE, "--set", "pair.gear_teeth=31", "--set", "bodies.gear_hub_radius_mm=12",
                          "-o", str(out), "--json"])
    names = {Path(f).name for f in info["files"]}
    assert names == {f"{g}{ext}" for g in ("pinion", "gear") for ext in ("_profile.csv", ".stl", ".step")} | {"pair_transverse.png"}
    assert (out / "summary.json").is_file()
    rows = (out / "pinion_profile.csv").read_text().splitlines()
    assert rows[0] == "x_mm,y_mm,label" and len(rows) > 200
    mesh = trimesh.load(out / "pinion.stl")
    assert mesh.is_watertight
    volume_mm3 = info["pinion"]["mass_kg"] / 7850.0 * 1e9
    assert mesh.volume == pytest.approx(volume_mm3, rel=2e-3)
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        tags = gmsh.model.occ.importShapes(str(out / "pinion.step"))
        gmsh.model.occ.synchronize()
        vol = sum(gmsh.model.occ.getMass(d, t) for d, t in tags if d == 3)
    finally:
        gmsh.finalize()
    assert vol == pytest.approx(volume_mm3, rel=2e-3)
    assert (out / "pair_transverse.png").read_bytes()[:4] == b"\x89PNG"


def _one_line_error(capsys, argv, needle, kind="error"):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith(f"asymgear: {kind}: {argv[1]}: ")
    assert needle in err
    return err


@pytest.mark.parametrize(
    "overrides, needle, limit",
    [
        (["geometry.min_tip_thickness_coefficient=0.8"], "geometry.min_tip_thickness_coefficient: pinion tip land", "tip_thickness"),
        (["geometry.min_tip_thickness_coefficient=0", "rack.pressure_angle_drive_deg=40", "rack.pinion_profile_shift_coefficient=1.0",
          "rack.tip_radius_coefficient_drive=0.05", "rack.tip_radius_coefficient_coast=0.05"], "pinion tip land -0.004 mm (transverse)", "pointed_tip"),
        (["pair.pinion_teeth=13", "rack.pressure_angle_drive_deg=20", "rack.pressure_angle_coast_deg=25"],
         "rack.pinion_profile_shift_coefficient: pinion undercut on the drive flank", "undercut"),
        (["pair.pinion_teeth=13"], "rack.pinion_profile_shift_coefficient: pinion undercut on the coast flank", "undercut"),
        (["rack.dedendum_coefficient=1.1", "rack.pressure_angle_drive_deg=20"], "the gear tip meets the pinion drive fillet (interference)", "interference"),
        (["pair.helix_angle_deg=0", "rack.addendum_coefficient=0.6", "rack.dedendum_coefficient=0.85", "rack.tip_radius_coefficient_drive=0.2",
          "rack.tip_radius_coefficient_coast=0.2"], "no continuous mesh on the drive flanks: total contact ratio", "contact_ratio"),
        (["bodies.pinion_hub_radius_mm=26"], "bodies.pinion_hub_radius_mm: 26.000 mm must be below the pinion root radius", None),
        (["bodies.gear_rim_thickness_mm=60"], "bodies.gear_rim_thickness_mm", None),
        (["rack.pressure_angle_drive_deg=40"], "rack.tip_radius_coefficient_drive: rack tip rounds overlap", "rack_tip"),
        (["rack.dedendum_coefficient=1.9", "rack.pressure_angle_drive_deg=40", "rack.tip_radius_coefficient_drive=0",
          "rack.tip_radius_coefficient_coast=0"], "rack.dedendum_coefficient: the rack tooth is pointed", "rack_tip"),
    ],
)
@pytest.mark.parametrize("command", ["check", "geometry"])
def test_bad_design_one_line_exit_2(capsys, tmp_path, command, overrides, needle, limit) -> None:
    """One line, exit 2; a geometric limit is a GeometricLimitError naming the limit, bad input an InputError."""
    argv = [command, CASE] + [a for o in overrides for a in ("--set", o)]
    if command == "geometry":
        argv += ["-o", str(tmp_path)]
    _one_line_error(capsys, argv, needle, "infeasible design" if limit else "error")
    with pytest.raises(InputError) as err:
        geometry_stage.result(load_case(CASE, overrides))
    assert getattr(err.value, "limit", None) == limit and isinstance(err.value, GeometricLimitError) == (limit is not None)
    if command == "geometry":
        assert not any(tmp_path.iterdir())


def test_run_stage_writes_into_the_stage_folder(tmp_path: Path) -> None:
    from asymgear.pipelines.stages import geometry as stage
    from asymgear.pipelines.commands.common import StageContext
    from asymgear.pipelines.case import load_case

    case = load_case(CASE, ["pair.gear_teeth=27", "bodies.gear_hub_radius_mm=10"])
    ctx = StageContext(tmp_path / "runs", tmp_path / "cache.sqlite")
    info = stage.run_stage(case, ctx)
    folder = tmp_path / "runs" / case.name / "geometry"
    assert {Path(f).parent for f in info["files"]} == {folder}
    assert json.loads((folder / "summary.json").read_text())["centre_distance_mm"] == pytest.approx(info["centre_distance_mm"])
    assert stage.result(case, ctx).gear.teeth == 27
