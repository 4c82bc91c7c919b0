"""Below everything: errors, atomic files, seeding, typed config parsing, thread settings, OU noise.

Nothing here knows about plants, data or learning; every other layer may import it."""
