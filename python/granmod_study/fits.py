"""Small fits shared by the figures and the claims."""

import math

import numpy as np


def slope_through_origin(x, y):
    """Least-squares slope s of y = s x and the uncentred R^2 = 1 - |y - s x|^2 / |y|^2
    (the paper's proportionality of group averages to the affine parts, Section 4.2)."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    sxx = float(np.dot(x, x))
    if sxx == 0:
        raise ValueError("slope through the origin of an all-zero abscissa")
    s = float(np.dot(x, y)) / sxx
    syy = float(np.dot(y, y))
    r2 = 1.0 - float(np.sum((y - s * x) ** 2)) / syy if syy > 0 else 1.0
    return s, r2


def decay_length(m, err):
    """Fits err(m) = A exp(-m / xi) by least squares on log err over the points with err > 0;
    returns (xi, A), or (inf, A) for a non-decaying error, or None with fewer than 2 points."""
    m = np.asarray(m, dtype=float)
    err = np.asarray(err, dtype=float)
    keep = err > 0
    if np.count_nonzero(keep) < 2:
        return None
    slope, intercept = np.polyfit(m[keep], np.log(err[keep]), 1)
    xi = -1.0 / slope if slope < -1e-12 else math.inf
    return xi, math.exp(intercept)


def fourier_2theta(theta, y):
    """Least-squares y ~ c0 + c cos 2theta + s sin 2theta; returns (c0, amplitude of the 2theta
    part)."""
    theta = np.asarray(theta, dtype=float)
    a = np.column_stack([np.ones_like(theta), np.cos(2 * theta), np.sin(2 * theta)])
    coef, *_ = np.linalg.lstsq(a, np.asarray(y, dtype=float), rcond=None)
    return float(coef[0]), float(math.hypot(coef[1], coef[2]))
