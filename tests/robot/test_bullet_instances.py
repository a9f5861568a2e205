"""Instance labels, the instance-level features operator and the image-only recogniser."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from robot.bullet.assets import variant_of
from robot.bullet.backend import BulletBackend
from robot.bullet.labels import label_code
from robot.bullet.models import CLASS_STYLES
from robot.bullet.scene import BulletScene, beyond_range
from robot.bullet.studio import appearance_model, instance_model
from robot.vision.operators import OPERATOR_LEVELS, RegionView, apply_operator
from robot.vision.regions import padded_box, region_boxes, region_of_pixels
from robot.world import PlacedObject
from tests.robot.bullet_worlds import small_world

CLASSES = list(CLASS_STYLES)


def shot(studio, name: str, cls: str, distance_m: float, yaw: float, bearing: float = 0.0):
    """Render ``name`` alone at ``distance_m`` and ``bearing``: the image, the padded crop of the
    region its pixels' centroid falls in, that region, and its pixel mask."""
    body = studio.place(cls, variant_of(name), distance_m, bearing, yaw, name)
    img = studio.render()
    studio.remove(body)
    ys, xs = np.nonzero(img.body == body)
    h, w = img.rgb.shape[:2]
    region = int(region_of_pixels(np.array([[xs.mean(), ys.mean()]]), h, w, (3, 3))[0])
    r0, r1, c0, c1 = padded_box(region_boxes(h, w, (3, 3))[region], h, w, 0.2)
    view = RegionView.of(img.rgb[r0:r1, c0:c1], img.depth_m[r0:r1, c0:c1])
    return img, view, region, img.body == body


def studio_scene(studio, img) -> BulletScene:
    """A scene of a studio render, on the studio's floor plan, with the studio's models."""
    return BulletScene(
        img, studio.world.floorplan, (), frozenset(), appearance_model,
        instance_models=instance_model,
    )  # fmt: skip


def test_label_codes_are_reproducible_and_differ_between_names():
    """A name's code is the same every time; siblings' codes differ; rows hold both colours."""
    a, b = label_code("printer1", 2, 5), label_code("printer2", 2, 5)
    assert (a == label_code("printer1", 2, 5)).all()
    assert not (a == b).all()
    assert all(0 < row.sum() < 5 for row in a)
    assert label_code("my-made-up-stapler", 1, 5).shape == (1, 5)


def test_operator_levels_constant():
    """Colour and shape are class-level, features instance-level."""
    assert OPERATOR_LEVELS == {"colour": "class", "shape": "class", "features": "instance"}


def test_sibling_renders_differ_in_their_label(studio):
    """Two printers of one variant at one pose render differently (only the label differs)."""
    names = [n for n in ("printer1", "printer2", "printer3", "printer4") if variant_of(n) == 0]
    names = names or ["printer1", "printer4"]
    imgs = []
    for n in names[:2]:
        body = studio.place("printer", 0, 1.5, 0.0, studio.heading + 0.3, n)
        imgs.append(studio.render().rgb.astype(int))
        studio.remove(body)
    assert (np.abs(imgs[0] - imgs[1]).sum(axis=2) > 60).sum() > 40


@pytest.mark.slow
@pytest.mark.parametrize("cls", CLASSES)
def test_features_fires_on_target_and_not_on_siblings(studio, cls):
    """At 1.6 m, over four same-class objects and two yaws each, features fires on the named
    object far more than on its siblings, and colour (class-level) fires on all of them."""
    siblings = [f"{cls}{i}" for i in range(1, 5)]
    hits, false_hits, colour = [], [], []
    for i, target in enumerate(siblings):
        for yaw in (0.4, 2.0):
            _, view, _, _ = shot(studio, target, cls, 1.6, yaw + i)
            for name in siblings:
                res = apply_operator(
                    "features", view, appearance_model(cls), None, instance_model(name, cls)
                )
                (hits if name == target else false_hits).append(res.detected)
            colour.append(apply_operator("colour", view, appearance_model(cls)).detected)
    assert np.mean(hits) >= 0.6 > np.mean(false_hits) + 0.4, (np.mean(hits), np.mean(false_hits))
    assert np.mean(false_hits) <= 0.15
    assert all(colour)


def test_features_does_not_fire_when_the_object_is_tiny(studio):
    """At 8.5 m a printer is ~13 px wide, under the 16 px the label needs: score 0."""
    _, view, _, _ = shot(studio, "printer1", "printer", 8.5, 0.4)
    res = apply_operator(
        "features", view, appearance_model("printer"), None, instance_model("printer1", "printer")
    )
    assert not res.detected and res.score == 0.0


PRINTER = PlacedObject("printer1", "printer", (4, 5), "lab", slot=2)
LAPTOP = PlacedObject("laptop1", "laptop", (4, 5), "lab", slot=1)


def test_recogniser_names_a_visible_object_without_the_mask():
    """The printer at ~1.7 m is named, in its cell, from the image alone: the scene rebuilt with
    every segmentation pixel set to -1 still names it; the target laptop is not reported."""
    world = small_world(objects=(PRINTER, LAPTOP), start=(4, 3), target="laptop1")
    with BulletBackend(world) as backend:
        scene = backend.observe(PRINTER.cell)
        blind_image = dataclasses.replace(
            scene.image,
            body=np.full_like(scene.image.body, -1),
            link=np.full_like(scene.image.link, -1),
        )
        blind = BulletScene(
            blind_image,
            scene.floorplan,
            scene.candidates,
            scene.hidden_names,
            scene.models,
            scene.config,
            instance_models=scene.instance_models,
            confidence=lambda d: 0.42,
        )
        rec = {r.name: r for r in blind.recognise()}
        assert "printer1" in rec and rec["printer1"].cell == PRINTER.cell
        assert 1.2 < rec["printer1"].distance_m < 2.2
        seen = blind.seen_objects()
        assert [s.name for s in seen] == ["printer1"]
        assert seen[0].confidence == 0.42 and seen[0].cls == "printer"


@pytest.mark.parametrize("cls", ["desktop", "monitor"])
@pytest.mark.parametrize("bearing", [-0.25, 0.25])
def test_features_matches_a_near_object_whole_though_it_overflows_its_region(studio, cls, bearing):
    """At 0.7 m an object runs past its region's padded box (its bottom is cut by the image's
    edge too): matched on the region's crop alone its label scores under 0.5, but the scene's
    operator matches the class blobs standing in the region's cells on the whole image, fires on
    the named object and not on a sibling."""
    name, sibling = f"{cls}1", f"{cls}2"
    img, _, _, _ = shot(studio, name, cls, 0.7, studio.heading + 0.4, bearing)
    scene = studio_scene(studio, img)
    cell = studio.world.floorplan.xy_to_cell(*studio.xy_at(0.7, bearing))
    region = int(scene.region_of_cells(np.array([cell]))[0])
    r0, r1, c0, c1 = scene.region_box(region)
    view = RegionView.of(img.rgb[r0:r1, c0:c1], img.depth_m[r0:r1, c0:c1])
    cropped = apply_operator(
        "features", view, appearance_model(cls), None, instance_model(name, cls)
    )
    assert cropped.score < 0.5
    assert scene.apply("features", region, cls, name).detected
    assert not scene.apply("features", region, cls, sibling).detected


def test_operators_do_not_fire_beyond_the_cameras_range(studio):
    """A printer 5.5 m away (beyond the 4 m range, half a cell of slack) is blanked before any
    operator looks, so neither colour nor features fires for its region; at 3 m both do. The
    rendered image itself is left as it was."""
    fired = {}
    for d in (3.0, 5.5):
        img, _, region, mask = shot(studio, "printer1", "printer", d, studio.heading + 0.4)
        scene = studio_scene(studio, img)
        fired[d] = [
            scene.apply(op, region, "printer", "printer1").detected for op in ("colour", "features")
        ]
        assert beyond_range(img, 0.5)[mask].mean() == (1.0 if d > 4.5 else 0.0)
    assert fired == {3.0: [True, True], 5.5: [False, False]}


@pytest.mark.parametrize("bearing", [-0.3, 0.3])
def test_features_answers_for_the_region_of_the_objects_cell(studio, bearing):
    """A printer 1 m away but 0.3 rad off the axis stands in the cell straight ahead, whose centre
    projects into the middle region, while its pixels lie mostly in a side region: colour and
    features answer for the region of the cell it stands in (as missions and calibration map
    cells to regions), not for the one its pixels fall in."""
    plan = studio.world.floorplan
    cell = plan.xy_to_cell(*studio.xy_at(1.0, bearing))
    img, _, pixels, _ = shot(studio, "printer1", "printer", 1.0, studio.heading + 0.4, bearing)
    scene = studio_scene(studio, img)
    own = int(scene.region_of_cells(np.array([cell]))[0])
    assert (own, pixels) == (4, 3 if bearing > 0 else 5)
    for op in ("colour", "features"):
        assert scene.apply(op, own, "printer", "printer1").detected, op
        assert not scene.apply(op, pixels, "printer", "printer1").detected, op


@pytest.mark.slow
def test_the_studio_measures_which_siblings_the_instance_matcher_mistakes():
    """camera6's label is close to camera1's and far from camera5's: the studio's records say
    camera6's matcher takes camera1 for it in over a third of camera1's views and camera5 in
    none, each ordered pair once, views counted per reference distance."""
    from bt.calibration.rigs.resemblance import resemblance_records
    from robot.bullet.studio import INSTANCE_DISTANCES_M, INSTANCE_YAWS

    recs = resemblance_records({"camera": ["camera6", "camera1", "camera5"]})
    pairs = {(r["target"], r["other"]): r for r in recs}
    assert len(recs) == 6 and len(pairs) == 6 and all(t != o for t, o in pairs)
    one = pairs[("camera6", "camera1")]
    assert one["distances_m"] == list(INSTANCE_DISTANCES_M)
    assert one["views"] == [INSTANCE_YAWS] * len(INSTANCE_DISTANCES_M)
    rate = {k: sum(r["positives"]) / sum(r["views"]) for k, r in pairs.items()}
    assert rate[("camera6", "camera1")] > 0.35
    assert rate[("camera6", "camera5")] == 0.0 and rate[("camera5", "camera6")] == 0.0
