"""Train files: schema, loading (``extends``, ``--set``), validation and JSON Schema.

A train file describes a consist (vehicles from named vehicle types), the
couplings between neighbouring vehicles (one per position, from the front),
locomotives (tractive effort and dynamic brake against speed, a notch
schedule), the track profile, the automatic air brake and the solver.  Files
compose with ``extends`` and ``--set key.path=value`` exactly like case files
(:mod:`exudyn_coupler.config`); every error is a
:class:`~exudyn_coupler.errors.ConfigError` naming the file that set the
value, the key path and the value.

The schema holds no physical numbers: those live in ``configs/trains/*.yaml``
with their sources.  Conventions: x is the distance along the track in the
direction of travel, the front of the train first; a coupling force is
positive in tension (draft).
"""

from __future__ import annotations

from typing import Any, ClassVar, Literal

from pydantic import Field, field_validator, model_validator

from ..config.solvers import IMPLICIT_METHODS, MODIFIED_NEWTON_ITERATIONS, MODIFIED_NEWTON_ITERATIONS_HELP
from ..documents.document import Document, Strict, name_problem
from .checks import semantic_problems
from .schema_drive import NotchPower, NotchSteps, PowerLimitedBrake, ResistanceOptions, TonnageResistance
from .schema_track import CurveSpec, GradientTable, TrainOutputs

__all__ = ["TrainConfig", "GearSpec", "CouplingType", "VehicleType", "LocomotiveType"]


# ---------------------------------------------------------------------------------------------
# vehicles and locomotives
# ---------------------------------------------------------------------------------------------
class Davis(Strict):
    """Davis running resistance R = A + B |v| + C v^2 of one vehicle, opposing its motion."""

    A_N: float = Field(ge=0, description="speed-independent term A [N]")
    B_N_s_per_m: float = Field(default=0.0, ge=0, description="linear term B [N s/m]")
    C_N_s2_per_m2: float = Field(default=0.0, ge=0, description="quadratic (aerodynamic) term C [N s^2/m^2]")


class Curve(Strict):
    """A force against speed, linear between points, constant beyond them."""

    speed_m_s: list[float] = Field(min_length=1, description="speeds, strictly increasing, >= 0 [m/s]")
    force_N: list[float] = Field(min_length=1, description="forces at those speeds, >= 0 [N]")


class NotchPoint(Strict):
    time_s: float = Field(ge=0, description="time [s]")
    notch: float = Field(description="throttle notch (> 0 traction, < 0 dynamic brake, 0 idle); "
                                     "linear between points")


class LocomotiveType(Strict):
    """Traction equipment: a curve at full notch (notch n gives n/notches of it) or notch traction with a
    power limit; a dynamic brake curve (scaled likewise) or a dynamic brake by notch and speed."""

    notches: int = Field(default=8, gt=0, description="number of throttle (and dynamic brake) notches")
    tractive_effort: Curve | None = Field(default=None, description="tractive effort at full notch against speed")
    notch_power: NotchPower | None = Field(default=None, description="instead of tractive_effort: "
                                           "F = min((n/N) TE_max, (n/N)^2 P_max / v)")
    dynamic_brake: Curve | None = Field(default=None, description="dynamic brake force at full notch")
    dynamic_brake_power: PowerLimitedBrake | None = Field(default=None, description="instead of dynamic_brake: "
                                                          "dynamic brake by notch and speed with a power limit")
    traction_lag_s: float = Field(default=0.0, ge=0, description="first-order lag of the notch seen by the "
                                  "traction equipment [s] (0: none)")
    notch_rate_per_s: float | None = Field(default=None, gt=0, description="largest rate of change of the notch "
                                           "seen by the traction equipment [notches/s] (null: none)")


class VehicleType(Strict):
    """One kind of vehicle (a 1-D body)."""

    mass_kg: float = Field(gt=0, description="mass on rails [kg] (grade force, brake reference)")
    length_m: float = Field(gt=0, description="length over coupler faces [m]")
    rotating_mass_fraction: float = Field(default=0.0, ge=0, le=1.0,
                                          description="rotating-mass allowance: inertia = mass (1 + fraction)")
    davis: Davis | None = Field(default=None, description="running resistance (or davis_tonnage)")
    davis_tonnage: TonnageResistance | None = Field(default=None, description="running resistance in the "
                                                    "benchmark's tonnage form (needs axle_load_kg)")
    axle_load_kg: float | None = Field(default=None, gt=0, description="mass per axle [kg]")
    brake_force_N: float = Field(default=0.0, ge=0, description="air-brake retarding force at full "
                                 "(emergency) cylinder pressure [N]")
    locomotive: str | None = Field(default=None, description="name of a locomotive type, or null")


# ---------------------------------------------------------------------------------------------
# couplings
# ---------------------------------------------------------------------------------------------
class GearSpec(Strict):
    """A draft gear: a fitted draft gear file (as the case files use) or an inline law."""

    file: str | None = Field(default=None, description="draft gear file (configs/draftgear/NAME.yaml, or a path)")
    side: Literal["left", "right"] = Field(default="left", description="which gear of that file")
    model: str | None = Field(default=None, description="inline law name (instead of file)")
    parameters: dict[str, Any] | None = Field(default=None, description="inline law parameters")
    parameter_overrides: dict[str, Any] = Field(default_factory=dict,
                                                description="dotted parameter names set on top of the file")

    @model_validator(mode="after")
    def _one_source(self):
        if (self.file is None) == (self.model is None):
            raise ValueError("give either 'file' (a draft gear file) or 'model' with 'parameters'")
        return self


class Locking(Strict):
    """Lock-up of the gears: past the total gear travel a stiff spring acts in parallel."""

    travel_m: float = Field(gt=0, description="gear travel of ONE gear until it goes solid [m]")
    stiffness_N_per_m: float = Field(gt=0, description="stiffness after lock-up [N/m]")


class CouplingType(Strict):
    """A coupling between two vehicles.

    ``lumped`` (default): a pure force element from ``gear``, ``slack_m`` and
    ``locking``.  ``detailed``: the coupler pair of a case file (``case``), with
    the train's ``gear`` in place of the case's draft gears if given:
    yokes, couplers, knuckles, the contacts CF1-CF6 and both draft gears, with
    the car bodies as the gear housings; masses, gears, contour, slacks,
    contact laws and the solver step come from the case, as ``case_overrides``
    leave them (its excitation, support and locking spring are the rig's and are
    not used).
    """

    kind: Literal["lumped", "detailed"] = Field(default="lumped", description="lumped force element or "
                                                "the detailed coupler pair component")
    gear: str | list[str] | None = Field(default=None, description="gear name (both gears) or [front vehicle's "
                                         "gear, rear vehicle's]; required for lumped, optional for detailed "
                                         "(replaces the case's draft_gears)")
    buff_gear: str | list[str] | None = Field(default=None, description="lumped: the gear(s) acting in buff "
                                              "(compression), if other than 'gear' (draft/buff asymmetry)")
    connection: Literal["coupler", "drawbar"] | None = Field(default=None, description="lumped: what joins the "
                                                             "vehicles; a drawbar has no slack")
    slack_m: float = Field(default=0.0, ge=0, description="lumped: total free slack of the coupling (dead zone) [m]")
    preload_N: float = Field(default=0.0, ge=0, description="lumped: gear preload: the force at which the gears "
                             "start to deflect once the slack is taken up [N]")
    preload_ramp_m: float = Field(default=1.0e-3, gt=0, description="lumped: the preload builds up over this "
                                  "gear deflection [m] (numerical: a jump would stall Newton)")
    locking: Locking | None = None
    case: str | list[str] | None = Field(default=None, description="detailed: the case file of the coupler pair "
                                         "(configs/NAME.yaml or a path), or [front unit's case, rear unit's case] "
                                         "whose heads must mate")
    case_overrides: dict[str, Any] = Field(default_factory=dict, description="detailed: --set style overrides "
                                           "applied to the case file(s), e.g. {solver.step_s: 2.0e-5}; a nested "
                                           "mapping stands for its key paths ({solver: {step_s: 2.0e-5}})")

    @field_validator("case_overrides", mode="before")
    @classmethod
    def _key_paths(cls, value: Any) -> Any:
        """A nested mapping under a plain key stands for its key paths: a study's overrides arrive nested
        (``{solver: {step_s: ...}}``), and applied as given such a mapping would replace the case's whole
        ``solver`` section. A key path's own value is kept whole (``draft_gears.right: {model: ...}`` replaces
        that gear, as ``--set`` does). One path given both ways (``solver.step_s`` and ``solver: {step_s}``,
        e.g. by two train files) is an error: which one was meant cannot be told."""
        if not isinstance(value, dict) or not value:
            return value
        out: dict = {}

        def walk(prefix: str, mapping: dict) -> None:
            for k, v in mapping.items():
                if not isinstance(k, str) or not k:
                    raise ValueError(f"keys are key paths (strings), got {k!r}")
                path = f"{prefix}.{k}" if prefix else k
                if "." not in k and isinstance(v, dict) and v:
                    walk(path, v)
                elif path in out:
                    raise ValueError(f"'{path}' is given twice, as a key path and nested under "
                                     f"'{path.split('.')[0]}' ({out[path]!r} and {v!r}); give it once")
                else:
                    out[path] = v

        walk("", value)
        return out

    def cases(self) -> list[str]:
        """[front unit's case, rear unit's case] of a detailed coupling ([] for lumped)."""
        if self.case is None:
            return []
        return [self.case, self.case] if isinstance(self.case, str) else list(self.case)


class Couplings(Strict):
    default: str = Field(description="coupling type used at every position not listed in 'positions'")
    positions: dict[int, str] = Field(default_factory=dict, description="position n (the connection behind "
                                      "vehicle n, from 1) -> coupling type")
    count: int | None = Field(default=None, ge=0, description="optional check: number of couplings")


class ConsistEntry(Strict):
    type: str = Field(description="vehicle type name")
    count: int = Field(default=1, gt=0)
    groups_of: int | None = Field(default=None, ge=2, description="the vehicles of this entry run in groups of "
                                  "this many (e.g. 2: wagon pairs); count must divide into them")
    within_group: str | None = Field(default=None, description="coupling type joining the vehicles inside a group "
                                     "(e.g. a drawbar); the groups join each other by the default")
    command_delay_s: float = Field(default=0.0, ge=0, description="locomotives of this entry follow the lead's "
                                   "notch commands this much later (remote / distributed power units) [s]")


# ---------------------------------------------------------------------------------------------
# track, brakes, initial state, solver
# ---------------------------------------------------------------------------------------------
class Segment(Strict):
    start_m: float = Field(description="track position where the segment starts [m]")
    grade: float = Field(default=0.0, ge=-0.1, le=0.1, description="rise over run [-], > 0 uphill")
    radius_m: float | None = Field(default=None, gt=0, description="curve radius [m]; null: straight")


class Track(Strict):
    front_position_m: float = Field(default=0.0, description="track position of the train's front at t = 0 [m]")
    segments: list[Segment] = Field(default_factory=lambda: [Segment(start_m=-1.0e9)],
                                    description="segments, start_m strictly increasing; the first "
                                                "extends backwards, the last forwards")
    curve_resistance_N_per_kg_m: float = Field(default=0.0, ge=0, description="curving resistance = mass * "
                                               "this / radius [N]")
    gradient: GradientTable | None = Field(default=None, description="gradient step table (instead of grades "
                                           "in segments)")
    grade_evaluation: Literal["length", "centre"] = Field(
        default="length", description="length: the grade force takes the mean gradient under the vehicle (the "
        "elevation difference of its ends over its length: continuous); centre: the gradient at its centre")
    curves: list[CurveSpec] = Field(default_factory=list, description="curves with transitions, in track order "
                                    "(instead of radii in segments)")
    gravity_m_s2: float = Field(default=9.81, gt=0)


class BrakePoint(Strict):
    time_s: float = Field(ge=0, description="time the brake valve commands the level [s]")
    level: float = Field(ge=0, le=1, description="fraction of the full brake force")


class AirBrake(Strict):
    propagation_speed_m_s: float = Field(gt=0, description="brake pipe signal speed [m/s]")
    build_up_s: float = Field(gt=0, description="cylinder build-up time from 0 to full [s]")
    valve_position_m: float = Field(default=0.0, ge=0, description="distance of the brake valve behind "
                                    "the front of the train [m]")
    schedule: list[BrakePoint] = Field(default_factory=list)


class Initial(Strict):
    speed_m_s: float = Field(default=0.0, description="common initial speed [m/s]")
    slack: Literal["bunched", "stretched", "centered"] = Field(
        default="centered", description="where every coupling sits in its slack at t = 0")


class TrainSolver(Strict):
    method: Literal[IMPLICIT_METHODS] = Field(default="generalized_alpha", description="Exudyn's implicit "
                                              "integrator (config.solvers.SOLVERS)")
    step_s: float = Field(gt=0, description="time step [s]")
    end_time_s: float = Field(gt=0)
    spectral_radius: float = Field(default=0.8, ge=0, le=1, description="generalized-alpha rho_inf")
    output_sample_s: float = Field(gt=0, description="sensor sampling period [s]")
    user_functions: Literal["symbolic", "python"] = "symbolic"
    newton_relative_tolerance: float = Field(default=1e-8, gt=0)
    modified_newton: bool = Field(default=True, description="keep the Jacobian while Newton converges "
                                  "(Exudyn's modified Newton)")
    modified_newton_iterations: int = Field(default=MODIFIED_NEWTON_ITERATIONS, ge=1, le=100,
                                            description=MODIFIED_NEWTON_ITERATIONS_HELP)
    velocity_regularization_m_s: float = Field(default=0.01, gt=0, description="standing_friction: regularized: "
                                               "resistance and brake forces use tanh(v / this) for sgn(v)")
    standing_friction: Literal["stick", "regularized"] = Field(
        default="stick", description="stick: speed-independent resistance, curving and brake forces hold a "
        "standing vehicle up to their limit (a sticking state); regularized: tanh(v / "
        "velocity_regularization_m_s) in place of sgn(v), a damper on every standing vehicle")
    stick_creep_m: float = Field(default=1.0e-4, gt=0, description="stick: a vehicle held at its full standing "
                                 "friction yields this much (the sticking state's stiffness is limit / creep)")
    lumped_forces: Literal["auto", "compiled", "items"] = Field(
        default="auto", description="exudyn engine: how the vehicle forces and lumped couplings are evaluated. "
        "compiled: all of them in one compiled object (the chain engine's equations, analytic tridiagonal "
        "Jacobian; gears tabulated_friction, linear, friction_wedge); items: one Exudyn user-function element "
        "each (any gear law); auto: compiled where the gears allow it and solver.user_functions is symbolic")
    engine: Literal["exudyn", "chain"] = Field(
        default="exudyn", description="exudyn: Exudyn's solver on per-vehicle force elements (any coupling and "
        "gear law, detailed couplings); chain: the compiled lumped-chain integrator (generalized-alpha, same "
        "equations; lumped couplings with the gear laws tabulated_friction, linear and friction_wedge), for long "
        "trains and runs")


class TrainConfig(Document):
    """A whole train file."""

    name: str
    description: str = ""
    vehicle_types: dict[str, VehicleType]
    locomotive_types: dict[str, LocomotiveType] = Field(default_factory=dict)
    gears: dict[str, GearSpec] = Field(default_factory=dict)
    coupling_types: dict[str, CouplingType]
    consist: list[ConsistEntry] = Field(min_length=1)
    couplings: Couplings
    notch_schedule: list[NotchPoint] = Field(default_factory=list)
    notch_steps: NotchSteps | None = Field(default=None, description="instead of notch_schedule: a control "
                                           "table, each notch held until the next row")
    resistance: ResistanceOptions = Field(default_factory=ResistanceOptions)
    track: Track = Field(default_factory=Track)
    air_brake: AirBrake | None = None
    initial: Initial = Field(default_factory=Initial)
    solver: TrainSolver
    outputs: TrainOutputs = Field(default_factory=TrainOutputs, description="what a run writes and shows (as in "
                                  "case files) and the reporting positions")

    kind: ClassVar[str] = "train"
    label: ClassVar[str] = "train file"

    @field_validator("name")
    @classmethod
    def _train_name(cls, v: str) -> str:
        problem = name_problem(v) if v else "the name must not be empty"
        if problem:
            raise ValueError(problem)
        return v

    # -- derived ---------------------------------------------------------------------------------
    def vehicles(self) -> list[str]:
        """Vehicle type name of every vehicle, from the front."""
        return [e.type for e in self.consist for _ in range(e.count)]

    def coupling_names(self) -> list[str]:
        """Coupling type name of every connection, from the front (index 0: position 1, behind vehicle 1).

        An explicit ``couplings.positions`` entry wins over a consist entry's ``within_group``
        pattern, which wins over ``couplings.default``.
        """
        names = [self.couplings.default] * (len(self.vehicles()) - 1)
        first = 0
        for e in self.consist:
            if e.groups_of and e.within_group:
                for k in range(e.count - 1):
                    if (k + 1) % e.groups_of:
                        names[first + k] = e.within_group
            first += e.count
        for pos, name in self.couplings.positions.items():
            if 1 <= pos <= len(names):
                names[pos - 1] = name
        return names

    def command_delays_s(self) -> list[float]:
        """Notch command delay of every vehicle, from the front."""
        return [e.command_delay_s for e in self.consist for _ in range(e.count)]

    def problems(self) -> list:
        """Everything the schema cannot check (cross references, counts, tables, gear parameters)."""
        return semantic_problems(self)
