"""Beyond the paper: each packing with its force chains (disks as circles, contacts as lines of
width proportional to |f_n|, periodic images drawn inside the cell) and the fluctuation field
(arrows v, colour w). Large packings are drawn in a window f h [0,1)^2 of the cell holding about
MAX_DRAWN disks (f = 1 for small ones): finer detail is invisible at figure size anyway, and the
SVG stays small."""

import math

import numpy as np
import matplotlib.pyplot as plt
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.patches import Polygon

from . import style

_OFFSETS = [(i, j) for i in (-1, 0, 1) for j in (-1, 0, 1)]
MAX_DRAWN = 2500


def window_fraction(n, max_drawn=MAX_DRAWN):
    """The fraction f of each cell vector drawn: the window f h [0,1)^2 holds about max_drawn
    of the n disks."""
    return min(1.0, math.sqrt(max_drawn / n)) if n > 0 else 1.0


def cell_polygon(h, f=1.0):
    """The window f h [0,1]^2 (the whole cell for f = 1) as a list of corners."""
    a, b = f * h[:, 0], f * h[:, 1]
    return np.array([[0.0, 0.0], a, a + b, b])


def disk_images(h, x, radius, f=1.0):
    """Every periodic image of the disks that overlaps the window f h [0,1]^2 (f = 1: the
    cell): (centres, radii, index of the disk each image belongs to)."""
    hinv = np.linalg.inv(h)
    s = x @ hinv.T
    s -= np.floor(s)
    reach = radius[:, None] * np.linalg.norm(hinv, axis=1)[None, :]
    centres, index = [], []
    for i, j in _OFFSETS:
        t = s + np.array([i, j], dtype=float)
        k = np.nonzero(np.all((t > -reach) & (t < f + reach), axis=1))[0]
        centres.append(t[k] @ h.T)
        index.append(k)
    index = np.concatenate(index)
    return np.concatenate(centres), radius[index], index


def segment_images(h, start, vector, f=1.0):
    """Images of the segments start -> start + vector that meet the window f h [0,1]^2
    (f = 1: the cell): arrays (index, p0, p1); a segment leaving the cell appears once per
    image that meets the window."""
    hinv = np.linalg.inv(h)
    s0 = start @ hinv.T
    shift = np.floor(s0)
    s0 -= shift
    s1 = s0 + vector @ hinv.T
    lo, hi = np.minimum(s0, s1), np.maximum(s0, s1)
    idx, p0, p1 = [], [], []
    for i, j in _OFFSETS:
        o = np.array([i, j], dtype=float)
        keep = np.all((lo + o < f) & (hi + o > 0), axis=1)
        k = np.nonzero(keep)[0]
        idx.append(k)
        p0.append((s0[k] + o) @ h.T)
        p1.append((s1[k] + o) @ h.T)
    return np.concatenate(idx), np.concatenate(p0), np.concatenate(p1)


def _frame(ax, h, f):
    poly = Polygon(cell_polygon(h, f), closed=True, fill=False, edgecolor="k", linewidth=1)
    ax.add_patch(poly)
    corners = cell_polygon(h, f)
    pad = 0.02 * np.ptp(corners, axis=0).max()
    ax.set_xlim(corners[:, 0].min() - pad, corners[:, 0].max() + pad)
    ax.set_ylim(corners[:, 1].min() - pad, corners[:, 1].max() + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    return Polygon(cell_polygon(h, f), closed=True, transform=ax.transData)


def _disks(ax, h, f, x, radius, facecolors, clip, linewidth):
    centres, radii, index = disk_images(h, x, radius, f)
    coll = EllipseCollection(2 * radii, 2 * radii, np.zeros_like(radii), units="xy",
                             offsets=centres, offset_transform=ax.transData,
                             facecolors=list(np.asarray(facecolors, dtype=object)[index]),
                             edgecolors="0.35", linewidths=linewidth)
    coll.set_clip_path(clip)
    ax.add_collection(coll)


def _line_scale(n):
    return 0.7 if n > 1000 else 1.0


def _window_note(f, n):
    return "" if f >= 1 else (f"\nwindow: {f:.0%} of each cell vector "
                              f"(about {round(f * f * n)} of {n} disks)")


def packing_picture(picture, outdir, options):
    """One packing and its force chains (contact forces of the prepared state)."""
    parts, cons = picture.particles, picture.contacts
    h = picture.cell
    n = len(parts)
    order = np.argsort(parts["id"])
    x = np.column_stack([parts["x"], parts["y"]])[order]
    radius = parts["radius"][order]
    rattler = parts["rattler"][order] != 0
    f = window_fraction(n)
    fig, ax = plt.subplots(figsize=(7.5, 7.5))
    clip = _frame(ax, h, f)
    faces = np.where(rattler, "0.85", "white")
    _disks(ax, h, f, x, radius, faces, clip, 0.3 * _line_scale(n))
    start = np.column_stack([cons["x_p"], cons["y_p"]])
    vec = np.column_stack([cons["lx"], cons["ly"]])
    idx, p0, p1 = segment_images(h, start, vec, f)
    fmax = float(np.max(np.abs(cons["fn"]))) if len(cons) else 0.0
    width = 3.0 * _line_scale(n) * np.abs(cons["fn"][idx]) / fmax if fmax > 0 else 0.5
    lines = LineCollection(np.stack([p0, p1], axis=1), linewidths=width, colors="tab:red")
    lines.set_clip_path(clip)
    ax.add_collection(lines)
    ax.set_title(f"Packing {picture.tag}: {style.gamma_label(picture.gamma_target)}, seed "
                 f"{picture.seed}, N = {n}{_window_note(f, n)}\nforce chains: line width ∝ "
                 f"$|f_n|$ (max {fmax:.3g}); rattlers grey")
    fig.tight_layout()
    return style.save(fig, outdir, f"packing_{picture.tag}", options)


def fluctuation_picture(picture, outdir, options):
    """The fluctuation field of one packing: arrows v / (eps_0 mean l), colour w / eps_0."""
    parts = picture.particles
    h = picture.cell
    n = len(parts)
    f = window_fraction(n)
    centres = np.column_stack([parts["x"], parts["y"]])
    s = centres @ np.linalg.inv(h).T
    s -= np.floor(s)
    keep = (parts["rattler"] == 0) & np.all(s < f, axis=1)
    x, y = (s[keep] @ h.T).T
    vx, vy, w = parts["vx"][keep], parts["vy"][keep], parts["w"][keep]
    fig, ax = plt.subplots(figsize=(8.2, 7.2))
    clip = _frame(ax, h, f)
    _disks(ax, h, f, centres, parts["radius"], ["none"] * n, clip, 0.2 * _line_scale(n))
    # Colour range: the 98th percentile of |w| (a few extreme rotations would wash it out).
    lim = float(np.percentile(np.abs(w), 98)) if w.size else 1.0
    lim = lim if lim > 0 else 1.0
    q = ax.quiver(x, y, vx, vy, w, cmap="coolwarm", clim=(-lim, lim), angles="xy",
                  pivot="middle", width=0.002)
    fig.colorbar(q, ax=ax, shrink=0.8, label=r"$\tilde\omega / \epsilon_0$")
    fld = picture.field
    ax.set_title(f"Fluctuation field {picture.tag}: {fld.get('method', '?')}, load "
                 f"{fld.get('load', '?')}, $k_t/k_n$ = {fld.get('kt_over_kn', '?')}"
                 f"{_window_note(f, n)}\n"
                 r"arrows $\tilde v/(\epsilon_0 \bar l)$, colour $\tilde\omega/\epsilon_0$")
    fig.tight_layout()
    return style.save(fig, outdir, f"fluctuation_{picture.tag}", options)


def packing_pictures(results, outdir, options):
    """A force-chain picture of every packing listed in study.json `pictures`."""
    out = []
    for p in results.pictures:
        out += packing_picture(p, outdir, options)
    return out


def fluctuation_pictures(results, outdir, options):
    """A fluctuation-field picture of every packing listed in study.json `pictures`."""
    out = []
    for p in results.pictures:
        out += fluctuation_picture(p, outdir, options)
    return out
