"""Data package: world models (PDDL domains, arena and object catalogues, example tasks)."""
