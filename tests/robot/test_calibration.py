"""Calibration: the VS fit falls with distance, and one seed gives one file."""

from __future__ import annotations

import json

import numpy as np
import pytest

from bt.cli import main
from robot.calibration import calibrate, fit_vs_model, vs_probability


def test_fit_recovers_known_parameters():
    """Maximum likelihood on samples drawn from a known VS model gets its parameters back."""
    rng = np.random.default_rng(0)
    d = rng.uniform(0.5, 6.0, 4000)
    th = rng.uniform(-30.0, 30.0, 4000)
    truth = np.array([0.85, 1.8, 1.4, 20.0])
    y = rng.random(4000) < vs_probability(truth, d, th)
    fit = fit_vs_model(d, th, y)
    got = np.array([fit["p_max"], fit["mu_m"], fit["sigma_m"], fit["sigma_bearing_deg"]])
    assert np.allclose(got, truth, rtol=0.15)


@pytest.mark.slow
def test_small_calibration_falls_with_distance_and_is_deterministic(tmp_path):
    """A small calibration's fitted p(D) falls from 1.5 m to 4.5 m, the operators beat chance,
    and a second run with the same seed writes the same file."""
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    doc = calibrate(a, seed=3, samples=80, plot=True, quiet=True)
    vs = doc["vs"]
    params = np.array([vs["p_max"], vs["mu_m"], vs["sigma_m"], vs["sigma_bearing_deg"]])
    near, far = vs_probability(params, np.array([1.5, 4.5]), np.zeros(2))
    assert near > far
    assert (tmp_path / "a.png").stat().st_size > 1000
    for op in doc["sp"]["operators"].values():
        assert op["tpr"] > op["fpr"]
    assert len(doc["samples"]) == 80
    calibrate(b, seed=3, samples=80, plot=False, quiet=True)
    assert a.read_bytes() == b.read_bytes()


def test_cli_writes_a_model_the_schema_accepts(tmp_path, capsys):
    """``asppomdp calibrate --json`` writes the file and prints a summary with the VS fit."""
    out = tmp_path / "m.json"
    assert main(["calibrate", "--out", str(out), "--samples", "20", "--seed", "1", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["out"] == str(out)
    doc = json.loads(out.read_text())
    assert doc["version"] == 1 and set(doc["sp"]["operators"]) == {"colour", "shape", "features"}
    assert 0.0 <= doc["vs"]["false_positive"] <= 1.0 and doc["vs"]["sigma_m"] > 0
    from pomdp.sensing import load_sensing_model  # the reader the POMDP side uses

    load_sensing_model(str(out))


def test_cli_rejects_too_few_samples(capsys):
    """Fewer than ten samples is a user error (exit 2, message names the flag)."""
    assert main(["calibrate", "--samples", "3"]) == 2
    assert "--samples" in capsys.readouterr().err
