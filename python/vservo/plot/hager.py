"""Figures of Hager 1997's section IV-D (vservo.analysis.hager): the stability and damping of
the point-to-point stereo servo over vergence and baseline errors, and the stable set of
points of a miscalibrated rig with the paper's boundaries (51)-(53) drawn over it.

    eigen_map(ax, result)                    a vergence_baseline_map result: min Re(eig M),
                                             its zero contour and the onset of underdamping
    stable_region(ax, l, theta, l_hat, theta_hat, xs=None, ys=None)
                                             the stable points (m) and the analytic boundaries
    figure(result=None, region=None)         a Figure of either or both panels

a run of a stereo skill (controller.type stereo_skill, scenarios/hager/):

    skill_panels(run)                        a Figure: the task errors |task_NAME| (m, log),
                                             the image error e_norm (log), the screw, the
                                             tool's path in 3-D (the panels with data)

and the experiments of its section V (the report vservo.report.hager1997 draws them from
vservo-sim runs: vservo.plot Runs, or anything indexed by column name):

    positioning(ax, runs, component)         Fig. 3: one component of the tool point minus the
                                             target (mm) against time, one colour a run
    edge_angles(run, edge)                   the tool edge's angles with the world X-Z and Y-Z
                                             planes (rad) at each row of a run
    alignment(ax, runs, edge, plane)         Fig. 4: one of those angles (deg) against time
    error_histogram(ax, values)              a Monte Carlo's errors (m, drawn in mm), marks
    overshoot_sweep(ax, x, overshoot)        overshoot against a swept parameter (log), the
                                             criterion and the onset marked
    median_lines(ax, x, series)              medians against a study's levels (log)
    trial_errors(ax, x, y, ok)               each trial's two final errors, the success box

The panel functions draw on the given axes and return their artists; `figure` makes a
vservo.plot Figure (no pyplot).  Importing the module draws nothing and changes no setting.
"""
import math

import numpy as np
from matplotlib.colors import ListedColormap, Normalize, TwoSlopeNorm
from matplotlib.lines import Line2D
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)

from ..analysis import hager as _h
from ._common import (Figure, InputError, as_runs, colours, envelope, grid_figure, holds_data, options,
                      panel_title, run_name, thin_path)
from .servo import law_unit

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
    ax.set_xlabel(r"vergence error  $\hat\theta - \theta$ (deg)", fontsize=options.label)
    ax.set_ylabel(r"baseline error  $\hat l - l$ (cm)", fontsize=options.label)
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
                         label=r"corrected: the disc on $2|\hat\theta|$", zorder=3)
    lines += ax.plot([-s, s], [0.0, 0.0], "ks", ms=5, label="camera centres", clip_on=False,
                     zorder=4)
    ax.set_xlim(xs.min(), xs.max())
    ax.set_ylim(ys.min(), ys.max())
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)", fontsize=options.label)
    ax.set_ylabel("y (m)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    panel_title(ax, f"stable set: $l$ = {100 * l:g} cm, $\\theta$ = {math.degrees(theta):g}°, "
                    f"$\\hat l$ = {100 * l_hat:g} cm, $\\hat\\theta$ = {math.degrees(theta_hat):g}°")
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


# ----------------------------------------------------------------------------- a skill's run

def task_names(run):
    """The skills of a run with a true task error task_NAME_x, _y, _z, in column order."""
    return [c[5:-2] for c in run.cols if c.startswith("task_") and c.endswith("_x")
            and all(run.has(c[:-1] + a) for a in "yz")]


def _log_lines(ax, t, series):
    """(label, y) on a log axis, the samples <= 0 left out; the panel says how many."""
    hidden = 0
    for k, (label, y) in enumerate(series):
        bad = np.isfinite(y) & (y <= 0)
        hidden += int(bad.sum())
        ax.plot(*envelope(t, np.where(bad, np.nan, y)), color=colours(k), lw=1.3, label=label)
    ax.set_yscale("log")
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    if hidden:
        ax.text(0.99, 0.02, f"{hidden} samples = 0 not drawn (log scale)",
                transform=ax.transAxes, ha="right", va="bottom", fontsize=options.note,
                color="0.3")


def skill_panels(run, title=None):
    """One stereo-skill run (a vservo.Result, a DataFrame or a CSV path) as a Figure of the
    panels it has data for: the true task error |task_NAME| of each skill (m, log), the
    image error |e| (e_norm, log) with the stop threshold, the commanded screw (v, m/s;
    w, rad/s; world axes) and the tool's true path in 3-D (start circle, end square)."""
    r = as_runs(run)[0]
    t = r["t"]
    tasks = [(name, np.sqrt(sum(r[f"task_{name}_{a}"] ** 2 for a in COMPONENTS)))
             for name in task_names(r)]
    tasks = [(name, y) for name, y in tasks if np.any(np.isfinite(y) & (y > 0))]
    draw = []
    if tasks:
        draw.append("task")
    if r.has("e_norm") and np.any(np.isfinite(r["e_norm"]) & (r["e_norm"] > 0)):
        draw.append("e_norm")
    for part in ("v", "w"):
        if any(holds_data(r, f"{part}_{a}") for a in COMPONENTS):
            draw.append(part)
    if all(r.has(f"tool_{a}") for a in COMPONENTS) and \
            np.isfinite(np.column_stack([r[f"tool_{a}"] for a in COMPONENTS])).all(axis=1).any():
        draw.append("tool")
    if not draw:
        raise InputError(f"{run_name(r)}: no stereo-skill columns with data (task_NAME_x, "
                         "e_norm, v_x, tool_x): not a skill (controller.type stereo_skill)?")
    fig, nrows, ncols = grid_figure(len(draw), 5.4, 4.2)
    for k, what in enumerate(draw):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d" if what == "tool" else None)
        if what == "task":
            _log_lines(ax, t, [(f"|task_{name}|", y) for name, y in tasks])
            ax.set_ylabel("task error (m)", fontsize=options.label)
            ax.legend(fontsize=options.legend, loc="best")
            panel_title(ax, "true task errors (log scale)")
        elif what == "e_norm":
            _log_lines(ax, t, [("|e|", r["e_norm"])])
            stop = r.param("controller.stop.e_norm")
            if isinstance(stop, (int, float)) and stop > 0:
                ax.axhline(stop, color="0.4", ls="--", lw=0.9, label=f"stop: |e| < {stop:g}")
                ax.legend(fontsize=options.legend, loc="best")
            unit = law_unit(r)
            ax.set_ylabel(f"|e| ({unit})" if unit else "|e|", fontsize=options.label)
            panel_title(ax, "image error norm |e| (e_norm, log scale)")
        elif what in ("v", "w"):
            for j, a in enumerate(COMPONENTS):
                ax.plot(*envelope(t, r[f"{what}_{a}"]), color=colours(j), lw=1.2,
                        label=f"{what}_{a}")
            ax.axhline(0.0, color="0.5", lw=0.6)
            ax.set_ylabel(f"{what} ({'m/s' if what == 'v' else 'rad/s'})",
                          fontsize=options.label)
            ax.legend(fontsize=options.legend, loc="best")
            ax.grid(True, lw=0.3, alpha=0.6)
            panel_title(ax, "commanded screw: " + ("velocity v" if what == "v"
                                                   else "angular velocity w"))
        else:
            x, y, z = (r[f"tool_{a}"] for a in COMPONENTS)
            ax.plot(*thin_path(x, y, z), color="C0", lw=1.4, label="tool")
            ok = np.flatnonzero(np.isfinite(x) & np.isfinite(y) & np.isfinite(z))
            ax.plot([x[ok[0]]], [y[ok[0]]], [z[ok[0]]], marker="o", color="C0", mec="k",
                    ls="none", label="start")
            ax.plot([x[ok[-1]]], [y[ok[-1]]], [z[ok[-1]]], marker="s", color="C0", mec="k",
                    ls="none", label="end")
            ax.set_xlabel("x (m)", fontsize=options.label)
            ax.set_ylabel("y (m)", fontsize=options.label)
            ax.set_zlabel("z (m)", fontsize=options.label)
            ax.legend(fontsize=options.legend, loc="upper left")
            panel_title(ax, "the tool's true path (world, m)")
        ax.tick_params(labelsize=options.tick)
        if what != "tool":
            ax.set_xlabel("t (s)", fontsize=options.label)
    if title is None:
        names = ", ".join(name for name in task_names(r)) or "no task"
        title = f"{r.describe()}: stereo skill ({names})"
        m = ((r.meta or {}).get("metrics") or {}).get("skill")
        if isinstance(m, dict) and "converged" in m:
            title += (f", converged at {float(m['converged_at']):.3g} s"
                      if m["converged"] and m.get("converged_at") is not None
                      else ", not converged")
    fig.suptitle(title, fontsize=options.suptitle)
    return fig


# ----------------------------------------------------------------------------- section V

COMPONENTS = ("x", "y", "z")
MARKS = ("C1", "C2", "C4", "C5", "C6")  # reference lines: not the data's C0, the onset's C3
PLANES = {"xz": "X-Z", "yz": "Y-Z"}


def _labels(runs, labels):
    if labels is None:
        labels = [getattr(r, "label", None) or f"run {k + 1}" for k, r in enumerate(runs)]
    if len(labels) != len(runs):
        raise ValueError(f"{len(labels)} labels for {len(runs)} runs")
    return list(labels)


def positioning(ax, runs, component, labels=None, skill="pp1"):
    """Fig. 3: the true task error `task_<skill>_<component>` of a point-to-point skill (the
    tool point minus the target point, m: the tool's position relative to the target) in mm
    against t (s), one colour a run.  Returns the lines."""
    if component not in COMPONENTS:
        raise ValueError(f"component '{component}': expected one of x, y, z")
    lines = []
    for k, (r, lab) in enumerate(zip(runs, _labels(runs, labels))):
        y = 1000.0 * np.asarray(r[f"task_{skill}_{component}"], dtype=float)
        lines += ax.plot(r["t"], y, color=colours(k), lw=1.3, label=lab)
    ax.axhline(0.0, color="0.5", lw=0.8, zorder=0)
    ax.set_xlabel("t (s)", fontsize=options.label)
    ax.set_ylabel(f"tool − target, {component} (mm)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    return lines


def rotations(tu):
    """The rotation matrices (n, 3, 3) of theta-u vectors (n, 3) (rad), Rodrigues' formula."""
    w = np.atleast_2d(np.asarray(tu, dtype=float))
    theta = np.linalg.norm(w, axis=1)
    safe = np.where(theta > 1e-15, theta, 1.0)
    k = w / safe[:, None]
    K = np.zeros((len(w), 3, 3))
    K[:, 0, 1], K[:, 0, 2], K[:, 1, 2] = -k[:, 2], k[:, 1], -k[:, 0]
    K[:, 1, 0], K[:, 2, 0], K[:, 2, 1] = k[:, 2], -k[:, 1], k[:, 0]
    s, c = np.sin(theta)[:, None, None], (1.0 - np.cos(theta))[:, None, None]
    return np.eye(3) + s * K + c * (K @ K)


def edge_directions(run, edge):
    """The tool edge (a vector in the tool frame, m) in the world at each row of a run: its
    tool_tux, tool_tuy, tool_tuz (theta-u, world) applied to it, as unit vectors (n, 3)."""
    tu = np.column_stack([np.asarray(run[f"tool_tu{a}"], dtype=float) for a in COMPONENTS])
    d = rotations(tu) @ np.asarray(edge, dtype=float)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def plane_angles(d):
    """(angle with the world X-Z plane, angle with the Y-Z plane) (rad) of directions (n, 3):
    the asin of their y and x components."""
    d = np.atleast_2d(np.asarray(d, dtype=float))
    d = d / np.linalg.norm(d, axis=1, keepdims=True)
    return np.arcsin(np.clip(d[:, 1], -1, 1)), np.arcsin(np.clip(d[:, 0], -1, 1))


def edge_angles(run, edge):
    """Fig. 4's two angles (rad) of the tool edge at each row: with X-Z and with Y-Z."""
    return plane_angles(edge_directions(run, edge))


def alignment(ax, runs, edge, plane, labels=None, target=None):
    """Fig. 4: the angle (deg) of the tool edge `edge` (tool frame) with the world plane
    `plane` ("xz" or "yz") against t (s), one colour a run; `target`: the target edge (world),
    whose angle is drawn dashed.  Returns the lines."""
    if plane not in PLANES:
        raise ValueError(f"plane '{plane}': expected xz or yz")
    which = 0 if plane == "xz" else 1
    lines = []
    for k, (r, lab) in enumerate(zip(runs, _labels(runs, labels))):
        a = edge_angles(r, edge)[which]
        lines += ax.plot(r["t"], np.degrees(a), color=colours(k), lw=1.3, label=lab)
    if target is not None:
        goal = math.degrees(float(plane_angles(target)[which][0]))
        lines.append(ax.axhline(goal, color="0.3", lw=1.0, ls="--", label="target edge"))
    ax.set_xlabel("t (s)", fontsize=options.label)
    ax.set_ylabel(f"angle with the {PLANES[plane]} plane (deg)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    return lines


def error_histogram(ax, values, label, bins=20, marks=(), log=False, colour="C0"):
    """A histogram of errors `values` (m) in mm; log: logarithmic bins and x axis.  marks:
    [(value in m, label, line style)] drawn as vertical lines.  Returns (patches, lines)."""
    v = 1000.0 * np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if log:
        v = v[v > 0]
        lo, hi = (float(v.min()), float(v.max())) if v.size else (1e-3, 1.0)
        if hi <= lo:
            lo, hi = lo / 2.0, hi * 2.0
        bins = np.geomspace(lo, hi, int(bins) + 1) if np.isscalar(bins) else bins
        ax.set_xscale("log")
    _, _, patches = ax.hist(v, bins=bins, color=colour, alpha=0.55, label=label,
                            histtype="stepfilled", edgecolor=colour)
    lines = []
    for k, (x, text, style) in enumerate(marks):
        lines.append(ax.axvline(1000.0 * x, color=MARKS[k % len(MARKS)], ls=style, lw=1.3,
                                label=text))
    ax.set_ylabel("trials", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    return patches, lines


def overshoot_sweep(ax, x, overshoot, threshold, onset=None, marks=(), scale=1.0,
                    floor=1e-12, label="overshoot"):
    """Overshoot (a fraction of the start's task error) against a swept parameter x (drawn
    times `scale`), log y: zeros at `floor` (hollow), the criterion `threshold` (dotted), the
    simulated onset (solid) and marks [(x, label, style)] (x unscaled).  Returns the lines."""
    x = scale * np.asarray(x, dtype=float)
    o = np.asarray(overshoot, dtype=float)
    order = np.argsort(x)
    x, o = x[order], o[order]
    shown = np.maximum(o, floor)
    lines = ax.plot(x, shown, color="C0", lw=1.0, label=label)
    over = o > threshold
    lines += ax.plot(x[over], shown[over], "o", color="C0", ms=3.5)
    lines += ax.plot(x[~over], shown[~over], "o", mfc="none", color="C0", ms=3.5,
                     label=f"≤ {threshold:g} (0 drawn at {floor:g})")
    ax.set_yscale("log")
    lines.append(ax.axhline(threshold, color="0.4", ls=":", lw=1.0, label="criterion"))
    if onset is not None:
        lines.append(ax.axvline(scale * onset, color="C3", lw=1.6,
                                label=f"simulated onset {scale * onset:.4g}"))
    for k, (v, text, style) in enumerate(marks):
        lines.append(ax.axvline(scale * v, color=MARKS[k % len(MARKS)], ls=style, lw=1.3,
                                label=text))
    ax.set_ylabel("overshoot (fraction of the start error)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    return lines


def median_lines(ax, x, series, log=True):
    """One line with markers per entry of series {label: y} over x (a study's medians
    against its levels), log y.  Returns the lines."""
    lines = []
    for k, (label, y) in enumerate(series.items()):
        lines += ax.plot(x, y, "o-", color=colours(k), lw=1.4, ms=5, label=label)
    if log:
        ax.set_yscale("log")
    ax.tick_params(labelsize=options.tick)
    return lines


def trial_errors(ax, x, y, ok, box=None, labels=None, log=False):
    """Each trial's two final errors (x, y) (drawn as given), a success (ok) filled, a failure
    hollow; box (x_max, y_max): the success criterion, drawn dashed from the axes' lower
    left; log: both axes logarithmic.  Returns the artists."""
    x, y, ok = np.asarray(x, float), np.asarray(y, float), np.asarray(ok, bool)
    if log:
        ax.set_xscale("log")
        ax.set_yscale("log")
    art = ax.plot(x[ok], y[ok], "o", color="C2", ms=5, label=f"success ({int(ok.sum())})")
    art += ax.plot(x[~ok], y[~ok], "o", mfc="none", color="C3", ms=5,
                   label=f"failure ({int((~ok).sum())})")
    if box is not None:
        bx, by = box
        fx, fy = np.isfinite(x) & (x > 0), np.isfinite(y) & (y > 0)
        x0 = min(float(x[fx].min()), bx) / 3.0 if log and fx.any() else (bx / 100 if log else 0.0)
        y0 = min(float(y[fy].min()), by) / 3.0 if log and fy.any() else (by / 100 if log else 0.0)
        art += ax.plot([x0, bx, bx], [by, by, y0], color="0.3", ls="--", lw=1.0,
                       label="criterion")
    if labels:
        ax.set_xlabel(labels[0], fontsize=options.label)
        ax.set_ylabel(labels[1], fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    return art
