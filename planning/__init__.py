"""Planning: PDDL problems from a world state, Fast Downward runs, plan parsing and validation."""
