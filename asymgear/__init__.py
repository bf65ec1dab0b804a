"""asymgear: asymmetric helical gear pairs, from the rack to the nonlinear dynamics.

The documented Python entry point. The stages live in the top-level packages ``geometry``,
``fem``, ``ltca`` and ``dynamics`` (each imports only from those before it); ``pipelines``
holds the command line, the case files, the cache and the reports.

    import asymgear
    asymgear.__version__          # the installed version
    asymgear.main(["keys"])       # the command line in-process; returns the exit code

``python -m asymgear ...`` and the ``asymgear`` command run :func:`main`.
"""

from __future__ import annotations

from typing import Sequence

from asymgear._version import __version__ as __version__

#: The top-level packages this distribution installs: one namespace.
PACKAGES = ("asymgear",)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``asymgear`` command line with ``argv`` (default: ``sys.argv[1:]``); the exit code."""
    from asymgear.pipelines.cli import main as cli

    return cli(argv)
