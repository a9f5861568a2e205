"""Explanations of a mission from its run folder (``asppomdp explain``, DESIGN 9).

:mod:`bt.explain.rerun` re-runs the mission from ``outcome.json`` (same seed, same run) with
recorders around its deciding calls; :mod:`bt.explain.document` turns what they saw into the
explanation's document and sentences. The KB-level reasons are :mod:`reasoning.explain` and
:mod:`reasoning.reasons`.
"""
