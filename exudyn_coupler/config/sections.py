"""The sections of a case file (everything but ``contacts``, which :mod:`.contacts` builds from the realizations).

The schema holds no numbers of the paper: defaults here are numerical settings only; every physical
value comes from the YAML files in ``configs/``.
"""
from __future__ import annotations

from typing import Any, Literal

from pydantic import Field, model_validator

from ..documents.document import Strict
from .solvers import (EXPLICIT_METHODS, IMPLICIT_METHODS, MODIFIED_NEWTON_ITERATIONS, MODIFIED_NEWTON_ITERATIONS_HELP,
                      SOLVERS)

__all__ = ["BodySpec", "Bodies", "Slacks", "GeometrySpec", "DraftGearSpec", "DraftGears", "LockingSpring",
           "Excitation", "Solver", "Conventional", "InitialState", "Outputs", "Limits"]


class BodySpec(Strict):
    """Mass properties of one body of a coupling unit (Table 5 of the paper)."""

    mass_kg: float = Field(gt=0, description="mass of the body [kg]")
    inertia_zz_kg_m2: float | None = Field(
        default=None, gt=0,
        description="moment of inertia about the vertical axis through the centre of mass [kg m^2]; "
                    "null: computed from the contour as a uniform plate of the given mass")


class Bodies(Strict):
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


class Slacks(Strict):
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


class GeometrySpec(Strict):
    contour: str = Field(description="contour file in geometry/ (or a path relative to the config file)")


class DraftGearSpec(Strict):
    """A draft gear force element F_dg(x, xdot) (SF1 left, SF2 right); parameters depend on the model."""

    model: str = Field(description="registered draft gear law, see `exudyn-coupler schema` / draftgear.REGISTRY")
    parameters: dict[str, Any] = Field(default_factory=dict, description="the law's parameters (SI; see the "
                                       "law's entry in `exudyn-coupler schema`)")


class DraftGears(Strict):
    """Both units' draft gears."""

    left: DraftGearSpec = Field(description="SF1, the left (supported) unit's gear")
    right: DraftGearSpec = Field(description="SF2, the right (excited) unit's gear")


class LockingSpring(Strict):
    """SF0: half of the locking stiffness of both friction gears, in series with the left gear (freight)."""

    enabled: bool = Field(default=False, description="the left unit rests on the locking spring SF0 (freight)")
    stiffness_N_per_m: float = Field(default=50e6, gt=0, description="SF0 stiffness: half of the ~100 MN/m "
                                     "locking stiffness of a friction gear (paper 3.2.2) [N/m]")
    damping_N_s_per_m: float = Field(default=0.0, ge=0, description="SF0 damping [N s/m]")


class Excitation(Strict):
    """SF3: longitudinal force on the right draft gear housing (laws of exudyn_coupler.laws.excitation).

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
        """The spec of :func:`exudyn_coupler.laws.excitation.create_excitation` (``file`` still relative)."""
        keys = {"sine": ("amplitude_N", "frequency_hz", "cycles", "sign", "duration_s"),
                "ramp": ("ramp_start_N", "ramp_end_N", "ramp_hold_s", "duration_s"),
                "constant": ("amplitude_N", "sign", "duration_s"), "timeseries": ("file",)}[self.form]
        spec = {"form": self.form}
        spec.update({k: float(getattr(self, k)) if k == "sign" else getattr(self, k) for k in keys
                     if getattr(self, k) is not None})
        return spec


class Solver(Strict):
    """Exudyn solver and its settings."""

    family: Literal["implicit", "explicit"] = Field(description="Exudyn solver family")
    method: Literal[tuple(SOLVERS)] = Field(description="Exudyn time integrator (config.solvers.SOLVERS)")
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
    modified_newton_iterations: int = Field(default=MODIFIED_NEWTON_ITERATIONS, ge=1, le=100,
                                            description=MODIFIED_NEWTON_ITERATIONS_HELP)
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
    stateful_gears: Literal["return_mapping", "active_set"] = Field(
        default="return_mapping", description="how a gear with a sticking state (friction_wedge_locked) is solved "
        "within a step: 'return_mapping' evaluates the return mapping in every Newton iteration; 'active_set' "
        "(implicit only) holds its branch (lower curve, locked, upper curve) fixed within Newton and switches it "
        "after Newton, one branch at a time, solving the step again: the same law, and no Newton cycling between "
        "the locked and the sliding slopes on light bodies (docs/draftgears.md)")

    @model_validator(mode="after")
    def _family_matches(self):
        if self.family == "explicit" and self.method not in EXPLICIT_METHODS:
            raise ValueError(f"method '{self.method}' is not explicit; explicit methods: {list(EXPLICIT_METHODS)}")
        if self.family == "implicit" and self.method not in IMPLICIT_METHODS:
            raise ValueError(f"method '{self.method}' is not implicit; implicit methods: {list(IMPLICIT_METHODS)}")
        if self.family == "explicit" and self.stateful_gears == "active_set":
            raise ValueError("stateful_gears 'active_set' switches branches after Newton: implicit solvers only; "
                             "use 'return_mapping' with an explicit solver")
        if self.family == "explicit" and self.joints == "constraints":
            raise ValueError("Exudyn's explicit solvers take no joints: use joints 'minimal' or 'auto'")
        if self.output_sample_s < self.step_s * (1 - 1e-9) and self.method not in ("ode23", "dopri5"):
            raise ValueError(f"output_sample_s ({self.output_sample_s}) must not be smaller than step_s ({self.step_s})")
        return self

    def joint_realization(self) -> str:
        if self.joints != "auto":
            return self.joints
        return "constraints" if self.family == "implicit" else "penalty"


class Conventional(Strict):
    """How the conventional model is derived from the detailed one (section 3.2)."""

    mass_fraction: float = Field(gt=0, le=1, description="all masses scaled by this (paper: 5 %)")
    dead_zone_fraction_of_slack: float = Field(ge=0, le=1, description="dead zone of each draft gear as a fraction "
                                                                       "of the total free play (paper: half)")


class InitialState(Strict):
    slack_position: float = Field(default=0.5, ge=0, le=1,
                                  description="0: couplers at full-draft contact, 1: full-buff contact")
    coupler_angular_velocity_rad_s: tuple[float, float] = Field(
        default=(0.0, 0.0), description="initial angular velocities of the left and right couplers about their "
                                        "yoke pins [rad/s] (detailed model)")


class Outputs(Strict):
    """What a run writes and shows."""

    timeseries_format: Literal["npz", "npz_compressed", "csv", "mat", "netcdf"] = Field(
        default="npz", description="file format of the time series (results.TIMESERIES_FORMATS): numpy npz "
                                   "(stored: fast to write and read), npz_compressed (the same file deflated: about "
                                   "25 % smaller for the detailed cases, 60 times slower to write), CSV with units in "
                                   "the header, MATLAB mat, netCDF with units as attributes")
    node_states: bool = Field(default=True, description="store all body poses (needed by animate)")
    progress: bool = Field(default=True, description="show the progress of a run by simulated time")


class Limits(Strict):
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
