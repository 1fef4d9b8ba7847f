"""Benchmarks: they print figures and same-run ratios, and assert nothing."""
