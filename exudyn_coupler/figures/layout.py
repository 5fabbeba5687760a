"""The one layout step of every figure the package saves."""

from __future__ import annotations

__all__ = ["tight_layout"]


def tight_layout(fig) -> None:
    """Lay ``fig`` out once with matplotlib's tight layout, and leave no layout engine behind.

    ``Figure.tight_layout`` leaves a placeholder engine on the figure, and ``savefig`` draws a figure that has an
    engine once more before it renders (to lay it out again): a fifth of the time of saving a paper figure as PNG
    and PDF, for the same pixels.
    """
    fig.tight_layout()
    fig.set_layout_engine(None)
