"""Calibration orchestration: views drawn from the mission's VS action set, deterministic per
seed, split by world, written as JSON + PNG + records, and the command's user errors."""

from __future__ import annotations

import json
from collections import Counter

import numpy as np
import pytest

from bt.calibration.pipeline import (
    class_names,
    collect_records,
    draw_views,
    read_records,
    refit,
    split_by_world,
    world_seeds,
    write_records,
)
from bt.calibration.rigs.views import without_timing
from bt.cli.main import main
from bt.mission import search_grid
from pomdp.sensing import load_sensing_model
from pomdp.vs_pomdp import VSPomdp
from robot.scenario.load import load_scenario
from robot.scenario.worlds import build_world


def _office(seed: int):
    world = build_world(load_scenario("office"), np.random.default_rng(seed))
    vs = VSPomdp(search_grid(world.floorplan, world.floorplan.opaque), load_sensing_model())
    return world, vs


def test_world_seeds_are_deterministic_and_distinct():
    """One seed spawns the same distinct world seeds every time; another seed, others."""
    a = world_seeds(3, 5)
    assert a == world_seeds(3, 5) and len(set(a)) == 5
    assert world_seeds(3, 2) == a[:2] and not set(a) & set(world_seeds(4, 5))


def test_views_come_from_the_action_set_deterministically():
    """Each view stands on an action's viewpoint facing its target cell; one seed, one draw;
    targets of the in-view case stand in Λ(a) and sibling-only targets do not."""
    world, vs = _office(1)
    views, extra = draw_views(world, vs, 200, np.random.default_rng(5))
    again, extra2 = draw_views(world, vs, 200, np.random.default_rng(5))
    assert [(v.viewpoint, v.look_at, v.target) for v in views] == [
        (v.viewpoint, v.look_at, v.target) for v in again
    ]
    assert extra == extra2
    acts = vs.actions
    names = {o.name: o for o in world.objects}
    for v, e in zip(views, extra):
        a = acts.action(e["action"])
        assert v.viewpoint == a.viewpoint_cell and v.look_at == a.target_cell
        assert v.target in names and v.target_class == names[v.target].cls
        assert np.array_equal(v.state_cells, vs.grid.state_cells)
        if e["case"] == "in_view":
            assert e["target_in_action_view"]
        if e["case"] == "sibling_only":
            assert not e["target_in_action_view"]
    cases = Counter(e["case"] for e in extra)
    assert 0.35 < cases["in_view"] / 200 < 0.65 and cases["sibling_only"] > 15


def test_class_names_hold_each_class_objects_and_its_absent_targets_name():
    """The studio measures every name a calibration world can search for: the objects', and
    the name an absent target of the class is given (one past the class's objects)."""
    world, _ = _office(1)
    names = class_names(load_scenario("office"), [world])
    assert names["camera"] == ["camera1", "camera2", "camera3", "camera4", "camera5", "camera6"]
    assert set(names) == set(load_scenario("office").hierarchy.primary)


def test_resembling_views_search_for_a_name_an_object_in_view_resembles():
    """The ``resembling`` case looks for a name (here an absent one) that an object standing
    in Λ(a) resembles, from an action whose view does not hold it; without resemblance
    there is no such case."""
    world, vs = _office(1)
    names = class_names(load_scenario("office"), [world])
    pairs = {"camera6": {"camera1": 0.5}, "laptop2": {"laptop4": 0.25}}  # target -> other
    views, extra = draw_views(world, vs, 300, np.random.default_rng(5), names, pairs)
    mine = [(v, e) for v, e in zip(views, extra) if e["case"] == "resembling"]
    assert 20 < len(mine) < 75  # 15% of 300
    where = {o.name: o.cell for o in world.objects}
    for v, e in mine:
        assert v.target in ("camera6", "laptop2") and not e["target_in_action_view"]
        other = {"camera6": "camera1", "laptop2": "laptop4"}[v.target]
        in_view = set(map(int, vs.actions.view_states(e["action"])))
        assert int(vs.grid.state_of_cell[where[other]]) in in_view
        if v.target in where:
            assert int(vs.grid.state_of_cell[where[v.target]]) not in in_view
    _, plain = draw_views(world, vs, 300, np.random.default_rng(5))
    assert not any(e["case"] == "resembling" for e in plain)


def test_split_holds_out_the_last_worlds():
    """The last quarter of the worlds (at least one) is held out, whole."""
    recs = [{"world": w, "view": i} for w in range(8) for i in range(3)]
    train, held, ids = split_by_world(recs)
    assert ids == [6, 7] and len(held) == 6 and len(train) == 18
    _, held2, ids2 = split_by_world([r for r in recs if r["world"] < 2])
    assert ids2 == [1] and len(held2) == 3


def test_records_round_trip(tmp_path):
    """Records written as JSONL read back equal, with their meta line."""
    recs = [{"world": 0, "view": 0, "regions": [], "timing": {"render_ms": 1.0}}]
    path = tmp_path / "m.records.jsonl"
    write_records(path, recs, {"seed": 2})
    assert read_records(path) == (recs, {"seed": 2})


def test_collect_records_is_deterministic_per_seed():
    """Two worlds, a few views each: records carry their world, the VS action and case, and
    the same seed gives the same records (timings aside)."""
    a = collect_records(2, 2, 4)
    b = collect_records(2, 2, 4)
    assert [without_timing(r) for r in a] == [without_timing(r) for r in b]
    assert [r["world"] for r in a] == [0, 0, 0, 0, 1, 1, 1, 1]
    assert {r["world_seed"] for r in a} == set(world_seeds(2, 2))
    assert all({"action", "case", "target_in_action_view"} <= set(r) for r in a)
    json.dumps(a)


@pytest.mark.slow
def test_cli_writes_json_png_records_and_refits(tmp_path, capsys):
    """``calibrate --json`` writes the model, its PNG and its records; the same seed gives the
    same JSON; ``--records`` refits to the same document without rendering."""
    a, b, c = tmp_path / "a.json", tmp_path / "b.json", tmp_path / "c.json"
    args = ["calibrate", "--samples", "60", "--worlds", "2", "--seed", "1", "--json",
            "--no-resemblance"]  # fmt: skip
    assert main([*args, "--out", str(a)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["out"] == str(a)
    assert {"height_m", "pitch_deg"} <= set(summary["camera"])
    assert summary["camera"]["height_m"] == pytest.approx(0.485, abs=0.02)
    assert a.with_suffix(".png").is_file()
    recs, meta = read_records(a.with_suffix(".records.jsonl"))
    assert len(recs) == 60 and meta["worlds"] == 2 and meta["seed"] == 1
    doc = json.loads(a.read_text())
    assert doc["fit"]["heldout_worlds"] == [1] and doc["heldout"]["views"] == 30
    assert "timing" not in json.dumps(doc)
    assert main([*args, "--out", str(b), "--no-plot"]) == 0
    assert a.read_bytes() == b.read_bytes()
    rec = str(a.with_suffix(".records.jsonl"))
    assert main(["calibrate", "--records", rec, "--out", str(c), "--no-plot", "--json"]) == 0
    assert c.read_bytes() == a.read_bytes()


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["--samples", "3"], "--samples"),
        (["--worlds", "1"], "--worlds"),
        (["--worlds", "20", "--samples", "12"], "--samples"),
        (["--records", "/nonexistent/r.jsonl"], "--records"),
        (["--records", "/nonexistent/r.jsonl", "--samples", "40"], "--samples"),
        (["--mission-looks", "-1"], "--mission-looks"),
        (["--jobs", "0"], "--jobs"),
    ],
)
def test_cli_rejects_bad_values(argv, flag, capsys):
    """Bad values are user errors: exit 2, with a message naming the option."""
    assert main(["calibrate", *argv]) == 2
    assert flag in capsys.readouterr().err


def test_refit_rejects_a_file_without_records(tmp_path):
    """A JSONL without calibration records is refused, naming --records."""
    path = tmp_path / "x.jsonl"
    path.write_text('{"hello": 1}\n')
    with pytest.raises(Exception, match="--records"):
        refit(path, tmp_path / "out.json")


def test_the_shipped_model_is_the_fit_of_its_records(tmp_path):
    """pomdp/data/sensing_default.json is what fitting its own calibration records gives
    (benchmarks/results/calibration/, gzipped): the fitting code and the shipped model cannot
    drift apart unseen. Changing the fit means refitting and shipping the result."""
    import gzip
    from importlib import resources

    from bt.calibration.pipeline import refit
    from tests.conftest import REPO

    src = REPO / "benchmarks" / "results" / "calibration" / "sensing_default.records.jsonl.gz"
    records = tmp_path / "sensing_default.records.jsonl"
    records.write_bytes(gzip.decompress(src.read_bytes()))
    doc = refit(records, tmp_path / "refit.json", plot=False)
    shipped = json.loads(
        resources.files("pomdp").joinpath("data", "sensing_default.json").read_text()
    )
    for key in ("camera", "vs", "sp", "recogniser", "resemblance", "visibility"):
        assert doc[key] == shipped[key], key


def test_the_labels_obliqueness_predicts_held_out_views_better(tmp_path):
    """Refitting the shipped records with --oblique: the same model but for the visibility
    section, which gains a shift per bin of the label's obliqueness, negative onto a corner
    for features; on the held-out worlds its features answers are predicted better (mean
    log-loss) than by the shipped share-only section (measured: 0.315 against 0.388)."""
    from importlib import resources

    from bt.calibration.pipeline import refit
    from tests.conftest import REPO

    src = REPO / "benchmarks" / "results" / "calibration" / "sensing_default.records.jsonl.gz"
    doc = refit(src, tmp_path / "oblique.json", plot=False, oblique=True)
    shipped = json.loads(
        resources.files("pomdp").joinpath("data", "sensing_default.json").read_text()
    )
    for key in ("camera", "vs", "sp", "recogniser", "resemblance"):
        assert doc[key] == shipped[key], key
    square, *corner = doc["visibility"]["oblique_log_odds"]["features"]
    assert square == 0.0 and max(corner) < -1.0
    assert "oblique_log_odds" not in shipped["visibility"]
    mine = doc["fit"]["visibility"]["heldout"]["features"]
    theirs = shipped["fit"]["visibility"]["heldout"]["features"]
    assert mine["views"] == theirs["views"] > 100
    assert mine["log_loss"] < theirs["log_loss"] < theirs["log_loss_calibrated"]
