"""The registry of draft gear fits by law name, and the polymer gear's fit (paper Eqs 2-4).

Every fit uses :func:`scipy.optimize.least_squares` and is registered in :data:`FITTERS`
(:func:`register_fitter`) and reached by :func:`fit_law`; the friction wedge fits are in
:mod:`.friction_fits` (registered when :mod:`exudyn_coupler.fitting` is imported). All fits are
deterministic (fixed start points, no randomness).
"""

from __future__ import annotations

import copy
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ..laws.draftgear.base import DraftGearLaw
from ..laws.draftgear.polymer import PolymerLaw
from .reference import REFERENCE_FILES, ReferenceCurves, load_reference_curves
from .report import FitReport, evaluate_fit

__all__ = [
    "fit_polymer",
    "fit_law",
    "Fitter",
    "FITTERS",
    "register_fitter",
    "POLYMER_GAMMA2_PER_M",
    "POLYMER_GAMMA3",
    "POLYMER_R",
]


def least_squares(*args: Any, **kwargs: Any):
    """:func:`scipy.optimize.least_squares`, imported at the first fit: scipy takes over half a second to import,
    and every reader of the reference curves (a reproduction and each of its drawing processes) imports this
    package without fitting anything."""
    from scipy.optimize import least_squares as scipy_least_squares

    return scipy_least_squares(*args, **kwargs)


def round_sig(value: float, digits: int = 6) -> float:
    """Round to ``digits`` significant digits (readable tables; exact round trip through YAML)."""
    return float(f"{value:.{digits}g}")


# --------------------------------------------------------------------------------------
# fitter registry
# --------------------------------------------------------------------------------------
FitFunction = Callable[[ReferenceCurves], "tuple[DraftGearLaw, FitReport]"]


@dataclass(frozen=True)
class Fitter:
    """How the parameters of one draft gear law are obtained from reference curves.

    Attributes
    ----------
    law : str
        Registry name of the law the fitter produces (:data:`~exudyn_coupler.laws.draftgear.base.REGISTRY`).
    reference : str
        Name of the packaged reference curves it fits (:data:`REFERENCE_FILES`).
    fit : callable
        ``fit(reference_curves) -> (law, FitReport)``.
    """

    law: str
    reference: str
    fit: FitFunction

    @property
    def function_name(self) -> str:
        """Name of the fit function (for provenance comments)."""
        return getattr(self.fit, "__name__", repr(self.fit))


FITTERS: dict[str, Fitter] = {}
"""Fitters by law name: ``FITTERS["polymer"].fit(load_reference_curves("polymer"))``."""


def register_fitter(law: str, reference: str) -> Callable[[FitFunction], FitFunction]:
    """Decorator registering ``fit(reference_curves) -> (law, report)`` in :data:`FITTERS` under ``law``."""
    if reference not in REFERENCE_FILES:
        raise ValueError(f"fitter for '{law}': unknown reference curves '{reference}'; "
                         f"available: {sorted(REFERENCE_FILES)}")

    def deco(fn: FitFunction) -> FitFunction:
        if law in FITTERS and FITTERS[law].fit is not fn:
            raise ValueError(f"a fitter for draft gear law '{law}' is registered twice")
        FITTERS[law] = Fitter(law, reference, fn)
        return fn
    return deco


def fit_law(law: str, reference: ReferenceCurves | None = None) -> tuple[DraftGearLaw, FitReport]:
    """Fit the registered law ``law`` to ``reference`` (default: its packaged reference curves).

    Raises
    ------
    KeyError
        No fitter for ``law``; the message lists the laws that have one.
    """
    fitter = FITTERS.get(law)
    if fitter is None:
        raise KeyError(f"no fitter registered for draft gear law '{law}'; laws with a fitter: "
                       f"{', '.join(sorted(FITTERS))}")
    ref = reference if reference is not None else load_reference_curves(fitter.reference)
    return fitter.fit(ref)


# --------------------------------------------------------------------------------------
# polymer fit (paper Eqs 2-4, procedure of [45] with the paper's Eq 4)
# --------------------------------------------------------------------------------------
POLYMER_GAMMA2_PER_M = -10.0
"""gamma2 of Eq 4, fixed in the fit [1/m]. With it free, the fit drives gamma2 -> 0 and
F2 -> -infinity (the mean curves only ask for a near-linear second term, the limit of
F2 exp(gamma2 x)), gaining < 0.02 % of the peak force in rms; fixing it keeps F0 and F2 of
readable size (the term is an initial stiffness that softens over 1/|gamma2| = 100 mm)."""

POLYMER_R = 1.0
POLYMER_GAMMA3 = 1000.0
"""r and gamma3 of Eq 2, fixed in the fit [-]: the factor 1 - exp(-gamma3 |xdot/xdot_max|^r)
then switches the dynamic force on over |xdot| ~ 0.01 m/s. The drop-hammer curves carry no
information below ~0.05 m/s (only the samples next to reversal); with r and gamma3 free
the fits run into their bounds (gamma3 -> infinity or q -> 0) without a better residual."""

_POLY_STATIC_STARTS = (15.0, 35.0, 70.0)
_POLY_DYN_STARTS = (0.5, 1.5, 3.0)


def _branch_magnitudes(ref: ReferenceCurves, mode: str, v0: float, phase: str
                       ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x, v, f = ref.curve(mode, v0, phase)
    return np.abs(x), np.abs(v), np.abs(f)


def _polymer_mean_points(ref: ReferenceCurves, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """Mean of loading and unloading curves, (u [m], F [N]), pooled over impact velocities.

    At every loading and unloading sample inside the deflection range common to both
    branches, the other branch is interpolated linearly in |x|.
    """
    us, fs = [], []
    for v0 in ref.impact_velocities:
        ul, _, fl = _branch_magnitudes(ref, mode, v0, "loading")
        uu, _, fu = _branch_magnitudes(ref, mode, v0, "unloading")
        ol, ou = np.argsort(ul, kind="stable"), np.argsort(uu, kind="stable")
        ul, fl, uu, fu = ul[ol], fl[ol], uu[ou], fu[ou]
        lo, hi = max(ul[0], uu[0]), min(ul[-1], uu[-1])
        grid = np.concatenate([ul[(ul >= lo) & (ul <= hi)], uu[(uu >= lo) & (uu <= hi)]])
        us.append(grid)
        fs.append(0.5 * (np.interp(grid, ul, fl) + np.interp(grid, uu, fu)))
    return np.concatenate(us), np.concatenate(fs)


def _fit_polymer_static(u: np.ndarray, f: np.ndarray) -> dict[str, float]:
    """Eq 4 with F0 = -(F1 + F2) (Fs(0) = 0) and gamma2 fixed; multi-start over gamma1."""
    scale = float(np.max(np.abs(f)))
    g2 = POLYMER_GAMMA2_PER_M

    def basis(g1: float) -> np.ndarray:
        return np.column_stack([np.expm1(g1 * u), np.expm1(g2 * u)])

    def resid(th: np.ndarray) -> np.ndarray:
        F1, g1, F2 = th
        return (basis(g1) @ np.array([F1, F2]) - f) / scale

    lb = np.array([0.0, 0.0, -1e9])
    ub = np.array([1e9, 500.0, 0.0])
    best = None
    for g1 in _POLY_STATIC_STARTS:
        coef, *_ = np.linalg.lstsq(basis(g1), f, rcond=None)  # F1, F2 are linear: LS start
        x0 = np.clip([coef[0], g1, coef[1]], lb + 1e-9, ub - 1e-9)
        sol = least_squares(resid, x0, bounds=(lb, ub), x_scale=[scale, 10.0, scale],
                            xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=2000)
        if best is None or sol.cost < best.cost - 1e-15:
            best = sol
    F1, g1, F2 = (round_sig(v) for v in best.x)
    return {"F0_N": -(F1 + F2), "F1_N": F1, "gamma1_per_m": g1, "F2_N": F2, "gamma2_per_m": g2}


def _eq2(th: Sequence[float], u_n: np.ndarray, v_n: np.ndarray) -> np.ndarray:
    F4, p, q = th
    return F4 * u_n ** p * v_n ** q * (1.0 - np.exp(-POLYMER_GAMMA3 * v_n ** POLYMER_R))


def _fit_polymer_dynamic(u_n: np.ndarray, v_n: np.ndarray, d: np.ndarray, scale: float) -> dict[str, float]:
    """Eq 2 (F3 = 0 as in the paper; r, gamma3 fixed) on a dynamic component d; multi-start over p."""

    def resid(th: np.ndarray) -> np.ndarray:
        return (_eq2(th, u_n, v_n) - d) / scale

    lb = np.array([0.0, 0.0, 0.0])
    ub = np.array([1e10, 8.0, 4.0])
    best = None
    for p in _POLY_DYN_STARTS:
        q = 0.5
        shape = _eq2((1.0, p, q), u_n, v_n)
        F4 = max(float(shape @ d / max(float(shape @ shape), 1e-300)), 1.0)  # linear LS start
        x0 = np.clip([F4, p, q], lb + 1e-9, ub - 1e-9)
        sol = least_squares(resid, x0, bounds=(lb, ub), x_scale="jac", xtol=1e-12, ftol=1e-12,
                            gtol=1e-12, max_nfev=2000)
        if best is None or sol.cost < best.cost - 1e-15:
            best = sol
    F4, p, q = (round_sig(v) for v in best.x)
    return {"F3_N": 0.0, "F4_N": F4, "p": p, "q": q, "r": POLYMER_R, "gamma3": POLYMER_GAMMA3}


@register_fitter("polymer", "polymer")
def fit_polymer(reference: ReferenceCurves | None = None) -> tuple[PolymerLaw, FitReport]:
    """Fit the polymer law (paper Eqs 2-4) to drop-hammer curves, following the paper.

    Per mode (draft, buff):

    1. static part: Eq 4 fitted on the mean of the loading and unloading curves
       (pooled over impact velocities), with F0 = -(F1 + F2) so that Fs(0) = 0 and
       gamma2 fixed (:data:`POLYMER_GAMMA2_PER_M`);
    2. dynamic parts: Eq 2 (F3 = 0, x_max = 0.2 m, xdot_max = 10 m/s, as in the paper;
       r and gamma3 fixed, :data:`POLYMER_GAMMA3`) fitted separately on loading - Fs
       and on Fs - unloading, as functions of |x| and |xdot| at the samples
       (parameters F4, p, q).

    Parameters
    ----------
    reference : ReferenceCurves, optional
        Defaults to the packaged ``"polymer"`` curves.

    Returns
    -------
    (PolymerLaw, FitReport)
        The fitted law (parameters rounded to 6 significant digits) and its residuals.
    """
    ref = reference if reference is not None else load_reference_curves("polymer")
    x_max, v_max = 0.2, 10.0
    params: dict[str, Any] = {"x_max_m": x_max, "xdot_max_m_s": v_max}
    for mode in ref.modes:
        u_mean, f_mean = _polymer_mean_points(ref, mode)
        static = _fit_polymer_static(u_mean, f_mean)
        params[mode] = {"static": static}

        def fs(u: np.ndarray, st: Mapping[str, float] = static) -> np.ndarray:
            return (st["F0_N"] + st["F1_N"] * np.exp(st["gamma1_per_m"] * u)
                    + st["F2_N"] * np.exp(st["gamma2_per_m"] * u))

        scale = float(np.max(f_mean))
        for phase, sign in (("loading", 1.0), ("unloading", -1.0)):
            parts = [_branch_magnitudes(ref, mode, v0, phase) for v0 in ref.impact_velocities]
            u = np.concatenate([p[0] for p in parts])
            v = np.concatenate([p[1] for p in parts])
            f = np.concatenate([p[2] for p in parts])
            d = sign * (f - fs(u))
            params[mode][phase] = _fit_polymer_dynamic(u / x_max, v / v_max, d, scale)
    if "buff" not in params:  # symmetric data: same set in buff
        params["buff"] = copy.deepcopy(params["draft"])
    law = PolymerLaw(params)
    method = ("fit_polymer: per mode, Eq 4 (F0 = -(F1+F2), gamma2 = -10 1/m fixed) on the mean of "
              "loading and unloading curves; Eq 2 (F3 = 0, r = 1, gamma3 = 1000 fixed) on loading - Fs "
              "and Fs - unloading separately (scipy least_squares, bounded, multi-start)")
    return law, evaluate_fit(law, ref, method)
