"""The distribution: the ``asymgear`` entry point, its version, and the one top-level name it
installs (the stage folders are mapped into ``asymgear`` by pyproject's package-dir)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import tomllib
from importlib.metadata import packages_distributions, version
from pathlib import Path

import pytest

import asymgear

ROOT = Path(__file__).resolve().parents[1]
#: The only top-level name the distribution installs.
TOP = "asymgear"
#: The repository folders that are packages of ``asymgear`` only: no bare import finds them.
BARE = ("geometry", "fem", "ltca", "dynamics", "pipelines")


def _listed() -> list[str]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]


def test_every_package_of_the_repository_is_listed_and_nothing_else() -> None:
    folders = sorted(
        ".".join(p.parent.relative_to(ROOT).parts) for p in ROOT.rglob("__init__.py")
        if not p.relative_to(ROOT).parts[0].startswith((".", "tests", "benchmarks", "build"))
    )
    found = sorted(f if f.split(".")[0] == "asymgear" else f"asymgear.{f}" for f in folders)
    assert sorted(_listed()) == found
    assert {n.split(".")[0] for n in _listed()} == {TOP}


def test_no_other_installed_distribution_owns_our_top_level_name() -> None:
    owners = packages_distributions()
    assert set(owners.get(TOP, [TOP])) == {TOP}, f"{TOP} is also installed by {owners[TOP]}"


def test_version_import_module_and_script() -> None:
    assert asymgear.__version__ == version("asymgear")
    out = subprocess.run([sys.executable, "-m", "asymgear", "--version"], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == f"asymgear {asymgear.__version__}"
    script = Path(sys.executable).parent / "asymgear"
    if script.exists():
        out = subprocess.run([str(script), "--version"], capture_output=True, text=True, check=True)
        assert out.stdout.strip() == f"asymgear {asymgear.__version__}"
    assert asymgear.main(["keys"]) == 0


def _run(python: Path, *args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(python), *args], cwd=cwd, capture_output=True, text=True, timeout=120)


@pytest.mark.skipif(shutil.which("git") is None or not (ROOT / ".git").exists(), reason="needs the git checkout")
def test_a_plain_install_into_a_fresh_environment_is_one_namespace(tmp_path: Path) -> None:
    """``pip install .`` (not editable) into a fresh virtual environment, used from outside the
    repository. Nothing is downloaded (~10 s): the environment has no pip of its own and reaches
    pip, setuptools and the dependencies through a .pth line naming this environment's
    site-packages (a plain path line, so the editable install's finder there stays off), and the
    wheel is built without isolation from a copy of the tracked tree (the build writes build/
    and *.egg-info next to the sources)."""
    files = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                           cwd=ROOT, capture_output=True, text=True, check=True).stdout.split("\0")
    tree = tmp_path / "tree"
    for name in filter(None, files):
        if (ROOT / name).is_file():  # a file deleted in the work tree is still listed
            (tree / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, tree / name)
    env = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(env)], check=True, timeout=60)
    python = env / "bin" / "python"
    site = Path(_run(python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])", cwd=tmp_path).stdout.strip())
    (site / "_dependencies.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    pip = _run(python, "-m", "pip", "install", "-q", "--no-deps", "--no-build-isolation", "--no-index", str(tree), cwd=tmp_path)
    assert pip.returncode == 0, pip.stderr[-2000:]

    outside = tmp_path / "elsewhere"
    outside.mkdir()
    clean = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTHONHOME")}
    probe = subprocess.run([str(python), "-c", "import asymgear.ltca, asymgear.pipelines.cli; print(asymgear.ltca.__file__)"],
                           cwd=outside, capture_output=True, text=True, env=clean, timeout=60)
    assert probe.returncode == 0, probe.stderr
    assert Path(probe.stdout.strip()).is_relative_to(site / TOP)
    for name in BARE:
        bare = subprocess.run([str(python), "-c", f"import {name}"], cwd=outside, capture_output=True, text=True, env=clean, timeout=60)
        assert bare.returncode != 0 and f"No module named '{name}'" in bare.stderr, (name, bare.stderr)
    out = subprocess.run([str(python), "-m", "asymgear", "--version"], cwd=outside, capture_output=True, text=True, env=clean, timeout=60)
    assert out.returncode == 0 and out.stdout.strip() == f"asymgear {version(TOP)}", out.stderr
    keys = subprocess.run([str(python), "-m", "asymgear", "keys"], cwd=outside, capture_output=True, text=True, env=clean, timeout=60)
    assert keys.returncode == 0, keys.stderr  # the commands are discovered inside the installed package

    installed = sorted(p.name for p in site.iterdir() if p.name not in ("_dependencies.pth", "__pycache__"))
    assert installed == [TOP, f"{TOP}-{version(TOP)}.dist-info"]
