"""Figures of Hager 1997's section IV-D (vservo.analysis.hager): the stability and damping of
the point-to-point stereo servo over vergence and baseline errors, and the stable set of
points of a miscalibrated rig with the paper's boundaries (51)-(53) drawn over it.

    eigen_map(ax, result)                    a vergence_baseline_map result: min Re(eig M),
                                             its zero contour and the onset of underdamping
    stable_region(ax, l, theta, l_hat, theta_hat, xs=None, ys=None)
                                             the stable points (m) and the analytic boundaries
    figure(result=None, region=None)         a Figure of either or both panels

The panel functions draw on the given axes and return their artists; `figure` makes a
vservo.plot Figure (no pyplot).  Importing the module draws nothing and changes no setting.
"""
import math

import numpy as np
from matplotlib.colors import ListedColormap, Normalize, TwoSlopeNorm
from matplotlib.lines import Line2D

from ..analysis import hager as _h
from ._common import Figure, options, panel_title

STABLE, UNSTABLE = "#cfe8cf", "#f2c4c4"


def _fmt_point(p):
    return f"({p[0]:g}, {p[1]:g}) m"


def _color_limits(v):
    """A colour range centred on 0 that the poles near a singular rig do not flatten: +- twice
    the median |value| (the calibrated loop is 1), saturated beyond."""
    finite = np.abs(v[np.isfinite(v)])
    lim = 2.0 * float(np.median(finite)) if finite.size else 1.0
    return TwoSlopeNorm(0.0, -lim, lim) if lim > 0 else Normalize(-1.0, 1.0)


def _contour(ax, x, y, z, level, **kw):
    """A contour at `level`, or None where z does not cross it (matplotlib would warn)."""
    finite = z[np.isfinite(z)]
    if finite.size == 0 or not (finite.min() < level < finite.max()):
        return None
    return ax.contour(x, y, z, levels=[level], **kw)


def eigen_map(ax, result, colorbar=True):
    """min Re(eig M) over the vergence error (deg) and the baseline error (cm) of a
    vservo.analysis.hager.vergence_baseline_map result, with the contour min Re = 0 (the
    continuous loop's stability limit, solid) and the edge of the overdamped set (the onset of
    underdamping of the sampled loop, dashed).  Returns {"mesh", "stability", "underdamping",
    "colorbar", "legend"} (None for a contour the map does not cross)."""
    r = result
    x, y = np.degrees(r.dtheta), 100.0 * r.dl
    z = np.ma.masked_invalid(r.min_re)
    mesh = ax.pcolormesh(x, y, z, shading="nearest", cmap="RdBu", norm=_color_limits(r.min_re))
    # the sign, not the value: min Re also changes sign through a pole (the reconstruction
    # at infinity), where a contour of the value would be drawn from a steep slope
    stability = _contour(ax, x, y, np.sign(r.min_re), 0.0, colors="black", linewidths=1.8)
    over = (r.code == 2).astype(float)
    underdamping = _contour(ax, x, y, over, 0.5, colors="black", linewidths=1.3,
                            linestyles="--")
    ax.set_xlabel("vergence error  θ̂ − θ (deg)", fontsize=options.label)
    ax.set_ylabel("baseline error  l̂ − l (cm)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    panel_title(ax, f"min Re eig M at P = {_fmt_point(r.point)}, l = {100 * r.l:g} cm, "
                    f"θ = {math.degrees(r.theta):g}°\nk = {r.k:g} 1/s, T = {1000 * r.T:.4g} ms, "
                    f"τ = {1000 * r.tau:.4g} ms: k_crit = {r.k_crit:.3g} 1/s")
    handles = [Line2D([], [], color="black", lw=1.6, label="min Re eig M = 0 (stability)"),
               Line2D([], [], color="black", lw=1.3, ls="--",
                      label="onset of underdamping (sampled loop)")]
    legend = ax.legend(handles=handles, fontsize=options.legend, loc="lower left")
    cb = None
    if colorbar:
        cb = ax.figure.colorbar(mesh, ax=ax)
        cb.set_label("min Re eig M", fontsize=options.label)
        cb.ax.tick_params(labelsize=options.tick)
    return {"mesh": mesh, "stability": stability, "underdamping": underdamping,
            "colorbar": cb, "legend": legend}


def default_grid(l, theta_hat):
    """(xs, ys) (m) for stable_region with theta = 0: three half-baselines either side and
    up to the lines' height there (theta_hat >= 0), or both discs, printed and corrected
    (theta_hat < 0)."""
    s = 0.5 * l
    if theta_hat < 0:
        cy, R = _h.disc_boundary(l, theta_hat)
        py, pR = _h.paper_disc_boundary(l, theta_hat)
        half, top = 1.15 * max(R, pR), 1.1 * max(cy + R, py + pR)
    else:
        half, top = 3.0 * s, max(4.0 * s, 1.3 * _h.cone_boundary(3.0 * s, l, theta_hat))
    return np.linspace(-half, half, 301), np.linspace(0.0, top, 301)


def stable_region(ax, l, theta, l_hat, theta_hat, xs=None, ys=None):
    """The points (m) where the loop with the true rig (l, theta) and the estimated one
    (l_hat, theta_hat) is stable (green) or not (red), the computed boundary (min Re = 0,
    black), the camera centres, and, for theta = 0, the paper's boundaries in metres: the lines
    (51)-(52) for theta_hat > 0; for theta_hat < 0 the disc (53) as printed (dashed) and the
    corrected disc, on which the baseline subtends 2 |theta_hat| (dotted).  The paper's units
    are half the baseline: (51)-(53) are drawn scaled by l/2.  Returns {"mesh", "boundary",
    "lines", "legend"}."""
    if xs is None or ys is None:
        gx, gy = default_grid(l, theta_hat)
        xs = gx if xs is None else xs
        ys = gy if ys is None else ys
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    v = _h.stable_region(l, theta, l_hat, theta_hat, xs, ys)
    side = np.where(np.isfinite(v), (v > 0).astype(float), np.nan)
    mesh = ax.pcolormesh(xs, ys, np.ma.masked_invalid(side), shading="nearest",
                         cmap=ListedColormap([UNSTABLE, STABLE]), vmin=0.0, vmax=1.0)
    boundary = _contour(ax, xs, ys, np.where(np.isfinite(v), np.sign(v), np.nan), 0.0,
                        colors="black", linewidths=0.8)
    lines = []
    s = 0.5 * l  # the paper's unit
    if theta == 0 and theta_hat > 0:
        t = math.tan(theta_hat)
        xr = np.linspace(-s, xs.max(), 200)
        xl = np.linspace(xs.min(), s, 200)
        lines += ax.plot(xl, -t * (xl - s), color="C1", lw=1.6, ls="--", label="eq. 51", zorder=3)
        lines += ax.plot(xr, t * (xr + s), color="C0", lw=1.6, ls="--", label="eq. 52", zorder=3)
    elif theta == 0 and theta_hat < 0:
        a = np.linspace(0.0, 2.0 * math.pi, 361)
        py, pR = _h.paper_disc_boundary(l, theta_hat)
        lines += ax.plot(pR * np.cos(a), py + pR * np.sin(a), color="C1", lw=1.6, ls="--",
                         label="eq. 53 as printed", zorder=3)
        cy, R = _h.disc_boundary(l, theta_hat)
        lines += ax.plot(R * np.cos(a), cy + R * np.sin(a), color="C0", lw=1.6, ls=":",
                         label="corrected: the disc on 2|θ̂|", zorder=3)
    lines += ax.plot([-s, s], [0.0, 0.0], "ks", ms=5, label="camera centres", clip_on=False,
                     zorder=4)
    ax.set_xlim(xs.min(), xs.max())
    ax.set_ylim(ys.min(), ys.max())
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)", fontsize=options.label)
    ax.set_ylabel("y (m)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    panel_title(ax, f"stable set: l = {100 * l:g} cm, θ = {math.degrees(theta):g}°, "
                    f"l̂ = {100 * l_hat:g} cm, θ̂ = {math.degrees(theta_hat):g}°")
    handles = [Line2D([], [], color=STABLE, lw=6, label="stable"),
               Line2D([], [], color=UNSTABLE, lw=6, label="unstable"),
               Line2D([], [], color="black", lw=1.0, label="min Re eig M = 0")] + lines
    legend = ax.legend(handles=handles, fontsize=options.legend, loc="upper right")
    return {"mesh": mesh, "boundary": boundary, "lines": lines, "legend": legend}


def figure(result=None, region=None, xs=None, ys=None):
    """A Figure of eigen_map(result) and/or stable_region(*region, xs, ys), region =
    (l, theta, l_hat, theta_hat) (m, rad), side by side."""
    panels = [p for p in (result, region) if p is not None]
    if not panels:
        raise ValueError("nothing to draw: give a map result, a region or both")
    fig = Figure(figsize=(6.4 * len(panels), 5.4), dpi=options.dpi, layout="constrained")
    axes = [fig.add_subplot(1, len(panels), i + 1) for i in range(len(panels))]
    if result is not None:
        eigen_map(axes[0], result)
    if region is not None:
        stable_region(axes[-1], *region, xs=xs, ys=ys)
    return fig
