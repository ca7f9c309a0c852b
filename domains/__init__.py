"""Ground floor: the RoboCup@Work world in Python beside its data (`atwork/`).

Arena, grid path search, catalogue, task model and parser, world state, YAML loading,
the error root and the skill contract.
"""
