"""The names a user picks a strategy by, declared once (light: the CLI reads them at start-up).

:mod:`asppomdp.settings` types the search settings with them; ``pomdp.policies``,
``pomdp.merging``, the CLI's choices and the scenario's ``[[expect]]`` tables take them from
here.
"""

from __future__ import annotations

from typing import Literal

PolicyName = Literal["info-gain", "lookahead", "heuristic", "greedy", "random"]
MergeName = Literal["bayesian", "none", "trust", "dirichlet"]
ExistenceName = Literal["paper", "exact", "off"]
PlannerName = Literal["none", "asp"]
