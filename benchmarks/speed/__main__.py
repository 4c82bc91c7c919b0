"""mlddpg benchmarks: prints each figure beside what it is compared against.

    python -m benchmarks.speed            # everything
    python -m benchmarks.speed collect    # one section

Figures are medians of interleaved repeats measured in this one run, on one core.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from benchmarks.speed import busy, collect, evaluate, floor, fqe, learn, members, octopus, online, scaling
from benchmarks.speed.harness import pin

SECTIONS = {"collect": collect.section, "octopus": octopus.section, "learn": learn.section,
            "evaluate": evaluate.section, "online": online.section, "busy": busy.section,
            "fqe": fqe.section, "floor": floor.section, "scaling": scaling.section,
            "members": members.section, "members-bits": members.agreement}

# the hidden entry points the sections run in fresh processes: name -> its call on the arguments
CHILDREN = {
    "_learn": lambda a: learn.child(int(a[0]), bool(int(a[1])), *map(int, a[2:3]), *a[3:4]),
    "_scale": lambda a: scaling.child(*map(int, a[0:4])),
    "_floor": lambda a: floor.child(int(a[0]), int(a[1]), *a[2:4]),
    "_online": lambda a: online.child(int(a[0]), a[1]),
    "_fqe": lambda a: fqe.child(int(a[0]), int(a[1]), bool(int(a[2])), int(a[3])),
    "_members": lambda a: members.child(int(a[0]), a[1]),
}


def main() -> None:
    if sys.argv[1:2] and sys.argv[1] in CHILDREN:
        return CHILDREN[sys.argv[1]](sys.argv[2:])
    ap = argparse.ArgumentParser(prog="python -m benchmarks.speed", description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("sections", nargs="*", choices=[[], *SECTIONS], default=[])
    args = ap.parse_args()
    pin()
    for name in args.sections or SECTIONS:
        SECTIONS[name]()


if __name__ == "__main__":
    np.seterr(all="raise")
    main()
