"""Behaviour-tree executive (py_trees), tracing and the command line."""
