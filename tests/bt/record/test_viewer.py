"""The run viewer: what the trace records for it, the page `asppomdp view` writes, and the page
in headless Chromium against what `asppomdp replay --tick N` prints."""

from __future__ import annotations

import base64
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bt.cli.main import main
from bt.record.browser import load_page
from bt.record.recorder import dequantize_belief, quantize_belief
from bt.record.trace import load_trace, replay
from robot.scenario.load import load_scenario
from tests.bt.record.pages import body_attrs, element, needs_chromium, text
from tests.conftest import REPO


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A grid mission on the office (seed 9: two questions, eight KB revisions, eight scenes)."""
    out = tmp_path_factory.mktemp("viewer") / "run"
    argv = ["run", "office", "--sim", "grid", "--seed", "9", "--json", "--out", str(out)]
    assert main(argv) == 0
    return out


def replay_text(trace: Path, tick: int, capsys: pytest.CaptureFixture[str]) -> str:
    capsys.readouterr()
    assert main(["replay", str(trace), "--tick", str(tick)]) == 0
    return capsys.readouterr().out


def ticks_of(trace: Path) -> dict[str, int]:
    """Ticks worth looking at: the first, one with an operator in the first scene, the last
    with an operator (a later scene), the last."""
    t = load_trace(trace)
    with_ops = [x["tick"] for x in t.ticks if "operators" in x.get("viewer", {})]
    assert len(with_ops) >= 3, "the mission should run operators on several ticks"
    return {
        "first": t.ticks[0]["tick"],
        "scene": with_ops[0],
        "later": with_ops[-1],  # the last scene's: the map has moved since the first scene
        "last": t.ticks[-1]["tick"],
    }


def test_quantized_belief_round_trip():
    """A belief map survives quantization to within max/510 a cell, its maximum exactly."""
    rng = np.random.default_rng(0)
    b = rng.random((7, 9)) ** 3
    b /= b.sum()
    rec = quantize_belief(b)
    back = dequantize_belief(rec, b.shape)
    assert np.abs(back - b).max() <= b.max() / 510 + 1e-12
    assert back.max() == pytest.approx(b.max(), abs=1e-6)
    assert quantize_belief(np.zeros((2, 2)))["max"] == 0.0


def test_trace_records_what_the_viewer_needs(grid_run):
    """Each tick's viewer record agrees with the blackboard replay shows at that tick: the
    belief's maximum and where it is, the robot's cell, the VS action, the operator run, and
    the questions asked."""
    trace = load_trace(grid_run / "trace.jsonl")
    world = trace.world
    assert world is not None
    plan = load_scenario("office").floorplan
    assert world["plan"]["rows"] == list(plan.rows) and world["sim"] == "grid"
    assert world["kb_facts"], "the KB's initial facts are in the header"
    shape = plan.shape
    pose = None
    checked = {"belief": 0, "nav": 0, "action": 0, "scene": 0}
    for tick, state in zip(trace.ticks, replay(trace.nodes, trace.ticks)):
        rec, changed = tick.get("viewer", {}), tick["changed"]
        pose = rec.get("pose", pose)
        if "belief" in rec:
            summary = state.blackboard["belief"]
            q = dequantize_belief(rec["belief"], shape)
            assert rec["belief"]["max"] == summary["max"]
            assert q[tuple(summary["argmax"])] == pytest.approx(summary["max"], abs=1e-6)
            checked["belief"] += 1
        if "nav" in changed and changed["nav"] is not None:
            assert list(plan.xy_to_cell(pose[0], pose[1])) == changed["nav"]["cell"]
            checked["nav"] += 1
        if "action" in changed and changed["action"] is not None:
            a = rec["action"]
            assert a["viewpoint"] == changed["action"]["from"]
            assert a["look_at"] == changed["action"]["look_at"]
            assert a["look_at"] in a["visible"]
            checked["action"] += 1
        fb = changed.get("scene")
        if isinstance(fb, str) and " on region " in fb:
            op = rec["operators"][-1]
            sign = "+" if op["detected"] else "-"
            assert fb == f"{op['operator']} on region {op['region']}: {sign}"
            checked["scene"] += 1
    assert all(n > 0 for n in checked.values()), checked
    outcome = json.loads((grid_run / "outcome.json").read_text())
    asked = [
        e
        for t in trace.ticks
        for e in t.get("viewer", {}).get("events", [])
        if e["event"] == "question"
    ]
    assert len(asked) == outcome["human_queries"] > 0
    claims = [t["viewer"]["claim"] for t in trace.ticks if "claim" in t.get("viewer", {})]
    assert claims[-1] == {"cell": outcome["claimed_cell"], "outcome": outcome["outcome"]}


def test_recording_does_not_change_the_mission(grid_run, capsys):
    """The same seed without a trace (so without the recorder) gives the same outcome."""
    capsys.readouterr()
    argv = ["run", "office", "--sim", "grid", "--seed", "9", "--json", "--no-artifacts"]
    assert main(argv) == 0
    plain = json.loads(capsys.readouterr().out)
    recorded = json.loads((grid_run / "outcome.json").read_text())
    timing = {"wall_s", "planning_s_per_decision", "artifacts"}
    assert {k: v for k, v in plain.items() if k not in timing} == {
        k: v for k, v in recorded.items() if k not in timing
    }


def test_view_writes_one_offline_page(grid_run, capsys, tmp_path):
    """`view RUN --json` names the page it wrote; the page loads nothing from anywhere: no
    address, no external script, style or image."""
    capsys.readouterr()
    page = tmp_path / "page.html"
    assert main(["view", str(grid_run), "--out", str(page), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["viewer"] == str(page) and doc["ticks"] > 0 and doc["frames"] == 0
    html = page.read_text(encoding="utf-8")
    assert "http://" not in html.lower() and "https://" not in html.lower()
    assert not re.search(r"<(link|iframe|object|embed)\b", html, re.I)
    assert not re.search(r"<script[^>]*\bsrc\s*=", html, re.I)
    assert not re.search(r"\b(src|href)\s*=\s*[\"'](?!data:|#)", html, re.I)
    assert "@import" not in html and "url(" not in html
    # the run's own page is the same page
    assert (grid_run / "viewer.html").read_text(encoding="utf-8") == html
    assert main(["view", str(grid_run / "trace.jsonl")]) == 0
    assert capsys.readouterr().out.strip() == str(grid_run / "viewer.html")


@needs_chromium
@pytest.mark.parametrize("which", ["first", "scene", "later", "last"])
def test_page_at_a_tick_shows_what_replay_prints(grid_run, capsys, which):
    """Opened at #tick=N, the page shows the tree with each node's status and the blackboard
    exactly as `replay --tick N` prints them, `time_units` included, and logs no error."""
    trace = grid_run / "trace.jsonl"
    tick = ticks_of(trace)[which]
    expected = replay_text(trace, tick, capsys)
    load = load_page(grid_run / "viewer.html", f"tick={tick}")
    assert body_attrs(load.dom).get("data-ready") == "1"
    assert body_attrs(load.dom).get("data-tick") == str(tick)
    shown = text(load.dom, "replay")
    assert shown + "\n" == expected
    units = re.search(r"^  time_units: (.*)$", expected, re.M)
    assert units is not None
    assert text(load.dom, "time-units") == units.group(1)
    tree = json.loads((grid_run / "trace.jsonl").read_text().splitlines()[0])["nodes"]
    assert all(n["name"] in shown for n in tree)
    assert text(load.dom, "errors") == "" and body_attrs(load.dom)["data-errors"] == "0"
    assert load.console == []


@needs_chromium
def test_the_browser_harness_sees_script_errors(tmp_path):
    """What the page tests rely on: a console message and an uncaught error are reported."""
    page = tmp_path / "broken.html"
    page.write_text(
        "<html><body><p id=o>x</p><script>console.log('hello from the page');"
        "document.getElementById('o').textContent = location.hash; noSuchFunction();"
        "</script></body></html>"
    )
    load = load_page(page, "tick=7")
    assert text(load.dom, "o") == "#tick=7"
    assert any("hello from the page" in m for m in load.console)
    assert any("noSuchFunction" in m for m in load.console)


@needs_chromium
def test_two_ticks_render_differently(grid_run):
    """Two ticks draw different maps, scenes and cursors; one tick drawn twice is the same."""
    ticks = ticks_of(grid_run / "trace.jsonl")
    page = grid_run / "viewer.html"
    a = load_page(page, f"tick={ticks['scene']}&digest=1").dom
    b = load_page(page, f"tick={ticks['later']}&digest=1").dom
    a2 = load_page(page, f"tick={ticks['scene']}&digest=1").dom
    for canvas in ("map", "camera", "curves"):
        da, db = element(a, canvas)[1]["data-digest"], element(b, canvas)[1]["data-digest"]
        assert da and db and da != db, canvas
        assert element(a2, canvas)[1]["data-digest"] == da, canvas
    for caption in ("map-caption", "camera-caption", "curves-caption", "replay"):
        assert text(a, caption) != text(b, caption), caption
    assert "VS action: look at" in text(a, "map-caption")
    assert "operator" in text(a, "camera-caption")


@needs_chromium
def test_play_steps_through_the_ticks(grid_run, tmp_path):
    """Pressing play advances the tick at the chosen rate (8 ticks/s: 16 ticks in 2 s of the
    browser's virtual time, a few fewer if loading took some of it, and one more when the
    budget's end falls on an interval's: measured 17 in one of three runs on a loaded
    machine)."""
    html = (grid_run / "viewer.html").read_text(encoding="utf-8")
    click = '<script>document.getElementById("play").click();</script></body>'
    page = tmp_path / "play.html"
    page.write_text(html.replace("</body>", click), encoding="utf-8")
    first = ticks_of(grid_run / "trace.jsonl")["first"]
    dom = load_page(page, f"tick={first}", budget_ms=2000).dom
    assert 10 <= int(body_attrs(dom)["data-tick"] or 0) - first <= 17
    assert text(dom, "play") == "pause" and body_attrs(dom)["data-errors"] == "0"


@needs_chromium
def test_a_tick_outside_the_trace_says_so(grid_run):
    """#tick=N past the end shows the last tick and says N is not in the trace."""
    last = ticks_of(grid_run / "trace.jsonl")["last"]
    dom = load_page(grid_run / "viewer.html", "tick=999999").dom
    assert body_attrs(dom)["data-tick"] == str(last)
    assert "tick 999999 is not in this trace" in text(dom, "notice")
    assert body_attrs(dom)["data-errors"] == "0"


def _strip_viewer_fields(src: Path, dst: Path) -> None:
    lines = []
    for line in src.read_text().splitlines():
        doc = json.loads(line)
        doc.pop("viewer", None)
        doc.pop("world", None)
        lines.append(json.dumps(doc))
    dst.write_text("\n".join(lines) + "\n")


def test_older_traces_still_replay_and_view(grid_run, tmp_path, capsys):
    """A trace written before the viewer's fields replays as before and still gets a page."""
    old = tmp_path / "old.jsonl"
    _strip_viewer_fields(grid_run / "trace.jsonl", old)
    assert "viewer" not in old.read_text()
    tick = ticks_of(grid_run / "trace.jsonl")["scene"]
    assert replay_text(old, tick, capsys) == replay_text(grid_run / "trace.jsonl", tick, capsys)
    assert main(["view", str(old)]) == 0
    assert capsys.readouterr().out.strip() == str(tmp_path / "old.html")
    assert (tmp_path / "old.html").stat().st_size > 0


@needs_chromium
def test_older_trace_page_in_chromium(grid_run, tmp_path, capsys):
    """The page of an older trace shows the tree and blackboard, says what it lacks, and logs
    no error."""
    old = tmp_path / "old.jsonl"
    _strip_viewer_fields(grid_run / "trace.jsonl", old)
    assert main(["view", str(old)]) == 0
    tick = ticks_of(grid_run / "trace.jsonl")["later"]
    load = load_page(tmp_path / "old.html", f"tick={tick}")
    assert text(load.dom, "replay") + "\n" == replay_text(old, tick, capsys)
    assert "written before the viewer" in text(load.dom, "notice")
    assert body_attrs(load.dom)["data-errors"] == "0" and load.console == []


def _bad_inputs(tmp: Path, run: Path) -> dict[str, tuple[list[str], str]]:
    (tmp / "empty").mkdir()
    (tmp / "notes.txt").write_text("not a trace\n")
    (tmp / "image.png").write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe\x00")
    (tmp / "notrace.jsonl").write_text('{"kind": "tick", "tick": 1}\n')
    (tmp / "noticks").mkdir()
    head = (run / "trace.jsonl").read_text().splitlines()[0]
    (tmp / "noticks" / "trace.jsonl").write_text(head + "\n")
    (tmp / "badout").mkdir()
    (tmp / "badout" / "trace.jsonl").write_text((run / "trace.jsonl").read_text())
    (tmp / "badout" / "outcome.json").write_text("{not json")
    return {
        "missing": ([str(tmp / "nowhere")], "nowhere: no such file"),
        "empty folder": ([str(tmp / "empty")], "empty: no trace.jsonl"),
        "not json": ([str(tmp / "notes.txt")], "notes.txt: line 1: not JSON"),
        "binary": ([str(tmp / "image.png")], "image.png: not a trace (not UTF-8 text)"),
        "no tree line": ([str(tmp / "notrace.jsonl")], "notrace.jsonl: no tree record"),
        "no tick": ([str(tmp / "noticks")], "trace.jsonl: the trace holds no tick"),
        "bad outcome": ([str(tmp / "badout")], "outcome.json: not JSON"),
        "bad --out": (
            [str(run), "--out", str(tmp / "no" / "dir" / "v.html")],
            "does not exist",
        ),
    }


@pytest.mark.parametrize(
    "case",
    [
        "missing",
        "empty folder",
        "not json",
        "binary",
        "no tree line",
        "no tick",
        "bad outcome",
        "bad --out",
    ],
)
def test_view_bad_input_exits_2_and_writes_nothing(grid_run, tmp_path, capsys, case):
    """Bad input to `view` is refused with exit 2, a message naming the file, and no page."""
    argv, needle = _bad_inputs(tmp_path, grid_run)[case]
    capsys.readouterr()
    assert main(["view", *argv]) == 2
    captured = capsys.readouterr()
    assert needle in captured.err and captured.out == ""
    assert not list(tmp_path.rglob("*.html"))


@pytest.fixture(scope="module")
def bullet_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    """`asppomdp run --seed 3` as a user types it: PyBullet, the office."""
    out = tmp_path_factory.mktemp("viewer-bullet") / "run"
    done = subprocess.run(
        [sys.executable, "-m", "asppomdp", "run", "--seed", "3", "--json", "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=REPO,
        timeout=300,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    return out, json.loads(done.stdout)


def _folder_bytes(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


@pytest.mark.slow
@pytest.mark.xdist_group("viewer-bullet")  # one worker runs their PyBullet mission
def test_bullet_run_writes_viewer_and_frames(bullet_run):
    """`run --seed 3` writes viewer.html with every scene's camera frame inline, keeps the
    frames as small JPEG files, and its folder stays far under 5 MB."""
    out, doc = bullet_run
    assert doc["artifacts"]["viewer"] == str(out / "viewer.html")
    trace = load_trace(out / "trace.jsonl")
    scenes = [t["viewer"]["scene"] for t in trace.ticks if "scene" in t.get("viewer", {})]
    assert scenes and all(s["frame"] for s in scenes)
    assert [s["n"] for s in scenes] == list(range(1, len(scenes) + 1))
    html = (out / "viewer.html").read_text(encoding="utf-8")
    for s in scenes:
        frame = out / s["frame"]
        assert frame.read_bytes()[:3] == b"\xff\xd8\xff"  # JPEG
        assert frame.stat().st_size < 60_000
        assert base64.b64encode(frame.read_bytes()).decode() in html
        assert len(s["boxes"]) == s["regions_shape"][0] * s["regions_shape"][1]
    assert "http://" not in html.lower() and "https://" not in html.lower()
    assert _folder_bytes(out) < 5_000_000


@pytest.mark.slow
@pytest.mark.xdist_group("viewer-bullet")
@needs_chromium
def test_bullet_page_shows_replay_and_the_camera(bullet_run, capsys):
    """At a tick of a scene, the PyBullet run's page shows replay's tree and time_units, the
    scene's frame with the operators run so far, and no error."""
    out, _ = bullet_run
    trace = out / "trace.jsonl"
    tick = ticks_of(trace)["later"]
    expected = replay_text(trace, tick, capsys)
    load = load_page(out / "viewer.html", f"tick={tick}")
    assert text(load.dom, "replay") + "\n" == expected
    units = re.search(r"^  time_units: (.*)$", expected, re.M)
    assert units is not None and text(load.dom, "time-units") == units.group(1)
    caption = text(load.dom, "camera-caption")
    assert re.search(r"frame frames/scene-\d{4}\.jpg", caption), caption
    assert re.search(r"on region \d", text(load.dom, "operators"))
    assert "frame file missing" not in caption
    assert body_attrs(load.dom)["data-errors"] == "0" and load.console == []


@pytest.mark.slow
@pytest.mark.xdist_group("viewer-bullet")  # one worker runs their PyBullet mission
def test_trace_away_from_its_frames_views_with_a_warning(bullet_run, tmp_path, capsys):
    """A PyBullet trace copied out of its run folder still views; the page says the frames
    are missing and `view` warns on stderr, naming them."""
    out, _ = bullet_run
    copy = tmp_path / "copy.jsonl"
    copy.write_text((out / "trace.jsonl").read_text())
    capsys.readouterr()
    assert main(["view", str(copy), "--json"]) == 0
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert doc["frames"] == 0 and doc["warnings"]
    assert all("camera frame missing" in w for w in doc["warnings"])
    assert str(tmp_path / "frames" / "scene-0001.jpg") in captured.err
    assert "data:image/jpeg" not in (tmp_path / "copy.html").read_text(encoding="utf-8")


@needs_chromium
def test_viewer_screenshot_script(grid_run, tmp_path):
    """scripts/viewer_screenshot.py screenshots a run's page: a PNG of the window's size."""
    from PIL import Image

    png = tmp_path / "viewer.png"
    done = subprocess.run(
        [sys.executable, "scripts/viewer_screenshot.py", "--run", str(grid_run), "--out", str(png),
         "--size", "1200x800"],
        capture_output=True, text=True, cwd=REPO, timeout=300, check=False,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["tick"] in {
        t["tick"] for t in load_trace(grid_run / "trace.jsonl").ticks
    }
    with Image.open(png) as image:
        assert image.size == (1200, 800)
        assert len(image.getcolors(256) or []) > 20  # panels, heat map and text, not a blank
