"""A run folder's file names, written once: what `mlddpg train` writes there (the policy, the
run's identity, the learning curve, the checkpoints, the timing, the snapshots), and what
`mlddpg eval` and `mlddpg fqe` add beside them. Every module that writes or reads one of them
takes its name from here; each file's format stays with its writer."""

from __future__ import annotations

POLICY = "policy.pt"                 # learn/policy_file.py: the final actor and critic
RUN = "run.json"                     # runs/spec.py: the run's identity and settings, written last
CURVE = "curve.csv"                  # runs/curve.py: the learning curve
TIMING = "timing.json"               # runs/spec.py: the last session's measurements (.dvcignore'd)
CHECKPOINT = "checkpoint.pt"         # learn/checkpoint.py: the newest checkpoint
PREVIOUS_CHECKPOINT = "checkpoint.prev.pt"  # the generation before it
SNAPSHOTS = "policies"               # policies/step-<n>.pt (train.snapshot_interval)
EVAL = "eval.json"                   # evaluate/final.py: `mlddpg eval RUN`
FQE = "fqe.json"                     # evaluate/fqe_run.py: `mlddpg fqe RUN`
