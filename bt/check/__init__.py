"""Scenario regression checks: the ``[[expect]]`` tables of scenario files, run and judged.

``runs`` plans, runs and judges the expectations; ``report`` prints them (a table, JSON, JUnit
XML); ``record`` writes what the runs measured back into a file as expectations. The command
is ``asppomdp check`` (``bt/cli/check.py``) and the pytest plugin ``asppomdp/pytest_plugin.py``.
"""
