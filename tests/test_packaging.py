"""The distribution: the ``asymgear`` entry point, its version, and the top-level names it claims."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from importlib.metadata import packages_distributions, version
from pathlib import Path

import asymgear

ROOT = Path(__file__).resolve().parents[1]


def _listed() -> list[str]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]


def test_every_package_of_the_repository_is_listed_and_nothing_else() -> None:
    folders = sorted(
        ".".join(p.parent.relative_to(ROOT).parts) for p in ROOT.rglob("__init__.py")
        if not p.relative_to(ROOT).parts[0].startswith((".", "tests", "benchmarks", "build"))
    )
    found = sorted(f if f.split(".")[0] == "asymgear" else f"asymgear.{f}" for f in folders)
    assert sorted(_listed()) == found
    assert sorted({n.split(".")[0] for n in _listed()}) == sorted(asymgear.PACKAGES) == ["asymgear"]


def test_no_other_installed_distribution_owns_our_top_level_names() -> None:
    owners = packages_distributions()
    foreign = {name: sorted(set(owners.get(name, [])) - {"asymgear"}) for name in asymgear.PACKAGES}
    assert not any(foreign.values()), f"top-level names also installed by: {foreign}"
    assert "asymgear" in owners.get("asymgear", ["asymgear"])


def test_version_import_module_and_script() -> None:
    assert asymgear.__version__ == version("asymgear")
    out = subprocess.run([sys.executable, "-m", "asymgear", "--version"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"asymgear {asymgear.__version__}"
    script = Path(sys.executable).parent / "asymgear"
    if script.exists():
        out = subprocess.run([str(script), "--version"], capture_output=True, text=True, check=True)
        assert out.stdout.strip() == f"asymgear {asymgear.__version__}"
    assert asymgear.main(["keys"]) == 0
