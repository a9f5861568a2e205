"""Target existence from positive and negative observations, and the termination decision.

Paper section 3.4. The VS belief ``B`` is conditioned on the target existing (event ``E``); this
module tracks ``p(¬E)`` beside it. For action ``a`` with viewed set Λ(a), detection probabilities
``p(D|s_i, a)`` on Λ(a) and false-positive rate ``ε``:

``mode="paper"`` (the paper's equations):

- negative observation, eq. ``eqn:notDetected``:
  ``p(¬E|¬D) = p(¬E) + p(E)(Σ_{Λ(a)} B(s_i) − Σ_{Λ(a)} B'(s_i))``, ``B'`` the updated belief;
- positive observation, eqs. ``eqn:ed`` and ``eqn:de``:
  ``p(¬E|D) = p(D|¬E)p(¬E) / (p(D|E)p(E) + p(D|¬E)p(¬E))`` with
  ``p(D|E) = Σ_{Λ(a)} p(D|s_i,a)B(s_i) + ε Σ_{∉Λ(a)} B(s_i)`` and
  ``p(D|¬E) = ε Σ_{∉Λ(a)} B(s_i)``.

``mode="exact"``: Bayes over the states plus an "absent" state whose observation is a false
positive with probability ``ε``: ``p(z|E) = Σ_i p(z|s_i,a) B(s_i)``, ``p(D|¬E) = ε``.

An observation that carries the scene's likelihood ``ℓ`` (1 off the scene) reads the same
equations with ``p(z|s_i,a) = ℓ_i`` and ``ε`` replaced by 1 (the evidence had the target been
elsewhere, or nowhere): exact, ``p(e|E) = Σ_i ℓ_i B(s_i)``, ``p(e|¬E) = 1``.

The two agree when Λ(a) is empty (nothing changes), on a positive observation from a perfect
sensor (``ε = 0``: ``p(¬E|D) = 0``) and on a negative one from a perfect sensor viewing every
state (``p(¬E|¬D) = 1``); the paper's negative update is additive, so elsewhere it differs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from asppomdp.grid import Cell
from pomdp.grid_model import BoolArray, FloatArray, SearchGrid
from pomdp.vs_pomdp import VSObservation, VSPomdp

Mode = Literal["paper", "exact"]
Outcome = Literal["found", "absent"]


def _clip01(x: float) -> float:
    return float(min(1.0, max(0.0, x)))


class ExistenceTracker:
    """Tracks ``p(¬E)``, the probability that the target is nowhere in the domain."""

    def __init__(self, p_absent: float, epsilon: float, mode: Mode = "paper") -> None:
        if mode not in ("paper", "exact"):
            raise ValueError(f"mode must be 'paper' or 'exact', not {mode!r}")
        if not 0.0 <= p_absent <= 1.0:
            raise ValueError("p_absent must lie in [0, 1]")
        self.mode: Mode = mode
        self.epsilon = float(epsilon)
        self._p_absent = float(p_absent)

    @property
    def p_absent(self) -> float:
        return self._p_absent

    def reset(self, p_absent: float) -> None:
        """Start again from a new prior (the KB was revised)."""
        self._p_absent = _clip01(p_absent)

    def update(
        self,
        belief: FloatArray,
        p_detect: FloatArray,
        in_view: BoolArray,
        detected: bool,
    ) -> float:
        """Update with one VS observation; returns the new ``p(¬E)``.

        ``belief`` is the VS belief *before* the observation, ``p_detect`` holds ``p(D|s_i, a)``
        for every state (``ε`` off Λ(a)) and ``in_view`` marks Λ(a). The updated belief ``B'`` of
        eq. ``eqn:notDetected`` is the Bayes update with the same model; when the observation is
        impossible if the target exists (``B'`` undefined), no belief is left in view.
        """
        pa = self._p_absent
        pe = 1.0 - pa
        eps = self.epsilon
        b = belief
        out_mass = float(b[~in_view].sum())
        p_d_e = float(np.dot(p_detect, b))  # Σ_Λ p(D|s_i,a)B(s_i) + ε Σ_∉Λ B(s_i)
        if self.mode == "paper":
            if detected:
                p_d_ne = eps * out_mass
                z = p_d_e * pe + p_d_ne * pa
                new = pa if z <= 0.0 else p_d_ne * pa / z
            else:
                post = (1.0 - p_detect) * b
                total = float(post.sum())
                after_in = float(post[in_view].sum()) / total if total > 0.0 else 0.0
                new = pa + pe * (float(b[in_view].sum()) - after_in)
        else:
            lik_e, lik_ne = (p_d_e, eps) if detected else (1.0 - p_d_e, 1.0 - eps)
            z = lik_e * pe + lik_ne * pa
            new = pa if z <= 0.0 else lik_ne * pa / z
        self._p_absent = _clip01(new)
        return self._p_absent

    def update_likelihood(
        self, belief: FloatArray, likelihood: FloatArray, detected: bool
    ) -> float:
        """:meth:`update` with the scene's likelihood over states (1 off the scene)."""
        pa = self._p_absent
        pe = 1.0 - pa
        b = belief
        in_view = likelihood != 1.0
        out_mass = float(b[~in_view].sum())
        p_e = float(np.dot(likelihood, b))
        if self.mode == "paper":
            if detected:
                z = p_e * pe + out_mass * pa
                new = pa if z <= 0.0 else out_mass * pa / z
            else:
                after_in = float((likelihood * b)[in_view].sum()) / p_e if p_e > 0.0 else 0.0
                new = pa + pe * (float(b[in_view].sum()) - after_in)
        else:
            z = p_e * pe + pa
            new = pa if z <= 0.0 else pa / z
        self._p_absent = _clip01(new)
        return self._p_absent

    def observe(self, ctx: VSPomdp, belief: FloatArray, k: int, obs: VSObservation | bool) -> float:
        """:meth:`update` for VS action ``k`` of ``ctx``; a sharpened detection views its region."""
        o = obs if isinstance(obs, VSObservation) else VSObservation(bool(obs))
        if o.likelihood is not None:
            return self.update_likelihood(belief, np.asarray(o.likelihood), o.detected)
        in_view = ctx.actions.view_mask(k)
        if o.detected and o.region_states is not None:
            in_view &= o.region_states
        p_detect = ctx.likelihood(k, VSObservation(True, o.confidence, o.region_states))
        return self.update(belief, p_detect, in_view, o.detected)


@dataclass(frozen=True)
class Termination:
    """A terminal decision: ``outcome`` and, when found, the claimed state, cell and belief."""

    outcome: Outcome
    state: int | None = None
    probability: float = 0.0
    cell: Cell | None = None


def termination(
    belief: FloatArray,
    p_absent: float,
    found_threshold: float = 0.8,
    absent_threshold: float = 0.9,
    grid: SearchGrid | None = None,
) -> Termination | None:
    """DESIGN 6: *absent* if ``p(¬E)`` exceeds its threshold, else *found* if one state's belief
    does; ``None`` to keep searching. Absence is checked first: a belief conditioned on
    existence can stay peaked on the last cells the evidence left it. With ``grid`` the claimed
    cell is filled in."""
    if p_absent > absent_threshold:
        return Termination("absent", None, float(p_absent))
    if belief.size:
        k = int(np.argmax(belief))
        if belief[k] > found_threshold:
            cell = grid.cell_of_state(k) if grid is not None else None
            return Termination("found", k, float(belief[k]), cell)
    return None
