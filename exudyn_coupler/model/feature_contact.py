"""Contact realization 2 (``feature``): each CF pair as a few contact points against the faces they meet.

Where GeneralContact (realization 1) covers every tagged face with spheres in a
search tree, this realization reads the geometry the contour files already
state: which face of one body meets which face of the other.

Elements (:func:`pair_elements`, pure numpy)
    For every face of the point-carrying body (the ``spheres`` side of the contour
    file) and every face of the other body of the same pair whose outward normal is
    opposite (within :data:`_ANTIPARALLEL_COS`), that overlaps it along the face and
    lies less than ``capture_m`` in front of it at t = 0, contact points are put on
    the point-carrying face: two at the ends of the overlap, ``end_inset_m`` inside
    (so the pair has rotational stiffness), or one at its middle.
Stiffness per pair
    The paper's 2e9 N/m is the stiffness of one contact pair (section 3.2.3).  The
    points of a pair are grouped by the direction of the force they put on the pair's
    first body; a point carries 1 / (size of its group) of the pair's stiffness and
    damping, so every fully engaged load path of a pair has the pair's stiffness
    whatever the number of faces drawn (issue 10: GeneralContact gives 3e9 N/m in buff
    and 1e9 N/m in draft).
Exudyn items (:class:`FeaturePair`)
    One ``ObjectContactSphereTriangle`` (C++) per point: a sphere of radius
    ``engagement_depth_m`` inside the point body whose surface passes through the point,
    against one triangle of the face body whose section with the model plane is the
    face, with the edges at the face's two ends (a point that slides past an end pushes on it).  The
    object computes ``k delta + d delta_dot`` (the ``linear`` law) or, with its impact
    model 2 and the impact velocity it records per point, ``k delta^n (1 + chi_hat
    delta_dot / max(v_min, v_impact))`` (the ``restitution`` law), both with regularized
    Coulomb friction (``frictionProportionalZone``, the ``coulomb`` law) of
    :mod:`exudyn_coupler.contactlaws` (:data:`SPHERE_TRIANGLE_LAWS`).  The ``impact``
    (ramped damping), ``hunt_crossley`` and ``flores`` (damping fixed at a reference
    velocity) laws are not among its options and are refused (:attr:`FeaturePair.normal_laws`).  Its Jacobian is the item's (Exudyn
    differentiates it numerically, friction included): no system-wide numerical
    Jacobian is needed.  Measurements and the choice: docs/feature_contact.md.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np

import exudyn as exu
from exudyn.itemInterface import NodeGenericData, ObjectContactSphereTriangle

from ..errors import GeometryError
from ..geometry import MatedPair, pairs_present
from ..topology import CONTACT_PAIRS
from .contact import ContactRealization, register
from .gc_mesh import contact_meshes, missing_faces_error
from .system import System

__all__ = ["ContactElement", "pair_elements", "element_gaps", "FeaturePair", "SPHERE_TRIANGLE_LAWS"]

#: faces count as facing each other when their outward normals are opposite within ~8 degrees
#: (the contours' faces of one pair meet at 0-5 degrees)
_ANTIPARALLEL_COS = 0.99
#: points whose force directions agree within ~11 degrees share one pair stiffness
_SAME_DIRECTION_COS = 0.98
#: half height of a contact triangle out of the model plane, in face lengths: the spheres stay at z = 0,
#: where the triangle's section is the face; its far edge crosses z = 0 at the face end at an angle
#: atan(1/20) = 0.05 rad from the normal of the plane, so a sphere meeting that end meets an edge that is
#: nearly perpendicular to the model plane, like the face's start edge
_TRIANGLE_HEIGHT_PER_LENGTH = 20.0
#: Exudyn's includeEdges flags of the triangle's far (1) and start (2) edges, the face's two ends: a point
#: whose sphere slides past a face end keeps pushing on the end (a rounded corner of radius
#: engagement_depth_m) instead of dropping its force; without them a point that had slid off while its
#: bodies kept closing came back onto its face 4 mm deep (freight, 5 Hz, slack position 0.3: 9 MN)
_END_EDGES = 2 | 4
#: initial tangential velocity and impact velocity of the data node (no history at t = 0)
_DATA_REST = (0.0, 0.0, 0.0)
_FORCE, _POSITION = exu.OutputVariableType.Force, exu.OutputVariableType.Position


@dataclass(frozen=True)
class ContactElement:
    """One contact point of ``point_body`` acting against one face of ``face_body`` (global, t = 0).

    Attributes
    ----------
    point_body, face_body : str
        Body names of :attr:`geometry.MatedPair.bodies`.
    point : ndarray (2,)
        Global contact point at t = 0 [m].
    face_start, tangent, normal : ndarray (2,)
        Start of the face [m], its unit tangent and its unit outward normal (pointing
        out of ``face_body``) at t = 0.
    length_m : float
        Face length [m]; the point acts while it projects onto ``[0, length_m]``.
    share : float
        Fraction of the pair's stiffness and damping carried by this point.
    point_feature, face_feature : str
        Feature names of the two faces (contour file).
    face_pair : int
        Index of the pair of facing faces the point belongs to, within its contact pair.
    """

    point_body: str
    face_body: str
    point: np.ndarray
    face_start: np.ndarray
    tangent: np.ndarray
    normal: np.ndarray
    length_m: float
    share: float
    point_feature: str
    face_feature: str
    face_pair: int = 0

    @property
    def gap0_m(self) -> float:
        """Signed gap at t = 0 [m] (negative: penetration)."""
        return float(self.normal @ (self.point - self.face_start))


def _face_frame(p0, p1):
    d = p1 - p0
    L = float(np.hypot(d[0], d[1]))
    t = d / L
    return t, np.array([t[1], -t[0]]), L       # counter-clockwise outline: the outside is on the right


def _points_on_overlap(lo: float, hi: float, inset: float, per_pair: int) -> tuple:
    return (lo + inset, hi - inset) if per_pair == 2 else (0.5 * (lo + hi),)


def _elements_of_group(spheres, faces, mated, s) -> list:
    """Elements of one (point body, face body) combination, one list per pair of facing faces."""
    A, B = mated.bodies[spheres.body], mated.bodies[faces.body]
    out = []
    for fid, fname in enumerate(spheres.face_names):
        pa = spheres.positions[spheres.face_ids == fid] + A.reference     # the face's two end points
        if len(pa) != 2:
            continue
        _, na, _ = _face_frame(pa[0], pa[1])
        for (b0, b1), bname in zip(faces.segments + B.reference, faces.names):
            tb, nb, L = _face_frame(b0, b1)
            if float(na @ nb) > -_ANTIPARALLEL_COS:
                continue
            gaps = (pa - b0) @ nb
            if gaps.min() < -s.engagement_depth_m or gaps.max() > s.capture_m:
                continue
            along = (pa - b0) @ tb
            lo, hi = max(0.0, float(along.min())), min(L, float(along.max()))
            if hi - lo <= 2.0 * s.end_inset_m:       # faces meeting at a corner only, not face to face
                continue
            points = [pa[0] + (sk - along[0]) / (along[1] - along[0]) * (pa[1] - pa[0])
                      for sk in _points_on_overlap(lo, hi, s.end_inset_m, s.points_per_face_pair)]
            out.append([ContactElement(spheres.body, faces.body, p, b0, tb, nb, L, 1.0, fname, bname) for p in points])
    return out


def pair_elements(pair: str, mated: MatedPair, settings) -> list[ContactElement]:
    """Contact elements of one CF pair, with the pair stiffness shared per force direction.

    Parameters
    ----------
    pair : str
        ``"CF1"`` ... ``"CF6"``.
    mated : geometry.MatedPair
        Bodies with the slacks applied, at t = 0.
    settings : config.FeatureContactSettings
        ``end_inset_m``, ``capture_m``, ``engagement_depth_m``, ``points_per_face_pair``,
        ``stiffness_per`` (``pair``: the pair's stiffness per force direction; ``face``: per
        facing face pair, as GeneralContact, for the equivalence check).

    Raises
    ------
    GeometryError
        The contours hold no face of the pair, or no two faces of it face each other
        within ``contacts.feature.capture_m`` (names the contour file, the pair and the value).
    """
    meshes = contact_meshes(mated, sphere_radius_m=0.0, sphere_spacing_m=1.0e3, end_margin_m=0.0, pairs=[pair])
    if pair not in meshes:
        raise missing_faces_error(pair, mated)
    elements = []
    for spheres, faces in meshes[pair].groups:
        for face_pair in _elements_of_group(spheres, faces, mated, settings):
            n = len({e.face_pair for e in elements})
            elements += [replace(e, face_pair=n) for e in face_pair]
    if not elements:
        raise GeometryError(f"{mated.contours.source}: contact pair {pair}: no two of its faces face each other "
                            f"within contacts.feature.capture_m = {settings.capture_m} m and "
                            f"engagement_depth_m = {settings.engagement_depth_m} m at the initial configuration")
    if settings.stiffness_per == "face":
        # every facing face pair carries the stiffness once (GeneralContact's ``stiffness_per: face``)
        faces = [e.face_pair for e in elements]
        return [replace(e, share=1.0 / faces.count(f)) for e, f in zip(elements, faces)]
    first = CONTACT_PAIRS[pair].combos[0][0]
    dirs = np.array([e.normal if e.point_body == first else -e.normal for e in elements])
    counts = ((dirs @ dirs.T) > _SAME_DIRECTION_COS).sum(axis=1)
    return [replace(e, share=1.0 / int(c)) for e, c in zip(elements, counts)]


def _element_arrays(elements, mated: MatedPair) -> dict:
    """The elements' geometry as arrays (n, ...), relative to their bodies' geometry frames (t = 0)."""
    def col(fn):
        return np.array([fn(e) for e in elements], float).reshape(len(elements), -1)
    return {
        "bodies": sorted({b for e in elements for b in (e.point_body, e.face_body)}),
        "point_body": [e.point_body for e in elements], "face_body": [e.face_body for e in elements],
        "point_ref": col(lambda e: mated.bodies[e.point_body].reference),
        "face_ref": col(lambda e: mated.bodies[e.face_body].reference),
        "point_rel": col(lambda e: e.point - mated.bodies[e.point_body].reference),
        "face_rel": col(lambda e: e.face_start - mated.bodies[e.face_body].reference),
        "tangent": col(lambda e: e.tangent), "normal": col(lambda e: e.normal),
        "length": np.array([e.length_m for e in elements], float),
    }


def _rotate_rows(phi, v):
    """Rows of v (n, 2) or (T, n, 2) turned by phi (T, n), element by element."""
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([c * v[..., 0] - s * v[..., 1], s * v[..., 0] + c * v[..., 1]], axis=-1)


def element_gaps(elements, mated: MatedPair, poses: Mapping[str, np.ndarray], arrays: dict | None = None) -> np.ndarray:
    """Signed gap of every element per sample [m], ``inf`` where the point is off its face (beyond its ends).

    A point deeper than the engagement depth behind its face is reported with its gap, not dropped: its
    sphere's centre has crossed the face and the contact pushes the wrong way, which the penetration
    monitor must see.

    ``poses[body]`` is (T, 3) or (3,): displacement (ux, uy, phi) of the body's geometry
    frame (:attr:`geometry.BodyShape.reference`) from t = 0.  Returns (T, n_elements).
    ``arrays`` (:func:`_element_arrays` of the same elements) saves rebuilding them per call.
    """
    if not elements:
        return np.zeros((np.atleast_2d(next(iter(poses.values()))).shape[0] if poses else 1, 0))
    a = _element_arrays(elements, mated) if arrays is None else arrays
    pose = {b: np.atleast_2d(np.asarray(poses[b], float)) for b in a["bodies"]}
    pa = np.stack([pose[b] for b in a["point_body"]], axis=1)            # (T, n, 3)
    pb = np.stack([pose[b] for b in a["face_body"]], axis=1)
    p = a["point_ref"] + pa[..., :2] + _rotate_rows(pa[..., 2], a["point_rel"])
    q = a["face_ref"] + pb[..., :2] + _rotate_rows(pb[..., 2], a["face_rel"])
    t = _rotate_rows(pb[..., 2], a["tangent"])
    n = _rotate_rows(pb[..., 2], a["normal"])
    d = p - q
    g, s = (n * d).sum(axis=-1), (t * d).sum(axis=-1)
    on = (s >= 0.0) & (s <= a["length"])
    return np.where(on, g, np.inf)


def _linear_items(law, share: float) -> dict:
    """``linear``: k delta + d delta_dot, the point's share of the pair's k and d."""
    return {"contactStiffness": law.p["stiffness_N_per_m"] * share,
            "contactDamping": law.p["damping_N_s_per_m"] * share, "impactModel": 0}


def _restitution_items(law, share: float) -> dict:
    """``restitution``: Exudyn's impact model 2 is chi_hat(c_r) of :func:`contactlaws.restitution_damping_factor`.

    Exudyn's power law is k1 delta^n; the law's is k delta_ref (delta/delta_ref)^n, so
    k1 = k delta_ref^(1 - n).  No linear damping is added (Exudyn would add it to the
    restitution damping).
    """
    p = law.p
    n = p["exponent"]
    return {"contactStiffness": p["stiffness_N_per_m"] * p["reference_penetration_m"] ** (1.0 - n) * share,
            "contactStiffnessExponent": n, "contactDamping": 0.0, "impactModel": 2,
            "restitutionCoefficient": p["restitution_coefficient"],
            "minimumImpactVelocity": p["minimum_impact_velocity_m_s"]}


#: the normal laws of contactlaws that ObjectContactSphereTriangle computes, with the item arguments for a
#: law and a point's share of the pair stiffness
SPHERE_TRIANGLE_LAWS = {"linear": _linear_items, "restitution": _restitution_items}


class _Activation:
    """Switches the sphere-triangle items of one coupling off while their points are far from their faces.

    Every item costs the same per right-hand side whether it touches or not (Exudyn evaluates its markers
    and geometry); most points of a pair are millimetres away from their faces for most of a run (the
    other side of the slack, the cavity walls). Every ``activation_check_period_s`` the gaps of all the
    coupling's points are computed from the node coordinates (one numpy evaluation), and an item is active
    while its point is closer to its face than ``activation_gap_m`` (``activeConnector``). A point closes
    that gap between two checks only at more than gap / period (10 m/s with the shipped 1 mm and 0.1 ms; the
    fastest impact in the paper's cases is 4.4 m/s); should the sphere of a switched-off item be found touching
    its face (or a face end), the run fails (:meth:`failure`) rather than go on with a missed contact.
    """

    def __init__(self, settings):
        self.gap_m, self.period_s = settings.activation_gap_m, settings.activation_check_period_s
        self.radius_m = settings.engagement_depth_m
        self.rows: list = []          # (object, point body, face body, point (node frame), start, normal, tangent, L, pair)
        self.installed = False
        self.next_check = -np.inf
        self.failed: dict | None = None
        self._arrays = None
        self.switched_on = self.switched_off = 0      # item switchings, for reports

    def register(self, pair: "FeaturePair", system: System) -> None:
        for e, (obj, _) in zip(pair.elements, pair.objects):
            a, b = pair.model_body(e.point_body), pair.model_body(e.face_body)
            self.rows.append((obj, a, b, e.point - system.bodies[a].node_ref, e.face_start - system.bodies[b].node_ref,
                              e.normal, e.tangent, e.length_m, pair.pair.name))

    def _finish(self, system: System) -> None:
        def col(i):
            return np.array([r[i] for r in self.rows], float)
        idx = lambda i: np.array([[system.ode2_index(r[i], k) for k in range(3)] for r in self.rows], int).T
        ref = lambda i: np.array([system.bodies[r[i]].node_ref for r in self.rows], float).T
        self._arrays = {"ia": idx(1), "ib": idx(2), "ra": ref(1), "rb": ref(2), "p": col(3).T, "s": col(4).T,
                        "n": col(5).T, "t": col(6).T, "L": col(7)}
        self.objects = [r[0] for r in self.rows]
        self.active = np.ones(len(self.rows), bool)

    def gaps(self, q: np.ndarray) -> tuple:
        """(gap of the point along the face normal, whether the item's sphere touches its face segment) at q.

        The sphere (radius engagement_depth_m, centre r along the face normal of t = 0, turning with the point
        body) touches where its centre is closer than r to the segment [start, start + L t], ends included.
        """
        a, r = self._arrays, self.radius_m
        qa, qb = q[a["ia"]], q[a["ib"]]
        ca, sa, cb, sb = np.cos(qa[2]), np.sin(qa[2]), np.cos(qb[2]), np.sin(qb[2])
        px = a["ra"][0] + qa[0] + ca * a["p"][0] - sa * a["p"][1]
        py = a["ra"][1] + qa[1] + sa * a["p"][0] + ca * a["p"][1]
        sx = a["rb"][0] + qb[0] + cb * a["s"][0] - sb * a["s"][1]
        sy = a["rb"][1] + qb[1] + sb * a["s"][0] + cb * a["s"][1]
        nx, ny = cb * a["n"][0] - sb * a["n"][1], sb * a["n"][0] + cb * a["n"][1]
        tx, ty = cb * a["t"][0] - sb * a["t"][1], sb * a["t"][0] + cb * a["t"][1]
        gap = nx * (px - sx) + ny * (py - sy)
        cx = px + r * (ca * a["n"][0] - sa * a["n"][1])                   # sphere centre, fixed in the point body
        cy = py + r * (sa * a["n"][0] + ca * a["n"][1])
        along = np.clip(tx * (cx - sx) + ty * (cy - sy), 0.0, a["L"])
        touching = np.hypot(cx - sx - along * tx, cy - sy - along * ty) < r
        return gap, touching

    def install(self, system: System) -> None:
        """Add the switching to the system's post-step hooks (once, whichever of the coupling's pairs binds first)."""
        if self.installed:
            return
        self.installed = True
        mbs, sd = system.mbs, system.mbs.systemData

        tolerance = 1e-9 * self.period_s                  # sums of steps fall short of the check times by rounding

        def post_step(mbs_, t):
            if t < self.next_check - tolerance:
                return
            self.next_check = t + self.period_s
            if self._arrays is None:
                self._finish(system)
            gap, touching = self.gaps(sd.GetODE2Coordinates())
            missed = np.flatnonzero(~self.active & touching)
            if len(missed) and self.failed is None:
                i = int(missed[0])
                self.failed = {"reason": f"a switched-off contact point closed {self.gap_m * 1e3:g} mm within "
                                         f"{self.period_s * 1e3:g} ms (gap {gap[i] * 1e3:.3g} mm)",
                               "item": self.rows[i][8], "time": t,
                               "hint": "lower contacts.feature.activation_check_period_s or raise activation_gap_m, "
                                       "or set activation_gap_m: null"}
            want = gap < self.gap_m
            for i in np.flatnonzero(want != self.active):
                mbs.SetObjectParameter(self.objects[i], "activeConnector", bool(want[i]))
                self.switched_on += bool(want[i])
                self.switched_off += not want[i]
            self.active = want

        system.on_post_step(post_step)

    def failure(self) -> dict | None:
        return self.failed


@register
class FeaturePair(ContactRealization):
    """One CF pair as contact points against faces, one ``ObjectContactSphereTriangle`` per point."""

    name = "feature"

    @classmethod
    def penetration_guard_m(cls, settings) -> float:
        """0.8 of the engagement depth (the sphere radius): at the full depth the sphere's centre reaches the face
        and the contact would push the wrong way; the margin covers the penetration reached between two checks."""
        return 0.8 * settings.engagement_depth_m
    #: the items' Jacobians are Exudyn's per-item numerical ones, friction included
    jacobian = "analytic"
    normal_laws = tuple(SPHERE_TRIANGLE_LAWS)
    friction_laws = ("coulomb",)

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.elements = pair_elements(self.pair.name, self.mated, self.settings) if self.present() else []
        self.objects: list = []
        self._nodes: dict = {}
        self._cache = None
        self._arrays = None
        self._stacked = None          # penetrations(): the coupling's pairs' elements stacked, built once
        self._activation: _Activation | None = None

    @classmethod
    def tune_solver(cls, settings, ss) -> None:
        """Exudyn's discontinuous (PostNewton) iteration of the contact objects, from ``contacts.feature``.

        Exudyn's defaults (5 iterations, step reduced to the recommended contact time) shrink the
        step to 1e-8 s at some impacts and stop the solver (measured, docs/feature_contact.md).
        """
        disc = ss.timeIntegration.discontinuous
        disc.maxIterations = settings.switching_iterations
        disc.useRecommendedStepSize = settings.recommended_step

    def present(self) -> bool:
        return self.pair.name in pairs_present(self.mated.contours)

    # -- Exudyn ---------------------------------------------------------------------------------
    def add(self, system: System) -> None:
        s = self.settings
        law = SPHERE_TRIANGLE_LAWS[self.normal.name]
        mu, v_reg = self.friction.p["mu_d"], self.friction.p["stiction_velocity_m_s"]
        r = s.engagement_depth_m
        for e in self.elements:
            h = _TRIANGLE_HEIGHT_PER_LENGTH * e.length_m
            pb, fb = self.model_body(e.point_body), self.model_body(e.face_body)
            centre = e.point + r * e.normal              # the sphere's surface passes through the point
            m_sphere = system.marker_rigid(pb, centre)
            m_face = system.marker_node_rigid(fb)
            a = e.face_start - system.bodies[fb].node_ref
            far = a + 2.0 * e.length_m * e.tangent       # section with z = 0: the face [a, a + L t]
            pts = exu.Vector3DList([[a[0], a[1], -h], [far[0], far[1], -h], [a[0], a[1], h]])
            node = system.mbs.AddNode(NodeGenericData(initialCoordinates=[e.gap0_m, *_DATA_REST],
                                                      numberOfDataCoordinates=4))
            obj = system.mbs.AddObject(ObjectContactSphereTriangle(
                markerNumbers=[m_sphere, m_face], nodeNumber=node, trianglePoints=pts, includeEdges=_END_EDGES,
                sphereRadius=r, dynamicFriction=mu, frictionProportionalZone=v_reg, **law(self.normal, e.share), name=f"{self.prefix}{self.pair.name}_point{len(self.objects)}"))
            self.objects.append((obj, node))
        if s.activation_gap_m is not None and self.objects:
            key = ("feature_activation", self.prefix)
            if key not in system.shared:
                system.shared[key] = _Activation(s)
            self._activation = system.shared[key]
            self._activation.register(self, system)

    def bind(self, system: System) -> None:
        mbs = system.mbs
        if self._activation is not None:
            self._activation.install(system)
        for b in self.bodies:
            self._nodes[b] = system.nodes[system.bodies[self.model_body(b)].node]
        # the readout's rows, in element order (the order the sums run in): (index of the item's gap in the system's
        # data coordinates, object, point body, face body), and per body (gap index, object, sign of the force on it)
        data = [int(mbs.systemData.GetNodeLTGData(node)[0]) for _, node in self.objects]
        objs = [o for o, _ in self.objects]
        self._rows = [(j, o, e.point_body, e.face_body) for j, o, e in zip(data, objs, self.elements)]
        self._touching = {b: [(data[i], objs[i], 1.0 if e.point_body == b else -1.0) for i, e in enumerate(self.elements)
                              if b in (e.point_body, e.face_body)] for b in self.bodies}
        self._mbs, self._sd, self._output = mbs, mbs.systemData, mbs.GetObjectOutput

    def _forces(self) -> dict:
        """(fx, fy, mz) on every body of the pair from the elements in contact (data gap < 0), once per state.

        The post-step hook and the sampling sensor ask for every body at the same instant
        (after an accepted step): the sums are cached under the system time.  The loops are kept lean (this runs
        at every output sample): one read of the data coordinates, Exudyn's outputs unpacked into Python floats,
        the sums in element order as before (bitwise the same numbers).
        """
        sd = self._sd
        t = sd.GetTime()
        if self._cache is not None and self._cache[0] == t:
            return self._cache[1]
        gaps = sd.GetDataCoordinates()
        out = {b: [0.0, 0.0, 0.0] for b in self._nodes}
        touching = [r for r in self._rows if gaps[r[0]] < 0.0]
        if touching:
            output, node_output = self._output, self._mbs.GetNodeOutput
            nodes = {b: node_output(n, _POSITION).tolist() for b, n in self._nodes.items()}
            for _, obj, point_body, face_body in touching:
                f0, f1, _ = output(obj, _FORCE).tolist()            # on the point (sphere) body
                c0, c1, _ = output(obj, _POSITION).tolist()         # contact point
                n0, n1, _ = nodes[point_body]
                acc = out[point_body]
                acc[0] += f0
                acc[1] += f1
                acc[2] += (c0 - n0) * f1 - (c1 - n1) * f0
                n0, n1, _ = nodes[face_body]
                acc = out[face_body]
                acc[0] += -f0
                acc[1] += -f1
                acc[2] += -((c0 - n0) * f1 - (c1 - n1) * f0)
        self._cache = (t, out)
        return out

    def force_xy_on(self, body: str) -> tuple:
        """(fx, fy) on ``body``: Exudyn's Force outputs of its points in contact, summed as :meth:`_forces` does.

        The peak tracker asks after every step; the contact positions (moments) are not needed, which halves the
        calls into Exudyn. Same points, same order, same sums as :meth:`force_on`: bitwise the same numbers.
        """
        gaps = self._sd.GetDataCoordinates()
        output = self._output
        fx = fy = 0.0
        for j, obj, sign in self._touching[body]:
            if gaps[j] < 0.0:
                f0, f1, _ = output(obj, _FORCE).tolist()
                fx += sign * f0
                fy += sign * f1
        return fx, fy

    def force_on(self, body: str) -> tuple:
        """Sum over the elements in contact at the last solver iteration of Exudyn's contact forces."""
        return tuple(self._forces()[body])

    def penetration(self, poses) -> np.ndarray:
        if self._arrays is None:
            self._arrays = _element_arrays(self.elements, self.mated)
        return -element_gaps(self.elements, self.mated, poses, self._arrays).min(axis=1)

    @classmethod
    def penetrations(cls, pairs: list, poses) -> list:
        """All pairs of one coupling in one evaluation of :func:`element_gaps` on their elements stacked.

        Every gap is computed element by element, so each pair's minimum is bitwise the one :meth:`penetration`
        gives; one numpy evaluation instead of one per pair (the monitor checks every 1 ms).
        """
        first = pairs[0]
        if any(c.mated is not first.mated or not c.elements for c in pairs):
            return [c.penetration(poses) for c in pairs]
        if first._stacked is None or first._stacked[0] != [id(c) for c in pairs]:
            elements = [e for c in pairs for e in c.elements]
            ends = np.cumsum([0] + [len(c.elements) for c in pairs])
            first._stacked = ([id(c) for c in pairs], elements, _element_arrays(elements, first.mated),
                              [slice(a, b) for a, b in zip(ends[:-1], ends[1:])])
        _, elements, arrays, slices = first._stacked
        gaps = element_gaps(elements, first.mated, poses, arrays)
        return [-gaps[:, sl].min(axis=1) for sl in slices]

    def anchors(self) -> dict:
        out: dict = {}
        for e in self.elements:
            for b, p in ((e.point_body, e.point), (e.face_body, e.point)):
                out.setdefault(b, []).append(p - self.mated.bodies[b].reference)
        return {b: np.mean(v, axis=0) for b, v in out.items()}

    def counts(self) -> dict:
        return {"contact_points": len(self.elements)}

    def failure(self) -> dict | None:
        """A failure the realization found during the run (a missed contact), for the run monitor."""
        return self._activation.failure() if self._activation is not None else None
