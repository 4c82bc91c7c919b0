"""The project's benchmarks: the speed figures of docs/speed.md (``python -m benchmarks.speed``)."""
