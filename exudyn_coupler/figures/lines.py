"""The samples a drawn line keeps: long series reduced to the extremes of their bins, every peak kept."""

from __future__ import annotations

__all__ = ["MAX_POINTS", "extremes_only"]

#: points a drawn line keeps at most (the extremes of every bin of samples): far more than a panel has pixels
MAX_POINTS = 6000


def extremes_only(x, y, max_points: int = MAX_POINTS):
    """(x, y) reduced to the samples that hold the extremes of x and of y in each of ``max_points / 4`` bins,
    in their order: a line through them looks as the full one does and keeps every peak (drawing 100 000
    samples per line costs seconds a figure, and a PDF of them is slow to open)."""
    import numpy as np

    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(y)
    bins = max(1, max_points // 4)
    if n <= max_points:
        return x, y
    size = -(-n // bins)                              # samples per bin (the last bin padded with edge values)
    pad = bins * size - n
    keep = [np.array([0, n - 1])]
    for v in (y, x):
        blocks = np.concatenate([v, np.full(pad, v[-1])]).reshape(bins, size)
        base = np.arange(bins) * size
        keep += [base + np.argmin(blocks, axis=1), base + np.argmax(blocks, axis=1)]
    idx = np.unique(np.minimum(np.concatenate(keep), n - 1))
    return x[idx], y[idx]
