"""Where the saturation penalty holds the actor: on the ERD's states, or also on the states the
greedy policy visits (docs/results/fidelity.md, 3.4).

    python studies/fidelity/penalty_support.py ERD RUN_DIR ...

For each finished run: the share of the final policy's action components beyond +-bound (the
penalty's, in scaled units) on every 30th observation of the run's ERD prefix. The same share
on the evaluation episode's states is the report's "beyond +-5" column.
"""

from __future__ import annotations

import argparse

import numpy as np
import torch

from mlddpg.data import erd as erd_mod
from mlddpg.learn.policy_file import load_policy
from mlddpg.report.studies import penalty


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("erd")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--every", type=int, default=30, help="every n-th observation of the prefix")
    args = ap.parse_args()
    whole = erd_mod.load(args.erd)
    print("| run | ERD observations | beyond the bound on the ERD's states | largest abs action |")
    print("| --- | --- | --- | --- |")
    for run in args.runs:
        pol = load_policy(run)
        o = whole.prefix(pol.spec.size).obs(pol.spec.obs_type)[0][::args.every]
        o = torch.as_tensor(np.asarray(o, dtype=np.float32))
        with torch.no_grad():
            a = pol.actor.greedy()(o.expand(len(pol.seeds), *o.shape)).numpy()
        bound = float(pol.train["saturation_bound"])
        b = penalty.beyond_bound(a, bound)
        print(f"| {run} | {len(o)} | {b['share']:.3f} | {b['max_abs']:.1f} |")


if __name__ == "__main__":
    main()
