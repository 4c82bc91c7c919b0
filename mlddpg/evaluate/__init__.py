"""Judging policies on a plant: batched greedy rollouts, the learning curve's evaluations,
`mlddpg eval`, the representation probe, Rerun recordings (recording.py, the only rerun
importer) and the evaluation figures (figures.py)."""
