"""The independent random streams of one mission (DESIGN 10's trial protocol)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class RandomStreams:
    """The independent random streams of one mission, spawned from its seed: the world (objects,
    target, start, known objects, knowledge added later), the sensing (the grid backend's
    operator outputs, which seen objects are recognised), the policy (its ties) and the human
    (presence, answers). An extra draw in one leaves the others as they were, so strategies
    compared on one seed share more than the world."""

    world: np.random.Generator
    sensing: np.random.Generator
    policy: np.random.Generator
    human: np.random.Generator

    @classmethod
    def from_seed(cls, seed: int) -> RandomStreams:
        world, sensing, policy, human = np.random.SeedSequence(seed).spawn(4)
        return cls(*(np.random.default_rng(s) for s in (world, sensing, policy, human)))
