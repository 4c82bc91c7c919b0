"""fqe.json's format, owned here for its writer (``evaluate.fqe_run``) and its readers (the
report, `mlddpg fqe`'s summary line), without the fitting code: its name and version, and the
one-line warning for a fit that had not converged."""

from __future__ import annotations

FQE_FORMAT, FQE_VERSION = "mlddpg-fqe", 1


def unconverged(doc: dict) -> str | None:
    """The one-line warning for an fqe.json whose fit had not converged (``evaluate.fqe
    .convergence``), None where it had or the file predates the record."""
    if doc.get("converged", True):
        return None
    convs = [d["convergence"] for d in doc["data"] if "convergence" in d]
    if any(c["max_relative_change"] is None for c in convs):
        return (f"FQE of {doc['run']} cannot be judged converged: its {doc['fqe']['steps']:,} "
                "regression steps hold no two windows with a copy into Q' each; raise fqe.steps (--steps)")
    worst = max(convs, key=lambda c: c["max_relative_change"])
    return (f"FQE of {doc['run']} had not converged: an estimate's mean over the last "
            f"{worst['window']:,} of {doc['fqe']['steps']:,} regression steps moved by "
            f"{100 * worst['max_relative_change']:.0f}% from the {worst['window']:,} before (more "
            f"than {100 * worst['threshold']:.0f}%): do not trust its values as they stand (more fqe.steps, "
            "--steps, may help; docs/fqe.md \"Convergence\")")
