"""Does a fresh clone reproduce the committed dvc.lock?

    python3 tools/check_lock.py [--dir DIR] [--keep]

Clones this repository's HEAD into DIR (a temporary folder by default), runs `make repro` there
(a new .venv, no data/, no DVC cache: every stage runs), then compares the clone's dvc.lock
with the committed one, stage by stage and output by output, and lists what `git status`
shows in the clone. Exit 0 when every hash matches and the clone is clean, 1 otherwise.

The promise holds on the machine kind that wrote the lock, with the thread counts of
params.yaml (OMP_NUM_THREADS is not read); the Rerun recordings are not DVC outputs
(their bytes differ on every write), see docs/reliability.md#a-reproducible-dvclock.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml


def _entries(lock: dict) -> dict[tuple[str, str, str], str]:
    """(stage, kind, path) -> md5 of every dependency and output a lock records."""
    out = {}
    for stage, body in lock.get("stages", {}).items():
        for kind in ("deps", "outs"):
            for item in body.get(kind, []):
                out[(stage, kind, item["path"])] = item.get("md5")
    return out


def compare(committed: dict, fresh: dict) -> list[str]:
    """One line per dependency or output whose hash differs, or that only one lock has."""
    a, b = _entries(committed), _entries(fresh)
    lines = []
    for key in sorted(set(a) | set(b)):
        stage, kind, path = key
        if a.get(key) != b.get(key):
            what = "missing in the fresh lock" if key not in b else \
                "not in the committed lock" if key not in a else "hash differs"
            lines.append(f"{stage}: {kind[:-1]} {path}: {what}")
    params = [s for s in set(committed.get("stages", {})) & set(fresh.get("stages", {}))
              if committed["stages"][s].get("params") != fresh["stages"][s].get("params")]
    lines += [f"{s}: params differ" for s in sorted(params)]
    return lines


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--dir", type=Path, help="where to clone (default: a temporary folder)")
    ap.add_argument("--keep", action="store_true", help="keep the clone afterwards")
    args = ap.parse_args()
    src = Path(subprocess.run(["git", "rev-parse", "--show-toplevel"], capture_output=True, text=True,
                              check=True).stdout.strip())
    base = args.dir or Path(tempfile.mkdtemp(prefix="mlddpg-lock-check-"))
    clone = base / "clone"
    subprocess.run(["git", "clone", "-q", str(src), str(clone)], check=True)
    head = subprocess.run(["git", "-C", str(clone), "rev-parse", "--short", "HEAD"], capture_output=True,
                          text=True, check=True).stdout.strip()
    log_path = base / "repro.log"  # outside the clone: its git status must stay clean
    print(f"cloned {src} at {head} into {clone}; running `make repro` (log: {log_path})", flush=True)
    t0 = time.time()
    with open(log_path, "w") as log:
        done = subprocess.run(["make", "repro"], cwd=clone, stdout=log, stderr=subprocess.STDOUT)
    stages = log_path.read_text().count("Running stage")
    print(f"make repro: exit {done.returncode}, {stages} stages, {time.time() - t0:.0f} s")
    committed = yaml.safe_load(subprocess.run(["git", "-C", str(clone), "show", "HEAD:dvc.lock"],
                                              capture_output=True, text=True, check=True).stdout)
    fresh = yaml.safe_load((clone / "dvc.lock").read_text())
    differs = compare(committed, fresh)
    dirty = subprocess.run(["git", "-C", str(clone), "status", "--porcelain"], capture_output=True,
                           text=True, check=True).stdout.splitlines()
    n = len(_entries(committed))
    print(f"{n - len(differs)} of {n} recorded hashes reproduced" if n else "the committed lock is empty")
    for line in differs:
        print("  " + line)
    print("git status in the clone: " + ("clean" if not dirty else ", ".join(dirty)))
    ok = done.returncode == 0 and not differs and not dirty
    if not args.keep and ok:
        shutil.rmtree(clone, ignore_errors=True)
        log_path.unlink(missing_ok=True)
        if args.dir is None:
            base.rmdir()
    print("reproduced" if ok else f"NOT reproduced (the clone stays in {clone})")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
