"""asppomdp: ASP knowledge bases combined with hierarchical POMDPs (Zhang & Sridharan).

The distribution ships five packages: ``asppomdp`` (shared error type and version),
``reasoning`` (ASP KB, priors), ``pomdp`` (VS/SP POMDPs, existence, merging),
``robot`` (scenarios, floor plan, backends, vision) and ``bt`` (behaviour tree, CLI).
"""

__version__ = "0.1.0"
