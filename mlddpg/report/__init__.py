"""`mlddpg report`: Table II, the paper's metrics, paired statistics, the objectives and online
sections, and the report's figures (figures.py)."""
