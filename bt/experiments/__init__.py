"""The paper's experiments (section 4, DESIGN 10), run at scale on the grid backend.

Each experiment is a list of *points* (a knowledge level, a merger, an entropy threshold...),
each point a batch of trials with seeds ``seed0 .. seed0 + trials - 1``; the same seeds serve
every point, so points compare on the same worlds (common random numbers). A trial is a pure
function of its :class:`~bt.experiments.trials.TrialSpec`, run in worker processes (``local``)
or on a Ray cluster (``ray``). Results: one CSV row per trial, a JSON summary per point, and a
PNG plot.
"""

from bt.experiments.definitions import EXPERIMENTS, Experiment

__all__ = ["EXPERIMENTS", "Experiment"]
