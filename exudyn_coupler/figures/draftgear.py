"""Fig 11: draft gear model fits (a, b) and 3-D force characteristics (c, d).

Matplotlib is imported inside the functions and used through its object-oriented
Agg canvas (no pyplot, no global backend switch), so importing this module is cheap
and works without a display.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import numpy as np

from .saving import tight_layout

if TYPE_CHECKING:  # pragma: no cover
    from ..laws.draftgear.base import DraftGearLaw
    from ..fitting.reference import ReferenceCurves

__all__ = ["draw_fig11", "plot_fit", "plot_surface", "draw_case_gears"]

_TITLES = {
    "polymer": "passenger polymer draft gear (Eqs 2-4)",
    "friction": "freight friction draft gear (Eqs 5-7)",
}
_FILES = {
    ("polymer", "fit"): "fig11a_polymer_fit.png",
    ("friction", "fit"): "fig11b_friction_fit.png",
    ("polymer", "surface"): "fig11c_polymer_surface.png",
    ("friction", "surface"): "fig11d_friction_surface.png",
}


def _new_figure(size: tuple[float, float]) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=120)
    FigureCanvasAgg(fig)
    return fig


def plot_fit(law: "DraftGearLaw", reference: "ReferenceCurves", path: str | Path,
             title: str | None = None) -> Path:
    """Force-deflection plot: reference curves (markers) and the law along the reference path.

    Parameters
    ----------
    law : DraftGearLaw
        Fitted law.
    reference : ReferenceCurves
        Reference drop-hammer curves (all modes and impact velocities are drawn).
    path : path
        PNG file to write.
    title : str, optional
        Figure title.
    """
    from ..laws.draftgear import registry as draftgear

    fig = _new_figure((7.0, 5.0))
    ax = fig.add_subplot(1, 1, 1)
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown"]
    for i, v0 in enumerate(reference.impact_velocities):
        c = colors[i % len(colors)]
        for j, mode in enumerate(reference.modes):
            x, v, f = reference.loop(mode, v0)
            # along the sampled path: a law with a sticking state follows its locked branch
            fm = np.asarray(draftgear.force_along_path(law, x, v)[0], dtype=float)
            ax.plot(x * 1e3, f / 1e3, "o", ms=2.5, color=c, alpha=0.6,
                    label=f"synthetic reference (stand-in, not measured), v0 = {v0:.1f} m/s" if j == 0 else None)
            ax.plot(x * 1e3, fm / 1e3, "-", lw=1.2, color=c,
                    label=f"model, v0 = {v0:.1f} m/s" if j == 0 else None)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.axvline(0.0, color="k", lw=0.5)
    ax.set_xlabel("deflection x [mm]  (buff < 0 < draft)")
    ax.set_ylabel("draft gear force F [kN]")
    ax.set_title((title or f"{law.name} fit") + "\nreference curves: synthetic stand-ins (no published drop-hammer data)",
                 fontsize=9)
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, ncol=2, loc="upper left")
    tight_layout(fig)
    out = Path(path)
    fig.savefig(out)
    return out


def plot_surface(law: "DraftGearLaw", path: str | Path, x_stroke_m: float = 0.06,
                 xdot_max_m_s: float = 3.0, title: str | None = None, n: int = 121) -> Path:
    """3-D force surface F(x, xdot) over x in [-x_stroke, x_stroke] and xdot in [-xdot_max, xdot_max].

    Parameters
    ----------
    law : DraftGearLaw
        Law to draw.
    path : path
        PNG file to write.
    x_stroke_m : float
        Deflection range [m].
    xdot_max_m_s : float
        Velocity range [m/s].
    title : str, optional
        Figure title.
    n : int
        Grid points per axis (odd, so that x = 0 and xdot = 0 are on the grid).
    """
    import mpl_toolkits.mplot3d  # noqa: F401  (registers the 3-D projection)

    x = np.linspace(-x_stroke_m, x_stroke_m, n)
    v = np.linspace(-xdot_max_m_s, xdot_max_m_s, n)
    X, V = np.meshgrid(x, v)
    F = np.asarray(law(X, V), dtype=float)
    fig = _new_figure((7.5, 5.5))
    ax = fig.add_subplot(1, 1, 1, projection="3d")
    ax.plot_surface(X * 1e3, V, F / 1e3, cmap="viridis", rstride=2, cstride=2, linewidth=0.0,
                    antialiased=True)
    ax.set_xlabel("deflection x [mm]")
    ax.set_ylabel("velocity xdot [m/s]")
    ax.set_zlabel("force F [kN]")
    ax.set_title(title or law.name)
    ax.view_init(elev=25.0, azim=-135.0)
    tight_layout(fig)
    out = Path(path)
    fig.savefig(out)
    return out


def draw_fig11(laws: Mapping[str, "DraftGearLaw"], references: Mapping[str, "ReferenceCurves"],
               out_dir: str | Path) -> list[Path]:
    """Draw Fig 11 a-d (whatever subset ``laws`` / ``references`` allow) as PNG files.

    Parameters
    ----------
    laws : Mapping
        ``{"polymer": law, "friction": law}`` (any subset).
    references : Mapping
        ``{"polymer": ReferenceCurves, "friction": ReferenceCurves}`` (any subset);
        11a/11b need both the law and its reference, 11c/11d only the law (the
        deflection range is the reference's largest deflection if available, else 60 mm).
    out_dir : path
        Output directory (created).

    Returns
    -------
    list of Path
        Files written, in the order a, b, c, d.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    for key in ("polymer", "friction"):
        if key in laws and key in references:
            paths.append(plot_fit(laws[key], references[key], out / _FILES[key, "fit"],
                                  title=f"Fig 11{'a' if key == 'polymer' else 'b'}: {_TITLES[key]}"))
    for key in ("polymer", "friction"):
        if key in laws:
            stroke = references[key].max_deflection_m if key in references else 0.06
            paths.append(plot_surface(laws[key], out / _FILES[key, "surface"], x_stroke_m=stroke,
                                      title=f"Fig 11{'c' if key == 'polymer' else 'd'}: {_TITLES[key]}"))
    return paths


def draw_case_gears(configs: Sequence, out_dir: str | Path) -> tuple[list[Path], list[str]]:
    """Fig. 11 of the left draft gear of each case config: the fit to its law's reference curves (where the law
    has some) and the 3-D force surface. Returns the files written and a note per law drawn without curves."""
    from ..fitting.fitters import FITTERS
    from ..fitting.reference import load_reference_curves
    from ..laws.draftgear.registry import create_law

    laws, refs, notes = {}, {}, []
    for cfg in configs:
        spec = cfg.draft_gears.left
        fitter = FITTERS.get(spec.model)
        key = fitter.reference if fitter is not None else None
        if key is None:
            notes.append(f"{cfg.case}: draft gear model '{spec.model}' has no reference curves; drawn without them")
            key = spec.model
        else:
            refs[key] = load_reference_curves(key)
        laws[key] = create_law(spec.model, spec.parameters)
    return draw_fig11(laws, refs, out_dir), notes
def plot_loop(law: "DraftGearLaw", path: str | Path, amplitudes_m=(0.02, 0.04, 0.06, 0.08), title: str | None = None,
              steps: int = 2000) -> tuple[Path, list[float]]:
    """Hysteresis loops of a stateful tabulated gear: the curves, and loops 0 -> a -> 0 (quasi-static) for
    each amplitude a, with the energy each loop dissipates; returns (path, energies [J])."""
    from ..laws.draftgear.registry import force_along_path

    fig = _new_figure((7.0, 5.0))
    ax = fig.add_subplot(1, 1, 1)
    xs = np.linspace(0.0, law.travel_m, 500)
    ax.plot(xs * 1e3, law.loading(xs) / 1e3, "k-", lw=1.2, label="loading curve")
    ax.plot(xs * 1e3, law.unloading(xs) / 1e3, "k--", lw=1.2, label="unloading curve")
    energies = []
    for a in amplitudes_m:
        up = np.linspace(0.0, a, steps)
        x = np.concatenate([up, up[::-1][1:]])
        f, _ = force_along_path(law, x, np.gradient(x))
        e = float(np.sum(0.5 * (f[1:] + f[:-1]) * np.diff(x)))
        energies.append(e)
        ax.plot(x * 1e3, f / 1e3, lw=0.9, label=f"loop to {a * 1e3:g} mm: {e / 1e3:.1f} kJ dissipated")
    ax.set(xlabel="deflection of one gear [mm]", ylabel="force [kN]",
           title=title or f"{law.name}: hysteresis loops (transitional stiffness "
                          f"{law.transitional_stiffness_N_per_m:.3g} N/m)")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out)
    return out, energies


def draw_train_gear_loops(specs: Sequence[str], out_dir: str | Path) -> list[tuple[Path, list[float]]]:
    """The hysteresis loops (:func:`plot_loop`) of train files' stateful tabulated gears, each given as
    ``TRAIN:GEAR`` (``ltd_benchmark/train1:fig3``); per spec the file written and the energy per loop [J].

    Raises
    ------
    ConfigError
        A spec without ``:``, a train file that does not load, no such gear in it, or a gear that is not a
        tabulated friction gear.
    """
    from ..errors import ConfigError
    from ..train.gears import gear_law
    from ..train.schema import TrainConfig

    out = []
    for spec in specs:
        train, sep, gear = spec.partition(":")
        if not sep or not train or not gear:
            raise ConfigError(f"--train-gear {spec!r}: expected TRAIN:GEAR, e.g. ltd_benchmark/train1:fig3")
        cfg = TrainConfig.load(train)
        if gear not in cfg.gears:
            raise ConfigError(f"--train-gear {spec}: no gear '{gear}' in the train file; its gears: "
                              f"{sorted(cfg.gears)}", cfg.source_file)
        law = gear_law(cfg.gears[gear], cfg.source_file)
        if not hasattr(law, "travel_m"):
            raise ConfigError(f"--train-gear {spec}: gear law '{law.name}' is not a tabulated friction gear",
                              cfg.source_file)
        out.append(plot_loop(law, Path(out_dir) / f"hysteresis_{cfg.name}_{gear}.png"))
    return out
