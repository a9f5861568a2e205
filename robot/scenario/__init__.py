"""Scenario files: loading and validation, the worlds a scenario and a seed make, generated
scenarios, and ``[[expect]]`` tables."""
