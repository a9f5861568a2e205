"""Tests of the sensing-model loader: the packaged default, the formula, and validation errors."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from asppomdp.errors import CalibrationError
from pomdp.sensing import load_sensing_model
from tests.pomdp.worlds import PARAMETRIC, PARAMETRIC_DOC


def test_default_loads_and_schema_values_parse(tmp_path):
    """The packaged default (parametric or calibrated) is valid; the schema's values parse."""
    m = load_sensing_model("default")
    assert 0.0 <= m.vs.false_positive <= 1.0 and m.sp.operators
    assert m.path.endswith("sensing_default.json")
    p = tmp_path / "parametric.json"
    p.write_text(json.dumps(PARAMETRIC_DOC))
    m = load_sensing_model(str(p))
    assert m.camera.horizontal_fov_deg == 60.0 and m.camera.range_m == 4.0
    assert m.vs.p_max == 0.9 and m.vs.false_positive == 0.05
    assert m.sp.regions == (3, 3)
    assert [o.name for o in m.sp.operators] == ["colour", "shape", "features"]


def test_p_detect_formula():
    """p = p_max exp(-½((d-μ)/σ)²) exp(-½(θ/σθ)²), floored at ε."""
    vs = PARAMETRIC.vs
    d, th = 2.5, math.radians(10.0)
    expect = 0.9 * math.exp(-0.5 * (1.0 / 1.5) ** 2) * math.exp(-0.5 * (10.0 / 25.0) ** 2)
    assert vs.p_detect(d, th) == pytest.approx(expect)
    assert vs.p_detect(40.0, 0.0) == pytest.approx(vs.false_positive)


def test_extra_keys_are_ignored(tmp_path):
    """Calibration output may carry samples and fit details."""
    doc = json.loads(json.dumps(PARAMETRIC_DOC))
    doc["samples"] = [{"d": 1.0, "hit": True}]
    doc["fit"] = {"rmse": 0.1}
    p = tmp_path / "cal.json"
    p.write_text(json.dumps(doc))
    assert load_sensing_model(str(p)).vs == PARAMETRIC.vs


def test_operator_level_defaults_to_class_and_is_read(tmp_path):
    """An operator without ``level`` is class-level; ``"instance"`` is read as given."""
    doc = json.loads(json.dumps(PARAMETRIC_DOC))
    for od in doc["sp"]["operators"].values():
        od.pop("level", None)
    doc["sp"]["operators"]["features"]["level"] = "instance"
    p = tmp_path / "levels.json"
    p.write_text(json.dumps(doc))
    levels = {o.name: o.level for o in load_sensing_model(str(p)).sp.operators}
    assert levels == {"colour": "class", "shape": "class", "features": "instance"}


def _set(doc, path, value):
    *head, last = path.split(".")
    for k in head:
        doc = doc[k]
    if value is KeyError:
        del doc[last]
    else:
        doc[last] = value


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("version", 3),
        ("camera.range_m", -1.0),
        ("camera.horizontal_fov_deg", "wide"),
        ("vs.p_max", 1.5),
        ("vs.false_positive", KeyError),
        ("vs.sigma_m", 0.0),
        ("sp.regions", [3]),
        ("sp.operators.colour.tpr", True),
        ("sp.operators", {}),
        ("camera.width_px", 0),
        ("sp.operators.features.level", "object"),
        ("sp.operators.colour.level", 1),
    ],
)
def test_bad_values_name_file_and_key(tmp_path, key, value):
    """Each malformed entry raises CalibrationError naming the file and the key."""
    doc = json.loads(json.dumps(PARAMETRIC_DOC))
    _set(doc, key, value)
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(doc))
    with pytest.raises(CalibrationError) as exc:
        load_sensing_model(str(p))
    assert str(p) in str(exc.value)
    assert key.split(".")[0] in str(exc.value)


def test_unreadable_and_invalid_json(tmp_path):
    """A missing file and broken JSON are CalibrationErrors too."""
    with pytest.raises(CalibrationError, match=r"nope\.json"):
        load_sensing_model(str(tmp_path / "nope.json"))
    p = tmp_path / "broken.json"
    p.write_text("{")
    with pytest.raises(CalibrationError, match=r"broken\.json"):
        load_sensing_model(str(p))
    assert np.isfinite(load_sensing_model().vs.mu_m)


def _v2_doc():
    doc = json.loads(json.dumps(PARAMETRIC_DOC))
    doc["version"] = 2
    doc["sp"]["distance_edges_m"] = [0.0, 1.5, 3.0]
    doc["sp"]["operators"]["features"]["level"] = "instance"
    doc["sp"]["operators"]["features"]["rates"] = {
        "target": [0.9, 0.3],
        "distractor": [0.05, 0.02],
        "other": [0.01, 0.01],
        "empty": [0.0, 0.0],
    }
    doc["recogniser"] = {
        "distance_edges_m": [0.0, 2.0, 4.0],
        "correct": [0.8, 0.3],
        "confused": [0.05, 0.1],
        "precision": [0.95, 0.7],
    }
    doc["resemblance"] = {
        "scale": 0.5,
        "share": 0.25,
        "rates": [0.5, 0.1],
        "pairs": {"camera6": {"camera1": 0.5, "camera2": 0.0}},
    }
    return doc


def test_resemblance_reads_the_studio_table_and_draws_unmeasured_pairs_from_its_names(tmp_path):
    """A measured pair has its studio rate (scaled by the operator's rate on the target); a pair
    the table does not hold gets a rate drawn from its names: the same every time, and over
    many pairs, a share ``share`` resembling, at the measured rates."""
    p = tmp_path / "v2.json"
    p.write_text(json.dumps(_v2_doc()))
    res = load_sensing_model(str(p)).resemblance
    assert res is not None and res.rates == (0.1, 0.5)
    assert res.studio_rate("camera6", "camera1") == 0.5
    assert res.studio_rate("camera6", "camera2") == 0.0
    assert res.p_positive("camera6", "camera1", 0.8) == pytest.approx(0.5 * 0.5 * 0.8)
    drawn = [res.studio_rate(f"mug{i}", f"mug{i + 1}") for i in range(20000)]
    assert drawn == [res.studio_rate(f"mug{i}", f"mug{i + 1}") for i in range(20000)]
    assert set(drawn) == {0.0, 0.1, 0.5}
    assert np.mean([r > 0 for r in drawn]) == pytest.approx(0.25, abs=0.01)
    assert res.studio_rate("mug1", "mug1") == 0.0
    assert load_sensing_model(str(tmp_path / "v2.json")).resemblance == res
    doc = _v2_doc()
    del doc["resemblance"]
    p.write_text(json.dumps(doc))
    assert load_sensing_model(str(p)).resemblance is None


def test_version_2_rates_by_region_state_and_distance(tmp_path):
    """A v2 operator's rate depends on the region state and the distance bin (outer bins open);
    an operator without rates reads its summary tpr/fpr by level."""
    p = tmp_path / "v2.json"
    p.write_text(json.dumps(_v2_doc()))
    m = load_sensing_model(str(p))
    ops = {o.name: o for o in m.sp.operators}
    f = ops["features"]
    assert f.p_positive("target", [0.2, 1.0, 2.0, 9.0]).tolist() == [0.9, 0.9, 0.3, 0.3]
    assert f.p_positive("distractor", 1.0) == pytest.approx(0.05)
    assert f.p_positive("empty", 5.0) == pytest.approx(0.0)
    c = ops["colour"]  # no rates: class-level, fires on distractors at its tpr
    assert c.p_positive("distractor", 1.0) == pytest.approx(c.tpr)
    assert c.p_positive("other", 1.0) == pytest.approx(c.fpr)
    assert m.recogniser is not None and m.recogniser.rates(3.0) == (0.3, 0.1, 0.7)


@pytest.mark.parametrize(
    ("path", "value"),
    [
        ("sp.operators.features.rates.target", [0.9]),
        ("sp.operators.features.rates.empty", [0.0, 1.5]),
        ("sp.operators.features.rates.other", KeyError),
        ("sp.distance_edges_m", [2.0, 1.0]),
        ("recogniser.precision", "high"),
        ("camera.pitch_deg", 120.0),
    ],
)
def test_version_2_bad_values_name_the_key(tmp_path, path, value):
    doc = _v2_doc()
    _set(doc, path, value)
    p = tmp_path / "bad2.json"
    p.write_text(json.dumps(doc))
    with pytest.raises(CalibrationError) as exc:
        load_sensing_model(str(p))
    assert str(p) in str(exc.value) and path.rsplit(".", 1)[0] in str(exc.value)


def test_camera_regions_follow_the_pitched_pinhole():
    """Near cells fall in the bottom row, far ones higher; left of the axis is the left column."""
    cam = PARAMETRIC.camera
    reg = cam.region_of(np.array([0.7, 2.0, 3.9, 2.0, -1.0]), np.array([0.0, 0.0, 0.0, 0.8, 0.0]),
                        (3, 3))  # fmt: skip
    assert reg[0] == 7 and reg[1] == 4 and reg[2] == 1
    assert reg[3] == 3  # 0.8 m left at 2 m: left column, middle row
    assert reg[4] == -1  # behind the camera


@pytest.mark.parametrize(
    ("path", "value", "key", "says"),
    [
        ("vs.p_max", "high", "vs.p_max", "valid number, got 'high'"),  # wrong type
        ("camera.width_px", 320.5, "camera.width_px", "valid integer, got 320.5"),
        ("camera.range_m", KeyError, "camera.range_m", "missing"),  # missing key
        ("sp.operators.shape.fpr", KeyError, "sp.operators.shape.fpr", "missing"),
        ("sp.operators.shape.fpr", 1.2, "sp.operators.shape.fpr", "less than or equal to 1"),
        ("vs.false_positive", -0.1, "vs.false_positive", "greater than or equal to 0"),
        ("sp.operators.features.rates.empty", [0.0, 1.5], "sp.operators.features.rates.empty[1]",
         "less than or equal to 1, got 1.5"),
        ("recogniser.correct", [0.8, 1.01], "recogniser.correct[1]", "less than or equal to 1"),
        ("recogniser.confused", [0.1], "recogniser.confused", "expected 2 probabilities"),
        ("resemblance.pairs.camera6.camera1", 1.5, "resemblance.pairs.camera6.camera1",
         "less than or equal to 1"),
        ("resemblance.scale", "high", "resemblance.scale", "number"),
    ],
)  # fmt: skip
def test_errors_name_the_file_and_the_exact_key(tmp_path, path, value, key, says):
    """A wrong type, a missing key and a probability out of [0, 1] are CalibrationErrors whose
    message is ``file: dotted.key[index]: what is wrong``."""
    doc = _v2_doc()
    _set(doc, path, value)
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(doc))
    with pytest.raises(CalibrationError) as exc:
        load_sensing_model(str(p))
    assert str(exc.value).startswith(f"{p}: {key}: ")
    assert says in str(exc.value)


def test_the_packaged_default_round_trips_through_the_schema():
    """The shipped file is a SensingDocument: dumped again, it is the same document."""
    from importlib import resources

    from asppomdp.sensing_schema import validate_sensing_document

    doc = json.loads(resources.files("pomdp").joinpath("data", "sensing_default.json").read_text())
    assert validate_sensing_document(doc).document() == doc


def test_the_scalar_rate_is_the_vector_rate_everywhere():
    """``p_positive_at`` (the grid backend's one-value call) gives exactly ``p_positive``'s value
    for every operator and state of the shipped model, at bin edges, between them, beyond both
    ends, with NaN, and with negative bearings; so does the recogniser's bin."""
    from pomdp.sensing import bin_at, bins_at

    model = load_sensing_model()
    rng = np.random.default_rng(3)
    for op in model.sp.operators:
        edges = op.rates.edges_m if op.rates is not None else (0.0, 1.0)
        dists = [*edges, *(e + 1e-9 for e in edges), -1.0, 0.0, 50.0, math.nan,
                 *rng.uniform(0, 6, 40)]  # fmt: skip
        for state in ("target", "distractor", "other", "empty"):
            for d in dists:
                for th in (0.0, -25.0, 25.0, 179.0, *rng.uniform(-60, 60, 3)):
                    want = float(op.p_positive(state, d, th))
                    assert op.p_positive_at(state, float(d), float(th)) == want
        for d in dists:
            assert bin_at(edges, float(d)) == int(bins_at(edges, d))


def _visibility_doc():
    doc = _v2_doc()
    doc["visibility"] = {
        "fraction_edges": [0.0, 0.5, 1.0],
        "log_odds": {"features": [-3.0, 1.0]},
        "boxes_m": {"camera": [[0.1, 0.12, 0.2], [0.11, 0.12, 0.21]]},
    }
    return doc


def test_visibility_moves_the_target_rate_in_log_odds_by_the_share_seen(tmp_path):
    p = tmp_path / "vis.json"
    p.write_text(json.dumps(_visibility_doc()))
    vis = load_sensing_model(str(p)).visibility
    assert vis is not None
    logit = math.log(0.8 / 0.2)
    hidden = 1 / (1 + math.exp(-(logit - 3.0)))
    assert vis.p_positive("features", 0.8, 0.2) == pytest.approx(hidden)
    assert vis.p_positive("features", 0.8, 1.0) == pytest.approx(1 / (1 + math.exp(-(logit + 1))))
    assert vis.p_positive("colour", 0.8, 0.0) == pytest.approx(0.8)  # no shifts for colour
    assert vis.box("camera", 3) == (0.11, 0.12, 0.21) and vis.box("mug", 0) is None
    assert load_sensing_model(str(tmp_path / "vis.json")).resemblance is not None


def test_the_labels_obliqueness_adds_its_own_shift_when_the_model_has_one(tmp_path):
    doc = _visibility_doc()
    doc["visibility"].update(
        oblique_edges_deg=[0.0, 30.0, 45.0], oblique_log_odds={"features": [0.0, -2.0]}
    )
    p = tmp_path / "obl.json"
    p.write_text(json.dumps(doc))
    vis = load_sensing_model(str(p)).visibility
    assert vis is not None and vis.oblique_edges_deg == (0.0, 30.0, 45.0)
    logit = math.log(0.8 / 0.2)
    assert vis.shift("features", 1.0, 40.0) == pytest.approx(1.0 - 2.0)
    assert vis.shift("features", 1.0, 10.0) == vis.shift("features", 1.0) == 1.0
    corner = 1 / (1 + math.exp(-(logit + 1.0 - 2.0)))
    assert vis.p_positive("features", 0.8, 1.0, 45.0) == pytest.approx(corner)
    assert vis.p_positive("colour", 0.8, 1.0, 45.0) == pytest.approx(0.8)
    p.write_text(json.dumps(_visibility_doc()))  # no obliqueness: the angle changes nothing
    plain = load_sensing_model(str(p)).visibility
    assert plain is not None and plain.shift("features", 1.0, 40.0) == 1.0


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (lambda v: v.update(oblique_log_odds={"features": [0.0]}), "visibility.oblique_edges_deg"),
        (
            lambda v: v.update(oblique_edges_deg=[0.0, 30.0], oblique_log_odds={}),
            "visibility.oblique_edges_deg",
        ),
        (
            lambda v: v.update(oblique_edges_deg=[0, 30, 45], oblique_log_odds={"features": [1]}),
            "visibility.oblique_log_odds.features",
        ),
        (lambda v: v.update(fraction_edges=[0.2, 1.0]), "visibility.fraction_edges"),
        (lambda v: v["log_odds"].update(features=[1.0]), "visibility.log_odds.features"),
        (lambda v: v["boxes_m"].update(camera=[]), "visibility.boxes_m.camera"),
        (lambda v: v["boxes_m"].update(camera=[[0.1, -1.0, 0.2]]), "visibility.boxes_m.camera"),
    ],
)
def test_a_bad_visibility_section_is_refused_naming_its_key(tmp_path, edit, key):
    doc = _visibility_doc()
    edit(doc["visibility"])
    p = tmp_path / "bad.json"
    p.write_text(json.dumps(doc))
    with pytest.raises(CalibrationError, match=rf"bad.json: {key}"):
        load_sensing_model(str(p))
