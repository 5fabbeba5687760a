"""The case schema: one pydantic model per section of a case file, and :class:`CaseConfig`.

The schema holds no numbers of the paper: defaults here are numerical settings only;
every physical value comes from the YAML files in ``configs/``.
"""
from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, PrivateAttr, field_validator, model_validator

from ..topology import PAIR_NAMES, free_play_m
from .paths import _resolve_geometry_path


#: contact pairs of the paper's Table 1 (our reading, DESIGN section 3)
CONTACT_PAIRS = PAIR_NAMES

_EXPLICIT_METHODS = ("rk44", "rk33", "rk67", "explicit_euler", "explicit_midpoint", "ode23", "dopri5")
_IMPLICIT_METHODS = ("generalized_alpha", "trapezoidal_index2", "newmark")


class _Strict(BaseModel):
    """Base of all schema sections: unknown keys are errors, NaN/inf are rejected."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, validate_default=True)


class BodySpec(_Strict):
    """Mass properties of one body of a coupling unit (Table 5 of the paper)."""

    mass_kg: float = Field(gt=0, description="mass of the body [kg]")
    inertia_zz_kg_m2: float | None = Field(
        default=None, gt=0,
        description="moment of inertia about the vertical axis through the centre of mass [kg m^2]; "
                    "null: computed from the contour as a uniform plate of the given mass")


class Bodies(_Strict):
    """Bodies per coupling unit (left and right units are identical)."""

    housing: BodySpec = Field(description="representative draft gear housing (small mass)")
    yoke: BodySpec = Field(description="yoke: carries the coupler's pin, moves with the draft gear")
    coupler: BodySpec = Field(description="coupler body: shank and head")
    knuckle: BodySpec = Field(description="knuckle: free inside its coupler head, bounded by contact")
    extra_body: BodySpec | None = Field(default=None, description="ground-fixed body carrying the locking spring SF0 "
                                                                  "(freight only)")
    housing_offset_m: float = Field(default=0.3, gt=0, le=5.0, description="distance of each housing behind its "
                                    "yoke pin (the extra body twice as far); positions of 1-D bodies do not enter "
                                    "the dynamics, only drawings and pose outputs [m]")


class Slacks(_Strict):
    """Design slacks of section 3.2.5 [m]; first letter side (l/r), second component."""

    d_lk_m: float = Field(ge=0, le=0.05, description="left knuckle slack d_lk [m]")
    d_rk_m: float = Field(ge=0, le=0.05, description="right knuckle slack d_rk [m]")
    d_lc_m: float = Field(ge=0, le=0.05, description="left contour slack d_lc (left knuckle head to right coupler) [m]")
    d_rc_m: float = Field(ge=0, le=0.05, description="right contour slack d_rc (right knuckle head to left coupler) [m]")
    d_uh_m: float = Field(default=0.0, ge=0, le=0.02, description="upper horn / wing pocket lateral slack d_uh [m]")
    d_lh_m: float = Field(default=0.0, ge=0, le=0.02, description="lower horn / wing pocket lateral slack d_lh [m]")
    knuckle_tail_clearance_m: float = Field(
        default=0.0, ge=0, le=0.005, description="lateral clearance of each knuckle tail between the lock and thrower "
                                                 "faces, per side [m]; bounds the knuckle rotation (paper's d3)")


class LawChoice(_Strict):
    """A registered law by name with parameters (missing ones take the law's defaults)."""

    model: str = Field(description="registered law name")
    parameters: dict[str, Any] = Field(default_factory=dict, description="the law's parameters (SI, see "
                                       "`exudyn-coupler schema`)")


class PairContact(_Strict):
    """Per-pair choice of contact law and friction, replacing the defaults of ``contacts`` for one pair."""

    law: str | None = Field(default=None, description="normal contact law of the pair (contactlaws.NORMAL_LAWS)")
    parameters: dict[str, Any] = Field(default_factory=dict, description="parameters merged over "
                                       "contacts.laws.<law> for this pair")
    friction: LawChoice | None = Field(default=None, description="friction law of the pair")


class GeneralContactSettings(_Strict):
    """Numerical settings of the GeneralContact realization (spheres on one contour, triangles on the other)."""

    sphere_radius_m: float = Field(gt=0, le=0.05, description="radius of the contact spheres [m]")
    sphere_spacing_m: float = Field(gt=0, le=0.1, description="largest distance between neighbouring spheres of a "
                                    "face [m]")
    end_margin_m: float = Field(default=1.0e-3, ge=0, le=0.05,
                                description="distance of the outermost sphere surface from a face end [m]")
    slab_half_height_m: float = Field(gt=0, le=1.0, description="half height of the extruded contact faces [m]")
    search_tree_cells: tuple[int, int, int] = Field(default=(8, 8, 1), description="GeneralContact search tree "
                                                    "cells in x, y, z over the search box")
    search_margin_x_m: float = Field(default=0.12, ge=0, le=1.0, description="search box margin around the "
                                     "contact items along x (draft gear strokes) [m]")
    search_margin_y_m: float = Field(default=0.03, ge=0, le=1.0, description="search box margin along y [m]")
    stiffness_per: Literal["face", "sphere"] = Field(
        default="face", description="'face': a fully engaged face has the given stiffness, shared by its spheres; "
                                    "'sphere': every sphere has it")
    triangle_stiffness_factor: float = Field(
        default=1.0e6, ge=1.0, le=1e9, description="triangle stiffness as a multiple of the sphere's: the serial "
                                                   "stiffness of a contact is then practically the sphere's")

    @model_validator(mode="after")
    def _spacing_vs_radius(self):
        if self.sphere_spacing_m > 4 * self.sphere_radius_m:
            raise ValueError("sphere_spacing_m must not exceed 4 x sphere_radius_m, otherwise a face can slip between "
                             f"spheres (got spacing {self.sphere_spacing_m}, radius {self.sphere_radius_m})")
        return self


class FeatureContactSettings(_Strict):
    """Numerical settings of the feature realization (contact points of one contour against faces of the other)."""

    end_inset_m: float = Field(default=2.0e-3, gt=0, le=0.02, description="distance of the contact points from the "
                               "ends of the overlap of two facing faces [m]; keeps them on their face under the "
                               "lateral knuckle play (0.75 mm); overlaps of at most twice this count as corners")
    capture_m: float = Field(default=0.03, gt=0, le=0.1, description="largest gap at t = 0 of two faces that can "
                             "meet [m] (above the 15 mm free play of the freight pair, below the 40 mm wall spacing "
                             "of the knuckle cavities)")
    engagement_depth_m: float = Field(default=5.0e-3, gt=0, le=0.02, description="depth below which a point stops "
                                      "acting on its face [m]: the radius of the contact sphere; the penetration "
                                      "guard is 0.8 of it, so no engaged point passes through its face")
    points_per_face_pair: Literal[1, 2] = Field(default=2, description="contact points per pair of facing faces: "
                                                "2 at the ends of their overlap (rotational stiffness of the "
                                                "contact), or 1 at its middle [-]")
    stiffness_per: Literal["pair", "face"] = Field(
        default="pair", description="'pair': each load path (force direction) of a pair has the law's stiffness "
                                    "whatever the number of faces drawn (paper 3.2.3: 2e9 N/m per contact pair); "
                                    "'face': every pair of facing faces has it, as general_contact's 'face' (for "
                                    "the equivalence check of the two realizations)")
    switching_iterations: int = Field(default=3, ge=1, le=20, description="Exudyn discontinuous (PostNewton) "
                                      "iterations per step that update the contact states [-]; more repeat a step "
                                      "until the states settle (3: with 1 a step could be accepted with unsettled states, "
                                      "docs/feature_contact.md)")
    recommended_step: bool = Field(default=False, description="let the contact objects shrink the step to the "
                                   "estimated time of first contact (Exudyn's default True stops some runs at "
                                   "1e-8 s steps)")
    activation_gap_m: float | None = Field(default=1.0e-3, gt=0, le=0.05, description="feature (not feature_laws, "
                                           "whose one object carries every point): a contact item is switched off "
                                           "while its point is farther than this from its face [m]; null: every "
                                           "item always on")
    activation_check_period_s: float = Field(default=1.0e-4, gt=0, le=1e-2, description="feature: how often the "
                                             "item switching is updated [s]; activation_gap_m / this is the fastest "
                                             "approach the switching follows")



#: realizations that read another realization's settings section
_SETTINGS_SECTION = {"feature_laws": "feature"}


class Contacts(_Strict):
    """Contact forces CF1-CF6: the laws per pair and the realization that computes them.

    ``law`` picks one of the normal contact laws; ``laws`` holds the parameter
    sets by law name, so ``--set contacts.law=impact`` switches to that law with
    its parameters (or its defaults).  ``friction`` is the friction law.
    """

    realization: Literal["general_contact", "feature", "feature_laws"] = Field(
        default="feature", description="how the contact pairs are computed (model.contact.REALIZATIONS); "
                                               "each realization has its settings section of the same name, "
                                               "feature_laws shares feature's")
    law: str = Field(default="linear", description="normal contact law of every pair (contactlaws.NORMAL_LAWS: "
                                                   "linear, impact, restitution, hunt_crossley, flores)")
    laws: dict[str, dict[str, Any]] = Field(default_factory=dict, description="parameters of the normal contact "
                                            "laws by law name; a law without an entry takes its defaults")
    friction: LawChoice = Field(default_factory=lambda: LawChoice(model="coulomb"),
                                description="friction law of every pair (contactlaws.FRICTION_LAWS)")
    pairs: dict[Literal[PAIR_NAMES], PairContact] = Field(
        default_factory=dict, description="per-pair law, parameters or friction")
    penetration_limit_m: float | None = Field(
        default=None, gt=0, le=0.01, description="a run stops when a contact penetrates deeper [m]; null: the contact "
                                                 "realization's own guard (general_contact: half the sphere radius, "
                                                 "feature: 0.8 of the engagement depth)")
    penetration_check_period_s: float = Field(default=1e-3, gt=0, description="how often penetration is checked [s]")
    general_contact: GeneralContactSettings | None = Field(
        default=None, description="settings of the general_contact realization")
    feature: FeatureContactSettings | None = Field(default_factory=FeatureContactSettings,
                                                   description="settings of the feature realization")

    def normal_law(self, pair: str) -> tuple[str, dict]:
        """(law name, parameters) of ``pair``: the pair's choice over the common one."""
        over = self.pairs.get(pair)
        name = over.law if over is not None and over.law is not None else self.law
        params = dict(self.laws.get(name, {}))
        if over is not None:
            params.update(over.parameters)
        return name, params

    def friction_law(self, pair: str) -> LawChoice:
        over = self.pairs.get(pair)
        return over.friction if over is not None and over.friction is not None else self.friction

    def law_path(self, pair: str) -> str:
        """Key path of the law choice that applies to ``pair`` (for messages)."""
        over = self.pairs.get(pair)
        return f"contacts.pairs.{pair}.law" if over is not None and over.law is not None else "contacts.law"

    def friction_path(self, pair: str) -> str:
        """Key path of the friction law choice that applies to ``pair`` (for messages)."""
        over = self.pairs.get(pair)
        return (f"contacts.pairs.{pair}.friction.model" if over is not None and over.friction is not None
                else "contacts.friction.model")

    def settings_section(self) -> str:
        """Name of the settings section of the chosen realization (``feature_laws`` uses ``feature``'s)."""
        return _SETTINGS_SECTION.get(self.realization, self.realization)

    def realization_settings(self):
        return getattr(self, self.settings_section())

    @model_validator(mode="after")
    def _settings_present(self):
        if self.realization_settings() is None:
            raise ValueError(f"contacts.realization '{self.realization}' needs its settings section "
                             f"contacts.{self.settings_section()}")
        return self


class GeometrySpec(_Strict):
    contour: str = Field(description="contour file in geometry/ (or a path relative to the config file)")


class DraftGearSpec(_Strict):
    """A draft gear force element F_dg(x, xdot) (SF1 left, SF2 right); parameters depend on the model."""

    model: str = Field(description="registered draft gear law, see `exudyn-coupler schema` / draftgear.REGISTRY")
    parameters: dict[str, Any] = Field(default_factory=dict, description="the law's parameters (SI; see the "
                                       "law's entry in `exudyn-coupler schema`)")


class DraftGears(_Strict):
    """Both units' draft gears."""

    left: DraftGearSpec = Field(description="SF1, the left (supported) unit's gear")
    right: DraftGearSpec = Field(description="SF2, the right (excited) unit's gear")


class LockingSpring(_Strict):
    """SF0: half of the locking stiffness of both friction gears, in series with the left gear (freight)."""

    enabled: bool = Field(default=False, description="the left unit rests on the locking spring SF0 (freight)")
    stiffness_N_per_m: float = Field(default=50e6, gt=0, description="SF0 stiffness: half of the ~100 MN/m "
                                     "locking stiffness of a friction gear (paper 3.2.2) [N/m]")
    damping_N_s_per_m: float = Field(default=0.0, ge=0, description="SF0 damping [N s/m]")


class Excitation(_Strict):
    """SF3: longitudinal force on the right draft gear housing (laws of exudyn_coupler.excitation).

    ``sine``: sign F0 sin(2 pi f t) (the paper); ``ramp``; ``constant``; ``timeseries``: a CSV file of
    time_s, force_N, interpolated linearly.
    """

    form: Literal["sine", "ramp", "constant", "timeseries"] = Field(
        default="sine", description="time function of SF3 (excitation.EXCITATIONS)")
    file: str | None = Field(default=None, description="timeseries: CSV file with columns time_s, force_N "
                             "(relative to the config file)")
    amplitude_N: float = Field(gt=0, le=1e8, description="F0 [N] (sine, constant)")
    frequency_hz: float = Field(gt=0, le=1000, description="f [Hz] (sine)")
    cycles: float = Field(default=5.0, gt=0, le=1e4, description="number of cycles simulated (sine)")
    sign: Literal[-1, 1] = Field(default=-1, description="-1: starts in buff, as the paper")
    ramp_start_N: float = Field(default=0.0, description="ramp: force at t = 0 [N] (positive = draft)")
    ramp_end_N: float = Field(default=0.0, description="ramp: force at end time [N]")
    duration_s: float | None = Field(default=None, gt=0, description="end time for ramp, constant and timeseries; "
                                     "overrides cycles [s]")
    ramp_hold_s: float = Field(default=0.0, ge=0, description="ramp: the start and end forces are held this long at "
                                                             "the beginning and the end [s]")

    def end_time_s(self) -> float:
        if self.duration_s is not None:
            return float(self.duration_s)
        if self.form != "sine":
            raise ValueError("duration_s is required for ramp, constant and timeseries excitation")
        return float(self.cycles / self.frequency_hz)

    @model_validator(mode="after")
    def _duration(self):
        if self.form in ("ramp", "constant", "timeseries") and self.duration_s is None:
            raise ValueError(f"excitation form '{self.form}' needs duration_s")
        if (self.form == "timeseries") != (self.file is not None):
            raise ValueError("excitation.file (a CSV of time_s, force_N) is needed by form 'timeseries' and only by it")
        return self

    def law_spec(self) -> dict:
        """The spec of :func:`exudyn_coupler.excitation.create_excitation` (``file`` still relative)."""
        keys = {"sine": ("amplitude_N", "frequency_hz", "cycles", "sign", "duration_s"),
                "ramp": ("ramp_start_N", "ramp_end_N", "ramp_hold_s", "duration_s"),
                "constant": ("amplitude_N", "sign", "duration_s"), "timeseries": ("file",)}[self.form]
        spec = {"form": self.form}
        spec.update({k: float(getattr(self, k)) if k == "sign" else getattr(self, k) for k in keys
                     if getattr(self, k) is not None})
        return spec


class Solver(_Strict):
    """Exudyn solver and its settings."""

    family: Literal["implicit", "explicit"] = Field(description="Exudyn solver family")
    method: Literal["generalized_alpha", "trapezoidal_index2", "newmark",
                    "rk44", "rk33", "rk67", "explicit_euler", "explicit_midpoint", "ode23", "dopri5"] = Field(
        description="Exudyn time integrator (model.solve.SOLVERS)")
    step_s: float = Field(gt=0, le=1e-2, description="fixed step, or maximum step of step-size control [s]")
    output_sample_s: float = Field(gt=0, le=1e-3, description="sensor sample period [s] (paper: 1e-3 s; finer for impacts)")
    joints: Literal["auto", "constraints", "penalty", "minimal"] = Field(
        default="auto", description="realization of the yoke pins J3/J4 (and J7): constraints = Lagrange multipliers "
                                    "(implicit only); penalty = stiff spring-dampers (any solver); minimal = one node "
                                    "shared by yoke and coupler (implicit, or conventional models); auto: constraints "
                                    "for implicit, penalty for explicit")
    penalty_stiffness_N_per_m: float = Field(default=2.0e11, gt=0, le=1e13, description="penalty joints: stiffness; "
                                             "the default makes them practically rigid like the paper's ADAMS joints "
                                             "(convergence study in docs/validation.md)")
    penalty_damping_N_s_per_m: float = Field(default=2.0e5, ge=0, description="penalty joints: damping "
                                             "(1e-6 x stiffness, as the contacts)")
    penalty_rotation_arm_m: float = Field(default=0.1, gt=0, le=10.0, description="penalty J7: rotational "
                                          "stiffness = translational stiffness x arm^2 (arm: about the coupler head "
                                          "half width) [m]")
    spectral_radius: float = Field(default=0.9, ge=0, le=1, description="generalized-alpha numerical damping")
    newton_relative_tolerance: float = Field(default=1e-6, gt=0, lt=1, description="implicit: Newton relative "
                                             "tolerance [-] (Exudyn's default is 1e-8; docs/validation.md, "
                                             "\"The Newton tolerance\")")
    newton_absolute_tolerance: float = Field(default=1e-10, gt=0, description="implicit: Newton absolute tolerance")
    modified_newton: bool = Field(default=True, description="implicit: reuse the Jacobian while Newton converges")
    jacobian: Literal["auto", "analytic", "numerical"] = Field(
        default="auto", description="implicit: 'numerical' differentiates the whole system (contacts with "
                                    "friction and user-function gears included); 'analytic' uses Exudyn's item "
                                    "jacobians; 'auto': the contact realization's choice for a detailed case "
                                    "(feature: analytic, general_contact: numerical), numerical otherwise")
    relative_tolerance: float = Field(default=1e-6, gt=0, lt=1, description="ode23/dopri5 step control")
    absolute_tolerance: float = Field(default=1e-8, gt=0, description="ode23/dopri5 step control")
    min_step_s: float = Field(default=1e-9, gt=0, description="smallest step of step-size control [s]")
    user_functions: Literal["python", "symbolic"] = Field(
        default="symbolic", description="draft gear and excitation user functions in Python or as Exudyn symbolic "
                                      "(compiled) expressions")
    threads: int = Field(default=1, ge=1, le=64, description="Exudyn solver threads (1: the models are small)")

    @model_validator(mode="after")
    def _family_matches(self):
        if self.family == "explicit" and self.method not in _EXPLICIT_METHODS:
            raise ValueError(f"method '{self.method}' is not explicit; explicit methods: {list(_EXPLICIT_METHODS)}")
        if self.family == "implicit" and self.method not in _IMPLICIT_METHODS:
            raise ValueError(f"method '{self.method}' is not implicit; implicit methods: {list(_IMPLICIT_METHODS)}")
        if self.family == "explicit" and self.joints == "constraints":
            raise ValueError("Exudyn's explicit solvers take no joints: use joints 'minimal' or 'auto'")
        if self.output_sample_s < self.step_s * (1 - 1e-9) and self.method not in ("ode23", "dopri5"):
            raise ValueError(f"output_sample_s ({self.output_sample_s}) must not be smaller than step_s ({self.step_s})")
        return self

    def joint_realization(self) -> str:
        if self.joints != "auto":
            return self.joints
        return "constraints" if self.family == "implicit" else "penalty"


class Conventional(_Strict):
    """How the conventional model is derived from the detailed one (section 3.2)."""

    mass_fraction: float = Field(gt=0, le=1, description="all masses scaled by this (paper: 5 %)")
    dead_zone_fraction_of_slack: float = Field(ge=0, le=1, description="dead zone of each draft gear as a fraction "
                                                                       "of the total free play (paper: half)")


class InitialState(_Strict):
    slack_position: float = Field(default=0.5, ge=0, le=1,
                                  description="0: couplers at full-draft contact, 1: full-buff contact")
    coupler_angular_velocity_rad_s: tuple[float, float] = Field(
        default=(0.0, 0.0), description="initial angular velocities of the left and right couplers about their "
                                        "yoke pins [rad/s] (detailed model)")


class Outputs(_Strict):
    """What a run writes and shows."""

    timeseries_format: Literal["npz", "csv", "mat", "netcdf"] = Field(
        default="npz", description="file format of the time series (results.TIMESERIES_FORMATS): numpy npz, CSV "
                                   "with units in the header, MATLAB mat, netCDF with units as attributes")
    node_states: bool = Field(default=True, description="store all body poses (needed by animate)")
    progress: bool = Field(default=True, description="show the progress of a run by simulated time")


class Limits(_Strict):
    """Plausibility bounds checked during a run: a run beyond them stops as failed, with its partial data.

    They catch a diverging integration (an unstable explicit step, an absurd law
    parameter) that would otherwise end as 'completed' with meaningless numbers.
    They are far outside any physical state of a coupler.
    """

    max_gear_deflection_m: float = Field(
        default=0.25, gt=0, le=10.0, description="largest draft gear deflection; AAR gears travel 83-150 mm, so "
                                                 "beyond 0.25 m the gear has gone through its stops [m]")
    max_speed_m_s: float = Field(
        default=50.0, gt=0, le=1e4, description="largest translational velocity of any body (impacts in the paper "
                                                "are about 2 m/s) [m/s]")
    max_angular_speed_rad_s: float = Field(
        default=500.0, gt=0, le=1e6, description="largest angular velocity of any body [rad/s]")
    max_energy_ratio: float = Field(
        default=10.0, gt=1, le=1e6, description="kinetic energy may not exceed this multiple of the initial "
                                                "kinetic energy plus the work put in by the excitation [-]")


class CaseConfig(_Strict):
    """One simulation case: coupling x model x load case x numerics."""

    case: str = Field(min_length=1, max_length=200, description="case name (used in file names and messages)")
    description: str = Field(default="", description="free text describing the case")
    coupling: str = Field(min_length=1, max_length=100, description="free label of the coupling (e.g. passenger, "
                          "freight); what differs between couplings follows from the data: the contour's features "
                          "(horn and wing pocket) and locking_spring.enabled")
    model: Literal["detailed", "conventional"] = Field(description="detailed: coupler and knuckle inertia, slacks "
                                                       "and contacts; conventional: locked couplers, 5 % masses, "
                                                       "slack as dead zone (paper section 3.2)")
    geometry: GeometrySpec = Field(description="contour file of the coupler heads and knuckles")
    bodies: Bodies = Field(description="masses and inertias of one coupling unit's bodies (paper Table 5)")
    slacks: Slacks = Field(description="design slacks (paper section 3.2.5)")
    contacts: Contacts = Field(description="contact pairs CF1-CF6: laws and realization")
    draft_gears: DraftGears = Field(description="the draft gears SF1 (left) and SF2 (right)")
    locking_spring: LockingSpring = Field(default_factory=LockingSpring, description="SF0 (freight)")
    conventional: Conventional = Field(description="how the conventional model derives from the detailed one")
    excitation: Excitation = Field(description="SF3, the force on the right housing")
    solver: Solver = Field(description="Exudyn solver and its settings")
    initial: InitialState = Field(default_factory=InitialState, description="initial state of the coupled pair")
    outputs: Outputs = Field(default_factory=Outputs, description="what a run writes and shows")
    limits: Limits = Field(default_factory=Limits, description="plausibility bounds checked during a run")

    _source_file: str = PrivateAttr(default="<dict>")
    _raw: dict = PrivateAttr(default_factory=dict)
    _provenance: dict = PrivateAttr(default_factory=dict)

    @field_validator("case")
    @classmethod
    def _case_name(cls, v: str) -> str:
        bad = set(v) & set('/\\:*?"<>|')
        if bad:
            raise ValueError(f"case name must be usable as a file name; remove {sorted(bad)}")
        return v

    @model_validator(mode="after")
    def _explicit_minimal(self):
        if self.model == "detailed" and self.solver.family == "explicit" and self.solver.joints == "minimal":
            raise ValueError("solver.joints 'minimal' cannot be used with explicit solvers for the detailed model: "
                             "Exudyn's explicit solvers eliminate the fixed lateral pin coordinate without its mass "
                             "coupling to the coupler rotation, which changes the dynamics; use 'penalty' or 'auto'")
        return self

    @model_validator(mode="after")
    def _locking_spring_body(self):
        if self.locking_spring.enabled and self.bodies.extra_body is None:
            raise ValueError("locking_spring.enabled needs bodies.extra_body (the ground-fixed body of J1/J0)")
        return self

    # -- convenience ---------------------------------------------------------------------------
    @property
    def source_file(self) -> str:
        return self._source_file

    @property
    def raw(self) -> dict:
        """The resolved (merged, overridden) document this config was validated from."""
        return copy.deepcopy(self._raw)

    def sha256(self) -> str:
        """Hash of the resolved configuration (canonical JSON of the validated model)."""
        text = json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def end_time_s(self) -> float:
        return self.excitation.end_time_s()

    def total_free_play_m(self) -> float:
        return total_free_play_m(self.slacks)

    def contour_path(self) -> Path:
        return _resolve_geometry_path(self.geometry.contour, self._source_file)

    def to_yaml(self) -> str:
        return yaml.safe_dump(self.model_dump(mode="json"), sort_keys=False)


def total_free_play_m(slacks: Slacks) -> float:
    """Longitudinal free travel of the coupled pair, :func:`exudyn_coupler.topology.free_play_m` of the slacks."""
    return free_play_m(slacks.d_lk_m, slacks.d_rk_m, slacks.d_lc_m, slacks.d_rc_m)
