"""A training run's identity and files: RunSpec and run.json (spec.py), curve.csv (curve.py),
and reading finished run folders (folders.py)."""
