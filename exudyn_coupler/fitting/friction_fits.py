"""The friction wedge gears' fits: Cole's Eqs 5-7 (stateless) and the wedge with its sticking state.

:func:`fit_friction_wedge` fits Eqs 5-7 in two stages; :func:`fit_friction_wedge_locked` keeps its
wedge angle and springs and fits the sticking state's mu and k_lock along the reference paths. Both
register in :data:`~.fitters.FITTERS`.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import numpy as np

from ..laws.draftgear.friction import FrictionWedgeLaw, LockedFrictionWedgeLaw, cole_friction_coefficient
from ..laws.draftgear.registry import force_along_path
from ..laws.ops import NUMPY_OPS
from .fitters import least_squares, register_fitter, round_sig
from .reference import FRICTION_WEDGE_ANGLE_RAD, ReferenceCurves, load_reference_curves
from .report import FitReport, evaluate_fit

__all__ = ["fit_friction_wedge", "fit_friction_wedge_locked"]


# --------------------------------------------------------------------------------------
# friction wedge fit (paper Eqs 5-7)
# --------------------------------------------------------------------------------------
def _multilinear(u: np.ndarray, c1: float, ks: Sequence[float], xs: Sequence[float]) -> np.ndarray:
    f = c1 + ks[0] * u
    for i, xb in enumerate(xs):
        f = f + (ks[i + 1] - ks[i]) * np.maximum(u - xb, 0.0)
    return f


def _cole_mu(speed: np.ndarray, mu_s: float, mu_k: float, v_tr: float) -> np.ndarray:
    """|mu| of Eq 6 at the speeds |xdot| >= 0 (0 at rest), from the law module's one Eq 6."""
    return cole_friction_coefficient(NUMPY_OPS, speed, mu_s, mu_k, v_tr)


def _friction_params(theta: float, mu: Sequence[float], kl: Sequence[float], xl: Sequence[float],
                     ku: Sequence[float], xu: float) -> dict[str, Any]:
    r = round_sig
    return {
        "theta_rad": r(theta), "mu_s": r(mu[0]), "mu_k": r(mu[1]), "xdot_tr_m_s": r(mu[2]),
        "xdot_blend_m_s": 0.0,
        "spring": {
            "loading": {"k1_N_per_m": r(kl[0]), "k2_N_per_m": r(kl[1]), "k3_N_per_m": r(kl[2]),
                        "k4_N_per_m": r(kl[3]), "x1_m": r(xl[0]), "x2_m": r(xl[1]), "x3_m": r(xl[2]),
                        "c1_N": 0.0},
            "unloading": {"k1_N_per_m": r(ku[0]), "k2_N_per_m": r(ku[1]), "x1_m": r(xu), "c1_N": 0.0},
        },
    }


class _WedgeData:
    """The reference curves as the wedge fits see them: |x|, |xdot|, |F|, the loading samples, tan(theta)."""

    def __init__(self, ref: ReferenceCurves, theta_rad: float):
        self.u, self.v, self.f = np.abs(ref.x_m), np.abs(ref.xdot_m_s), np.abs(ref.F_N)
        self.loading = np.sign(ref.x_m) * ref.xdot_m_s >= 0.0
        self.scale = ref.peak_force_N
        self.tan_t = math.tan(theta_rad)
        self.u_top = float(np.max(self.u))

    def ratio(self, mu: np.ndarray) -> np.ndarray:
        """F / F_spring of Eq 5 on the loading and the unloading samples."""
        return np.where(self.loading, self.tan_t / (self.tan_t - mu), self.tan_t / (self.tan_t + mu))


def _unpack_spring(th: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """4 stiffnesses and 3 stage lengths -> stiffnesses and break points."""
    ks = th[:4]
    xs = np.cumsum(th[4:7])
    return ks, xs


def _fit_shared_spring(d: _WedgeData):
    """Stage 1: mu_s, mu_k, xdot_tr of Eq 6 and one 4-stage spring shared by loading and unloading."""
    def resid1(th: np.ndarray) -> np.ndarray:
        mu_s, mu_k, v_tr = th[:3]
        ks, xs = _unpack_spring(th[3:])
        return (_multilinear(d.u, 0.0, ks, xs) * d.ratio(_cole_mu(d.v, mu_s, mu_k, v_tr)) - d.f) / d.scale

    mu_cap = 0.95 * d.tan_t
    d0 = np.array([0.25, 0.25, 0.25]) * d.u_top
    mu0 = (0.3, 0.25, 0.05)
    # spring stiffnesses from a linear least-squares start (the spring is linear in k)
    cols = [d.u] + [np.maximum(d.u - xb, 0.0) for xb in np.cumsum(d0)]
    design = np.column_stack(cols) * d.ratio(_cole_mu(d.v, *mu0))[:, None]
    incr, *_ = np.linalg.lstsq(design, d.f, rcond=None)
    k0 = np.maximum(np.cumsum(incr), 1e5)
    x0 = np.concatenate([mu0, k0, d0])
    lb = np.concatenate([[0.0, 0.0, 1e-3], [0.0] * 4, [1e-3] * 3])
    ub = np.concatenate([[mu_cap, mu_cap, 1.0], [1e10] * 4, [d.u_top] * 3])
    return least_squares(resid1, np.clip(x0, lb, ub), bounds=(lb, ub), loss="soft_l1", f_scale=0.02,
                         x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=4000)


def _fit_branch_springs(d: _WedgeData, s1, rat: np.ndarray):
    """Stage 2: friction kept; the loading (4 stages) and unloading (2 stages) springs of Eq 7."""
    u, loading = d.u, d.loading

    def resid2(th: np.ndarray) -> np.ndarray:
        ks, xs = _unpack_spring(th[:7])
        ku1, ku2, xu = th[7:]
        spring = np.where(loading, _multilinear(u, 0.0, ks, xs), _multilinear(u, 0.0, (ku1, ku2), (xu,)))
        return (spring * rat - d.f) / d.scale

    ks1, xs1 = _unpack_spring(s1.x[3:])
    un = ~loading
    best_u = None
    for xu in (0.5 * d.u_top, 0.7 * d.u_top, 0.85 * d.u_top):  # unloading spring start: 2-stage LS fit
        a = np.column_stack([u[un], np.maximum(u[un] - xu, 0.0)])
        c, *_ = np.linalg.lstsq(a, _multilinear(u[un], 0.0, ks1, xs1), rcond=None)
        err = float(np.sum((a @ c - _multilinear(u[un], 0.0, ks1, xs1)) ** 2))
        if best_u is None or err < best_u[0]:
            best_u = (err, c[0], c[0] + c[1], xu)
    x0 = np.concatenate([s1.x[3:], [max(best_u[1], 1e5), max(best_u[2], 1e5), best_u[3]]])
    lb = np.concatenate([[0.0] * 4, [1e-3] * 3, [0.0, 0.0, 1e-3]])
    ub = np.concatenate([[1e10] * 4, [d.u_top] * 3, [1e10, 1e10, d.u_top]])
    return least_squares(resid2, np.clip(x0, lb, ub), bounds=(lb, ub), loss="soft_l1", f_scale=0.02,
                         x_scale="jac", xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=4000)


@register_fitter("friction_wedge", "friction")
def fit_friction_wedge(reference: ReferenceCurves | None = None,
                       theta_rad: float = FRICTION_WEDGE_ANGLE_RAD) -> tuple[FrictionWedgeLaw, FitReport]:
    """Fit the friction wedge law (paper Eqs 5-7) to drop-hammer curves by least squares.

    The wedge angle is fixed (only mu / tan(theta) is identifiable from forces).
    Stage 1 fits mu_s, mu_k, xdot_tr and one 4-stage spring shared by loading and
    unloading (Cole's physics: one spring, friction makes the hysteresis); stage 2
    keeps the friction parameters and fits the 4-stage loading and the 2-stage
    unloading springs of Eq 7 (intercepts c1 = 0, others by continuity). Both stages
    use all curves (both modes, all impact velocities) with a soft-L1 loss (scale 2 %
    of the peak force), which keeps the few samples inside the reversal transition
    of the reference from dominating.

    Returns
    -------
    (FrictionWedgeLaw, FitReport)
        Parameters rounded to 6 significant digits.
    """
    ref = reference if reference is not None else load_reference_curves("friction")
    data = _WedgeData(ref, theta_rad)
    s1 = _fit_shared_spring(data)
    mu_s, mu_k, v_tr = s1.x[:3]
    s2 = _fit_branch_springs(data, s1, data.ratio(_cole_mu(data.v, mu_s, mu_k, v_tr)))
    ks, xs = _unpack_spring(s2.x[:7])
    law = FrictionWedgeLaw(_friction_params(theta_rad, (mu_s, mu_k, v_tr), ks, xs, s2.x[7:9], s2.x[9]))
    method = ("fit_friction_wedge: theta fixed; stage 1 mu_s, mu_k, xdot_tr and a shared 4-stage spring; "
              "stage 2 loading (4-stage) and unloading (2-stage) springs of Eq 7 with c1 = 0 "
              "(scipy least_squares, bounded, soft-L1 loss scale 2 % of peak force, all curves)")
    notes = ("the largest residuals sit just after velocity reversal, where the reference "
             "(Dahl pre-sliding state) crosses from the loading to the unloading branch over "
             "~0.2 mm while the stateless Eqs 5-7 jump at xdot = 0",)
    return law, evaluate_fit(law, ref, method, notes)


# --------------------------------------------------------------------------------------
# friction wedge with the sticking state (Cole's locked branch)
# --------------------------------------------------------------------------------------
_LOG10_K_LOCK_BOUNDS = (7.0, 11.0)
"""Search range of log10(k_lock [N/m]) in the fit: 10 MN/m (softer than any gear's locked
stiffness) to 100 GN/m (stiffer than the steel wedge contacts)."""


@register_fitter("friction_wedge_locked", "friction")
def fit_friction_wedge_locked(reference: ReferenceCurves | None = None,
                              theta_rad: float = FRICTION_WEDGE_ANGLE_RAD
                              ) -> tuple[LockedFrictionWedgeLaw, FitReport]:
    """Fit the friction wedge law with the sticking state to drop-hammer curves.

    The wedge angle and the Eq 7 springs are those of :func:`fit_friction_wedge`
    (kept, not refitted). The stateful law has two parameters of its own, the
    constant sliding coefficient mu and the locking stiffness k_lock of the
    reversal; both are fitted along the reference paths (state reset at every
    impact, committed at every sample), soft-L1 loss with the 2 % scale of
    :func:`fit_friction_wedge`, start mu = mu_k of Eq 6, k_lock = 1 GN/m.

    Returns
    -------
    (LockedFrictionWedgeLaw, FitReport)
        Parameters rounded to 6 significant digits.
    """
    ref = reference if reference is not None else load_reference_curves("friction")
    stateless, _ = fit_friction_wedge(ref, theta_rad)
    theta, spring = stateless.p["theta_rad"], stateless.to_dict()["spring"]
    loops = [ref.loop(m, v0) for m in ref.modes for v0 in ref.impact_velocities]
    scale = ref.peak_force_N

    def law_of(mu: float, k_lock: float) -> LockedFrictionWedgeLaw:
        return LockedFrictionWedgeLaw({"theta_rad": theta, "mu": float(mu),
                                       "locking_stiffness_N_per_m": float(k_lock), "spring": spring})

    def resid(th: np.ndarray) -> np.ndarray:  # th = (mu, log10 k_lock)
        law = law_of(th[0], 10.0 ** th[1])
        return np.concatenate([(force_along_path(law, x, v)[0] - f) / scale for x, v, f in loops])

    lb = np.array([0.0, _LOG10_K_LOCK_BOUNDS[0]])
    ub = np.array([0.95 * math.tan(theta_rad), _LOG10_K_LOCK_BOUNDS[1]])
    x0 = np.clip([stateless.p["mu_k"], 9.0], lb, ub)
    sol = least_squares(resid, x0, bounds=(lb, ub), loss="soft_l1", f_scale=0.02, x_scale=[0.1, 1.0],
                        xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=200)
    law = law_of(round_sig(sol.x[0]), round_sig(10.0 ** sol.x[1]))
    method = ("fit_friction_wedge_locked: theta and the Eq 7 springs of fit_friction_wedge kept; mu and "
              "k_lock fitted along the reference paths with the state committed at every sample "
              "(scipy least_squares, bounded, soft-L1 loss scale 2 % of peak force, all curves)")
    notes = ("the fitted k_lock is the stiffness of the reference's reversal transition (sticking "
             "wedges); the paper's ~100 MN/m locking stiffness of the whole gear is the SF0 spring "
             "(50 MN/m, two gears in series) of the freight model",)
    return law, evaluate_fit(law, ref, method, notes)
