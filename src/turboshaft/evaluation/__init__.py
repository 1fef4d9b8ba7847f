"""Figures of merit and the paper's published numbers (numpy only; importable by ``ros``)."""
