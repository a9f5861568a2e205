"""Fitting the sensing model from calibration records: synthetic records of a known sensor."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bt.calibration.fit.model import fit_sensing_model, replay, write_plots
from pomdp.sensing import parse_sensing_model
from pomdp.sp_pomdp import SPConfig

TRUE = {  # operator -> state -> rate (distance-free except features, which fades past 2.5 m)
    "colour": {"target": 0.85, "distractor": 0.8, "other": 0.08, "empty": 0.02},
    "shape": {"target": 0.5, "distractor": 0.45, "other": 0.1, "empty": 0.02},
    "features": {"target": 0.9, "distractor": 0.05, "other": 0.02, "empty": 0.01},
}
CAMERA = {"horizontal_fov_deg": 60.0, "range_m": 4.0, "width_px": 320, "height_px": 240}


def _rate(op, state, d, bearing=0.0):
    r = TRUE[op][state]
    if op == "features" and state == "target" and (d > 2.5 or abs(bearing) > 20.0):
        r = 0.1  # the tag is too small far away, and cut at the image's edge
    return r


def _records(n, seed):
    rng = np.random.default_rng(seed)
    out = []
    for v in range(n):
        t = int(rng.integers(9)) if rng.random() < 0.6 else -1
        tb = float(rng.uniform(-30, 30))
        regions = []
        for r in range(9):
            d = float(rng.uniform(0.8, 4.0))
            state = "target" if r == t else str(rng.choice(["distractor", "other", "empty"],
                                                           p=[0.2, 0.3, 0.5]))  # fmt: skip
            th = tb if r == t else 0.0
            ops = {op: bool(rng.random() < _rate(op, state, d, th)) for op in TRUE}
            regions.append({"state": state, "distance_m": d, "n_cells": 3,
                            "cells_distance_m": d, "ops": ops})  # fmt: skip
        td = regions[t]["distance_m"] if t >= 0 else None
        out.append({"world_seed": seed, "view": v, "target_region": t, "target_distance_m": td,
                    "target_bearing_deg": tb if t >= 0 else None,
                    "regions": regions,
                    "visible": [{"name": "a1", "cls": "a", "distance_m": 1.2}],
                    "recognised": [{"reported": "a1", "cls": "a", "distance_m": 1.2,
                                    "correct": bool(rng.random() < 0.8)}]})  # fmt: skip
    return out


@pytest.fixture(scope="module")
def fitted():
    train, held = _records(300, 1), _records(120, 2)
    return fit_sensing_model(train, held, {"camera": CAMERA, "regions": [3, 3],
                                           "source": "synthetic"}), train  # fmt: skip


def test_rates_recover_the_sensor_by_state_and_distance(fitted):
    doc, _ = fitted
    ops = doc["sp"]["operators"]
    assert ops["colour"]["rates"]["distractor"][0][3] == pytest.approx(0.8, abs=0.12)
    assert ops["features"]["rates"]["distractor"][0][3] < 0.15
    target = ops["features"]["rates"]["target"]  # [bearing bin][distance bin]
    near, far, edge = target[0][2], target[0][-1], target[-1][2]
    assert near > 0.7 and far < 0.35 and edge < 0.4
    assert ops["features"]["level"] == "instance" and ops["colour"]["level"] == "class"
    # the document is a valid version-2 sensing model
    model = parse_sensing_model(json.loads(json.dumps(doc)))
    assert model.recogniser is not None and model.recogniser.rates(1.2)[2] > 0.6


def test_pipeline_replay_and_heldout_check(fitted):
    """Replayed through the SP, near targets are found in their region (feature matching tells
    them from siblings there); the held-out check compares the fitted curve with replays."""
    doc, train = fitted
    model = parse_sensing_model(json.loads(json.dumps(doc)))
    cfg = SPConfig.from_sensing(model.sp)
    p_state = np.asarray(doc["fit"]["clutter_prior"])
    near = [r for r in train if r["target_region"] >= 0 and r["target_distance_m"] < 2.3
            and abs(r["target_bearing_deg"]) < 20.0]  # fmt: skip
    right = sum(replay(r, cfg, p_state)[0] == r["target_region"] for r in near)
    # the ceiling is about 0.85 x 0.9: colour misses 15% of targets and then nothing looks again
    assert len(near) > 30 and right / len(near) > 0.7
    near_sib = [r for r in train if r["target_region"] < 0
                and all(g["distance_m"] < 2.3 for g in r["regions"] if g["state"] == "distractor")
                and any(g["state"] == "distractor" for g in r["regions"])]  # fmt: skip
    sib = sum(replay(r, cfg, p_state)[0] is not None for r in near_sib)
    # what is left is the sensor: features fires on 5% of siblings, and scenes hold several
    assert near_sib and sib / len(near_sib) < 0.25
    held = doc["heldout"]
    assert held["views"] == 120 and held["detection_mean_abs_error"] < 0.25
    assert held["operators"]["colour"]["distractor"]["observed"] > 0.6


def test_replay_never_repeats_a_pair(fitted):
    doc, train = fitted
    model = parse_sensing_model(json.loads(json.dumps(doc)))
    cfg = SPConfig.from_sensing(model.sp)
    p_state = np.tile([0.2, 0.3, 0.5], (9, 1))
    _region, conf, steps = replay(train[0], cfg, p_state)
    assert steps <= 27 and 0.0 <= conf <= 1.0


def test_plot_is_written(fitted, tmp_path):
    doc, train = fitted
    png = tmp_path / "cal.png"
    write_plots(doc, train, png)
    assert png.stat().st_size > 10_000


def test_document_is_the_schema_dumped_in_its_order(fitted):
    """The fitter builds a SensingDocument: its keys come in the schema's order, the camera
    keeps only the fields it was given, and validating the dump gives the same document."""
    from asppomdp.sensing_schema import validate_sensing_document

    doc, _ = fitted
    assert list(doc) == ["version", "source", "camera", "vs", "sp", "recogniser", "fit", "heldout"]
    assert list(doc["camera"]) == list(CAMERA)
    assert validate_sensing_document(json.loads(json.dumps(doc))).document() == doc


def test_a_bin_without_views_borrows_its_states_rate():
    """'Sparse bins borrow from their neighbours' evidence' (the module's docstring): an
    operator that never fired on thousands of empty regions is not given a 10% false-positive
    rate in a distance bin no view happened to fall in."""
    from bt.calibration.fit.model import fit_rates

    rng = np.random.default_rng(5)
    records = []
    for v in range(400):
        regions = []
        for _ in range(9):
            d = float(rng.choice([rng.uniform(0.2, 0.9), rng.uniform(2.1, 3.9)]))  # not 1-2 m
            ops = {"colour": False, "features": False}
            regions.append({"state": "empty", "distance_m": d, "n_cells": 3,
                            "cells_distance_m": d, "ops": ops})  # fmt: skip
        records.append({"view": v, "target_region": -1, "regions": regions})
    empty = np.array(fit_rates(records)["colour"]["rates"]["empty"])
    counts = np.array(fit_rates(records)["colour"]["counts"]["empty"])
    assert counts[0, 1] == 0 and counts[0, 0] > 1000  # 1.0-1.5 m: no view; 0-1 m: many
    assert empty[0, 0] < 0.001  # where thousands of views never saw it fire
    assert empty[0, 1] < 0.01  # and where none looked, its state's evidence decides


def _pair(target, other, positives, views=12):
    return {"target": target, "other": other, "cls": "camera", "distances_m": [1.0, 1.6, 2.2],
            "views": [views] * 3, "positives": positives}  # fmt: skip


def test_resemblance_is_the_studio_rate_scaled_to_what_mission_views_saw():
    """The section holds each pair's studio rate, the share and rates of resembling pairs,
    and a scale fitted from the training regions that hold a resembling sibling: where the
    instance operator fired on a fifth of them, scale x studio rate x its rate on the target
    comes out near a fifth."""
    from bt.calibration.fit.model import fit_rates, fit_resemblance

    rng = np.random.default_rng(3)
    train = []
    for v in range(600):
        target = {"state": "target", "distance_m": 1.5, "n_cells": 2, "cells_distance_m": 1.5,
                  "ops": {"features": True}}  # fmt: skip
        sib = {"state": "distractor", "distance_m": 1.5, "n_cells": 2, "cells_distance_m": 1.5,
               "siblings": [["camera1" if v % 2 else "camera2", 1.5]],
               "ops": {"features": bool(v % 2 and rng.random() < 0.2)}}  # fmt: skip
        train.append({"view": v, "target": "camera6", "target_region": 0,
                      "target_bearing_deg": 0.0, "regions": [target, sib]})  # fmt: skip
    fitted = fit_rates(train)
    fitted["features"]["level"] = "instance"
    pairs = [
        _pair("camera6", "camera1", [6, 6, 8]),
        _pair("camera6", "camera2", [0, 0, 0]),
        _pair("camera1", "camera6", [1, 0, 0]),
        _pair("camera2", "camera6", [0, 0, 0]),
    ]
    section, report = fit_resemblance(pairs, train, fitted)
    assert section["pairs"]["camera6"] == {"camera1": 0.5556, "camera2": 0.0}
    assert section["share"] == 0.5 and section["rates"] == [0.0278, 0.5556]
    assert report["exposures"] == 300  # only camera1 resembles camera6
    fired = sum(r["regions"][1]["ops"]["features"] for r in train)
    assert report["fired"] == fired
    p_target = np.array(fitted["features"]["rates"]["target"]).max()
    assert section["scale"] * 0.5556 * p_target == pytest.approx(fired / 300, abs=0.01)


@pytest.mark.parametrize("case", ["resembling", "mission"])
def test_views_drawn_to_meet_resembling_siblings_fit_the_resemblance_alone(fitted, case):
    """Calibration draws some views to meet a resembling sibling, far more often than a
    mission does, and records missions' own looks at siblings: they fit the resemblance's
    scale, and nothing else in the model moves."""
    doc, train = fitted
    extra = []
    for r in _records(100, 9):
        for reg in r["regions"]:
            if reg["state"] == "distractor":
                reg["siblings"] = [["camera1", reg["distance_m"]]]
                reg["ops"]["features"] = True
        extra.append({**r, "case": case, "target": "camera6"})
    pairs = [_pair("camera6", "camera1", [6, 6, 8]), _pair("camera1", "camera6", [0, 0, 0])]
    meta = {"camera": CAMERA, "regions": [3, 3], "source": "synthetic"}
    both = fit_sensing_model([*train, *extra], _records(120, 2), meta, pairs)
    for key in ("vs", "sp", "recogniser", "heldout"):
        assert both[key] == doc[key], key
    assert both["fit"]["resembling_views" if case == "resembling" else "mission_looks"] == 100
    assert both["fit"]["resemblance"]["fired"] > 50 and both["resemblance"]["scale"] > 0.5


def test_visibility_shifts_explain_the_answers_in_each_bin_of_the_share_seen():
    """Views of the target whose matcher never fires when under a quarter of it is seen and
    fires nine times in ten when all of it is: per bin, the fitted log-odds shift on the
    calibrated target rate gives back the bin's observed rate (half a count besides), and a
    bin with no views gets no shift."""
    from bt.calibration.fit.model import fit_rates, fit_visibility

    rng = np.random.default_rng(5)
    train = []
    for v in range(800):
        frac = 0.1 if v % 4 == 0 else 1.0
        z = bool(frac == 1.0 and rng.random() < 0.9)
        target = {"state": "target", "distance_m": 1.5 + (v % 3) * 0.7, "n_cells": 2,
                  "cells_distance_m": 1.5, "ops": {"features": z}}  # fmt: skip
        train.append({"view": v, "target": "camera6", "target_region": 0,
                      "target_bearing_deg": 3.0, "regions": [target],
                      "target_visible_fraction": frac})  # fmt: skip
    fitted = fit_rates(train)
    boxes = {"camera": [[0.1, 0.1, 0.2]] * 3}
    section, report = fit_visibility(train, fitted, boxes, fraction_edges=(0.0, 0.5, 0.999, 1.0))
    hidden, middle, whole = section["log_odds"]["features"]
    assert hidden < -3.0 < 0.0 < whole and middle == 0.0
    assert section["views"] == 800 and section["boxes_m"] == boxes
    for label, observed in (("0-0.5", 0.0), ("0.999-1", 0.9)):
        got = report["bins"][label]["features"]
        assert got["views"] == (200 if observed == 0.0 else 600)
        assert got["observed"] == pytest.approx(observed, abs=0.03)
        calibrated = got["calibrated"]
        shifted = 1 / (1 + np.exp(-(np.log(calibrated / (1 - calibrated)) + got["log_odds"])))
        assert shifted == pytest.approx(max(observed, 0.0), abs=0.05)
    with pytest.raises(ValueError, match="target_visible_fraction"):
        fit_visibility([{**r, "target_visible_fraction": None} for r in train], fitted, boxes)


def test_obliqueness_and_share_shifts_are_fitted_together():
    """Whole targets matched nine times in ten with their label square to the camera and
    three in ten onto its corner, hidden ones never: the obliqueness bin past 30° gets the
    shift that, added to its share bin's, gives back its rate, the first bin's is 0, and
    without the obliqueness the fit is the share-only one."""
    from bt.calibration.fit.model import OBLIQUE_KEY, fit_rates, fit_visibility

    rng = np.random.default_rng(7)
    train = []
    for v in range(1200):
        frac = 0.1 if v % 4 == 0 else 1.0
        obl = 40.0 if (v // 12) % 3 == 0 else 10.0  # apart from the share and the distance
        rate = 0.0 if frac < 1.0 else (0.3 if obl > 30 else 0.9)
        z = bool(rng.random() < rate)
        target = {"state": "target", "distance_m": 1.5 + (v % 3) * 0.7, "n_cells": 2,
                  "cells_distance_m": 1.5, "ops": {"features": z}}  # fmt: skip
        train.append({"view": v, "target": "camera6", "target_region": 0,
                      "target_bearing_deg": 3.0, "regions": [target],
                      "target_visible_fraction": frac, OBLIQUE_KEY: obl})  # fmt: skip
    fitted = fit_rates(train)
    boxes = {"camera": [[0.1, 0.1, 0.2]] * 3}
    edges = (0.0, 0.5, 0.999, 1.0)
    section, report = fit_visibility(train, fitted, boxes, fraction_edges=edges,
                                     oblique_edges=(0.0, 30.0, 45.0))  # fmt: skip
    square, corner = section["oblique_log_odds"]["features"]
    assert square == 0.0 and corner < -2.0
    assert section["oblique_edges_deg"] == [0.0, 30.0, 45.0]
    whole = section["log_odds"]["features"][2]
    calibrated = report["bins"]["0.999-1"]["features"]["calibrated"]
    logit = np.log(calibrated / (1 - calibrated))
    for shift, observed in ((whole, 0.9), (whole + corner, 0.3)):
        assert 1 / (1 + np.exp(-(logit + shift))) == pytest.approx(observed, abs=0.06)
    corners = sum((v // 12) % 3 == 0 for v in range(1200))
    assert report["oblique_bins"]["30-45 deg"]["features"]["views"] == corners
    plain, _ = fit_visibility([{k: v for k, v in r.items() if k != OBLIQUE_KEY} for r in train],
                              fitted, boxes, fraction_edges=edges)  # fmt: skip
    assert "oblique_log_odds" not in plain and "oblique_edges_deg" not in plain
    assert plain["log_odds"]["features"][2] < whole
