"""Families of paired comparisons and their multiplicity correction (docs/method.md#endpoints,
#statistics).

A family is a set of tests read together (the endpoints name two: ML-DDPG minus the paper's
DDPG, and minus DDPG with a fixed input standardisation, over the same settings). Each member
is a vector of per-seed paired differences; its test is the two-sided one-sample t-test of
mean 0 (n - 1 degrees of freedom), and within the family the p-values are adjusted by Holm's
step-down procedure (Holm 1979), which keeps the familywise error at ``ALPHA`` for any
dependence between the tests. Beside each: the unadjusted 95% t-interval, the
Bonferroni-width interval (level 1 - ALPHA / m: a simultaneous interval for the m members,
conservative next to Holm's test), and the sign count with its exact two-sided sign test.
"""

from __future__ import annotations

from collections.abc import Sequence
from fnmatch import fnmatchcase
from math import comb

import numpy as np

from mlddpg.report.stats import LEVEL, MIN_N, interval, t_coverage

ALPHA = 1 - LEVEL


def t_test(values) -> float | None:
    """Two-sided p-value of the one-sample t-test of mean 0: t = mean / (s / sqrt(n)), s with
    ddof 1, p = P(|T_{n-1}| >= |t|); None below n = 2. With s = 0: p = 1 where the mean is 0,
    else 0 (every difference the same non-zero number)."""
    x = np.asarray(values, dtype=np.float64)
    if len(x) < 2:
        return None
    mean, s = float(x.mean()), float(x.std(ddof=1))
    if s == 0:
        return 1.0 if mean == 0 else 0.0
    t = abs(mean) / (s / np.sqrt(len(x)))
    return max(0.0, 1.0 - t_coverage(t, len(x) - 1))


def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm's step-down adjusted p-values, in the input's order: with p_(1) <= ... <= p_(m),
    p~_(i) = max over j <= i of min(1, (m - j + 1) p_(j)). A member is rejected at familywise
    level a exactly where its adjusted p-value is below a."""
    p = np.asarray(pvalues, dtype=np.float64)
    m = len(p)
    order = np.argsort(p, kind="stable")
    adjusted = np.minimum(1.0, (m - np.arange(m)) * p[order])
    adjusted = np.maximum.accumulate(adjusted)
    out = np.empty(m)
    out[order] = adjusted
    return out.tolist()


def sign_count(values) -> dict:
    """How many differences are positive and negative (zeros left out), and the exact two-sided
    sign test's p-value: 2 P(B <= min(k+, k-)) for B ~ Binomial(k+ + k-, 1/2), at most 1."""
    x = np.asarray(values, dtype=np.float64)
    pos, neg = int((x > 0).sum()), int((x < 0).sum())
    n = pos + neg
    tail = sum(comb(n, i) for i in range(min(pos, neg) + 1)) / 2 ** n if n else 1.0
    return {"positive": pos, "negative": neg, "p": min(1.0, 2 * tail)}


def family(members: dict[str, Sequence[float]], alpha: float = ALPHA) -> dict:
    """Each member's per-seed differences: n, mean, the 95% t-interval, the Bonferroni-width
    interval (level 1 - alpha / m), the t-test's p-value unadjusted and Holm-adjusted within
    the family (members of n < 2 have no test and do not count in m), and the sign count."""
    names = list(members)
    p = {k: t_test(members[k]) for k in names}
    tested = [k for k in names if p[k] is not None]
    adjusted = dict(zip(tested, holm([p[k] for k in tested])))
    m = len(tested)
    out = {}
    for k in names:
        ci = interval(members[k])
        wide = interval(members[k], level=1 - alpha / m) if m and ci["n"] >= MIN_N else None
        out[k] = {**ci, "p": p[k], "p_holm": adjusted.get(k),
                  "rejected": adjusted.get(k) is not None and adjusted[k] < alpha,
                  "bonferroni": None if wide is None else
                  {"level": 1 - alpha / m, "ci_low": wide["ci_low"], "ci_high": wide["ci_high"]},
                  "signs": sign_count(members[k])}
    return {"members": out, "m": m, "alpha": alpha, "correction": "Holm"}


def select(settings: Sequence[str], patterns: Sequence[str]) -> list[str]:
    """The settings (``env/obs/size`` names) any of the glob ``patterns`` matches, in order."""
    return [s for s in settings if any(fnmatchcase(s, p) for p in patterns)]
