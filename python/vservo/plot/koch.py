"""Figures of Koch 2010's grasping experiments (chapter 4), drawn from vservo-sim runs of
scenarios/koch/ (vservo.plot Runs, or anything indexed by the trace's column names: the
`grasp` group of the trace). The report vservo.report.koch2010 composes them:

    shade_phases(ax, run, names)             the phases of a run as bands behind the data
    estimate_errors(ax, runs, labels)        Fig. 4.3: |estimate - true point| (cm) over time
    trajectory_3d(ax, run)                   Figs. 4.4-4.5: the TCP's and the camera's paths,
                                             the estimates over time, the true point
    centre_image(ax, run, names)             (u, v) of the selection centre over time, tracked
                                             and true, the phases shaded
    study(ax_err, ax_fail, x, median, lo, hi, failed, labels)
                                             a study: the median 3-D error (mm) with its
                                             10-90 % band, the failure rate, against the level
    descent(ax_f, ax_p, run, threshold, marks)
                                             the contact force (sensor and true) and the
                                             penetration during the descent, the threshold and
                                             the stop marked

The panel functions draw on the given axes and return their artists. Importing the module
draws nothing and changes no setting.
"""
import numpy as np
from matplotlib.patches import Patch

from ._common import colours, options, panel_title

# One pale colour a phase (center, depth, approach, descend, close, lift): behind the data.
PHASE_COLOURS = ("#e8eef7", "#f7ede0", "#e6f2e6", "#f5e4e4", "#ede6f3", "#f2efe0")


def _style(ax, xlabel, ylabel):
    ax.set_xlabel(xlabel, fontsize=options.label)
    ax.set_ylabel(ylabel, fontsize=options.label)
    ax.tick_params(labelsize=options.tick)


def phase_spans(run, names):
    """[(name, t0, t1)] of the phases a run went through, in order (the trace's `phase`
    column indexes names; an index past them is the end)."""
    t, ph = np.asarray(run["t"], float), np.asarray(run["phase"], float)
    out = []
    if t.size == 0:
        return out
    starts = np.flatnonzero(np.r_[True, np.diff(ph) != 0])
    ends = np.r_[starts[1:], t.size]
    for s, e in zip(starts, ends):
        k = int(ph[s])
        if 0 <= k < len(names):
            out.append((names[k], float(t[s]), float(t[min(e, t.size - 1)])))
    return out


def shade_phases(ax, run, names):
    """Each phase of the run as a pale band; returns legend handles, one a phase."""
    handles = []
    for name, t0, t1 in phase_spans(run, names):
        k = list(names).index(name)
        ax.axvspan(t0, t1, color=PHASE_COLOURS[k % len(PHASE_COLOURS)], lw=0, zorder=0)
        handles.append(Patch(color=PHASE_COLOURS[k % len(PHASE_COLOURS)], label=name))
    return handles


def estimate_errors(ax, runs, labels, log=True):
    """The estimate's error |estimate - true point| (cm) against t (s), one colour a run
    (nan before the first estimate: no line there). Returns the lines."""
    lines = []
    for k, (r, lab) in enumerate(zip(runs, labels)):
        y = 100.0 * np.asarray(r["estimate_error"], float)
        lines += ax.plot(r["t"], y, color=colours(k), lw=1.2, label=lab)
    if log:
        ax.set_yscale("log")
    _style(ax, "t (s)", "estimate error (cm)")
    return lines


def trajectory_3d(ax, run, every=1):
    """The TCP's and the camera's true paths (m), the estimates (coloured by time) and the
    true tracked point at its first estimate's time. ax: a 3-D axes. Returns the artists."""
    out = []
    tcp = [np.asarray(run[f"tcp_{a}"], float) for a in "xyz"]
    cam = [np.asarray(run[f"camera_{a}"], float) for a in "xyz"]
    out += ax.plot(*tcp, color="C0", lw=1.4, label="TCP")
    out += ax.plot(*cam, color="C1", lw=1.0, ls="--", label="camera")
    est = np.array([np.asarray(run[f"estimate_{a}"], float) for a in "xyz"])
    ok = np.flatnonzero(np.all(np.isfinite(est), axis=0))[::every]
    if ok.size:
        out.append(ax.scatter(*est[:, ok], c=np.asarray(run["t"], float)[ok], cmap="viridis",
                              s=6, label="estimates (colour: time)", depthshade=False))
        p = [float(np.asarray(run[f"point_{a}"], float)[ok[0]]) for a in "xyz"]
        out.append(ax.scatter(*p, color="C3", marker="*", s=120, label="true point",
                              depthshade=False))
    out += ax.plot([tcp[0][0]], [tcp[1][0]], [tcp[2][0]], "ko", ms=4, label="start")
    ax.set_xlabel("x (m)", fontsize=options.label)
    ax.set_ylabel("y (m)", fontsize=options.label)
    ax.set_zlabel("z (m)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    return out


def centre_image(ax, run, names):
    """u and v (px) of the tracked selection centre (solid) and of the true centre (dotted)
    over time, the phases shaded. Returns (lines, phase handles)."""
    handles = shade_phases(ax, run, names)
    lines = []
    for k, c in enumerate("uv"):
        lines += ax.plot(run["t"], run[f"centre_{c}"], color=colours(k), lw=1.2, label=c)
        lines += ax.plot(run["t"], run[f"true_centre_{c}"], color=colours(k), lw=1.0, ls=":",
                         label=f"true {c}")
    _style(ax, "t (s)", "selection centre (px)")
    return lines, handles


def study(ax_err, ax_fail, x, median, lo, hi, failed, labels=None):
    """A study's levels x (numbers, or positions with `labels` as tick labels): the median
    3-D error (m, drawn in mm) with the 10-90 % band, and the failure rate (0..1). NaN where
    no run of a level succeeded. Returns the artists."""
    x = np.asarray(x, float)
    med, lo, hi = (1000.0 * np.asarray(v, float) for v in (median, lo, hi))
    out = [ax_err.fill_between(x, lo, hi, color="C0", alpha=0.2, lw=0, label="10-90 %")]
    out += ax_err.plot(x, med, "o-", color="C0", lw=1.4, label="median")
    out += ax_fail.plot(x, 100.0 * np.asarray(failed, float), "s-", color="C3", lw=1.4)
    ax_fail.set_ylim(-5, 105)
    for ax in (ax_err, ax_fail):
        if labels is not None:
            ax.set_xticks(x)
            ax.set_xticklabels(labels, fontsize=options.tick)
    ax_err.set_ylabel("3-D error (mm)", fontsize=options.label)
    ax_fail.set_ylabel("failed (% of runs)", fontsize=options.label)
    for ax in (ax_err, ax_fail):
        ax.tick_params(labelsize=options.tick)
    return out


def descent(ax_f, ax_p, run, threshold, marks):
    """The force sensor's reading and the true contact force (N), with the threshold, and
    the penetration (mm), against t (s) over the rows of `run` (the caller windows it);
    marks: [(t, label)] drawn on both panels. Returns the artists."""
    out = []
    out += ax_f.plot(run["t"], run["force"], color="C0", lw=1.0, label="force sensor")
    out += ax_f.plot(run["t"], run["force_true"], color="C1", lw=1.4, label="true force")
    out.append(ax_f.axhline(threshold, color="0.3", ls="--", lw=1.0,
                            label=f"threshold {threshold:g} N"))
    out += ax_p.plot(run["t"], 1000.0 * np.asarray(run["penetration"], float), color="C2",
                     lw=1.4, label="penetration")
    for k, (t, label) in enumerate(marks):
        for ax in (ax_f, ax_p):
            out.append(ax.axvline(t, color=colours(k + 3), ls=":", lw=1.2,
                                  label=label if ax is ax_f else None))
    _style(ax_f, "t (s)", "force (N)")
    _style(ax_p, "t (s)", "penetration (mm)")
    return out


def titled(ax, text):
    panel_title(ax, text)
