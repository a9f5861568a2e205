"""What a run's viewer needs, recorded tick by tick into the trace (DESIGN 9).

:class:`ViewRecorder` watches a :class:`WatchedRun` (a built mission) from outside: after each
tick it reads the mission's state and returns only what changed since the last tick, which
:class:`bt.record.trace.TraceWriter` stores as the tick line's ``"viewer"`` field. It also wraps the
mission's backend (:meth:`ViewRecorder.watch`) to see each scene as it is captured, since a
scene can start and be decided within one tick. Nothing here changes what the mission does.

Fields of a ``"viewer"`` record (each present only on ticks where it changed):

- ``pose``: ``[x_m, y_m, yaw_rad]`` in the ``map`` frame (REP 103);
- ``belief``: the belief map quantized to uint8 (``q``: base64 of the row-major bytes,
  ``round(255 b / max)``) and its ``max``: the first undecided target's;
- ``beliefs``: with several targets, each target's belief map, quantized, by name;
- ``action``: the VS action (``viewpoint``, ``look_at``, ``heading_rad``, ``visible``: the
  cells of Λ(a)), or ``null``;
- ``scene``: a new scene: ``n`` (1, 2, ...), ``frame`` (the camera image's file, relative to
  the trace's folder; ``null`` on the grid backend or without a frames folder), image ``size``
  ``[w, h]``, ``regions_shape``, the padded region ``boxes`` ``[row0, row1, col0, col1]``
  operators see, ``cells`` ``[[row, col, region], ...]`` the scene projects;
- ``operators``: ``[{"operator", "region", "detected", "score"}, ...]`` run on this tick;
- ``sp``: the SP belief over the regions and "not here" (``belief``), and its decision
  (``declared``: a region or ``null`` for not-here, ``confidence``) once made;
- ``seen``: objects recognised in the scene (``name``, ``cls``, ``cell``, ``confidence``);
- ``told`` / ``retracted``: facts the KB took in or dropped (``atom``, ``source``,
  ``confidence``), ``conflicts``: the KB's resolved conflicts (``reason``);
- ``events``: the mission's new events (questions and answers, closed doors, ...);
- ``claim``: ``{"cell", "outcome"}`` once the mission has an outcome.
"""

from __future__ import annotations

import base64
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol

import cv2
import numpy as np

from asppomdp.grid import Cell

if TYPE_CHECKING:
    from bt.mission import Mission
    from robot.world import World


class WatchedRun(Protocol):
    """What the recorder reads of a run (:class:`bt.runner.MissionRun` is one): the world, the
    mission, and what names the run."""

    world: World
    mission: Mission

    def identity(self) -> dict[str, Any]:
        """Scenario, simulator, seed, target and its class."""
        ...


FRAME_JPEG_QUALITY = 80
FRAME_MAX_WIDTH_PX = 320  # frames wider than this are downscaled


def quantize_belief(belief_map: np.ndarray) -> dict[str, Any]:
    """``{"max", "q"}``: the map scaled to 0..255 by its maximum, as base64 uint8 bytes."""
    b = np.asarray(belief_map, dtype=np.float64)
    top = float(b.max()) if b.size else 0.0
    q = np.zeros(b.shape, np.uint8) if top <= 0 else np.round(b / top * 255.0).astype(np.uint8)
    return {"max": round(top, 6), "q": base64.b64encode(q.tobytes()).decode("ascii")}


def dequantize_belief(record: dict[str, Any], shape: tuple[int, int]) -> np.ndarray:
    """The map a :func:`quantize_belief` record stands for (to within max/510 a cell)."""
    q = np.frombuffer(base64.b64decode(record["q"]), np.uint8).reshape(shape)
    return q.astype(np.float64) / 255.0 * float(record["max"])


def world_header(run: WatchedRun) -> dict[str, Any]:
    """The static part the viewer draws on: floor plan, target and truth, the KB's facts."""
    world, plan = run.world, run.world.floorplan
    target = world.target
    truth = list(world.object(target.name).cell) if target.present else None
    several = {}
    if len(world.targets) > 1:  # the viewer's selector of whose belief it draws
        several["targets"] = [
            {
                "name": t.name,
                "cls": t.cls,
                "true_cell": list(world.object(t.name).cell) if t.present else None,
            }
            for t in world.targets
        ]
    return {
        **run.identity(),
        **several,
        "true_cell": truth,
        "plan": {
            "rows": list(plan.rows),
            "legend": dict(plan.legend),
            "cell_size_m": plan.cell_size_m,
        },
        "objects": [[o.name, o.cls, list(o.cell)] for o in world.objects],
        "kb_facts": [_fact(f) for f in run.mission.kb.facts],
    }


def _fact(f: Any) -> dict[str, Any]:
    return {"atom": f.text, "source": f.source, "confidence": round(float(f.confidence), 4)}


class _SceneLog:
    """What the watched backend saw since the last tick."""

    def __init__(self) -> None:
        self.scene: dict[str, Any] | None = None
        self.operators: list[dict[str, Any]] = []
        self.seen: list[dict[str, Any]] = []

    def take(self) -> dict[str, Any]:
        out: dict[str, Any] = {}
        if self.scene is not None:
            out["scene"] = self.scene
        if self.operators:
            out["operators"] = self.operators
        if self.seen:
            out["seen"] = self.seen
        self.scene, self.operators, self.seen = None, [], []
        return out


class WatchedScene:
    """A scene that logs its region projection, operator results and recognised objects."""

    def __init__(self, scene: Any, log: _SceneLog) -> None:
        self._scene = scene
        self._log = log

    def __getattr__(self, name: str) -> Any:
        return getattr(self._scene, name)

    def region_of_cells(self, cells: np.ndarray) -> np.ndarray:
        region = self._scene.region_of_cells(cells)
        if self._log.scene is not None:
            cells2 = np.atleast_2d(np.asarray(cells, dtype=np.int64))
            seen = region >= 0
            self._log.scene["cells"] = [
                [int(r), int(c), int(g)]
                for (r, c), g in zip(cells2[seen].tolist(), region[seen].tolist())
            ]
        return region

    def apply(
        self, operator: str, region: int, target_class: str, target_name: str | None = None
    ) -> Any:
        res = self._scene.apply(operator, region, target_class, target_name)
        self._log.operators.append(
            {
                "operator": operator,
                "region": int(region),
                "detected": bool(res.detected),
                "score": round(float(res.score), 4),
            }
        )
        return res

    def seen_objects(self) -> list[Any]:
        seen = self._scene.seen_objects()
        self._log.seen.extend(
            {
                "name": s.name,
                "cls": s.cls,
                "cell": list(s.cell),
                "confidence": round(float(s.confidence), 4),
            }
            for s in seen
        )
        return seen


class WatchedBackend:
    """A backend whose scenes are logged (and their camera images saved) as they are taken."""

    def __init__(self, backend: Any, recorder: ViewRecorder) -> None:
        self._backend = backend
        self._recorder = recorder

    def __getattr__(self, name: str) -> Any:
        return getattr(self._backend, name)

    def observe(self, look_at: Cell) -> WatchedScene:
        scene = self._backend.observe(look_at)
        return WatchedScene(scene, self._recorder.scene_taken(scene))


class ViewRecorder:
    """Per-tick ``"viewer"`` records of one mission run; camera frames go to ``frames_dir``
    (named relative to its parent, the run's folder), or are not kept when it is ``None``."""

    def __init__(self, run: WatchedRun, frames_dir: Path | None = None) -> None:
        self.run = run
        self.frames_dir = frames_dir
        self._log = _SceneLog()
        self._scenes = 0
        self._last: dict[str, Any] = {}
        self._action: Any = None
        self._sp: Any = None
        self._sp_key: Any = None
        self._events = 0
        self._kb_key: Any = None
        self._fact_seqs: dict[int, Any] = {f.seq: f for f in run.mission.kb.facts}
        self._conflicts = len(run.mission.kb.conflicts)

    @property
    def mission(self) -> Mission:
        return self.run.mission

    def header(self) -> dict[str, Any]:
        return world_header(self.run)

    def watch(self, backend: Any) -> WatchedBackend:
        """``backend``, wrapped so that the scenes it captures are recorded."""
        return WatchedBackend(backend, self)

    # -- scenes ------------------------------------------------------------------------------
    def scene_taken(self, scene: Any) -> _SceneLog:
        self._scenes += 1
        rec: dict[str, Any] = {
            "n": self._scenes,
            "frame": None,
            "regions_shape": list(scene.regions_shape),
        }
        image = getattr(scene, "image", None)
        rgb = getattr(image, "rgb", None)
        if rgb is not None:
            h, w = rgb.shape[:2]
            rec["size"] = [int(w), int(h)]
            n = int(np.prod(scene.regions_shape))
            box = getattr(scene, "region_box", None)
            if callable(box):
                rec["boxes"] = [[int(v) for v in box(r)] for r in range(n)]
            if self.frames_dir is not None:
                rec["frame"] = self._save_frame(np.asarray(rgb), self._scenes)
        self._log.scene = rec
        return self._log

    def _save_frame(self, rgb: np.ndarray, n: int) -> str:
        assert self.frames_dir is not None
        self.frames_dir.mkdir(parents=True, exist_ok=True)
        h, w = rgb.shape[:2]
        bgr = cv2.cvtColor(np.ascontiguousarray(rgb[..., :3]), cv2.COLOR_RGB2BGR)
        if w > FRAME_MAX_WIDTH_PX:
            size = (FRAME_MAX_WIDTH_PX, round(h * FRAME_MAX_WIDTH_PX / w))
            bgr = cv2.resize(bgr, size, interpolation=cv2.INTER_AREA)
        name = f"scene-{n:04d}.jpg"
        cv2.imwrite(
            str(self.frames_dir / name), bgr, [cv2.IMWRITE_JPEG_QUALITY, FRAME_JPEG_QUALITY]
        )
        return f"{self.frames_dir.name}/{name}"

    # -- ticks -------------------------------------------------------------------------------
    def after_tick(self) -> dict[str, Any]:
        """What changed on the tick just run (empty when nothing did)."""
        m = self.mission
        out: dict[str, Any] = {}
        pose = m.backend.robot_pose()
        self._changed(out, "pose", [round(pose.x, 3), round(pose.y, 3), round(pose.yaw, 3)])
        self._changed(out, "belief", quantize_belief(m.belief_map()))
        if len(m.targets) > 1:
            maps = {
                ts.target.name: quantize_belief(ts.search.grid.to_map(ts.search.belief))
                for ts in m.targets
            }
            self._changed(out, "beliefs", maps)
        if m.action is not self._action:
            self._action = m.action
            out["action"] = None if m.action is None else self._action_record()
        out.update(self._log.take())
        sp = self._sp_record()
        if sp is not None:
            out["sp"] = sp
        if len(m.events) > self._events:
            out["events"] = m.events[self._events :]
            self._events = len(m.events)
        out.update(self._kb_changes())
        if m.outcome is not None:
            cell = list(m.claimed_cell) if m.claimed_cell is not None else None
            self._changed(out, "claim", {"cell": cell, "outcome": m.outcome})
        return out

    def _changed(self, out: dict[str, Any], key: str, value: Any) -> None:
        if self._last.get(key) != value:
            self._last[key] = value
            out[key] = value

    def _action_record(self) -> dict[str, Any]:
        m = self.mission
        a = m.action
        assert a is not None
        states = m.search.vs.actions.view_states(a.index)
        cells = m.search.grid.state_cells[states]
        return {
            "viewpoint": list(a.viewpoint_cell),
            "look_at": list(a.target_cell),
            "heading_rad": round(float(a.heading_rad), 4),
            "visible": [[int(r), int(c)] for r, c in cells.tolist()],
        }

    def _sp_record(self) -> dict[str, Any] | None:
        sp = self.mission.sp
        if sp is None:
            return None
        key = (id(sp), sp.steps, sp.done)
        if sp is self._sp and key == self._sp_key:
            return None
        self._sp, self._sp_key = sp, key
        rec: dict[str, Any] = {"belief": [round(float(v), 4) for v in sp.belief[:-1]]}
        if sp.done:
            region, conf = sp.result()
            rec["declared"] = region
            rec["confidence"] = round(float(conf), 4)
        return rec

    def _kb_changes(self) -> dict[str, Any]:
        kb = self.mission.kb
        key = (kb.told_revisions, len(kb.conflicts))
        if key == self._kb_key:
            return {}
        self._kb_key = key
        now = {f.seq: f for f in kb.facts}
        out: dict[str, Any] = {}
        told = [_fact(f) for s, f in sorted(now.items()) if s not in self._fact_seqs]
        gone = [_fact(f) for s, f in sorted(self._fact_seqs.items()) if s not in now]
        if told:
            out["told"] = told
        if gone:
            out["retracted"] = gone
        conflicts = kb.conflicts
        if len(conflicts) > self._conflicts:
            out["conflicts"] = [{"reason": c.reason} for c in conflicts[self._conflicts :]]
            self._conflicts = len(conflicts)
        self._fact_seqs = now
        return out


__all__ = ["ViewRecorder", "dequantize_belief", "quantize_belief", "world_header"]
