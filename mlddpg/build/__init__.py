"""The composition layer: what a training command hands the trainer (the run, its data source,
its layer 1, its curve evaluator), built from the params, the data and the plant, and the
inputs the commands load (``build.inputs``: an ERD prefix, how to make a missing file).

Everything that decides what a run learns from lives here, not in the CLI, so it is a code
dependency of the pipeline's stages."""
