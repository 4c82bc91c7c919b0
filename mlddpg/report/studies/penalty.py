"""Where the saturation penalty holds the actor (studies/fidelity/penalty_support.py,
docs/results/fidelity.md 3.4): the share of the final policies' action components beyond the
penalty's bound (docs/method.md#the-saturation-penalty), on the states the script feeds them."""

from __future__ import annotations

import numpy as np


def beyond_bound(actions: np.ndarray, bound: float) -> dict:
    """The share of action components with |a| > ``bound`` (in scaled units) over every seed,
    state and component, and the largest |a| (compared in the actions' own dtype)."""
    a = np.abs(np.asarray(actions))
    return {"share": float((a > bound).mean()), "max_abs": float(a.max())}
