"""The plots a visual-servo user looks at first, for any robot: the error norm on a log scale,
the features' paths in each camera's image plane, and overlays of any columns of several runs
(each run one colour in every panel, or each run's difference from a reference run).
"""
import re

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle

from ._common import (Figure, InputError, as_runs, colours, envelope, kind_of, options,
                      panel_title, run_name, thin_path)


# ----------------------------------------------------------------------------- features

class Feature:
    """One image point of a camera: its columns u, v, u_des, v_des and seen (u_des, v_des:
    None when the run has no goal image, seen: None when not in the trace)."""

    def __init__(self, camera, name, u, v, u_des=None, v_des=None, seen=None):
        self.camera, self.name = camera, name
        self.u, self.v, self.u_des, self.v_des, self.seen = u, v, u_des, v_des, seen

    @property
    def goal(self):
        return self.u_des is not None


def camera_names(run):
    """The listed cameras' names, else the stereo rig's (Hager's left and right)."""
    cams = run.parameters.get("cameras")
    if isinstance(cams, list):
        return [c["name"] for c in cams if isinstance(c, dict) and isinstance(c.get("name"), str)]
    names = run.param("stereo_rig.names")
    return [n for n in names if isinstance(n, str)] if isinstance(names, list) else []


def image_features(run, goal=False):
    """{camera: [Feature, ...]} in column order: every listed camera's CAM_FEAT_u/_v, with
    their _u_des/_v_des when the run has them (a point, or a segment's centre), and for the
    thesis SCARA the overhead camera's O1 (I1, J1) and O2 (I2, J2). A column prefix is split
    into camera and feature by the camera names of the run's parameters; without them (a
    bare DataFrame) at its first underscore, and only a prefix with _seen or _des columns is
    a feature (Koch's centre_u, centre_v are not). goal: only the features with _des."""
    cams = sorted(camera_names(run), key=len, reverse=True)
    out = {}
    for name in run.cols:
        if not name.endswith("_u") or not run.has(name[:-2] + "_v"):
            continue
        prefix = name[:-2]
        des = [prefix + s for s in ("_u_des", "_v_des")]
        has_goal = all(run.has(c) for c in des)
        seen = prefix + "_seen" if run.has(prefix + "_seen") else None
        cam = next((c for c in cams if prefix.startswith(c + "_")), None)
        if cam is None:
            if cams or not (has_goal or seen):
                continue
            cam = prefix.split("_", 1)[0] if "_" in prefix else prefix
        if goal and not has_goal:
            continue
        feat = prefix[len(cam) + 1:] or prefix
        out.setdefault(cam, []).append(Feature(cam, feat, name, prefix + "_v",
                                               *(des if has_goal else (None, None)), seen))
    if not out and all(run.has(c) for c in ("I1", "J1", "I2", "J2")):
        thesis_goal = all(run.has(f"{c}{m}_des") for c in "IJ" for m in "12")
        if thesis_goal or not goal:
            out["overhead"] = [Feature("overhead", f"O{m}", f"I{m}", f"J{m}",
                                       *((f"I{m}_des", f"J{m}_des") if thesis_goal
                                         else (None, None))) for m in "12"]
    return out


def image_size(run, camera):
    for c in run.parameters.get("cameras", []) if isinstance(run.parameters.get("cameras"), list) else []:
        if isinstance(c, dict) and c.get("name") == camera and isinstance(c.get("size"), list):
            return tuple(float(x) for x in c["size"][:2])
    names, size = run.param("stereo_rig.names"), run.param("stereo_rig.size")
    if isinstance(names, list) and camera in names and isinstance(size, list):
        return tuple(float(x) for x in size[:2])
    return None


def seen_values(run, f, col):
    y = run[col]
    if f.seen is None:
        return y
    return np.where(run[f.seen] > 0.5, y, np.nan)


def other_plots(run, tried):
    """The end of a one-line message: which plot fits a run that `tried` cannot draw."""
    kind = kind_of(run)
    if kind == "joints" and tried != "error_norm":
        return "plot its joint errors with vservo.plot.error_norm"
    fits = []
    if kind == "grasp":
        fits.append("vservo.plot.koch.grasp_panels")
    elif kind in ("thesis", "servo", "skill"):
        fits.append("vservo.plot.panels")
    if tried != "image_plane" and image_features(run):
        fits.append("vservo.plot.image_plane")
    if not fits:
        return "plot its columns with vservo.plot.overlay(run, columns)"
    return "plot it with " + " or ".join(fits)


# ----------------------------------------------------------------------------- image plane

def image_plane(runs, labels=None, cameras=None, title=None, desired_path=None,
                label_keys=None):
    """Each camera's image plane (one panel a camera): every feature's path (u, v) in px, its
    start (circle) and where it ended (square); where the run has the goal image (_u_des,
    _v_des), the goal at the end (star) and the desired path dashed when the desired image
    moves (desired_path=None: when it moves more than 1 px). Samples where the camera did
    not see the feature are left out, and so are the features it never saw and the cameras
    that saw none. The image is drawn as its frame (the camera's `size`) with v down, as
    pixel rows go; the thesis overhead camera (I, J) keeps J up, as the thesis draws it.

    One run: one colour a feature. Several: one colour a run (its label in the legend), the
    first run's desired image in black. cameras: the names to draw (default: all); labels,
    label_keys as overlay's. A run without image columns raises InputError naming the plot
    that fits."""
    runs = as_runs(runs, labels, label_keys)
    first = runs[0]
    feats = image_features(first)
    if not feats:
        raise InputError(f"{run_name(first)}: no camera image columns (CAM_FEAT_u, _v; I1, "
                         f"J1, ... of the thesis SCARA): {other_plots(first, 'image_plane')}")
    if cameras is not None:
        cameras = [cameras] if isinstance(cameras, str) else list(cameras)
        for c in cameras:
            if c not in feats:
                raise InputError(f"camera '{c}': not in the run (cameras: {', '.join(feats)})")
        feats = {c: feats[c] for c in cameras}
    # a feature no run saw and without a goal would be an empty entry; a camera of them,
    # an empty panel
    feats = {cam: [f for f in fs if f.goal or any(_seen_once(r, f) for r in runs)]
             for cam, fs in feats.items()}
    feats = {cam: fs for cam, fs in feats.items() if fs}
    if not feats:
        raise InputError(f"{run_name(first)}: no camera saw a feature: "
                         f"{other_plots(first, 'image_plane')}")
    many = len(runs) > 1
    n = len(feats)
    fig = Figure(figsize=(6.4 * n, 5.6), dpi=options.dpi, layout="constrained")
    axes = fig.subplots(1, n, squeeze=False)[0]
    for ax, (cam, fs) in zip(axes, feats.items()):
        goals = False
        for i, f in enumerate(fs):
            colour_f = "k" if many else colours(i)
            if f.goal:
                goals = True
                ud, vd = first[f.u_des], first[f.v_des]
                moves = desired_path
                if moves is None:
                    span = np.nanmax(np.hypot(ud - ud[-1], vd - vd[-1]), initial=0.0)
                    moves = bool(span > 1.0)
                if moves:
                    ax.plot(*thin_path(ud, vd), color=colour_f, ls="--", lw=0.9, alpha=0.7,
                            zorder=3)
                ax.plot([ud[-1]], [vd[-1]], marker="*", ms=13, color=colour_f, mec="k",
                        mew=0.6, ls="none", zorder=6)
            for k, r in enumerate(runs):
                if not _seen_once(r, f):
                    continue
                c = colours(k) if many else colours(i)
                u, v = seen_values(r, f, f.u), seen_values(r, f, f.v)
                ax.plot(*thin_path(u, v), color=c, lw=1.4, alpha=0.9, zorder=4)
                ok = np.flatnonzero(np.isfinite(u) & np.isfinite(v))
                ax.plot([u[ok[0]]], [v[ok[0]]], marker="o", ms=6, color=c, mec="k",
                        mew=0.6, ls="none", zorder=5)
                ax.plot([u[ok[-1]]], [v[ok[-1]]], marker="s", ms=5, color=c, mec="k",
                        mew=0.6, ls="none", zorder=5)
                if not many:
                    ax.annotate(f.name, (u[ok[0]], v[ok[0]]), textcoords="offset points",
                                xytext=(5, 5), fontsize=options.note, color=c)
        size = image_size(first, cam)
        if size:
            ax.add_patch(Rectangle((0, 0), size[0], size[1], fill=False, ec="0.4", lw=0.8,
                                   zorder=1))
        ax.set_aspect("equal", adjustable="datalim")
        if cam != "overhead" or size:  # pixel rows go down
            ax.invert_yaxis()
        thesis = cam == "overhead" and not size
        ax.set_xlabel("I (px)" if thesis else "u (px)", fontsize=options.label)
        ax.set_ylabel("J (px)" if thesis else "v (px)", fontsize=options.label)
        ax.tick_params(labelsize=options.tick)
        ax.grid(True, lw=0.3, alpha=0.6)
        panel_title(ax, f"camera {cam}: {len(fs)} feature{'s' if len(fs) > 1 else ''} in the image")
        handles = [Line2D([], [], marker="o", color="0.3", mec="k", ls="none", label="start"),
                   Line2D([], [], marker="s", color="0.3", mec="k", ls="none", label="end")]
        if goals:
            handles.append(Line2D([], [], marker="*", ms=11, color="0.3", mec="k", ls="none",
                                  label="goal (desired image)"))
        if many:
            handles = [Line2D([], [], color=colours(k), lw=2, label=r.label)
                       for k, r in enumerate(runs)] + handles
        ax.legend(handles=handles, fontsize=options.legend, loc="best")
    fig.suptitle(title or _title(runs, "feature paths in the image plane"),
                 fontsize=options.suptitle)
    return fig


def _seen_once(run, f):
    """Whether the run saw the feature at least once (its u, v finite where seen)."""
    if not (run.has(f.u) and run.has(f.v)):
        return False
    u, v = seen_values(run, f, f.u), seen_values(run, f, f.v)
    return bool(np.any(np.isfinite(u) & np.isfinite(v)))


def _title(runs, what):
    names = list(dict.fromkeys(r.describe() for r in runs))
    base = names[0] if len(names) == 1 else " vs ".join(names)
    if len(runs) > 1 and len(names) == 1:
        base += f", {len(runs)} runs"
    return f"{base}: {what}"


# ----------------------------------------------------------------------------- error norm

def joint_errors(run, prefix="e"):
    """The joint error columns e1..en grouped by unit: [(unit, [columns]), ...]; one group
    with unit "" when the units are not known."""
    cols = sorted((c for c in run.cols if re.fullmatch(prefix + r"\d+", c)),
                  key=lambda c: int(c[len(prefix):]))
    groups = {}
    for c in cols:
        groups.setdefault(run.units.get(c, ""), []).append(c)
    return list(groups.items())


def law_unit(run):
    """The unit of a law's e_norm: the trace's when it is one (not "1"), else a skill's
    (normalised image units, m for position feedback), else the units of a servo's features
    (IBVS: normalised; PBVS: m, rad); "" when not known."""
    unit = run.units.get("e_norm", "")
    if unit not in ("", "1"):
        return unit
    if kind_of(run) == "skill":
        return "m" if run.param("controller.feedback") == "position" else "normalised image units"
    comps = [c for c in run.cols if c.startswith("e_") and run.has("s_" + c[2:])]
    units = list(dict.fromkeys(run.units.get(c, "") for c in comps))
    if not units or not all(units):
        return ""
    return ", ".join("normalised" if u == "1" else u for u in units)


def norm_series(run, what):
    """One error norm of a run over its rows, None when the run lacks its columns: what =
    ("image", camera), ("joint", unit, columns), ("law",) (e_norm) or ("estimate",)
    (estimate_error)."""
    if what[0] == "image":
        feats = image_features(run, goal=True).get(what[1])
        if not feats:
            return None
        total = np.zeros(run.n)
        seen_any = np.zeros(run.n, dtype=bool)
        for f in feats:
            du = seen_values(run, f, f.u) - run[f.u_des]
            dv = seen_values(run, f, f.v) - run[f.v_des]
            d2 = du * du + dv * dv
            ok = np.isfinite(d2)
            total += np.where(ok, d2, 0.0)
            seen_any |= ok
        return np.where(seen_any, np.sqrt(total), np.nan)
    if what[0] == "law":
        return run["e_norm"] if run.has("e_norm") else None
    if what[0] == "estimate":
        return run["estimate_error"] if run.has("estimate_error") else None
    cols = [c for c in what[2] if run.has(c)]
    return np.sqrt(sum(run[c] * run[c] for c in cols)) if cols else None


def error_panels(run, image=True, joints=True):
    """The error norms a run has columns for (error_norm keeps those with samples): each
    camera with a goal image, each unit of the joint errors, the law's e_norm, a grasp's
    estimate error."""
    panels = []
    if image:
        panels += [("image", cam) for cam in image_features(run, goal=True)]
    if joints:
        panels += [("joint", unit, cols) for unit, cols in joint_errors(run)]
    if run.has("e_norm"):
        panels.append(("law",))
    if run.has("estimate_error"):
        panels.append(("estimate",))
    return panels


def error_norm(runs, labels=None, image=True, joints=True, true=False, time=None, title=None,
               floor=None, label_keys=None):
    """The error norms over time on a log scale, one panel each, of the errors the runs'
    columns hold (a panel is drawn only when a run has samples to put on it):

    - per camera with a goal image (_u_des, _v_des), the image error |s - s*| = sqrt(sum
      over the seen features of (u - u_des)^2 + (v - v_des)^2), px (the thesis overhead
      camera: O1 and O2's I, J);
    - the joint error |e| = sqrt(sum of e_i^2) per unit (rad over the revolute joints, m
      over the prismatic ones), when e1.. are not all zero, with |e_true| thinner and
      lighter when true=True;
    - the law's own |e| (e_norm) of a visual servo (its features' units) or a stereo skill
      (normalised image units);
    - a grasp's estimate error |estimate - true point| (m), from its first estimate on.

    An error of exactly 0 (a digitised image that matches) has no place on a log axis: below
    `floor` (default: none) samples are left out and the panel says how many. Several runs:
    one colour a run, labels (or label_keys, as overlay's) in the legend. A run with none of
    these errors raises InputError naming the plot that fits."""
    runs = as_runs(runs, labels, label_keys)
    for r in runs:
        if time is not None:
            r.window(*time)
    first = runs[0]
    lo = floor if floor is not None else 0.0
    panels = []
    for r in runs:
        for what in error_panels(r, image, joints):
            if what in panels:
                continue
            if any(y is not None and np.any(np.isfinite(y) & (y > lo))
                   for y in (norm_series(x, what) for x in runs)):
                panels.append(what)
    if not panels:
        raise InputError(f"{run_name(first)}: no error that holds data (an image error "
                         "CAM_FEAT_u_des, joint errors e1.., e_norm, estimate_error): "
                         f"{other_plots(first, 'error_norm')}")
    n = len(panels)
    ncols = min(n, 3)
    nrows = -(-n // ncols)
    fig = Figure(figsize=(5.2 * ncols, 3.8 * nrows + 0.4), dpi=options.dpi, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=True).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    many = len(runs) > 1
    for ax, what in zip(axes, panels):
        hidden = 0
        total = 0
        for k, r in enumerate(runs):
            y = norm_series(r, what)
            if y is None:
                continue
            series = [(y, 1.3, colours(k))]
            if true and what[0] == "joint":
                tcols = [c.replace("e", "e_true", 1) for c in what[2]]
                if all(r.has(c) for c in tcols):
                    light = tuple(0.45 * np.array(_rgb(colours(k))) + 0.55)
                    series.append((norm_series(r, ("joint", what[1], tcols)), 0.8, light))
            for y, lw, c in series:
                bad = np.isfinite(y) & (y <= lo)
                hidden += int(bad.sum())
                total += int(np.isfinite(y).sum())
                y = np.where(bad, np.nan, y)
                ax.plot(*envelope(r["t"], y), color=c, lw=lw)
        ax.set_yscale("log")
        ax.grid(True, which="both", lw=0.3, alpha=0.5)
        ax.tick_params(labelsize=options.tick)
        if what[0] == "image":
            ax.set_ylabel("|s - s*| (px)", fontsize=options.label)
            panel_title(ax, f"camera {what[1]}: image error norm")
        elif what[0] == "joint":
            unit = what[1]
            names = ", ".join(what[2]) if len(what[2]) <= 4 else f"{what[2][0]} .. {what[2][-1]}"
            ax.set_ylabel(f"|e| ({unit})" if unit else "|e|", fontsize=options.label)
            panel_title(ax, f"joint error norm |e| ({names})")
        elif what[0] == "law":
            unit = law_unit(first)
            ax.set_ylabel(f"|e| ({unit})" if unit else "|e|", fontsize=options.label)
            law = {"servo": "the visual servo's", "skill": "the skills'"}.get(kind_of(first),
                                                                             "the law's")
            panel_title(ax, f"{law} error norm |e| (e_norm)")
        else:
            unit = first.units.get("estimate_error") or "m"
            ax.set_ylabel(f"estimate error ({unit})", fontsize=options.label)
            panel_title(ax, "grasp: |estimate - true point|")
        if hidden:
            ax.text(0.99, 0.02, f"{hidden} of {total} samples {'= 0' if floor is None else f'<= {floor:g}'}"
                    " not drawn (log scale)", transform=ax.transAxes, ha="right",
                    va="bottom", fontsize=options.note, color="0.3")
    for ax in axes[max(0, n - ncols):n]:
        ax.set_xlabel("t (s)", fontsize=options.label)
    handles = [Line2D([], [], color=colours(k), lw=2, label=r.label) for k, r in enumerate(runs)] if many else []
    if true and any(w[0] == "joint" for w in panels):
        handles.append(Line2D([], [], color="0.7", lw=0.8, label="|e_true| (true error)"))
    if handles:
        axes[0].legend(handles=handles, fontsize=options.legend, loc="best")
    fig.suptitle(title or _title(runs, "error norms"), fontsize=options.suptitle)
    return fig


def _rgb(c):
    from matplotlib.colors import to_rgb
    return to_rgb(c)


# ----------------------------------------------------------------------------- overlay

def overlay(runs, columns=None, labels=None, difference=False, reference=0, time=None,
            title=None, ncols=3, marks=None, label_keys=None):
    """Any columns of several runs on shared panels (one panel a column), each run one colour
    in every panel and one legend entry. columns: names (default: the joint errors e1..en of
    the first run). labels: one per run; label_keys: a key path or a list of them whose
    values label the runs instead ("controller.kp.0 = 2000": a sweep's axes); default: the
    scenario names when they differ, else the parameters that differ.

    difference=True draws each run minus the reference run (runs[reference], interpolated on
    each run's times when they differ), so small differences are seen at their own scale.
    marks: [(t, label), ...] vertical lines."""
    runs = as_runs(runs, labels, label_keys)
    if difference and len(runs) < 2:
        raise InputError("difference: needs two runs or more")
    if not -len(runs) <= reference < len(runs):
        raise InputError(f"reference {reference}: there are {len(runs)} runs")
    for r in runs:
        if time is not None:
            r.window(*time)
    first = runs[0]
    if columns is None:
        columns = [c for _, cs in joint_errors(first) for c in cs]
    elif isinstance(columns, str):
        columns = [columns]
    for r in runs:
        for c in columns:
            if not r.has(c):
                raise InputError(f"{r.path}: missing column '{c}'")
    ref = runs[reference]
    n = len(columns)
    ncols = max(1, min(n, ncols))
    nrows = -(-n // ncols)
    fig = Figure(figsize=(5.0 * ncols, 3.5 * nrows + 0.5), dpi=options.dpi, layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False, sharex=True).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax, col in zip(axes, columns):
        for k, r in enumerate(runs):
            y = r[col]
            if difference:
                if r is ref:
                    continue
                base = ref[col] if np.array_equal(r["t"], ref["t"]) else np.interp(
                    r["t"], ref["t"], ref[col])
                y = y - base
            ax.plot(*envelope(r["t"], y), color=colours(k), lw=1.1, alpha=0.9,
                    zorder=3 + len(runs) - k)
        if difference:
            ax.axhline(0.0, color=colours(reference % len(runs)), lw=0.8, ls="--", zorder=2)
        for j, (tm, _) in enumerate(marks or []):
            ax.axvline(tm, color="0.3", ls=("--", "-.", ":")[j % 3], lw=0.9)
        unit = first.units.get(col, "")
        ylabel = f"{col} - reference" if difference else col
        ax.set_ylabel(ylabel + (f" ({unit})" if unit else ""), fontsize=options.label)
        ax.tick_params(labelsize=options.tick)
        ax.grid(True, lw=0.3, alpha=0.6)
        panel_title(ax, f"{col}: each run minus the reference" if difference else col)
    for ax in axes[max(0, n - ncols):n]:
        ax.set_xlabel("t (s)", fontsize=options.label)
    handles = [Line2D([], [], color=colours(k), lw=2,
                      ls="--" if (difference and r is ref) else "-",
                      label=r.label + (" (reference)" if difference and r is ref else ""))
               for k, r in enumerate(runs)]
    handles += [Line2D([], [], color="0.3", ls=("--", "-.", ":")[j % 3], lw=0.9,
                       label=f"{lab}, {tm:g} s") for j, (tm, lab) in enumerate(marks or [])]
    axes[0].legend(handles=handles, fontsize=options.legend, loc="best")
    fig.suptitle(title or _title(runs, "difference from the reference run" if difference
                                 else "runs overlaid"), fontsize=options.suptitle)
    return fig
