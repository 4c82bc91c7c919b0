"""The FQE study's per-snapshot numbers (studies/fqe/fqe_table.py, docs/results/fqe.md): each
snapshot's FQE estimate and its truth, both seed means of the discounted value of the data's
episode starts (docs/fqe.md#the-estimate, #checked-against-the-truth-on-the-same-quantity),
and the estimate's error."""

from __future__ import annotations


def snapshot_gaps(doc: dict) -> list[dict]:
    """Per policy snapshot of an fqe.json: its name, the FQE estimate and the truth (seed
    means) and FQE minus truth (None where there is no truth: no plant to run)."""
    return [{"name": p["name"], "value": p["value_mean"], "truth": p["truth_mean"],
             "gap": None if p["truth_mean"] is None else p["value_mean"] - p["truth_mean"]}
            for p in doc["policies"]]
