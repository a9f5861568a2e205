"""The behaviour-tree executive (py_trees): the tree, its behaviours, the mission they drive,
and the runner that builds one from a scenario.

Subpackages, each above the executive: ``record`` (trace, viewer), ``experiments``, ``check``
(``[[expect]]`` tables), ``calibration`` (rigs render, fit models) and ``cli``.
"""
