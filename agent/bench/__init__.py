"""Benchmarks: one module per benchmark, run by `youbot-agent bench NAME`."""
