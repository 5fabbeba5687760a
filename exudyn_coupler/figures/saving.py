"""Saving a figure: its layout, its formats, and files written whole (matplotlib is imported by the callers)."""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["FORMATS", "check_formats", "tight_layout", "save_figure"]

#: the formats a figure can be saved in (each is one more rendering: 0.2-0.4 s per paper figure)
FORMATS = ("png", "pdf", "svg")


def check_formats(formats) -> tuple[str, ...]:
    """``formats`` as a tuple of :data:`FORMATS` (a list, a tuple or one comma-separated str); ValueError naming
    what is not one of them."""
    items = [f for f in formats.split(",") if f.strip()] if isinstance(formats, str) else formats
    if not isinstance(items, (list, tuple)) or not items or not all(isinstance(f, str) for f in items):
        raise ValueError(f"figure formats must be a non-empty list of {', '.join(FORMATS)}, got {formats!r}")
    out = tuple(dict.fromkeys(f.strip().lower().lstrip(".") for f in items))
    bad = [f for f in out if f not in FORMATS]
    if bad:
        raise ValueError(f"unknown figure format(s) {bad}; expected some of {', '.join(FORMATS)}")
    return out


def tight_layout(fig) -> None:
    """Lay ``fig`` out once with matplotlib's tight layout, and leave no layout engine behind.

    ``Figure.tight_layout`` leaves a placeholder engine on the figure, and ``savefig`` draws a figure that has an
    engine once more before it renders (to lay it out again): a fifth of the time of saving a paper figure as PNG
    and PDF, for the same pixels.
    """
    fig.tight_layout()
    fig.set_layout_engine(None)


def save_figure(fig, out: Path, stem: str, formats: tuple = ("png", "pdf"), dpi: int = 150) -> list[Path]:
    """``out/stem.<format>`` for each of ``formats``, each written whole and then renamed (a killed run leaves no
    half figure); the same stem in a format not drawn now, left by an earlier run, is removed as stale (as is a
    partial file a killed run left), and so is the file of a format whose saving fails."""
    formats = check_formats(formats)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in formats:
        p = out / f"{stem}.{ext}"
        part = out / f".{stem}.{ext}.part"
        try:
            fig.savefig(part, dpi=dpi, format=ext)
            os.replace(part, p)
        except BaseException:
            p.unlink(missing_ok=True)        # an earlier run's figure would be taken for this one's
            raise
        finally:
            part.unlink(missing_ok=True)
        paths.append(p)
    for ext in set(FORMATS) - set(formats):
        (out / f"{stem}.{ext}").unlink(missing_ok=True)
    for left in out.glob(f".{stem}.*.part"):
        left.unlink(missing_ok=True)
    return paths
