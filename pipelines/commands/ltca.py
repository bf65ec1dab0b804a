"""``asymgear ltca CASE [--positions N] [--json]``: loaded tooth contact analysis over one mesh period."""

from __future__ import annotations

import argparse
import numpy as np


from asymgear.pipelines import options
from asymgear.pipelines.commands import common
from asymgear.pipelines.stages import ltca as stage


def _run(args: argparse.Namespace) -> int:
    args.overrides += options.positions(args.positions)  # validated like the key
    case = common.load(args)
    return common.report(args, stage.run_ltca(case, common.context(args)), lambda out: (
        f"{case.name}: K_m mean {out['mean_N_per_m']:.4g} N/m, peak-to-peak {out['peak_to_peak_N_per_m']:.4g} N/m "
        f"over {out['positions']} positions ({out['source']}); TE loaded {np.mean(out['te_loaded_um']):.3f} um"
    ))


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("ltca", help="loaded tooth contact analysis: K_m, load sharing, TE over one mesh period")
    common.add_case_arguments(p)
    p.add_argument("--positions", type=int, default=None, metavar="N", help="mesh positions (overrides ltca.positions)")
    p.set_defaults(func=_run)
