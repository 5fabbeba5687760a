"""The ``rig`` assembly: the paper's load case built from components.

Left draft gear unit (SF1) and right unit (SF2) around a coupling (the
detailed coupler pair, or the locked coupling of the conventional model); the
left housing held by a support (J1 to ground, or the freight's extra body
through the locking spring SF0); the excitation SF3 on the right housing.
Numbers come from the case config; this module only decides which component
gets which.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable

from .. import contactlaws, draftgear, geometry
from ..config import CaseConfig, excitation_law
from ..config.provenance import _with_source
from ..errors import ConfigError, GeometryError, Problem
from ..topology import CONTACT_PAIRS, FREE_HOUSING_JOINT, SIDES, UNIT_GEAR, body
from .component import Assembly
from .contact import REALIZATIONS, create_realization
from .couplings import DetailedCouplerPair, KnuckleMass, LockedCoupling
from .gear import DraftGearUnit, Excitation, FixedSupport, GearSpec, LockingSupport
from .joints import CouplerMass, JointSettings, joint_realization
from .monitor import RunMonitor, plausibility_bounds
from .system import System
from . import feature_contact, feature_laws, general_contact  # noqa: F401 - register the contact realizations

__all__ = ["BuiltModel", "build_rig", "contact_realizations", "coupling_components", "CouplingParts"]


@dataclass
class BuiltModel:
    """An assembled Exudyn system, its components and the map from the paper's item names to Exudyn indices."""

    config: CaseConfig
    system: System
    assembly: Assembly
    realization: str
    mated: Any                       # geometry.MatedPair at the initial configuration
    laws: dict                       # 'SF1' -> draft gear law used (dead zone included)
    monitor: RunMonitor
    items: dict = field(default_factory=dict)

    @property
    def mbs(self):
        return self.system.mbs

    @property
    def SC(self):
        return self.system.SC

    @property
    def sensors(self) -> dict:
        return self.system.sensors

    @property
    def nodes(self) -> dict:
        return self.system.nodes

    @property
    def bodies(self) -> dict:
        return self.system.bodies

    @property
    def joints(self) -> dict:
        return self.system.joints

    @property
    def contacts(self) -> dict:
        """Contact pair name -> its realization (detailed model)."""
        return {c.pair.name: c for comp in self.assembly.find(DetailedCouplerPair) for c in comp.pairs}

    def counts(self) -> dict:
        """Numbers of items, for tests and reports."""
        return dict(self.items)


def _masses(cfg: CaseConfig, mated, scale: float) -> tuple[dict, dict]:
    B = cfg.bodies

    def izz(spec, shape):
        if spec.inertia_zz_kg_m2 is not None:
            return spec.inertia_zz_kg_m2 * scale
        return spec.mass_kg * scale * shape.radius_of_gyration_sq()

    couplers, knuckles = {}, {}
    for side in SIDES:
        shape = mated.bodies[body("coupler", side)]
        couplers[side] = CouplerMass(B.yoke.mass_kg * scale, B.coupler.mass_kg * scale, izz(B.coupler, shape),
                                     shape.reference, shape.centroid_local)
        ks = mated.bodies[body("knuckle", side)]
        knuckles[side] = KnuckleMass(B.knuckle.mass_kg, izz(B.knuckle, ks))
    return couplers, knuckles


def _gear_law(cfg: CaseConfig, side: str, dead_zone_m: float):
    spec = getattr(cfg.draft_gears, side)
    law = draftgear.create_law(spec.model, spec.parameters)
    return draftgear.DeadZone(law, dead_zone_m) if dead_zone_m > 0 else law


def penetration_limit(cfg: CaseConfig) -> float:
    """``contacts.penetration_limit_m``, or the case's contact realization's own guard when it is null.

    An explicit limit beyond what the realization's geometry holds is a :class:`ConfigError`.
    """
    c = cfg.contacts
    cls = REALIZATIONS[c.realization]
    guard = cls.penetration_guard_m(c.realization_settings())
    if c.penetration_limit_m is None:
        return guard
    if c.penetration_limit_m > guard:
        raise ConfigError("contacts.penetration_limit_m is deeper than the contact realization's geometry holds",
                          cfg.source_file, [Problem("contacts.penetration_limit_m",
                                                    f"at most {guard:g} m for '{c.realization}' with its settings",
                                                    c.penetration_limit_m)])
    return c.penetration_limit_m


def contact_realizations(cfg: CaseConfig, mated, prefix: str = "") -> list:
    """The contact realizations of the pairs the contours hold (no Exudyn items yet: see ``add``).

    ``prefix`` is the coupler pair component's name prefix (its bodies' names).

    A law the chosen realization cannot compute is a :class:`ConfigError` naming the key and value.
    """
    c = cfg.contacts
    cls = REALIZATIONS[c.realization]
    settings = c.realization_settings()
    out = []
    for p in geometry.pairs_present(mated.contours):
        name, params = c.normal_law(p)
        fr = c.friction_law(p)
        for kind, chosen, allowed, path in (("normal contact law", name, cls.normal_laws, c.law_path(p)),
                                            ("friction law", fr.model, cls.friction_laws, c.friction_path(p))):
            if chosen not in allowed:
                others = [n for n, k in REALIZATIONS.items()
                          if chosen in (k.normal_laws if kind == "normal contact law" else k.friction_laws)]
                where = (f"contacts.realization {' or '.join(repr(o) for o in others)} computes it" if others
                         else "no contacts.realization computes it")
                problem = Problem(path, f"'{c.realization}' computes {list(allowed)}; choose one of them, or: {where}",
                                  chosen)
                raise ConfigError(f"contact realization '{c.realization}' cannot compute the {kind} '{chosen}'",
                                  cfg.source_file, [_with_source(problem, cfg._provenance, cfg.source_file)])
        try:
            out.append(create_realization(c.realization, CONTACT_PAIRS[p], mated,
                                          contactlaws.create_normal_law(name, params),
                                          contactlaws.create_friction_law(fr.model, fr.parameters), settings,
                                          prefix=prefix))
        except GeometryError as exc:        # the contour file is named; say which case uses it
            raise GeometryError(f"case {cfg.source_file}: {exc}") from exc
    return out


@dataclass
class CouplingParts:
    """The coupling between two units' yokes and the two draft gear units (SF1 left, SF2 right) of a case."""

    mated: Any
    laws: dict                       # 'SF1', 'SF2' -> draft gear law (dead zone included)
    units: list                      # [left DraftGearUnit, right DraftGearUnit]
    coupling: Any                    # DetailedCouplerPair or LockedCoupling

    @property
    def components(self) -> list:
        return [*self.units, self.coupling]


def coupling_components(cfg: CaseConfig, prefix: str = "", housings: dict | None = None,
                        right: CaseConfig | None = None, mated=None) -> CouplingParts:
    """Draft gear units and coupling of a case config, with a name prefix and optional housing ports.

    Parameters
    ----------
    cfg : CaseConfig
        The case (its left unit, contacts, solver settings; the right unit too unless ``right``).
    prefix : str
        Name prefix of every body, item and channel of the parts.
    housings : dict, optional
        ``{"left": body, "right": body}``: existing bodies (e.g. car bodies) used as the
        draft gear housings; without it each unit adds its own 1-D housing (the rig).
    right : CaseConfig, optional
        Case of the right unit (masses, draft gear); default ``cfg``.
    mated : MatedPair, optional
        The mated pair (default: ``cfg``'s contours and slacks at its ``initial.slack_position``).
    """
    right = right or cfg
    sides = {"left": cfg, "right": right}
    if mated is None:
        mated = geometry.build_mated_pair(geometry.load_contours(cfg.contour_path()), cfg.slacks.model_dump(),
                                          cfg.initial.slack_position)
    detailed = cfg.model == "detailed"
    scale = 1.0 if detailed else cfg.conventional.mass_fraction
    symbolic = cfg.solver.user_functions == "symbolic"
    sol = cfg.solver
    joints = joint_realization(sol.joint_realization(), JointSettings(
        sol.penalty_stiffness_N_per_m, sol.penalty_damping_N_s_per_m, sol.penalty_rotation_arm_m))
    couplers, knuckles = {}, {}
    for side, c in sides.items():
        cm, km = _masses(c, mated, scale)
        couplers[side], knuckles[side] = cm[side], km[side]
    dead = 0.0 if detailed else cfg.conventional.dead_zone_fraction_of_slack * cfg.total_free_play_m()
    off = cfg.bodies.housing_offset_m
    laws, units = {}, []
    for side, facing, x in (("left", 1, mated.pins["left"][0] - off), ("right", -1, mated.pins["right"][0] + off)):
        c, sf = sides[side], UNIT_GEAR[side]
        laws[sf] = _gear_law(c, side, dead)
        ports = {"yoke": prefix + body("yoke", side)}
        if housings is not None:
            ports["housing"] = housings[side]
        units.append(DraftGearUnit(prefix, side, sf, GearSpec(laws[sf], symbolic), facing, ports, x,
                                   c.bodies.housing.mass_kg * scale, cfg.case,
                                   housing_joint="" if housings is not None else FREE_HOUSING_JOINT[side]))
    if detailed:
        coupling = DetailedCouplerPair(prefix, mated, couplers, joints, knuckles,
                                       contact_realizations(cfg, mated, prefix),
                                       cfg.initial.coupler_angular_velocity_rad_s)
    else:
        coupling = LockedCoupling(prefix, mated, couplers, joints)
    return CouplingParts(mated, laws, units, coupling)


def build_rig(cfg: CaseConfig, progress: Callable[[float, float], None] | None = None) -> BuiltModel:
    """Build and assemble the Exudyn system of a case (the paper's rig).

    Parameters
    ----------
    cfg : CaseConfig
        Validated configuration.
    progress : callable(t_s, end_time_s), optional
        Called about once per wall-clock second during a run.
    """
    parts = coupling_components(cfg)
    mated, laws, units, coupling = parts.mated, parts.laws, parts.units, parts.coupling
    detailed = cfg.model == "detailed"
    symbolic = cfg.solver.user_functions == "symbolic"
    realization = cfg.solver.joint_realization()
    B = cfg.bodies
    off = B.housing_offset_m
    constraint_sensor = realization == "constraints"
    ls = cfg.locking_spring
    if ls.enabled:
        laws["SF0"] = draftgear.create_law("locking_spring", {"stiffness_N_per_m": ls.stiffness_N_per_m})
        support = LockingSupport("", {"housing": "housing_left", "gear": "SF1"}, constraint_sensor, laws["SF0"],
                                 ls.damping_N_s_per_m, mated.pins["left"][0] - 2 * off, B.extra_body.mass_kg)
    else:
        support = FixedSupport("", {"housing": "housing_left", "gear": "SF1"}, constraint_sensor)
    excitation = Excitation("", {"body": "housing_right"}, excitation_law(cfg), symbolic)

    system = System(cfg.case)
    monitor = RunMonitor(cfg.case, cfg.end_time_s(), cfg.contacts.penetration_check_period_s, progress)
    monitor.install(system)
    if detailed:
        monitor.penetration_sources.append(lambda q: coupling.penetration_now(system, q))
        monitor.penetration_limit_m = penetration_limit(cfg)
    assembly = Assembly(system, [*units, support, coupling, excitation])
    assembly.build()
    monitor.bounds = plausibility_bounds(system, cfg.limits, [(u.sf, u.facing, u.yoke, u.housing) for u in units],
                                         (excitation.law.scalar, excitation.ports["body"]))
    if detailed:
        monitor.failure_sources += [c.failure for c in coupling.pairs]
    return BuiltModel(cfg, system, assembly, realization, mated, laws, monitor, _items(cfg, system, assembly))


def _items(cfg: CaseConfig, system: System, assembly: Assembly) -> dict:
    freight = cfg.locking_spring.enabled
    model_bodies = sorted({b for b in system.bodies if b != "extra_body" or freight})
    pairs = [c for comp in assembly.find(DetailedCouplerPair) for c in comp.pairs]
    counts = {c.pair.name: c.counts() for c in pairs}
    items = {
        "bodies": model_bodies,
        "n_bodies": len(model_bodies),
        "exudyn_nodes": len(system.nodes),
        "ode2_coordinates": int(system.mbs.systemData.ODE2Size()),
        "joints": sorted(system.joints),
        "joint_realization": {j: v["realization"] for j, v in sorted(system.joints.items())},
        "constraint_equations": system.n_constraint_equations,
        "connectors": sorted(system.connectors),
        "loads": sorted(system.loads),
        "contact_pairs": sorted(counts),
        "contact_realization": cfg.contacts.realization,
        "realization": cfg.solver.joint_realization(),
    }
    # the realization's own counts per pair (general_contact: spheres, triangles; feature: contact_points)
    for key in sorted({k for v in counts.values() for k in v}):
        items[key] = {p: v[key] for p, v in counts.items() if key in v}
    return items
