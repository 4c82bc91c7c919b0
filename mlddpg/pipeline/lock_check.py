"""Is the committed dvc.lock current? Every stage's recorded code and params hashes against the
tree's (`make test` runs it through tests/test_dvc_lock.py).

    python -m mlddpg.pipeline.lock_check [--repo DIR]

DVC's own status of every stage, read for its dependencies only: a repository file (one git
tracks, or a folder holding some) or a params.yaml key whose hash differs from dvc.lock's makes
the stage stale. Outputs, and dependencies that are other stages' outputs (data/, absent from a
fresh clone and its empty cache), are allowed to differ or be missing. Exit 0 when no stage is
stale; else one line naming the stale stages and the commands that re-record them, exit 1.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

FIX = ("`dvc repro` re-records them (or `dvc commit -f STAGE` where the change leaves the "
       "outputs as they are)")


def tracked_paths(repo: Path) -> set[str] | None:
    """The files git tracks in ``repo``, or None where git cannot tell (no git, no repository)."""
    try:
        out = subprocess.run(["git", "ls-files"], cwd=repo, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return set(out.stdout.splitlines())


def _tracked(path: str, tracked: set[str] | None) -> bool:
    if tracked is None:
        return not path.startswith("data/")
    return path in tracked or any(t.startswith(path.rstrip("/") + "/") for t in tracked)


def stale(status: dict, tracked: set[str] | None) -> dict[str, list[str]]:
    """Per stale stage, what changed: repository files and ``params.yaml:KEY`` entries, from
    DVC's status (``{stage: [{"changed deps": {path: state or {key: state}}}, ...]}``)."""
    out: dict[str, list[str]] = {}
    for stage, entries in status.items():
        changed: list[str] = []
        for entry in entries if isinstance(entries, list) else []:
            if not isinstance(entry, dict):
                continue
            for path, state in entry.get("changed deps", {}).items():
                if isinstance(state, dict):      # params: {key: "modified" | "new" | "deleted"}
                    changed += [f"{Path(path).name}:{k}" for k in sorted(state)]
                elif _tracked(path, tracked):
                    changed.append(path)
        if changed:   # a repository other than the working directory's names "PATH/dvc.yaml:STAGE"
            out[stage.rpartition("dvc.yaml:")[2]] = changed
    return out


def message(found: dict[str, list[str]]) -> str:
    """The one line: how many stages, the first few with what changed, and the fix."""
    names = sorted(found)
    shown = ", ".join(f"{s} ({', '.join(found[s][:2])}{', ...' if len(found[s]) > 2 else ''})"
                      for s in names[:3])
    more = f" and {len(names) - 3} more" if len(names) > 3 else ""
    return f"dvc.lock is stale for {len(names)} stage(s): {shown}{more}; {FIX}"


def dvc_status(repo: Path) -> dict:
    """DVC's status of every stage of ``repo``'s dvc.yaml."""
    from dvc.repo import Repo

    with Repo(str(repo)) as r:
        return r.status()


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repo", type=Path, default=Path("."))
    args = ap.parse_args(argv)
    found = stale(dvc_status(args.repo), tracked_paths(args.repo))
    if found:
        print(message(found), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
