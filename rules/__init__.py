"""Data package: the `.clp` rule files (core/ and strategies/) and the strategy registry YAML."""
