"""params.yaml as frozen dataclasses, the plant constants, and the registries (plants, algorithms).

Imports only mlddpg.common."""
