"""The parts of a case between and inside the two draft gear housings: the units and their coupling.

The rig builds them around its supports and excitation; a train builds them between two car bodies,
which then stand for the housings. Also here: what a case asks of the solver and of the run monitor
(the Jacobian, the penetration limit), which both assemblies need.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Any

from ..config.schema import CaseConfig
from ..contacts.base import REALIZATIONS, create_realization
from ..errors import ConfigError, GeometryError, Problem
from ..geometry.contours import pairs_present
from ..geometry.topology import CONTACT_PAIRS, FREE_HOUSING_JOINT, SIDES, UNIT_GEAR, body
from ..laws.contact import create_normal_law
from ..laws.draftgear.registry import DeadZone, create_law
from ..laws.friction import create_friction_law
from .couplings import DetailedCouplerPair, KnuckleMass, LockedCoupling
from .gear import DraftGearUnit, GearSpec
from .joints import CouplerMass, JointSettings, joint_realization
from .solvers import SolverPlan

log = logging.getLogger(__name__)

__all__ = ["prepare_contacts", "CouplingParts", "coupling_components", "contact_realizations", "penetration_limit", "case_jacobian",
           "realization_tuning", "case_solver_plan"]


def case_jacobian(cfg: CaseConfig) -> str:
    """'analytic' or 'numerical': ``solver.jacobian``, with 'auto' resolved by the case's contact realization.

    A detailed case takes its realization's ``jacobian`` (feature: the items' own, general_contact: the
    system-wide numerical one, since GeneralContact's item Jacobians miss the friction); the other models
    keep the system-wide numerical Jacobian (user-function gears).
    """
    choice = cfg.solver.jacobian
    if choice != "auto":
        return choice
    if cfg.detailed:
        return REALIZATIONS[cfg.contacts.realization].jacobian
    return "numerical"


def realization_tuning(cfg: CaseConfig) -> tuple:
    """What the contact realization of a detailed case sets in Exudyn's settings (``fn(settings)``), or ()."""
    if not cfg.detailed:
        return ()
    cls, settings = REALIZATIONS[cfg.contacts.realization], cfg.contacts.realization_settings()
    return (lambda ss: cls.tune_solver(settings, ss),)


def prepare_contacts(cases, progress=None) -> None:
    """Let the contact realizations of detailed cases compile or load what they need before a build.

    Their notes (``compiling contact kernel…``) go to ``progress.note`` where the progress has one (the CLI's
    progress line, a study worker's run.log), else to the log.
    """
    note = getattr(progress, "note", None) or log.info
    for name in dict.fromkeys(c.contacts.realization for c in cases if c.detailed):
        REALIZATIONS[name].prepare(note)


def case_solver_plan(cfg: CaseConfig) -> SolverPlan:
    """What a case asks of the solver (``solver`` of its file; the Jacobian and tuning of its realization)."""
    sol = cfg.solver
    return SolverPlan(sol.method, sol.step_s, cfg.end_time_s(), sol.output_sample_s, sol.spectral_radius,
                      sol.newton_relative_tolerance, sol.newton_absolute_tolerance, sol.modified_newton,
                      sol.modified_newton_iterations, case_jacobian(cfg) == "numerical", sol.min_step_s,
                      sol.relative_tolerance, sol.absolute_tolerance, sol.threads, realization_tuning(cfg))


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
    law = create_law(spec.model, spec.parameters)
    return DeadZone(law, dead_zone_m) if dead_zone_m > 0 else law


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
                          cfg.source_file, [cfg.located(Problem("contacts.penetration_limit_m",
                                                                f"at most {guard:g} m for '{c.realization}' with its "
                                                                "settings", c.penetration_limit_m))])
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
    for p in pairs_present(mated.contours):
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
                                  cfg.source_file, [cfg.located(problem)])
        try:
            out.append(create_realization(c.realization, CONTACT_PAIRS[p], mated,
                                          create_normal_law(name, params),
                                          create_friction_law(fr.model, fr.parameters), settings,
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
        mated = cfg.mated_pair()
    detailed = cfg.detailed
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
        gear = GearSpec(laws[sf], symbolic, sol.stateful_gears == "active_set")
        units.append(DraftGearUnit(prefix, side, sf, gear, facing, ports, x,
                                   c.bodies.housing.mass_kg * scale, cfg.case,
                                   housing_joint="" if housings is not None else FREE_HOUSING_JOINT[side]))
    if detailed:
        coupling = DetailedCouplerPair(prefix, mated, couplers, joints, knuckles,
                                       contact_realizations(cfg, mated, prefix),
                                       cfg.initial.coupler_angular_velocity_rad_s)
    else:
        coupling = LockedCoupling(prefix, mated, couplers, joints)
    return CouplingParts(mated, laws, units, coupling)


