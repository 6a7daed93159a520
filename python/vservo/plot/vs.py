"""Figures of classical visual servoing (IBVS, PBVS, 2.5D: controller.type visual_servo), as
Corke's Robotics Toolbox and ViSP's tutorials draw them: one run's panels (the points in the
image with their goal, the feature errors, the camera twist, |e| on a log scale, the camera's
path in 3-D with the target), several runs overlaid, and a sweep of one error source.

The geometry comes from the run's sidecar (`parameters`): the servo camera (controller.camera
in `cameras`: focal_length, center, size; a pinhole without distortion), the scene points (in
the target's frame), initial.camera_to_target (c_T_o) and controller.goal (c*_T_o), rotations
as theta-u vectors (rad). The target sits in the world where the camera of the trace's first
row (camera_x .. camera_tuz, world_T_c) sees it at c_T_o: world_T_o = world_T_c(0) c_T_o.
"""
import math

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Rectangle
from matplotlib.ticker import MaxNLocator
from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)

from ._common import (Figure, InputError, as_runs, check_columns, colours, envelope, options,
                      panel_title, thin_path)
from .sweep import Summary, copy_summary, draw_lines, metric_label, select_rows

TWIST = ("v_x", "v_y", "v_z", "w_x", "w_y", "w_z")
POSE = ("camera_x", "camera_y", "camera_z", "camera_tux", "camera_tuy", "camera_tuz")
REQUIRED = ("t", "e_norm") + TWIST + POSE
SCHEMES = {"ibvs": "IBVS", "pbvs": "PBVS", "2.5d": "2.5D"}
AXIS_LENGTH = 0.15  # m: the optical axes drawn at the start and the goal
PANELS_SIZE = (15.0, 9.0)
COMPARE_SIZE = (13.0, 10.0)
MARGINS = {  # subplots_adjust when options.layout is None (the report's fixed margins)
    "panels": dict(left=0.055, right=0.985, bottom=0.065, top=0.91, wspace=0.28, hspace=0.32),
    "compare": dict(left=0.07, right=0.985, bottom=0.06, top=0.92, wspace=0.22, hspace=0.28),
}


# ----------------------------------------------------------------------------- geometry

def rotation(w):
    """The rotation matrix of a theta-u vector (rad), Rodrigues' formula."""
    w = np.asarray(w, dtype=float)
    theta = float(np.linalg.norm(w))
    if theta < 1e-15:
        return np.eye(3)
    k = w / theta
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(theta) * K + (1.0 - math.cos(theta)) * (K @ K)


def pose_param(run, key):
    """(R, t) of a parameter {translation, rotation (theta-u)}."""
    node = run.param(key)
    if not isinstance(node, dict) or "translation" not in node:
        raise InputError(f"{run.path}: the sidecar has no parameter {key} "
                         "(translation, rotation): not a visual-servo run?")
    try:
        t = np.array(node["translation"], dtype=float).reshape(3)
        R = rotation(np.array(node.get("rotation", [0.0, 0.0, 0.0]), dtype=float).reshape(3))
    except (TypeError, ValueError):
        raise InputError(f"{run.path}: parameter {key}: expected 3 numbers each") from None
    return R, t


class Camera:
    """The servo camera's name, intrinsics (fx, fy, cx, cy, px) and image size."""

    def __init__(self, run):
        name = run.param("controller.camera")
        cams = run.param("cameras")
        if not isinstance(cams, list) or not cams:
            raise InputError(f"{run.path}: no cameras in the sidecar's parameters (the .json "
                             "beside the CSV, of a visual-servo run)")
        cam = next((c for c in cams if isinstance(c, dict) and c.get("name") == name), None)
        if cam is None:
            raise InputError(f"{run.path}: the servo camera '{name}' is not in the sidecar's "
                             "cameras")
        try:
            self.fx, self.fy = (float(x) for x in cam["focal_length"][:2])
            self.cx, self.cy = (float(x) for x in cam["center"][:2])
            self.size = tuple(float(x) for x in cam["size"][:2])
        except (KeyError, TypeError, ValueError):
            raise InputError(f"{run.path}: camera '{name}': focal_length, center and size "
                             "expected in the sidecar") from None
        self.name = name
        self.digitise = bool(cam.get("digitise", False))

    def pixels(self, x, y):
        """Normalised image coordinates -> pixels: u = fx x + cx, v = fy y + cy."""
        return self.fx * np.asarray(x) + self.cx, self.fy * np.asarray(y) + self.cy

    def project(self, points):
        """Points in the camera frame (n x 3, m) -> pixels (u, v)."""
        p = np.asarray(points, dtype=float)
        return self.pixels(p[:, 0] / p[:, 2], p[:, 1] / p[:, 2])


def scene_points(run):
    """(names, n x 3 array) of the scene's points, in the target's frame (m)."""
    scene = run.param("scene")
    names, pts = [], []
    for item in scene if isinstance(scene, list) else []:
        if isinstance(item, dict) and item.get("type", "point") == "point" and "point" in item:
            names.append(str(item.get("name")))
            pts.append([float(x) for x in item["point"][:3]])
    if not names:
        raise InputError(f"{run.path}: no scene points in the sidecar's parameters")
    return names, np.array(pts)


def point_columns(run):
    """[(point, u column, v column, seen column or None)] of the servo camera's image of each
    scene point that has columns CAM_POINT_u, _v in the trace."""
    cam = Camera(run).name
    out = []
    for name in scene_points(run)[0]:
        u, v, seen = f"{cam}_{name}_u", f"{cam}_{name}_v", f"{cam}_{name}_seen"
        if run.has(u) and run.has(v):
            out.append((name, u, v, seen if run.has(seen) else None))
    if not out:
        raise InputError(f"{run.path}: no image columns of the scene points "
                         f"({cam}_POINT_u, {cam}_POINT_v)")
    return out


def delivered(run, cols):
    """(u, v) of a point as delivered, NaN where the camera did not see it."""
    _, u, v, seen = cols
    if seen is None:
        return run[u], run[v]
    ok = run[seen] > 0.5
    return np.where(ok, run[u], np.nan), np.where(ok, run[v], np.nan)


def scheme_of(run):
    s = run.param("controller.scheme")
    return str(s) if s is not None else "?"


def goal_pixels(run):
    """{point: (u, v)} of the goal image: the desired features sd_POINT_x/y (IBVS) converted
    with the intrinsics, else (PBVS, 2.5D) the scene points projected at controller.goal."""
    cam = Camera(run)
    names = [c[0] for c in point_columns(run)]
    if all(run.has(f"sd_{n}_x") and run.has(f"sd_{n}_y") for n in names):
        return {n: tuple(float(a) for a in cam.pixels(run[f"sd_{n}_x"][-1],
                                                       run[f"sd_{n}_y"][-1])) for n in names}
    R, t = pose_param(run, "controller.goal")
    all_names, pts = scene_points(run)
    u, v = cam.project(pts @ R.T + t)
    return {n: (float(a), float(b)) for n, a, b in zip(all_names, u, v) if n in names}


def camera_pose(run, row):
    """(R, t) of world_T_c at a row of the trace."""
    c = [run[k][row] for k in POSE]
    return rotation(c[3:]), np.array(c[:3], dtype=float)


def target_pose(run):
    """(R, t) of world_T_o: the first row's camera pose composed with c_T_o."""
    R0, t0 = camera_pose(run, 0)
    Rc, tc = pose_param(run, "initial.camera_to_target")
    return R0 @ Rc, R0 @ tc + t0


def target_points(run, frame="world"):
    """(names, n x 3) of the scene points in the world (frame="world") or target frame."""
    names, pts = scene_points(run)
    if frame == "target":
        return names, pts
    R, t = target_pose(run)
    return names, pts @ R.T + t


def camera_path(run, frame="world"):
    """(x, y, z) of the camera's true position at every row, in the world or target frame."""
    p = np.column_stack([run["camera_x"], run["camera_y"], run["camera_z"]])
    if frame == "target":
        R, t = target_pose(run)
        p = (p - t) @ R
    return p[:, 0], p[:, 1], p[:, 2]


def goal_camera(run, frame="world"):
    """(position, optical axis) of the goal camera: o_T_c* = (c*_T_o)^-1, in the world or
    target frame."""
    Rg, tg = pose_param(run, "controller.goal")
    pos, axis = -Rg.T @ tg, Rg.T[:, 2]
    if frame == "world":
        R, t = target_pose(run)
        pos, axis = R @ pos + t, R @ axis
    return pos, axis


def start_axis(run, frame="world"):
    """The optical axis (camera z) at the first row, in the world or target frame."""
    R0, _ = camera_pose(run, 0)
    if frame == "target":
        return target_pose(run)[0].T @ R0[:, 2]
    return R0[:, 2]


def servo_runs(runs, labels=None):
    runs = as_runs(runs, labels)
    for r in runs:
        check_columns(r, REQUIRED)
        point_columns(r)  # the sidecar's camera and scene, the image columns
    return runs


def feature_errors(run):
    """{feature: [(component, column)]} of the error columns e_FEAT_COMP (those with s_)."""
    out = {}
    for c in run.cols:
        if c.startswith("e_") and run.has("s_" + c[2:]) and "_" in c[2:]:
            feat, comp = c[2:].rsplit("_", 1)
            out.setdefault(feat, []).append((comp, c))
    return out


def image_error(run):
    """|s - s*| in px: over the points seen, sqrt(sum (u - u*)^2 + (v - v*)^2)."""
    goal = goal_pixels(run)
    total = np.zeros(run.n)
    seen = np.zeros(run.n, dtype=bool)
    for cols in point_columns(run):
        u, v = delivered(run, cols)
        d2 = (u - goal[cols[0]][0]) ** 2 + (v - goal[cols[0]][1]) ** 2
        ok = np.isfinite(d2)
        total += np.where(ok, d2, 0.0)
        seen |= ok
    return np.where(seen, np.sqrt(total), np.nan)


def servo_metrics(run):
    m = ((run.meta or {}).get("metrics") or {}).get("servo")
    return m if isinstance(m, dict) else {}


def outcome(run):
    """'converged in 305 iterations (12.2 s)' from the sidecar's metrics.servo."""
    m = servo_metrics(run)
    if not m:
        return ""
    if m.get("converged"):
        return f"converged in {m.get('iterations')} iterations ({float(m['converged_at']):.3g} s)"
    return f"not converged after {m.get('iterations')} iterations"


# ----------------------------------------------------------------------------- panels

def line_style(k):
    """Run k's line style when runs are overlaid: paths that coincide stay visible."""
    return ("-", "--", "-.", ":")[k % 4]


def run_handles(runs):
    return [Line2D([], [], color=colours(k), ls=line_style(k), lw=2, label=r.label)
            for k, r in enumerate(runs)]


def new_figure(size, kind):
    fig = Figure(figsize=size, dpi=options.dpi, layout=options.layout)
    if options.layout is None:
        fig.subplots_adjust(**MARGINS[kind])
    return fig


def draw_image(ax, runs):
    """The points' paths in the servo camera's image (px, v down): start (circle), end
    (square), goal (star); one colour a point for one run, a run for several."""
    many = len(runs) > 1
    first = runs[0]
    goals = [goal_pixels(r) for r in runs]
    for k, r in enumerate(runs):
        for i, cols in enumerate(point_columns(r)):
            c = colours(k) if many else colours(i)
            u, v = delivered(r, cols)
            ax.plot(*thin_path(u, v), color=c, lw=1.4, alpha=0.9, zorder=4,
                    ls=line_style(k))
            ok = np.flatnonzero(np.isfinite(u) & np.isfinite(v))
            if ok.size:
                ax.plot([u[ok[0]]], [v[ok[0]]], marker="o", ms=6, color=c, mec="k", mew=0.6,
                        ls="none", zorder=5)
                ax.plot([u[ok[-1]]], [v[ok[-1]]], marker="s", ms=5, color=c, mec="k",
                        mew=0.6, ls="none", zorder=5)
                if not many:
                    ax.annotate(cols[0], (u[ok[0]], v[ok[0]]), textcoords="offset points",
                                xytext=(5, 5), fontsize=options.note, color=c)
            g = goals[k][cols[0]]
            differs = k > 0 and cols[0] in goals[0] and math.dist(g, goals[0][cols[0]]) > 1.0
            if k == 0 or differs:
                ax.plot([g[0]], [g[1]], marker="*", ms=13, ls="none", mec="k", mew=0.6,
                        color=(c if differs or not many else "k"), zorder=6,
                        gid=f"goal {cols[0]}")
    cam = Camera(first)
    ax.add_patch(Rectangle((0, 0), cam.size[0], cam.size[1], fill=False, ec="0.3", lw=1.0,
                           zorder=1))
    ax.set_xlim(-0.03 * cam.size[0], 1.03 * cam.size[0])
    ax.set_ylim(1.03 * cam.size[1], -0.03 * cam.size[1])  # pixel rows go down
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("u (px)", fontsize=options.label)
    ax.set_ylabel("v (px)", fontsize=options.label)
    ax.tick_params(labelsize=options.tick)
    ax.grid(True, lw=0.3, alpha=0.6)
    handles = [Line2D([], [], marker="o", color="0.5", mec="k", ls="none", label="start"),
               Line2D([], [], marker="s", color="0.5", mec="k", ls="none", label="end"),
               Line2D([], [], marker="*", ms=11, color="0.5", mec="k", ls="none", label="goal")]
    ax.legend(handles=(run_handles(runs) if many else []) + handles, fontsize=options.legend,
              loc="best")
    n = len(point_columns(first))
    panel_title(ax, f"image of camera {cam.name} ({cam.size[0]:g} x {cam.size[1]:g} px): "
                    f"{n} point{'s' if n > 1 else ''}")


def draw_space(ax, runs, frame):
    """The camera's true path in 3-D (world or target frame) with the target's points, the
    start (circle) and goal (star) positions and their optical axes (dotted)."""
    many = len(runs) > 1
    names, pts = target_points(runs[0], frame)
    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], ls="none", marker="s", ms=5, color="k",
            gid="target points", zorder=6)
    if 3 <= len(names) <= 8:
        loop = np.vstack([pts, pts[:1]])
        ax.plot(loop[:, 0], loop[:, 1], loop[:, 2], color="0.4", lw=0.8)
    for k, r in enumerate(runs):
        c = colours(k)
        x, y, z = camera_path(r, frame)
        ax.plot(*thin_path(x, y, z), color=c, lw=1.5, ls=line_style(k))
        ax.plot([x[-1]], [y[-1]], [z[-1]], marker="s", ms=5, color=c, mec="k", ls="none")
        starts = [(np.array([x[0], y[0], z[0]]), start_axis(r, frame), "o")]
        if k == 0 or many:
            starts.append(goal_camera(r, frame) + ("*",))
        for (p, axis, marker) in starts:
            ax.plot([p[0]], [p[1]], [p[2]], marker=marker, ms=11 if marker == "*" else 6,
                    color=c if many else ("k" if marker == "*" else c), mec="k", ls="none")
            tip = p + AXIS_LENGTH * axis
            ax.plot([p[0], tip[0]], [p[1], tip[1]], [p[2], tip[2]], color="0.3", lw=0.9,
                    ls=":")
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(5))
    ax.set_xlabel("x (m)", labelpad=1)
    ax.set_ylabel("y (m)", labelpad=1)
    ax.set_zlabel("z (m)", labelpad=1)
    ax.tick_params(labelsize=options.note, pad=0)
    try:
        ax.set_aspect("equal")  # matplotlib >= 3.6
    except NotImplementedError:
        pass
    handles = [Line2D([], [], marker="s", color="k", ls="none", label="target points"),
               Line2D([], [], marker="o", color="0.5", mec="k", ls="none", label="start"),
               Line2D([], [], marker="*", ms=11, color="0.5", mec="k", ls="none", label="goal"),
               Line2D([], [], color="0.3", ls=":", label=f"optical axis ({AXIS_LENGTH:g} m)")]
    ax.legend(handles=handles, fontsize=options.legend, loc="upper left")
    panel_title(ax, f"camera path in the {frame} frame (m)")


def log_panel(ax, runs, series, x="t"):
    """Positive values of series(run) on a log scale; the panel says how many were <= 0."""
    hidden = 0
    for k, r in enumerate(runs):
        y = series(r)
        bad = np.isfinite(y) & (y <= 0)
        hidden += int(bad.sum())
        ax.plot(*envelope(r[x], np.where(bad, np.nan, y)), color=colours(k), lw=1.3,
                ls=line_style(k))
    ax.set_yscale("log")
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.tick_params(labelsize=options.tick)
    ax.set_xlabel("t (s)" if x == "t" else "control update k", fontsize=options.label)
    if hidden:
        ax.text(0.99, 0.02, f"{hidden} samples <= 0 not drawn (log scale)",
                transform=ax.transAxes, ha="right", va="bottom", fontsize=options.note,
                color="0.3")


def stop_marks(ax, run, x="t"):
    """The stop threshold |e| < controller.stop.e_norm and the convergence time."""
    stop = run.param("controller.stop.e_norm")
    if isinstance(stop, (int, float)) and stop > 0:
        ax.axhline(stop, color="0.4", ls="--", lw=0.9, label=f"stop: |e| < {stop:g}")
    m = servo_metrics(run)
    if x == "t" and m.get("converged") and m.get("converged_at") is not None:
        ax.axvline(float(m["converged_at"]), color="C3", ls=":", lw=1.0,
                   label=f"converged, {float(m['converged_at']):.3g} s")


def error_units(run, cols):
    units = list(dict.fromkeys(run.units.get(c, "") for c in cols))
    text = ", ".join("normalised" if u in ("1", "") else u for u in units)
    return text


def draw_errors(ax, run):
    feats = feature_errors(run)
    if not feats:
        raise InputError(f"{run.path}: no feature error columns (e_FEATURE_COMPONENT with "
                         "s_FEATURE_COMPONENT)")
    t = run["t"]
    styles = ("-", "--", "-.", ":", (0, (5, 1)), (0, (1, 1)))
    cols = []
    for i, (feat, comps) in enumerate(feats.items()):
        for j, (comp, col) in enumerate(comps):
            one = len(feats) == 1
            ax.plot(*envelope(t, run[col]), color=colours(j if one else i),
                    ls="-" if one else styles[j % len(styles)], lw=1.2,
                    label=comp if one else f"{feat} {comp}")
            cols.append(col)
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_ylabel(f"e ({error_units(run, cols)})", fontsize=options.label)
    ax.legend(fontsize=options.legend, ncol=2 if len(cols) > 4 else 1, loc="best")
    names = ", ".join(feats)
    panel_title(ax, f"feature errors e = s - s* ({names})")


def draw_twist(ax, run, names, unit, what):
    for j, c in enumerate(names):
        ax.plot(*envelope(run["t"], run[c]), color=colours(j), lw=1.2, label=c)
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_ylabel(f"{what} ({unit})", fontsize=options.label)
    ax.legend(fontsize=options.legend, loc="best")
    panel_title(ax, f"commanded {what} in the camera frame")


def time_axes(ax):
    ax.grid(True, lw=0.3, alpha=0.6)
    ax.tick_params(labelsize=options.tick)
    ax.set_xlabel("t (s)", fontsize=options.label)


def vs_panels(run, label=None, title=None):
    """One visual-servo run: (a) the points in the servo camera's image (px) from the
    delivered CAM_POINT_u/_v, start, end and goal (IBVS: sd_POINT_x/y in pixels; PBVS, 2.5D:
    the scene points projected at controller.goal), the image border; (b) the camera's path
    in the world with the target's points, the start and goal positions; (c) |e| (e_norm) on
    a log scale with the stop threshold; (d) the feature errors e_*; (e) the commanded
    translational and (f) angular velocity in the camera frame, against t."""
    r = servo_runs([run], None if label is None else [label])[0]
    fig = new_figure(PANELS_SIZE, "panels")
    gs = fig.add_gridspec(2, 3)
    ax_img = fig.add_subplot(gs[0, 0])
    ax_3d = fig.add_subplot(gs[0, 1], projection="3d")
    ax_e = fig.add_subplot(gs[0, 2])
    ax_f = fig.add_subplot(gs[1, 0], sharex=ax_e)
    ax_v = fig.add_subplot(gs[1, 1], sharex=ax_e)
    ax_w = fig.add_subplot(gs[1, 2], sharex=ax_e)
    draw_image(ax_img, [r])
    draw_space(ax_3d, [r], "world")
    log_panel(ax_e, [r], lambda x: x["e_norm"])
    stop_marks(ax_e, r)
    ax_e.set_ylabel(f"|e| ({error_units(r, ['e_norm'])} units of the features)",
                    fontsize=options.label)
    ax_e.legend(fontsize=options.legend, loc="best")
    panel_title(ax_e, "error norm |e| (log scale)")
    draw_errors(ax_f, r)
    draw_twist(ax_v, r, TWIST[:3], "m/s", "velocity v")
    draw_twist(ax_w, r, TWIST[3:], "rad/s", "angular velocity w")
    for ax in (ax_f, ax_v, ax_w):
        time_axes(ax)
    scheme = SCHEMES.get(scheme_of(r), scheme_of(r))
    head = title or f"{r.describe()}: {scheme}"
    fig.suptitle(head + (f", {outcome(r)}" if outcome(r) and not title else ""),
                 fontsize=options.suptitle)
    return fig


def vs_compare(runs, labels=None, x="t", title=None):
    """Several visual-servo runs overlaid, one colour a run: (a) |e| on a log scale (each
    scheme in its own features' units), (b) the image error |s - s*| (px, from the delivered
    points and the goal image: the same measure for every scheme), against t or against the
    control update k (x="iteration"); (c) the points' paths in the image; (d) the camera paths
    in the target's frame (runs from different worlds, e.g. the free camera and the PUMA,
    start at the same place there)."""
    if x not in ("t", "iteration"):
        raise InputError(f"x '{x}': expected 't' or 'iteration'")
    runs = servo_runs(runs, labels)
    for r in runs:
        check_columns(r, [x])
    fig = new_figure(COMPARE_SIZE, "compare")
    gs = fig.add_gridspec(2, 2)
    ax_e = fig.add_subplot(gs[0, 0])
    ax_p = fig.add_subplot(gs[0, 1], sharex=ax_e)
    ax_img = fig.add_subplot(gs[1, 0])
    ax_3d = fig.add_subplot(gs[1, 1], projection="3d")
    log_panel(ax_e, runs, lambda r: r["e_norm"], x)
    ax_e.set_ylabel("|e| (each scheme's feature units)", fontsize=options.label)
    ax_e.legend(handles=run_handles(runs), fontsize=options.legend, loc="best")
    panel_title(ax_e, "error norm |e| (log scale)")
    log_panel(ax_p, runs, image_error, x)
    ax_p.set_ylabel("|s - s*| (px)", fontsize=options.label)
    panel_title(ax_p, "image error over the points seen (px, log scale)")
    draw_image(ax_img, runs)
    draw_space(ax_3d, runs, "target")
    fig.suptitle(title or " vs ".join(r.label for r in runs), fontsize=options.suptitle)
    return fig


# ----------------------------------------------------------------------------- study

def vector_norms(s, x):
    """A copy of the summary whose axis x, when its values are vectors ("[0.02,0,0]"), is
    replaced by their norms (a theta-u rotation: its angle), named |x|; else s and x."""
    texts = s.cols[x]
    try:
        vecs = [[float(a) for a in t.strip().strip("[]").split(",")] if t.strip().startswith("[")
                else None for t in texts]
    except ValueError:
        return s, x
    if any(v is None for v in vecs):
        return s, x
    name = f"|{x}|"
    s = copy_summary(s)
    s.cols = dict(s.cols)
    s.cols[name] = [f"{math.sqrt(sum(a * a for a in v)):.3g}" for v in vecs]
    s.header = s.header + [name]
    s.axes = [name if a == x else a for a in s.axes]
    return s, name


def vs_study(summary, x, metrics=("position_error", "converged_at"), group="controller.scheme",
             where=(), log_x=False, log_y=False, title=None):
    """A sweep of visual servos (DIR/summary.csv, or vservo.sweep's DataFrame): each metric
    (the servo metrics: position_error, rotation_error, converged_at, iterations, image_path,
    camera_path, min_margin, ...) against the swept key x, one line per value of group (the
    scheme), the mean over the seeds with min-max and 10-90 % bands. Runs that failed or
    diverged are left out (the figure says how many), and so are the runs that did not
    converge from converged_at (its value is nan). An axis of vectors (a mount rotation) is
    drawn against their norms. where: [(key, value), ...] keeps only those rows."""
    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    s = copy_summary(Summary.of(summary))
    for name, what in ((x, "axis"), (group, "group")):
        if name:
            s.require(name, what)
    for m in metrics:
        s.require(m, "metric")
    s = select_rows(s, where)
    s, x = vector_norms(s, x)
    bad = np.zeros(s.n, dtype=bool)
    for col in ("failed", "diverged"):
        if col in s.cols:
            bad |= s.numbers(col) > 0
    n = len(metrics)
    ncols = min(n, 3)
    nrows = -(-n // ncols)
    fig = Figure(figsize=(6.2 * ncols, 4.8 * nrows + 0.6), dpi=options.dpi,
                 layout=options.layout or "constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax, m in zip(axes, metrics):
        v = s.numbers(m)
        v[bad | ~np.isfinite(v)] = np.nan
        draw_lines(ax, s, x, group, m, v, log_x, log_y)
        missing = int((~bad & np.isnan(v)).sum())
        if missing:
            ax.text(0.99, 0.02, f"{missing} run{'s' if missing > 1 else ''} without a value "
                    f"({'not converged' if m == 'converged_at' else 'nan'}) left out",
                    transform=ax.transAxes, ha="right", va="bottom", fontsize=options.note,
                    color="0.3")
        ax.set_ylabel(metric_label(m), fontsize=options.label)
    if not title:
        scen = (s.manifest or {}).get("scenario") or str(s.path)
        title = f"sweep of {scen}: {s.n} runs"
    nb = int(bad.sum())
    if nb:
        title += f"  [{nb} failed or diverged run{'s' if nb > 1 else ''} left out]"
    fig.suptitle(title, fontsize=options.suptitle - 1)
    return fig
