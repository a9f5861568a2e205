"""Prior beliefs from answer sets: the paper's Postulates 1-3 as DESIGN 5 reads them.

For target ``t`` of primary class ``c_t`` and room ``k``, every primary class ``n`` with
``a_{n,k}`` known objects in ``k`` (the target excluded) gives support (eqns ``perception`` and
``hyp2``)::

    ψ_{n,k} = 0                                   if a_{n,k} = 0
            = (ln a_{n,k} + ξ) / Π_{h=2..H_n} W_h  otherwise,  ξ = 1

where ``H_n`` is 1 + the number of edges from ``n`` up to the lowest common ancestor of ``n``
and ``c_t`` and ``W_h`` the number of child classes of the node at height ``h`` on that path
(height 1 is ``n``; the LCA is at height ``H_n``). Postulate 3 (eqn ``dir_init``) sums the
support: ``α_k = Σ_n ψ_{n,k}``. The Dirichlet mean (eqn ``dir_prior``) uses smoothed
``α'_k = α_k + λ``; the Beta mean per room (eqn ``betaP``) is ``α'_k / (α'_k + β_k)`` with
``β_k = λ_β + Σ_n ψ_{n,k}`` computed from known non-existence; and (eqn ``betaRooms``)
``p(¬E) = Π_k (1 − p(E_k|B))``. A human's "the target is in room r" adds κ to ``α_r``.

Ranges: ψ ≥ 0 (ψ ≥ ξ / Π W > 0 whenever a ≥ 1); α ≥ 0; every probability lies in [0, 1].
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from reasoning.hierarchy import ClassHierarchy

XI = 1.0


@dataclass(frozen=True)
class PriorConfig:
    """Constants of the prior. ``smoothing`` is λ, ``beta_smoothing`` λ_β, ``human_weight`` κ."""

    xi: float = XI
    smoothing: float = 0.5
    beta_smoothing: float = 1.0
    human_weight: float = 3.0


@dataclass(frozen=True)
class Prior:
    """The prior over rooms for one target; arrays are indexed like ``rooms``."""

    target_class: str
    rooms: tuple[str, ...]
    alpha: npt.NDArray[np.float64]  # raw evidence Σ ψ (+ κ per human answer), ≥ 0
    alpha_smoothed: npt.NDArray[np.float64]  # α' = α + λ
    beta: npt.NDArray[np.float64]  # λ_β + Σ ψ of non-existence
    dirichlet: npt.NDArray[np.float64]  # p(E_k | D), sums to 1
    p_exists_room: npt.NDArray[np.float64]  # p(E_k | B) in [0, 1]
    p_absent: float  # p(¬E)

    @property
    def alpha0(self) -> float:
        """α_0 = Σ α'_k, the Dirichlet's concentration (used by the Dirichlet-weighted merge)."""
        return float(self.alpha_smoothed.sum())

    def as_json(self) -> dict[str, object]:
        """The ``asppomdp prior --json`` document (DESIGN 9): arrays aligned with ``rooms``."""
        return {
            "target_class": self.target_class,
            "rooms": list(self.rooms),
            "alpha": self.alpha.tolist(),
            "dirichlet": self.dirichlet.tolist(),
            "p_exists_room": self.p_exists_room.tolist(),
            "p_absent": self.p_absent,
        }


def class_divisor(hierarchy: ClassHierarchy, n: str, target_class: str) -> float | None:
    """Π_{h=2..H_n} W_h for primary class ``n`` (Postulate 2); ``None`` if no common ancestor.

    The path climbs from ``n`` to the LCA; the node at height ``h`` (``n`` is height 1, the LCA
    height ``H_n``) contributes its number of child classes.
    """
    below = hierarchy.path_to_lca(n, target_class)
    if below is None:
        return None
    if not below:
        return 1.0
    # nodes at heights 2..H_n: the parents of each class on the path below the LCA
    divisor = 1.0
    for node in below:
        parent = hierarchy.parent[node]
        divisor *= len(hierarchy.children[parent])
    return divisor


def psi(count: int, divisor: float, xi: float = XI) -> float:
    """ψ for ``count`` known objects of one class in one room (eqn ``hyp2``)."""
    if count <= 0:
        return 0.0
    return (math.log(count) + xi) / divisor


def support(
    target_class: str,
    hierarchy: ClassHierarchy,
    rooms: Sequence[str],
    counts: Mapping[tuple[str, str], int],
    xi: float = XI,
) -> npt.NDArray[np.float64]:
    """α_k = Σ_n ψ_{n,k} (eqn ``dir_init``) from ``counts[(class, room)]``."""
    out = np.zeros(len(rooms))
    index = {r: k for k, r in enumerate(rooms)}
    divisors: dict[str, float | None] = {}
    for (cls, room), a in counts.items():
        if room not in index or a <= 0:
            continue
        if cls not in divisors:
            divisors[cls] = class_divisor(hierarchy, cls, target_class)
        d = divisors[cls]
        if d is not None:
            out[index[room]] += psi(a, d, xi)
    return out


def count_by_class_room(
    locations: Mapping[str, str], classes: Mapping[str, str], exclude: Iterable[str] = ()
) -> Counter[tuple[str, str]]:
    """``a_{n,k}``: known objects per (primary class, room), the excluded names left out."""
    skip = set(exclude)
    return Counter(
        (classes[o], room) for o, room in locations.items() if o not in skip and o in classes
    )


def compute_prior(
    target: str,
    target_class: str,
    hierarchy: ClassHierarchy,
    rooms: Sequence[str],
    locations: Mapping[str, str],
    classes: Mapping[str, str],
    absent: Iterable[tuple[str, str]] = (),
    human_rooms: Iterable[str] = (),
    config: PriorConfig = PriorConfig(),
) -> Prior:
    """The prior for ``target`` from answer-set facts.

    ``locations``: object → room from ``holds(in(O,R),I)``; ``classes``: object → primary class
    from ``is(O,C)``; ``absent``: (class, room) pairs from ``-holds(exists(C,R),I)``;
    ``human_rooms``: rooms a human named for the target (each adds κ to that room's α).
    """
    if target_class not in hierarchy.children:
        raise ValueError(f"unknown target class {target_class!r}")
    rooms = tuple(rooms)
    counts = count_by_class_room(locations, classes, exclude=[target])
    alpha = support(target_class, hierarchy, rooms, counts, config.xi)
    for r in human_rooms:
        if r in rooms:
            alpha[rooms.index(r)] += config.human_weight
    absent_counts: Counter[tuple[str, str]] = Counter(
        (c, r) for c, r in set(absent) if c in hierarchy.primary
    )
    beta = config.beta_smoothing + support(target_class, hierarchy, rooms, absent_counts, config.xi)
    alpha_s = alpha + config.smoothing
    total = alpha_s.sum()
    dirichlet = alpha_s / total if total > 0 else np.full(len(rooms), 1.0 / max(1, len(rooms)))
    denom = alpha_s + beta
    p_room = np.divide(alpha_s, denom, out=np.zeros_like(alpha_s), where=denom > 0)
    p_absent = float(np.prod(1.0 - p_room))
    return Prior(
        target_class=target_class,
        rooms=rooms,
        alpha=alpha,
        alpha_smoothed=alpha_s,
        beta=beta,
        dirichlet=dirichlet,
        p_exists_room=p_room,
        p_absent=p_absent,
    )
