"""The DVC pipeline's tooling: each stage's code dependencies (deps.py), and `mlddpg sweep`,
the stages as Ray tasks (sweep.py, ray_tasks.py)."""
