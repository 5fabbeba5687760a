"""The contact points of the ``feature`` realizations: where they sit on the faces they meet, and their gaps.

For every face of the point-carrying body (the ``spheres`` side of the contour file) and every face
of the other body of the same pair whose outward normal is opposite (within
:data:`_ANTIPARALLEL_COS`), that overlaps it along the face and lies less than ``capture_m`` in
front of it at t = 0, contact points are put on the point-carrying face: two at the ends of the
overlap, ``end_inset_m`` inside (so the pair has rotational stiffness), or one at its middle.

Stiffness per pair: the paper's 2e9 N/m is the stiffness of one contact pair (section 3.2.3). The
points of a pair are grouped by the direction of the force they put on the pair's first body; a
point carries 1 / (size of its group) of the pair's stiffness and damping, so every fully engaged
load path of a pair has the pair's stiffness whatever the number of faces drawn (GeneralContact's
per-face stiffness gives 3e9 N/m in buff and 1e9 N/m in draft on the shipped contours). Pure numpy.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Mapping

import numpy as np

from ..errors import GeometryError
from ..geometry.mated import MatedPair
from ..geometry.topology import CONTACT_PAIRS
from .gc_mesh import contact_meshes, missing_faces_error

__all__ = ["ContactElement", "pair_elements", "element_arrays", "element_gaps"]

#: faces count as facing each other when their outward normals are opposite within ~8 degrees
#: (the contours' faces of one pair meet at 0-5 degrees)
_ANTIPARALLEL_COS = 0.99
#: points whose force directions agree within ~11 degrees share one pair stiffness
_SAME_DIRECTION_COS = 0.98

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


def element_arrays(elements, mated: MatedPair) -> dict:
    """The elements' geometry as arrays (n, ...), relative to their bodies' geometry frames (t = 0)."""
    def col(fn):
        return np.array([fn(e) for e in elements], float).reshape(len(elements), -1)
    bodies = sorted({b for e in elements for b in (e.point_body, e.face_body)})
    return {
        "bodies": bodies,
        "point_body": [e.point_body for e in elements], "face_body": [e.face_body for e in elements],
        # each element's bodies as indices into "bodies" (the gaps read the poses by them)
        "point_index": np.array([bodies.index(e.point_body) for e in elements], np.intp),
        "face_index": np.array([bodies.index(e.face_body) for e in elements], np.intp),
        "point_ref": col(lambda e: mated.bodies[e.point_body].reference),
        "face_ref": col(lambda e: mated.bodies[e.face_body].reference),
        "point_rel": col(lambda e: e.point - mated.bodies[e.point_body].reference),
        "face_rel": col(lambda e: e.face_start - mated.bodies[e.face_body].reference),
        "tangent": col(lambda e: e.tangent), "normal": col(lambda e: e.normal),
        "length": np.array([e.length_m for e in elements], float),
    }


def _turn_rows(c, s, v):
    """Rows of v (n, 2) turned by the angles whose cosines and sines are c, s (T, n), element by element."""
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
    a = element_arrays(elements, mated) if arrays is None else arrays
    bodies = a["bodies"]
    pose = np.stack([np.atleast_2d(np.asarray(poses[b], float)) for b in bodies], axis=1)   # (T, bodies, 3)
    cos, sin = np.cos(pose[..., 2]), np.sin(pose[..., 2])        # once per body and sample, not per element
    ia, ib = a["point_index"], a["face_index"]
    ca, sa, cb, sb = cos[:, ia], sin[:, ia], cos[:, ib], sin[:, ib]  # (T, n)
    p = a["point_ref"] + pose[:, ia, :2] + _turn_rows(ca, sa, a["point_rel"])
    q = a["face_ref"] + pose[:, ib, :2] + _turn_rows(cb, sb, a["face_rel"])
    t = _turn_rows(cb, sb, a["tangent"])
    n = _turn_rows(cb, sb, a["normal"])
    d = p - q
    g, s = (n * d).sum(axis=-1), (t * d).sum(axis=-1)
    on = (s >= 0.0) & (s <= a["length"])
    return np.where(on, g, np.inf)
