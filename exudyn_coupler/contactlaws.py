"""Contact laws of the coupler contacts CF1-CF6: normal force F_n(delta, delta_dot) and friction.

Pure functions written once against :class:`~exudyn_coupler.draftgear.Ops`, like the draft
gear laws, so that each law runs on numpy arrays (:meth:`NormalContactLaw.__call__`), on
Python floats (:meth:`NormalContactLaw.scalar`) and as ``exudyn.symbolic`` expressions
(pass ``make_symbolic_ops(exudyn.symbolic)``). No Exudyn import here.

Conventions (SI units)
----------------------
delta : penetration [m]; delta > 0 when the contours overlap.
delta_dot : penetration rate [m/s]; > 0 while approaching (compression).
F_n : normal force [N], >= 0 (repulsive). Every normal law is exactly zero for
    delta <= 0 and is clipped at zero (a contact never pulls).
Friction: slip velocity v [m/s] of the body the force acts on, relative to the other
    body; the returned tangential force opposes v.

Laws: :data:`NORMAL_LAWS` ``linear``, ``impact`` (ADAMS IMPACT, the paper's),
``hunt_crossley`` and ``flores`` (restitution-based, chi fixed at a reference velocity),
``restitution`` (chi from the impact velocity of each contact); :data:`FRICTION_LAWS`
``coulomb`` (regularized, one coefficient: the shipped default) and ``static_dynamic`` (the paper's). Power laws are written k delta_ref (delta/delta_ref)^e, so the
stiffness k [N/m] keeps its unit for any exponent. Each normal law predicts the
restitution of a free two-body impact without time integration
(:func:`impact_energy_loss`). Formulas, sources and checks: docs/contact_laws.md.
"""

from __future__ import annotations

import abc
import math
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import numpy as np

from .draftgear import NUMPY_OPS, Ops, ParameterSpec
from .draftgear import DraftGearLaw, _closest  # kept importable here
from .ops import pow_abs as _pow_abs
from .errors import ParameterError, Problem
# the friction laws, the law base and the registry helpers moved to contact_friction (module size)
from .contact_friction import (
    FRICTION_LAWS, CoulombFriction, FrictionLaw, StaticDynamicFriction, _create, _Law, _register, adams_step,
    create_friction_law, register_friction_law)

__all__ = [
    "adams_step", "NormalContactLaw", "NORMAL_LAWS", "register_normal_law", "create_normal_law",
    "LinearContactLaw", "ImpactLaw", "HuntCrossleyLaw", "FloresLaw", "RestitutionLaw", "hunt_crossley_restitution",
    "restitution_damping_factor",
    "hunt_crossley_chi", "ImpactEnergy", "impact_energy_loss", "FrictionLaw", "FRICTION_LAWS",
    "register_friction_law", "create_friction_law", "StaticDynamicFriction", "CoulombFriction",
]

#: the paper's stiffness of coupler components, section 3.2.3 [N/m]
PAPER_STIFFNESS_N_PER_M = 2.0e9
#: the paper's damping, "0.0001 % of stiffness", section 3.2.3 [N s/m]
PAPER_DAMPING_N_S_PER_M = 2.0e9 * 1.0e-6
#: reference penetration of the power laws: 1 mm, ADAMS's default length unit, in which
#: k = 2e9 N/m = 2e6 N/mm gives F = 2e6 N * (delta / 1 mm)^e
REFERENCE_PENETRATION_M = 1.0e-3

# Names importable from this module before the friction laws, the law base and the registry helpers
# moved to exudyn_coupler.contact_friction, kept importable from here (the public ones are in __all__).
_KEPT_IMPORTABLE = (DraftGearLaw, _closest, ParameterError, Problem)


# --------------------------------------------------------------------------------------
# base class and registry of the normal laws
# --------------------------------------------------------------------------------------
class NormalContactLaw(_Law, abc.ABC):
    """A normal contact law F_n(delta, delta_dot) [N] with declared, validated parameters.

    Parameters
    ----------
    parameters : Mapping, optional
        Parameter values by name; missing ones take their defaults. Unknown names,
        non-numbers and values out of bounds raise :class:`ParameterError` naming the
        parameter, its unit and the bound.
    """

    @abc.abstractmethod
    def force(self, delta: Any, delta_dot: Any, ops: Ops = NUMPY_OPS) -> Any:
        """Normal force [N] at penetration ``delta`` [m] and rate ``delta_dot`` [m/s]."""

    def restitution(self, v0: float, mass_kg: float) -> float:
        """Predicted coefficient of restitution of a free impact at approach speed v0.

        Parameters
        ----------
        v0 : float
            Relative normal velocity at first contact [m/s], > 0.
        mass_kg : float
            Effective mass m1 m2 / (m1 + m2) of the two bodies [kg].
        """
        raise NotImplementedError(f"contact law '{self.name}' predicts no restitution")


NORMAL_LAWS: dict[str, type[NormalContactLaw]] = {}
"""Registered normal contact laws by name (the ``contacts.law`` key of a config)."""

def register_normal_law(cls: type[NormalContactLaw]) -> type[NormalContactLaw]:
    """Class decorator adding a law to :data:`NORMAL_LAWS` under ``cls.name``."""
    return _register(NORMAL_LAWS, "normal contact law", cls)


def create_normal_law(name: str, parameters: Mapping[str, Any] | None = None) -> NormalContactLaw:
    """Instantiate the registered normal contact law ``name`` (unknown names list the closest)."""
    return _create(NORMAL_LAWS, "normal contact law", name, parameters)


def _in_contact(ops: Ops, delta: Any, force: Any) -> Any:
    """max(force, 0) where delta > 0, exactly 0 elsewhere."""
    return ops.where(delta > 0, ops.maximum(force, 0.0), 0.0)


def _check_impact_inputs(v0: float, mass_kg: float) -> None:
    if not (math.isfinite(v0) and v0 > 0.0):
        raise ValueError(f"impact velocity v0 must be a finite number > 0 m/s (got {v0!r})")
    if not (math.isfinite(mass_kg) and mass_kg > 0.0):
        raise ValueError(f"effective mass must be a finite number > 0 kg (got {mass_kg!r})")


_STIFFNESS = ParameterSpec("stiffness_N_per_m", "N/m", "contact stiffness k per contact pair "
                           "(paper 3.2.3: 2e9 N/m)", default=PAPER_STIFFNESS_N_PER_M, lower=0.0,
                           lower_exclusive=True)
_REF_DEPTH = ParameterSpec("reference_penetration_m", "m", "penetration delta_ref at which the power "
                           "law has the secant stiffness k (1 mm: ADAMS's default length unit)",
                           default=REFERENCE_PENETRATION_M, lower=0.0, lower_exclusive=True)


# --------------------------------------------------------------------------------------
# normal laws
# --------------------------------------------------------------------------------------
@register_normal_law
class LinearContactLaw(NormalContactLaw):
    """Linear spring-damper F_n = max(0, k delta + d delta_dot) for delta > 0.

    The reference (GeneralContact) realization's law. Defaults: the paper's 2e9 N/m and
    "0.0001 % of stiffness" damping, 2e3 N s/m (section 3.2.3).
    """

    name: ClassVar[str] = "linear"
    equation: ClassVar[str] = "k delta + d delta_dot, clipped at 0 (paper 3.2.3 values)"
    parameter_specs: ClassVar[tuple[ParameterSpec, ...]] = (
        _STIFFNESS,
        ParameterSpec("damping_N_s_per_m", "N s/m", "viscous damping d (paper: 0.0001 % of k)",
                      default=PAPER_DAMPING_N_S_PER_M, lower=0.0),
    )

    def force(self, delta: Any, delta_dot: Any, ops: Ops = NUMPY_OPS) -> Any:
        """F_n [N]."""
        k, d = self.p["stiffness_N_per_m"], self.p["damping_N_s_per_m"]
        return _in_contact(ops, delta, k * delta + d * delta_dot)

    def restitution(self, v0: float, mass_kg: float) -> float:
        """Exact restitution of the clipped linear law (independent of v0).

        With zeta = d / (2 sqrt(k m)), omega_d = omega_n sqrt(1 - zeta^2), the bodies
        separate when k delta + d delta_dot = 0, at omega_d t_s = pi - atan2(B, A),
        A = 1 - 2 zeta^2, B = 2 zeta sqrt(1 - zeta^2); then
        e = exp(-zeta omega_n t_s) |cos(omega_d t_s) - zeta/sqrt(1 - zeta^2) sin(omega_d t_s)|.
        """
        _check_impact_inputs(v0, mass_kg)
        k, d = self.p["stiffness_N_per_m"], self.p["damping_N_s_per_m"]
        zeta = d / (2.0 * math.sqrt(k * mass_kg))
        if zeta >= 1.0:
            raise ValueError(f"damping ratio {zeta:.3g} >= 1: the linear law is overdamped")
        root = math.sqrt(1.0 - zeta * zeta)
        theta = math.pi - math.atan2(2.0 * zeta * root, 1.0 - 2.0 * zeta * zeta)
        return math.exp(-zeta * theta / root) * abs(math.cos(theta) - zeta / root * math.sin(theta))


class _PowerLaw(NormalContactLaw):
    """Shared k delta_ref (delta/delta_ref)^e of the power laws."""

    _exponent_key: ClassVar[str] = "exponent"

    def _prepare(self) -> None:
        self._k_ref = self.p["stiffness_N_per_m"] * self.p["reference_penetration_m"]
        self._inv_ref = 1.0 / self.p["reference_penetration_m"]
        self._e = self.p[self._exponent_key]

    def elastic_force(self, delta: Any, ops: Ops = NUMPY_OPS) -> Any:
        """k delta_ref (max(delta, 0)/delta_ref)^e [N] (base capped, never overflows)."""
        return self._k_ref * _pow_abs(ops, ops.maximum(delta, 0.0) * self._inv_ref, self._e)

    def _max_penetration(self, v0: float, mass_kg: float) -> float:
        """Penetration at which the undamped law stores 1/2 m v0^2 [m]."""
        e = self._e
        return (0.5 * mass_kg * v0 * v0 * (e + 1.0) / self._k_ref) ** (1.0 / (e + 1.0)) \
            / self._inv_ref ** (e / (e + 1.0))


@register_normal_law
class ImpactLaw(_PowerLaw):
    """The ADAMS IMPACT function used by the paper (section 3.2.3)::

        F_n = max(0, k delta_ref (delta/delta_ref)^e + STEP(delta, 0, 0, d_max, c_max) delta_dot)

    The damping coefficient grows from 0 at first contact to c_max at delta = d_max
    (cubic STEP, :func:`adams_step`), so the force is continuous at contact.
    Defaults: k = 2e9 N/m and c_max = 0.0001 % of k (paper 3.2.3); e = 2.2, the MSC Adams
    default exponent for steel parts; d_max = 0.01 mm, "a reasonable value" by the Adams/Solver
    CONTACT statement (the paper's ref [62] values are not available to us; docs/contact_laws.md).
    """

    name: ClassVar[str] = "impact"
    equation: ClassVar[str] = "ADAMS IMPACT: k delta^e + STEP(delta, 0, 0, d_max, c_max) delta_dot"
    parameter_specs: ClassVar[tuple[ParameterSpec, ...]] = (
        _STIFFNESS,
        ParameterSpec("exponent", "-", "force exponent e (MSC Adams default 2.2; Hertz 1.5)",
                      default=2.2, lower=1.0, upper=4.0),
        ParameterSpec("max_damping_N_s_per_m", "N s/m", "full damping c_max (paper: 0.0001 % of k)",
                      default=PAPER_DAMPING_N_S_PER_M, lower=0.0),
        ParameterSpec("damping_depth_m", "m", "penetration d_max of full damping (0.01 mm: Adams/Solver "
                      "CONTACT, docs/contact_laws.md)", default=1.0e-5, lower=0.0, upper=0.01, lower_exclusive=True),
        _REF_DEPTH,
    )

    def damping_coefficient(self, delta: Any, ops: Ops = NUMPY_OPS) -> Any:
        """STEP(delta, 0, 0, d_max, c_max) [N s/m]."""
        return adams_step(ops, delta, 0.0, 0.0, self.p["damping_depth_m"], self.p["max_damping_N_s_per_m"])

    def force(self, delta: Any, delta_dot: Any, ops: Ops = NUMPY_OPS) -> Any:
        """F_n [N]."""
        f = self.elastic_force(delta, ops) + self.damping_coefficient(delta, ops) * delta_dot
        return _in_contact(ops, delta, f)

    def _damping_work(self, v: float, mass_kg: float, nodes: tuple) -> float:
        """Work of the damping over one half of an undamped impact at speed v [J].

        Along the undamped path the speed is u(delta) = sqrt(v^2 - 2 U(delta)/m), U the
        elastic energy; the work is integral_0^delta_max c(delta) u(delta) d delta,
        with delta = delta_max (1 - s^2) to remove the square-root singularity.
        """
        s, w = nodes
        d_m = self._max_penetration(v, mass_kg)
        delta = d_m * (1.0 - s * s)
        energy = self._k_ref / self._inv_ref / (self._e + 1.0) * (delta * self._inv_ref) ** (self._e + 1.0)
        u = np.sqrt(np.maximum(v * v - 2.0 * energy / mass_kg, 0.0))
        return float(np.sum(w * self.damping_coefficient(delta) * u * 2.0 * d_m * s))

    def restitution(self, v0: float, mass_kg: float, n_points: int = 400) -> float:
        """Restitution from the energy the damping dissipates (small-dissipation estimate).

        The approach is taken as the undamped path at speed v0 and the rebound as the
        undamped path at the rebound speed e v0, so e solves
        m v0^2 (1 - e^2) / 2 = W(v0) + W(e v0) (:meth:`_damping_work`, fixed point).
        Neglected terms are of second order in the dissipation: the error stays below
        (1 - e)^2 (tests/unit/test_contactlaws.py, e = 0.72-0.98, v0 = 0.5-5 m/s).
        """
        _check_impact_inputs(v0, mass_kg)
        s, w = np.polynomial.legendre.leggauss(n_points)
        nodes = (0.5 * (s + 1.0), 0.5 * w)
        kinetic = 0.5 * mass_kg * v0 * v0
        approach = self._damping_work(v0, mass_kg, nodes)
        e = math.sqrt(max(1.0 - approach / kinetic, 0.0))
        for _ in range(200):
            e_new = math.sqrt(max(1.0 - (approach + self._damping_work(e * v0, mass_kg, nodes)) / kinetic, 0.0))
            if abs(e_new - e) < 1e-14:
                break
            e = e_new
        return e_new


# --- restitution-based laws (Hunt-Crossley form) ----------------------------------------
def _g(u: float) -> float:
    """u - ln(1 + u): the first integral of the Hunt-Crossley impact in chi-scaled speed."""
    return u - math.log1p(u)


def _bisect(f, lo: float, hi: float, iterations: int = 200) -> float:
    """Root of f on [lo, hi], f(lo) and f(hi) of opposite signs (pure Python)."""
    f_lo = f(lo)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        f_mid = f(mid)
        if (f_mid > 0.0) == (f_lo > 0.0):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
        if hi - lo <= 1e-15 * max(abs(hi), 1e-300):
            break
    return 0.5 * (lo + hi)


def hunt_crossley_restitution(chi_v0: float) -> float:
    """Exact restitution of F = k delta^n (1 + chi delta_dot) for chi * v0 = ``chi_v0``.

    From m v dv/d(delta) = -k delta^n (1 + chi v), the rebound speed w satisfies
    g(chi v0) = g(-chi w) with g(u) = u - ln(1 + u), whatever m, k and n: the
    restitution e = w / v0 depends on chi v0 only.
    """
    if chi_v0 <= 0.0:
        return 1.0
    target = _g(chi_v0)
    # h(w) = g(-w) = -w - ln(1 - w) rises from 0 to infinity on (0, 1)
    w = _bisect(lambda x: -x - math.log1p(-x) - target, 0.0, 1.0 - 1e-16)
    return min(w / chi_v0, 1.0)


def hunt_crossley_chi(restitution: float, v_ref: float) -> float:
    """The chi [s/m] for which :func:`hunt_crossley_restitution` gives ``restitution`` at v_ref."""
    c = restitution
    if c >= 1.0:
        return 0.0
    # F(u) = g(u) - g(-c u) > 0 for small u, -> -inf as u -> 1/c
    u = _bisect(lambda x: _g(x) - (-c * x - math.log1p(-c * x)), 1e-12, (1.0 - 1e-15) / c)
    return u / v_ref


_RESTITUTION_SPECS = (
    _STIFFNESS,
    ParameterSpec("exponent", "-", "force exponent n (Hertz: 1.5)", default=1.5, lower=1.0, upper=4.0),
    ParameterSpec("restitution_coefficient", "-", "coefficient of restitution c_r at the "
                  "reference impact velocity", lower=0.0, upper=1.0, lower_exclusive=True),
    ParameterSpec("reference_velocity_m_s", "m/s", "impact velocity v_ref at which the restitution "
                  "is c_r (1 m/s: within the 0.5-5 m/s of the coupler impacts)", default=1.0,
                  lower=0.0, lower_exclusive=True),
    _REF_DEPTH,
)


class _RestitutionLaw(_PowerLaw):
    """F_n = max(0, k delta_ref (delta/delta_ref)^n (1 + chi delta_dot)); subclasses set chi."""

    parameter_specs: ClassVar[tuple[ParameterSpec, ...]] = _RESTITUTION_SPECS

    @staticmethod
    @abc.abstractmethod
    def damping_factor(restitution: float, v_ref: float) -> float:
        """chi [s/m] from c_r and v_ref."""

    def _prepare(self) -> None:
        super()._prepare()
        self.chi_s_per_m = self.damping_factor(self.p["restitution_coefficient"],
                                               self.p["reference_velocity_m_s"])

    def force(self, delta: Any, delta_dot: Any, ops: Ops = NUMPY_OPS) -> Any:
        """F_n [N]."""
        return _in_contact(ops, delta, self.elastic_force(delta, ops) * (1.0 + self.chi_s_per_m * delta_dot))

    def restitution(self, v0: float, mass_kg: float) -> float:
        """Exact restitution at v0 (:func:`hunt_crossley_restitution`); independent of mass_kg."""
        _check_impact_inputs(v0, mass_kg)
        return hunt_crossley_restitution(self.chi_s_per_m * v0)


@register_normal_law
class HuntCrossleyLaw(_RestitutionLaw):
    """Hunt-Crossley force with chi chosen so that the restitution at v_ref is exactly c_r.

    F_n = k delta_ref (delta/delta_ref)^n (1 + chi delta_dot). The restitution of this
    form depends only on chi v0 (:func:`hunt_crossley_restitution`), not on mass,
    stiffness or exponent, so chi needs no impact velocity at run time: it is fixed
    once from (c_r, v_ref) by :func:`hunt_crossley_chi`. Restitution then falls with
    impact velocity (about 1 - (2/3) chi v0 for small chi v0), as measured for metals
    (Hunt & Crossley 1975 built the law on that observation). For c_r -> 1,
    chi -> 3(1 - c_r)/(2 v_ref), Hunt & Crossley's own factor.
    """

    name: ClassVar[str] = "hunt_crossley"
    equation: ClassVar[str] = "k delta^n (1 + chi delta_dot), chi exact for c_r at v_ref"

    @staticmethod
    def damping_factor(restitution: float, v_ref: float) -> float:
        """Exact chi [s/m]."""
        return hunt_crossley_chi(restitution, v_ref)


@register_normal_law
class FloresLaw(_RestitutionLaw):
    """Flores et al. (2011) damping factor chi = 8 (1 - c_r) / (5 c_r v_ref) in the same force.

    Flores, Machado, Silva & Martins, Multibody Syst Dyn 25 (2011) 357-375. Their closed
    form is approximate: :meth:`restitution` gives the exact value this chi produces.
    """

    name: ClassVar[str] = "flores"
    equation: ClassVar[str] = "k delta^n (1 + chi delta_dot), chi = 8(1 - c_r)/(5 c_r v_ref) (Flores 2011)"

    @staticmethod
    def damping_factor(restitution: float, v_ref: float) -> float:
        """Flores et al.'s chi [s/m]."""
        return 8.0 * (1.0 - restitution) / (5.0 * restitution * v_ref)


def restitution_damping_factor(restitution: float) -> float:
    """Dimensionless damping factor chi_hat(c_r) = chi v_i of the ``restitution`` law.

    The pair of closed forms that Exudyn's contact objects call impact model 2 ("mixed
    Gonthier et al. / Carvalho-Martins"): 3 (1 - c)(11 - c) / (2 (1 + 9 c)) for c > 1/3 and
    (1 - c^2)/c below; they meet at c = 1/3 (value 8/3).  Checked against the exact
    :func:`hunt_crossley_chi` in tests/unit/test_contactlaws.py.
    """
    c = restitution
    if c > 1.0 / 3.0:
        return 1.5 * (1.0 - c) * (11.0 - c) / (1.0 + 9.0 * c)
    return (1.0 - c * c) / c


@register_normal_law
class RestitutionLaw(_PowerLaw):
    """Hunt-Crossley force whose damping follows the impact velocity: every impact has restitution c_r.

    F_n = max(0, k delta_ref (delta/delta_ref)^n (1 + chi_hat(c_r) delta_dot / v_i)) with
    v_i = max(v_min, impact velocity), the normal approach speed when the contact closed
    (:func:`restitution_damping_factor`).  Since the restitution of this form depends only
    on chi v0 (:func:`hunt_crossley_restitution`) and here chi v0 = chi_hat(c_r) whenever
    v0 >= v_min, every impact above v_min rebounds with nearly the restitution c_r (exact value:
    :meth:`restitution`; within 2e-4 of c_r for c_r >= 0.5, docs/contact_laws.md); slower ones lose less.  The contact
    needs the impact velocity as a state: the ``feature`` realization has it (Exudyn's
    ``ObjectContactSphereTriangle``, impact model 2, records it per contact point), a bare
    F(delta, delta_dot) does not, so :meth:`force` takes it as an argument and, without it,
    uses v_min (a contact that closed slowly or was closed at the start).
    The default exponent 1 keeps the paper's linear stiffness per pair (2e9 N/m).
    """

    name: ClassVar[str] = "restitution"
    equation: ClassVar[str] = "k delta^n (1 + chi_hat(c_r) delta_dot / max(v_min, v_impact))"
    parameter_specs: ClassVar[tuple[ParameterSpec, ...]] = (
        _STIFFNESS,
        ParameterSpec("exponent", "-", "force exponent n (1: the paper's linear stiffness per pair; "
                      "Hertz: 1.5)", default=1.0, lower=1.0, upper=4.0),
        ParameterSpec("restitution_coefficient", "-", "coefficient of restitution c_r of every impact "
                      "faster than v_min", lower=0.05, upper=1.0),
        ParameterSpec("minimum_impact_velocity_m_s", "m/s", "v_min, lower bound of the impact velocity "
                      "in the damping (0.5 m/s: the low end of the coupler impacts, issue 11)",
                      default=0.5, lower=0.0, lower_exclusive=True),
        _REF_DEPTH,
    )

    def _prepare(self) -> None:
        super()._prepare()
        self.chi_hat = restitution_damping_factor(self.p["restitution_coefficient"])

    def force(self, delta: Any, delta_dot: Any, ops: Ops = NUMPY_OPS, impact_velocity: float | None = None) -> Any:
        """F_n [N]; ``impact_velocity`` [m/s] of the current contact (None: v_min)."""
        v_i = self.p["minimum_impact_velocity_m_s"]
        if impact_velocity is not None:
            v_i = max(v_i, float(impact_velocity))
        return _in_contact(ops, delta, self.elastic_force(delta, ops) * (1.0 + (self.chi_hat / v_i) * delta_dot))

    def restitution(self, v0: float, mass_kg: float) -> float:
        """Exact restitution of an impact at v0 (:func:`hunt_crossley_restitution`); independent of mass."""
        _check_impact_inputs(v0, mass_kg)
        return hunt_crossley_restitution(self.chi_hat * v0 / max(v0, self.p["minimum_impact_velocity_m_s"]))


# --------------------------------------------------------------------------------------
# single two-body impact
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ImpactEnergy:
    """Prediction for a free central impact of two point masses.

    Attributes
    ----------
    restitution : float
        Coefficient of restitution e [-].
    kinetic_energy_J : float
        Kinetic energy of the relative motion before impact, m* v0^2 / 2 [J].
    dissipated_J : float
        Energy lost in the impact, m* v0^2 (1 - e^2) / 2 [J].
    effective_mass_kg : float
        m* = m1 m2 / (m1 + m2) [kg].
    """

    restitution: float
    kinetic_energy_J: float
    dissipated_J: float
    effective_mass_kg: float


def impact_energy_loss(law: NormalContactLaw, v0: float, m1_kg: float, m2_kg: float) -> ImpactEnergy:
    """Restitution and energy dissipated when masses m1, m2 meet at relative speed v0 [m/s].

    Uses the law's own prediction (:meth:`NormalContactLaw.restitution`), no time
    integration; the momentum is conserved, so only the relative motion loses energy.
    """
    if not (m1_kg > 0.0 and m2_kg > 0.0):
        raise ValueError(f"masses must be > 0 kg (got {m1_kg!r}, {m2_kg!r})")
    m_eff = m1_kg * m2_kg / (m1_kg + m2_kg)
    e = law.restitution(v0, m_eff)
    kinetic = 0.5 * m_eff * v0 * v0
    return ImpactEnergy(e, kinetic, kinetic * (1.0 - e * e), m_eff)
