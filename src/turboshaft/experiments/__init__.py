"""Experiments: benchmarks, training data, case studies, reports (may use matplotlib)."""
