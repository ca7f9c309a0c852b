"""The agent: CLIPS gateway, task-spec parser, episode loop, trace, benchmarks and CLI."""
