"""Shared settings of the simulator tests (slow tests are deselected by pyproject's addopts)."""
