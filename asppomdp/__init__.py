"""asppomdp: ASP knowledge bases combined with hierarchical POMDPs (Zhang & Sridharan).

This package is the foundation every other imports (the project's error type, file writing,
grid geometry, settings, the sensing model's schema) and, on top, the entry points:
:mod:`asppomdp.api` (a mission from Python) and :mod:`asppomdp.pytest_plugin`. The other
packages: ``reasoning`` (the ASP KB, priors), ``pomdp`` (VS/SP POMDPs, existence, merging),
``robot`` (world, scenarios, backends, vision) and ``bt`` (the behaviour-tree executive, run
recording, experiments, checks, calibration, the command line). docs/DESIGN.md section 2 gives
the layers.
"""

__version__ = "0.1.0"
