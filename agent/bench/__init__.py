"""Every benchmark (kb, sim, skills, planner, strategies), its reports, statistics and backends."""
