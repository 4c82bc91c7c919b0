"""Experience Replay Databases: the ERD file (erd.py), its transitions as tensors (replay.py),
collecting one on a plant (collect.py) and Minari datasets in and out (minari_io.py).

Data does not know who learns from it: nothing here imports mlddpg.learn."""
