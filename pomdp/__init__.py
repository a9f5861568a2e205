"""Hierarchical POMDPs for object search (Zhang & Sridharan, sections 3.2, 3.4 and 3.5).

The probabilistic half of the architecture, as a library that imports neither ``bt`` nor
``robot``; inputs are plain arrays (:class:`pomdp.grid_model.SearchGrid`).

- :mod:`pomdp.grid_model`: states of the VS-POMDP (cells of accessible rooms), flat beliefs.
- :mod:`pomdp.sensing`: the sensing-model JSON (VS detection, SP operator rates).
- :mod:`pomdp.visibility`: viewpoints, viewed sets Λ(a) by ray casting, the VS action set.
- :mod:`pomdp.vs_pomdp`: Bayes update, entropy, information gain, the time-cost model.
- :mod:`pomdp.policies`: ``info-gain``, ``lookahead``, ``heuristic``, ``random``.
- :mod:`pomdp.sp_pomdp`: the scene-processing POMDP over image regions and operators, its
  actions chosen online by a two-step lookahead (the offline PBVI baseline is
  ``benchmarks/pbvi.py``).
- :mod:`pomdp.existence`: p(¬E) from positive and negative observations; termination.
- :mod:`pomdp.merging`: Bayesian merging of ASP priors and baselines.
- :mod:`pomdp.human`: when and what to ask a human; a simulated human.

Assumptions throughout: one static target; the robot's own position is known.
"""
