"""Screenshot a run's viewer.html in headless Chromium (the README's image of the viewer).

    python scripts/viewer_screenshot.py [--run RUN_DIR] [--tick N] [--out docs/viewer.png]
                                        [--size 1600x1120]

Without ``--run`` it first runs ``asppomdp run --seed 3`` (PyBullet, the office) into a
temporary folder. The tick defaults to the last operator of the run's second scene, so the
camera panel shows an image with its operators' results. The PNG is saved with a 256-colour
palette (Pillow). Prints one JSON document (the PNG, the run folder, the tick); errors exit 2.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path


def parse_args(argv: list[str]) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--run", metavar="RUN_DIR", help="a run folder (default: run --seed 3)")
    p.add_argument("--tick", type=int, help="tick to show (default: in the second scene)")
    p.add_argument("--out", default="docs/viewer.png", help="PNG to write")
    p.add_argument("--size", default="1600x1120", help="browser window, WIDTHxHEIGHT pixels")
    return p.parse_args(argv)


def scene_tick(trace: Path) -> int:
    """The tick of the last operator of the second scene (of the first, if only one)."""
    from bt.record.trace import load_trace

    scene = 0
    best: dict[int, int] = {}
    for t in load_trace(trace).ticks:
        rec = t.get("viewer", {})
        if "scene" in rec:
            scene = rec["scene"]["n"]
        if "operators" in rec and scene:
            best[scene] = t["tick"]
    if not best:
        return load_trace(trace).ticks[-1]["tick"]
    return best.get(2, best[min(best)])


def main(argv: list[str]) -> int:
    args = parse_args(argv)
    from PIL import Image

    from asppomdp.errors import AspPomdpError
    from bt.record.browser import screenshot
    from bt.record.viewer import locate, write_viewer

    try:
        width, height = (int(v) for v in args.size.lower().split("x"))
    except ValueError:
        print(
            f"viewer_screenshot: error: --size {args.size!r} is not WIDTHxHEIGHT", file=sys.stderr
        )
        return 2
    out = Path(args.out)
    if not out.parent.is_dir():
        print(
            f"viewer_screenshot: error: {out}: folder {out.parent} does not exist", file=sys.stderr
        )
        return 2
    with tempfile.TemporaryDirectory(prefix="asppomdp-viewer-") as tmp:
        run_dir = Path(args.run) if args.run else Path(tmp) / "run"
        try:
            if not args.run:
                cmd = [sys.executable, "-m", "asppomdp", "run", "--seed", "3", "--json"]
                done = subprocess.run([*cmd, "--out", str(run_dir)], stdout=subprocess.DEVNULL)
                if done.returncode != 0:
                    return done.returncode
            trace = locate(run_dir)
            page = write_viewer(trace, Path(tmp) / "viewer.html")
            tick = args.tick if args.tick is not None else scene_tick(trace)
            raw = screenshot(page.path, Path(tmp) / "shot.png", f"tick={tick}", (width, height))
        except AspPomdpError as exc:
            print(f"viewer_screenshot: error: {exc}", file=sys.stderr)
            return 2
        # a 256-colour palette keeps the text sharp at about half the size of the raw PNG
        Image.open(raw).convert("RGB").quantize(256, dither=Image.Dither.NONE).save(
            out, optimize=True
        )
        doc = {"png": str(out), "run": str(run_dir) if args.run else None, "tick": tick}
    json.dump(doc, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
