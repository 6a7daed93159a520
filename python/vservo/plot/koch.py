"""Figures of Koch 2010's grasping experiments (chapter 4), drawn from vservo-sim runs of
scenarios/koch/ (a vservo.Result, a trace DataFrame, a CSV path, a vservo.plot Run, or a dict
of the trace's columns: the `grasp` group of the trace). The report vservo.report.koch2010
composes them:

    grasp_panels(run)                        a Figure of one grasp: the panels below that the
                                             run has data for, the phases named and shaded
    phase_names(run)                         the phases' names (the parameters' or "phase k")
    shade_phases(ax, run, names=None)        the phases of a run as bands behind the data
    estimate_errors(ax, runs, labels=None)   Fig. 4.3: |estimate - true point| (cm) over time
    trajectory_3d(ax, run)                   Figs. 4.4-4.5: the TCP's and the camera's paths,
                                             the estimates over time, the true point
    centre_image(ax, run, names=None)        (u, v) of the selection centre over time, tracked
                                             and true, the phases shaded
    study(ax_err, ax_fail, x, median, lo, hi, failed, labels)
                                             a study: the median 3-D error (mm) with its
                                             10-90 % band, the failure rate, against the level
    descent(ax_f, ax_p, run, threshold, marks)
                                             the contact force (sensor and true) and the
                                             penetration during the descent, the threshold and
                                             the stop marked

The panel functions draw on the given axes and return their artists; names=None takes the
phases' names from the run (phase_names). Importing the module draws nothing and changes no
setting.
"""
import numpy as np
from matplotlib.patches import Patch
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)

from ._common import InputError, Run, colours, grid_figure, options, panel_title, run_name

# One pale colour a phase (center, depth, approach, descend, close, lift): behind the data.
PHASE_COLOURS = ("#e8eef7", "#f7ede0", "#e6f2e6", "#f5e4e4", "#ede6f3", "#f2efe0")


def _style(ax, xlabel, ylabel):
    ax.set_xlabel(xlabel, fontsize=options.label)
    ax.set_ylabel(ylabel, fontsize=options.label)
    ax.tick_params(labelsize=options.tick)


def phase_names(run):
    """The names of a grasp's phases, in order: each of the parameters' controller.phases
    by its name, else its behaviour (`do`), else the sidecar's metrics.grasp.phases; without
    parameters "phase k" for each index the trace's `phase` column reaches."""
    run = Run.of(run)
    phases = run.param("controller.phases")
    listed = ((run.meta or {}).get("metrics") or {}).get("grasp") or {}
    listed = listed.get("phases") if isinstance(listed, dict) else None
    if isinstance(phases, list) and phases:
        return [_phase_name(p, listed, k) for k, p in enumerate(phases)]
    if isinstance(listed, list) and listed:
        return [str(n) for n in listed]
    ph = np.asarray(run["phase"], float) if run.has("phase") else np.array([])
    top = int(np.nanmax(ph)) if np.isfinite(ph).any() else -1
    return [f"phase {k}" for k in range(top + 1)]


def _phase_name(phase, listed, k):
    if isinstance(phase, dict):
        for key in ("name", "do"):
            if isinstance(phase.get(key), str) and phase[key]:
                return phase[key]
    if isinstance(listed, list) and k < len(listed):
        return str(listed[k])
    return f"phase {k}"


def phase_spans(run, names=None):
    """[(name, t0, t1)] of the phases a run went through, in order (the trace's `phase`
    column indexes names; an index past them is the end)."""
    run = Run.of(run)
    names = phase_names(run) if names is None else names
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


def shade_phases(ax, run, names=None):
    """Each phase of the run as a pale band; returns legend handles, one a phase."""
    run = Run.of(run)
    names = phase_names(run) if names is None else names
    handles = []
    for name, t0, t1 in phase_spans(run, names):
        k = list(names).index(name)
        ax.axvspan(t0, t1, color=PHASE_COLOURS[k % len(PHASE_COLOURS)], lw=0, zorder=0)
        handles.append(Patch(color=PHASE_COLOURS[k % len(PHASE_COLOURS)], label=name))
    return handles


def estimate_errors(ax, runs, labels=None, log=True):
    """The estimate's error |estimate - true point| (cm) against t (s), one colour a run (a
    run, or a list of them; labels: default "run 1", ...; nan before the first estimate: no
    line there). Returns the lines."""
    runs = [Run.of(r) for r in (runs if isinstance(runs, (list, tuple)) else [runs])]
    labels = labels if labels is not None else [f"run {k + 1}" for k in range(len(runs))]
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
    run = Run.of(run)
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


def centre_image(ax, run, names=None):
    """u and v (px) of the tracked selection centre (solid) and of the true centre (dotted)
    over time, the phases shaded. Returns (lines, phase handles)."""
    run = Run.of(run)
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
    the penetration (mm), against t (s) over the rows of `run` (the caller windows it;
    threshold None: not drawn); marks: [(t, label)] drawn on both panels. Returns the artists."""
    run = Run.of(run)
    out = []
    out += ax_f.plot(run["t"], run["force"], color="C0", lw=1.0, label="force sensor")
    out += ax_f.plot(run["t"], run["force_true"], color="C1", lw=1.4, label="true force")
    if threshold is not None:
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


def _finite(run, name):
    return run.has(name) and bool(np.isfinite(np.asarray(run[name], float)).any())


def _descent_window(run, names):
    """The rows from 0.5 s before the descent's end to 0.6 s after it (the contact and the
    stop, as the report draws them), as a new Run; None when the run did not descend or has
    no force columns."""
    if "descend" not in names or not all(run.has(c) for c in ("force", "force_true",
                                                               "penetration")):
        return None
    t, ph = np.asarray(run["t"], float), np.asarray(run["phase"], float)
    idx = np.flatnonzero(ph == names.index("descend"))
    if not idx.size:
        return None
    w = Run.of({c: run[c] for c in ("t", "force", "force_true", "penetration")})
    w.window(float(t[idx[-1]]) - 0.5, float(t[idx[-1]]) + 0.6)
    return w


def _threshold(run, names):
    until = run.param(f"controller.phases.{names.index('descend')}.until.force_above")
    return float(until) if isinstance(until, (int, float)) else None


def grasp_panels(run, title=None):
    """One grasp (controller.type phases: a vservo.Result, a DataFrame or a CSV path) as a
    Figure of the panels it has data for: the TCP's and the camera's paths with the
    estimates in 3-D, the selection centre in the image and the estimate's error over time
    (the phases shaded, named by phase_names), and once the run descended the force and
    the penetration with the threshold and the sidecar's crossing and stop times."""
    run = Run.of(run)
    for c in ("t", "phase"):
        if not run.has(c):
            raise InputError(f"{run_name(run)}: missing column '{c}': not a grasp "
                             "(controller.type phases)?")
    names = phase_names(run)
    grasp = ((run.meta or {}).get("metrics") or {}).get("grasp") or {}
    draw = []
    if all(_finite(run, f"tcp_{a}") for a in "xyz") and all(run.has(f"{w}_{a}") for a in "xyz"
                                                            for w in ("camera", "estimate",
                                                                      "point")):
        draw.append(("3d", "paths and estimates (m)"))
    if all(_finite(run, c) for c in ("centre_u", "centre_v")):
        draw.append(("centre", "the selection centre in the image"))
    if _finite(run, "estimate_error") and np.nanmax(run["estimate_error"]) > 0:
        draw.append(("estimate", "|estimate - true point|"))
    window = _descent_window(run, names)
    if window is not None:
        draw += [("force", "the descent: contact force"), ("penetration", "penetration")]
    if not draw:
        raise InputError(f"{run_name(run)}: no grasp columns with data (tcp_*, centre_u, "
                         "estimate_error, force)")
    fig, nrows, ncols = grid_figure(len(draw), 5.6, 4.6)
    axes = {what: fig.add_subplot(nrows, ncols, k + 1, projection="3d" if what == "3d" else None)
            for k, (what, _) in enumerate(draw)}
    phase_handles = []
    for what, text in draw:
        ax = axes[what]
        if what == "3d":
            trajectory_3d(ax, run, every=max(1, run.n // 400))
            ax.legend(fontsize=options.legend, loc="upper left")
        elif what == "centre":
            lines, phase_handles = centre_image(ax, run, names)
            ax.legend(handles=lines + phase_handles, fontsize=options.legend, ncol=2)
        elif what == "estimate":
            shade_phases(ax, run, names)
            estimate_errors(ax, [run], ["estimate error"])
        elif what == "force":
            marks = [(grasp[k], label) for k, label in
                     (("t_force_cross", "true force above the threshold"),
                      ("t_descent_end", "descent ended"))
                     if isinstance(grasp.get(k), (int, float))]
            descent(ax, axes["penetration"], window, _threshold(run, names), marks)
            ax.legend(fontsize=options.legend)
        panel_title(ax, text)
    if title is None:
        title = run.describe()
        if isinstance(grasp.get("phase_reached"), str):
            title += f": reached {grasp['phase_reached']}"
            if grasp.get("success"):
                title += ", grasped"
            elif grasp.get("failure") not in (None, "", "none"):
                title += f", failed ({grasp['failure']})"
    fig.suptitle(title, fontsize=options.suptitle)
    return fig
