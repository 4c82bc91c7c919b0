"""params.yaml as frozen dataclasses, the plant constants, the observation types, and the registries
(plants, algorithms).

Imports only mlddpg.common."""
