"""mlddpg's speed benchmarks (``python -m benchmarks.speed [section ...]``): one module per
section, the shared measuring in ``harness``; ``sb3_ddpg.py`` and ``d3rlpy_fqe.py`` are the
references' children, run in their own venvs."""
