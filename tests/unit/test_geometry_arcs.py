"""Arc rows of contour files (exudyn_coupler.geometry) and the curved contours built from them.

Chord geometry of :func:`arc_points` against the circle (end points, radius, chord count, centre side,
inscribed-polygon area); the errors of bad arc rows; the recess of an arc (every chord along its own
normal: a recessed arc stays an arc about the same centre); the curved contour files: same pairs, free
play equal to the design slack by pose scans of the feature elements, one pair stiffness per load
path, the draft pin protector closing with the pulling lugs, the knuckle tail clearance.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from exudyn_coupler.geometry import contours as geo
from exudyn_coupler.geometry.mated import build_mated_pair
from exudyn_coupler.geometry.arcs import DEFAULT_CHORD_ANGLE_DEG
from exudyn_coupler.config.schema import CaseConfig
from exudyn_coupler.errors import GeometryError
from exudyn_coupler.geometry.contours import Outline, load_contours, polygon_properties, recess
from exudyn_coupler.geometry.arcs import arc_points

ROOT = Path(__file__).resolve().parents[2]
CURVED = {"passenger_detailed": ROOT / "geometry" / "h_type_curved.yaml",
          "freight_detailed": ROOT / "geometry" / "e_type_curved.yaml"}
SHIPPED = {"passenger_detailed": ROOT / "geometry" / "h_type.yaml", "freight_detailed": ROOT / "geometry" / "e_type.yaml"}


# --- chord geometry ------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("side", ["convex", "concave"])
@pytest.mark.parametrize("p0, p1, radius, angle_deg", [
    ((0.0, 0.0), (1.0, 0.0), 0.5, 10.0),          # semicircle: 180 deg, 18 chords
    ((0.1, -0.2), (0.1, 0.3), 0.4, 7.5),          # 77.4 deg -> 11 chords
    ((-0.1, 0.09), (-0.1, 0.06), 0.11, 7.5),      # the lower lug crown: 15.7 deg -> 3 chords
])
def test_arc_chords_lie_on_the_circle_with_equal_angles(p0, p1, radius, angle_deg, side):
    pts, centre, start, sweep, n = arc_points(p0, p1, radius, side, chord_angle_rad=math.radians(angle_deg))
    half = 0.5 * math.dist(p0, p1)
    expected_sweep = 2.0 * math.asin(half / radius)
    assert abs(sweep) == pytest.approx(expected_sweep, rel=1e-12)
    assert n == math.ceil(math.degrees(expected_sweep) / angle_deg - 1e-9) and len(pts) == n + 1
    np.testing.assert_array_equal(pts[0], p0)
    np.testing.assert_array_equal(pts[-1], p1)
    np.testing.assert_allclose(np.linalg.norm(pts - centre, axis=1), radius, rtol=1e-12)
    chords = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    np.testing.assert_allclose(chords, 2.0 * radius * math.sin(expected_sweep / (2 * n)), rtol=1e-9)
    # the centre is on the solid side (left of p0 -> p1) for a convex arc, on the other side for a concave one
    t = np.subtract(p1, p0)
    left = float(t[0] * (centre[1] - p0[1]) - t[1] * (centre[0] - p0[0])) > 0
    assert left == (side == "convex") or math.isclose(abs(sweep), math.pi)
    assert (sweep > 0) == (side == "convex")
    assert math.atan2(p0[1] - centre[1], p0[0] - centre[0]) == pytest.approx(start, abs=1e-12)


def test_explicit_chord_count_and_the_bulge():
    pts, centre, _, sweep, n = arc_points((0.0, 0.0), (0.0, 0.2), 0.2, "convex", chords=3)
    assert n == 3 and len(pts) == 4
    # walking +y with the solid on the left (-x): a convex arc bulges to +x by the sagitta R (1 - cos(sweep/2))
    sagitta = 0.2 * (1.0 - math.cos(math.asin(0.5)))
    mid = arc_points((0.0, 0.0), (0.0, 0.2), 0.2, "convex", chords=2)[0][1]
    assert mid[0] == pytest.approx(sagitta, rel=1e-12) and mid[1] == pytest.approx(0.1, rel=1e-12)
    assert centre[0] < 0 and sweep == pytest.approx(math.pi / 3, rel=1e-12)


def test_a_radius_below_half_the_chord_is_refused():
    with pytest.raises(ValueError, match="below half the chord"):
        arc_points((0.0, 0.0), (1.0, 0.0), 0.49, "convex", chords=4)


def _tiny(arc_opts=None, chord_angle=None) -> dict:
    """Unit square coupler whose top edge (row 2, from (1, 1) to (0, 1)) may be an arc; triangle knuckle."""
    top = [1.0, 1.0, "face_b"] + ([arc_opts] if arc_opts is not None else [])
    doc = {"name": "tiny", "pin": [-1.0, 0.0], "head_point": [0.0, 0.0],
           "features": {"face_a": {"pair": "own", "carries": "spheres"},
                        "face_b": {"pair": "own", "carries": "triangles", "slack": "knuckle"}},
           "coupler": {"outline": [[0.0, 0.0, None], [1.0, 0.0, None], top, [0.0, 1.0, None]]},
           "knuckle": {"outline": [[0.0, 2.0, "face_a"], [0.5, 1.5, None], [1.0, 2.0, None]]}}
    if chord_angle is not None:
        doc["arc_chord_angle_deg"] = chord_angle
    return doc


def _write(tmp_path, doc, name="arc.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


@pytest.mark.parametrize("side, sign", [("convex", 1.0), ("concave", -1.0)])
@pytest.mark.parametrize("chord_angle, n", [(10.0, 18), (30.0, 6), (None, 24)])
def test_a_semicircle_row_loads_as_chords_with_the_inscribed_area(tmp_path, side, sign, chord_angle, n):
    cs = load_contours(_write(tmp_path, _tiny({"arc_radius_m": 0.5, "side": side}, chord_angle)))
    outl = cs.coupler
    assert len(outl.vertices) == 3 + n
    assert outl.features == [None, None] + ["face_b"] * n + [None]       # every chord carries the row's feature
    assert outl.rows == [0, 1] + [2] * n + [3]
    (arc,) = cs.arcs["coupler"]
    assert (arc.row, arc.feature, arc.radius_m, arc.side, arc.chords) == (2, "face_b", 0.5, side, n)
    np.testing.assert_allclose(arc.centre, [0.5, 1.0], atol=1e-15)
    assert cs.chord_angle_deg == (chord_angle or DEFAULT_CHORD_ANGLE_DEG)
    # unit square +- the inscribed half polygon: n triangles of area r^2 sin(pi / n) / 2
    area, cen, polar = polygon_properties(outl.vertices)
    half_poly = 0.5 * n * 0.25 * math.sin(math.pi / n)
    assert area == pytest.approx(1.0 + sign * half_poly, rel=1e-12)
    assert cen[0] == pytest.approx(0.5, abs=1e-12) and polar > 0
    assert (cen[1] > 0.5) == (side == "convex")                          # the bulge moves the centroid
    assert cs.arcs["knuckle"] == []


# --- errors ---------------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("opts, message", [
    ({"arc_radius_m": 0.4, "side": "convex"},
     r"coupler\.outline\[2\]\[3\]\.arc_radius_m: 0\.4 m is smaller than half the distance 0\.5 m to the next vertex"),
    ({"arc_radius_m": -1.0, "side": "convex"}, r"coupler\.outline\[2\]\[3\]\.arc_radius_m: expected a positive radius \[m\], got -1\.0"),
    ({"arc_radius_m": "big", "side": "convex"}, r"coupler\.outline\[2\]\[3\]\.arc_radius_m: expected a positive radius \[m\], got 'big'"),
    ({"side": "convex"}, r"coupler\.outline\[2\]\[3\]\.arc_radius_m: expected a positive radius \[m\], got None"),
    ({"arc_radius_m": 1.0, "side": "outward"},
     r"coupler\.outline\[2\]\[3\]\.side: expected one of \('convex', 'concave'\) \(convex: bulging out of the solid\), got 'outward'"),
    ({"arc_radius_m": 1.0, "side": "convex", "chords": 0},
     r"coupler\.outline\[2\]\[3\]\.chords: expected an integer number of chords 1 \.\.\. 360, got 0"),
    ({"arc_radius_m": 1.0, "side": "convex", "chords": 2.5},
     r"coupler\.outline\[2\]\[3\]\.chords: expected an integer number of chords 1 \.\.\. 360, got 2\.5"),
    ({"arc_radius_m": 1.0, "side": "convex", "radius": 1.0},
     r"coupler\.outline\[2\]\[3\]: unknown arc keys \['radius'\]; expected \['arc_radius_m', 'side', 'chords'\]"),
    (0.5, r"coupler\.outline\[2\]\[3\]: the 4th entry must be a mapping \{arc_radius_m: R, side: convex\|concave\}, got 0\.5"),
])
def test_bad_arc_rows_name_the_file_row_and_key(tmp_path, opts, message):
    p = _write(tmp_path, _tiny(opts))
    with pytest.raises(GeometryError, match=rf"^{p}: {message}"):
        load_contours(p)


@pytest.mark.parametrize("angle", [0.0, 90.0, "fine", True])
def test_bad_chord_angle(tmp_path, angle):
    p = _write(tmp_path, _tiny({"arc_radius_m": 0.5, "side": "convex"}, angle))
    with pytest.raises(GeometryError, match=rf"^{p}: arc_chord_angle_deg: expected the angle of one arc chord in "
                                            rf"degrees, 0\.5 \.\.\. 45, got {angle!r}"):
        load_contours(p)


def test_a_row_of_five_entries_is_refused(tmp_path):
    doc = _tiny()
    doc["coupler"]["outline"][2] = [1.0, 1.0, "face_b", {"arc_radius_m": 1.0, "side": "convex"}, 3]
    p = _write(tmp_path, doc)
    with pytest.raises(GeometryError, match=r"coupler\.outline\[2\]: expected \[x, y, feature or null\] or"):
        load_contours(p)


def test_a_concave_arc_that_turns_the_outline_clockwise_is_refused(tmp_path):
    """A concave semicircle on every side of a small square eats more than the square: the polygon inverts."""
    doc = _tiny()
    doc["knuckle"]["outline"] = [[0.0, 0.0, "face_a", {"arc_radius_m": 0.5, "side": "concave"}],
                                 [1.0, 0.0, None, {"arc_radius_m": 0.5, "side": "concave"}],
                                 [1.0, 1.0, None, {"arc_radius_m": 0.5, "side": "concave"}],
                                 [0.0, 1.0, None, {"arc_radius_m": 0.5, "side": "concave"}]]
    p = _write(tmp_path, doc)
    with pytest.raises(GeometryError, match=r"knuckle\.outline: vertices must run counter-clockwise"):
        load_contours(p)


# --- recess of an arc ----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("side, sign", [("convex", -1.0), ("concave", 1.0)])
def test_recessed_arc_stays_on_a_circle_about_the_same_centre(tmp_path, side, sign):
    """Chords of angle a moved by d along their normals meet at radius R -+ d / cos(a / 2), at the same angles.

    R = 0.6 m over the 1 m top edge: 112.9 deg in 12 chords of 9.4 deg; the arc meets the square's sides at
    38 deg, so no step is inserted there.
    """
    cs = load_contours(_write(tmp_path, _tiny({"arc_radius_m": 0.6, "side": side}, 10.0)))
    arc = cs.arcs["coupler"][0]
    n = arc.chords
    assert n == 12
    d = 0.01
    out = recess(cs.coupler, [d if f == "face_b" else 0.0 for f in cs.coupler.features])
    assert len(out.vertices) == len(cs.coupler.vertices) and out.rows == cs.coupler.rows
    r_new = 0.6 + sign * d / math.cos(0.5 * abs(arc.sweep_rad) / n)
    inner_old, inner_new = cs.coupler.vertices[3:2 + n], out.vertices[3:2 + n]      # the n - 1 inner vertices
    np.testing.assert_allclose(np.linalg.norm(inner_new - arc.centre, axis=1), r_new, rtol=1e-12)
    ang = lambda v: np.arctan2(v[:, 1] - arc.centre[1], v[:, 0] - arc.centre[0])
    np.testing.assert_allclose(ang(inner_new), ang(inner_old), atol=1e-12)
    # every chord is parallel to its original, at distance d, on the solid side (left of the walking direction)
    for i in range(2, 2 + n):
        a0, a1, b0, b1 = cs.coupler.vertices[i], cs.coupler.vertices[i + 1], out.vertices[i], out.vertices[i + 1]
        t = (a1 - a0) / np.linalg.norm(a1 - a0)
        for b in (b0, b1):
            assert float(t[0] * (b - a0)[1] - t[1] * (b - a0)[0]) == pytest.approx(d, rel=1e-9)


def test_recess_steps_where_a_tangent_arc_continues_a_face_with_another_offset():
    """A flat edge then a tangent chord 3.75 deg off it, moved by 0 and d: a step, not a vertex 15 d away."""
    a = math.radians(3.75)
    v = np.array([[0.0, 0.0], [1.0, 0.0], [1.0 + math.cos(a), math.sin(a)], [1.0, 1.0]])
    outl = Outline(v, ["flat", "chord", None, None], [0, 1, 2, 3])
    d = 0.01
    out = recess(outl, [0.0, d, 0.0, 0.0])
    assert out.features[:3] == ["flat", None, "chord"] and out.rows[:3] == [0, None, 1]
    np.testing.assert_allclose(out.vertices[1], [1.0, 0.0], atol=1e-15)                       # the flat end stays
    np.testing.assert_allclose(out.vertices[2], [1.0 - d * math.sin(a), d * math.cos(a)], atol=1e-15)  # chord start, moved by d
    assert geo.STEP_ANGLE_DEG == 20.0


# --- the curved contour files --------------------------------------------------------------------------------------
def _mated(case, extra=(), slack_position=0.5):
    cfg = CaseConfig.load(case, [f"geometry.contour={CURVED[case].name}", *extra])
    return cfg, build_mated_pair(load_contours(cfg.contour_path()), cfg.slacks.model_dump(), slack_position)


@pytest.mark.parametrize("case", list(CURVED))
def test_curved_files_have_the_shipped_features_pairs_and_arcs(case):
    curved, shipped = load_contours(CURVED[case]), load_contours(SHIPPED[case])
    assert set(curved.features) == set(shipped.features) | {"pin_protector_draft"}
    assert curved.features["pin_protector_draft"].slack == "knuckle"
    assert geo.pairs_present(curved) == geo.pairs_present(shipped)
    arcs = {(k, a.feature) for k, lst in curved.arcs.items() for a in lst}
    assert {("knuckle", "knuckle_nose"), ("knuckle", "knuckle_lug"), ("coupler", "pulling_lug")} <= arcs
    assert (("coupler", "guard_arm") in arcs) == (case == "freight_detailed")
    for outl in (curved.coupler, curved.knuckle):
        assert polygon_properties(outl.vertices)[0] > 0
    # the knuckle is the same part, a little reshaped: area within 3 %, centroid within 5 mm
    a_c, c_c, _ = polygon_properties(curved.knuckle.vertices)
    a_s, c_s, _ = polygon_properties(shipped.knuckle.vertices)
    assert a_c == pytest.approx(a_s, rel=0.03) and np.linalg.norm(c_c - c_s) < 5e-3


def _elements(cfg, mated):
    from exudyn_coupler.contacts.feature_points import pair_elements
    return {p: pair_elements(p, mated, cfg.contacts.feature) for p in geo.pairs_present(mated.contours)}


def _penetration(els, mated, cfg, u, s_left, s_right):
    """Deepest penetration over pairs for the left coupler fixed, the right one at u, knuckles at travels s."""
    from exudyn_coupler.contacts.feature_points import element_gaps
    du = u - mated.u_m
    poses = {"coupler_left": [0.0, 0.0, 0.0], "coupler_right": [du, 0.0, 0.0],
             "knuckle_left": [s_left - mated.s_left_m, 0.0, 0.0],
             "knuckle_right": [du - (s_right - mated.s_right_m), 0.0, 0.0]}
    return float(-element_gaps(els, mated, poses)[0].min())


def _closing(els, mated, cfg, knuckles, lo, hi):
    """Separation u where the first element closes (penetration 1 nm), by bisection to 1 nm."""
    closed = lambda u: _penetration(els, mated, cfg, u, *knuckles) > 1e-9
    assert closed(lo) != closed(hi)
    while hi - lo > 1e-9:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if closed(mid) == closed(lo) else (lo, mid)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("case, expected_m", [("passenger_detailed", 3.0e-3), ("freight_detailed", 15.0e-3)])
def test_free_play_of_the_curved_pair_equals_the_design_slack(case, expected_m):
    cfg, mated = _mated(case)
    els = _elements(cfg, mated)
    sl = mated.slacks
    draft_els = els["CF1"] + els["CF2"] + els["CF5"]
    buff_els = els["CF1"] + els["CF2"] + els["CF3"] + els["CF4"]
    k, c = sl["d_lk_m"] + sl["d_rk_m"], min(sl["d_lc_m"], sl["d_rc_m"])
    draft = _closing(draft_els, mated, cfg, (sl["d_lk_m"], sl["d_rk_m"]), 0.0, k + 3e-3)
    buff = _closing(buff_els, mated, cfg, (0.0, 0.0), -c - 3e-3, 0.0)
    assert draft == pytest.approx(k, abs=5e-9) and buff == pytest.approx(-c, abs=5e-9)
    assert draft - buff == pytest.approx(expected_m, abs=1e-8)


@pytest.mark.parametrize("case", list(CURVED))
def test_every_arc_chord_of_a_load_path_gets_its_points_and_one_pair_stiffness(case):
    cfg, mated = _mated(case)
    els = _elements(cfg, mated)
    count = lambda pair, feat: sum(e.point_feature == feat for e in els[pair])
    assert count("CF5", "knuckle_nose") == 2 * 6                    # 3 + 3 chords of the S, two points each
    assert count("CF1", "knuckle_lug") == 2 * 6                     # 3 + 3 chords of the lug crowns
    draft = [e for e in els["CF1"] if e.normal[0] < -0.5]           # faces of the coupler, facing -x
    assert {e.face_feature for e in draft} == {"pulling_lug", "pin_protector_draft"}
    assert sum(e.share for e in draft) == pytest.approx(1.0, rel=1e-12)
    assert sum(e.share * e.normal[0] ** 2 for e in draft) == pytest.approx(1.0, rel=0.01)
    nose = [e for e in els["CF5"] if e.point_feature == "knuckle_nose"]
    assert sum(e.share for e in nose) == pytest.approx(1.0, rel=1e-12)
    tilt = np.degrees(np.arctan2(np.abs([e.normal[1] for e in nose]), np.abs([e.normal[0] for e in nose])))
    np.testing.assert_allclose(sorted(set(np.round(tilt, 6))), [2.616545, 7.849636, 13.082727], atol=1e-5)
    assert len({np.sign(e.normal[1] * e.normal[0]) for e in nose}) == 1   # the S tilts the force one way
    if case == "freight_detailed":
        guard = [e for e in els["CF3"] if e.point_feature == "knuckle_outer"]
        assert guard and sum(e.share for e in guard) == pytest.approx(1.0, rel=1e-12)


@pytest.mark.parametrize("case", list(CURVED))
def test_the_draft_pin_protector_closes_with_the_pulling_lugs(case):
    """Left knuckle at the buff position (s = 0): the tooth's rear face is d_lk clear; at s = d_lk it touches."""
    cfg, mated = _mated(case, slack_position=1.0)                   # first buff contact: s_L = s_R = 0
    from exudyn_coupler.contacts.feature_points import element_gaps
    els = [e for e in _elements(cfg, mated)["CF1"] if e.face_feature in ("pin_protector_draft", "pulling_lug")
           and abs(e.normal[1]) < 1e-9]
    assert {e.face_feature for e in els} == {"pin_protector_draft", "pulling_lug"}
    d = mated.slacks["d_lk_m"]
    zero = {b: [0.0, 0.0, 0.0] for b in mated.bodies}
    np.testing.assert_allclose(element_gaps(els, mated, zero)[0], d, atol=1e-12)
    moved = dict(zero, knuckle_left=[d, 0.0, 0.0])
    np.testing.assert_allclose(element_gaps(els, mated, moved)[0], 0.0, atol=1e-12)


@pytest.mark.parametrize("case", list(CURVED))
def test_knuckle_tail_clearance_still_recesses_the_lock_walls(case):
    c = 0.5e-3
    cfg, mated = _mated(case, [f"slacks.knuckle_tail_clearance_m={c}"])
    lock = [e for e in _elements(cfg, mated)["CF1"] if e.face_feature == "lock_wall"]
    assert len(lock) == 4
    np.testing.assert_allclose([e.gap0_m for e in lock], c, atol=1e-12)


def test_the_geometry_figure_measures_every_clearance_and_lists_the_arcs():
    """At full draft (slack position 0) the draft pin protector touches, the buff one is d_lk clear."""
    from exudyn_coupler.figures.geometry import arc_labels, clearances
    _, mated = _mated("passenger_detailed", slack_position=0.0)
    got = {c["name"]: c["value_m"] for c in clearances(mated)}
    d = 1.5e-3
    expected = {"knuckle slack left (lug)": 0.0, "knuckle slack left (shoulder)": d,
                "pin protector left (buff)": d, "pin protector left (draft)": 0.0,
                "lateral knuckle play left (throat)": d / 2, "knuckle tail left (lock / thrower)": 0.0,
                "nose gap (CF5)": 0.0, "nose tip to throat (CF5)": 4e-3,
                "upper horn (left pocket)": 2e-3,
                "horn tip to left pocket bottom": 20e-3 + mated.u_m}      # 20 mm at zero slack, u = 3 mm apart
    for name, value in expected.items():
        assert got[name] == pytest.approx(value, abs=1e-9), name
    assert "guard arm left" not in got                               # no guard arm on the H-type
    labels = arc_labels(mated)
    left = sorted((a["body"], a["feature"], a["chords"]) for a in labels if a["body"].endswith("left"))
    assert left == [("coupler_left", "pulling_lug", 3), ("coupler_left", "pulling_lug", 3),
                    ("knuckle_left", "knuckle_lug", 3), ("knuckle_left", "knuckle_lug", 3),
                    ("knuckle_left", "knuckle_nose", 1), ("knuckle_left", "knuckle_nose", 3),
                    ("knuckle_left", "knuckle_nose", 3)]
    assert all(len(a["points"]) == a["chords"] + 1 for a in labels)
    assert len(labels) == 2 * len(left)                              # the right unit has the same arcs


@pytest.mark.parametrize("case", list(CURVED))
def test_element_gaps_over_many_samples_are_those_of_each_element_turned_alone(case):
    """The gaps of every element at many random poses, bitwise those of turning each element's rows by its own
    body's angle (the definition; the function computes each body's cosine and sine once per sample)."""
    from exudyn_coupler.contacts.feature_points import element_arrays, element_gaps

    cfg, mated = _mated(case)
    els = [e for group in _elements(cfg, mated).values() for e in group]
    rng = np.random.default_rng(7)
    poses = {b: rng.normal(0.0, [5e-3, 2e-3, 0.05], size=(257, 3)) for b in mated.bodies}
    a = element_arrays(els, mated)

    def turned(phi, v):
        c, s = np.cos(phi), np.sin(phi)
        return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], axis=-1)

    pa = np.stack([poses[b] for b in a["point_body"]], axis=1)
    pb = np.stack([poses[b] for b in a["face_body"]], axis=1)
    d = ((a["point_ref"] + pa[..., :2] + turned(pa[..., 2], a["point_rel"]))
         - (a["face_ref"] + pb[..., :2] + turned(pb[..., 2], a["face_rel"])))
    g, s = (turned(pb[..., 2], a["normal"]) * d).sum(axis=-1), (turned(pb[..., 2], a["tangent"]) * d).sum(axis=-1)
    expected = np.where((s >= 0.0) & (s <= a["length"]), g, np.inf)
    got = element_gaps(els, mated, poses, a)
    assert got.shape == (257, len(els)) and np.isfinite(got).any()
    assert np.array_equal(got, expected)
