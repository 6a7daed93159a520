"""vservo.plot's generic figures (error_norm, image_plane, panels) on one short run of each
kind (thesis SCARA, general arm, Tang's PUMA through lines, visual servos, stereo skills, a
grasp), in memory: every visible panel holds data, or the call raises a one-line InputError
naming the plot that fits. Also on the trace's coming default columns (the per-joint
columns of a visual servo, a skill or a grasp dropped, no torques for a kinematic robot, the
goal image CAM_FEAT_u_des/_v_des of a visual servo), so the figures need neither."""
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

import vservo
import vservo.plot as vp
from vservo.plot import koch

SRC = pathlib.Path(os.environ.get("VSERVO_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SIM = os.environ.get("VSERVO_SIM", str(SRC / "build" / "vservo-sim"))
SCENARIOS = {  # name: seconds simulated (the grasp's first estimate comes at 2.7 s)
    "traj3": 0.5, "puma560_cartesian": 0.5, "puma_lines": 0.5, "vs/ibvs_4points": 1.0,
    "vs/puma_pbvs_4points": 1.0, "hager/point_to_point": 1.0, "hager/floppy": 1.0,
    "koch/grasp": 3.0}
LAWS_WITHOUT_JOINT_COLUMNS = ("visual_servo", "stereo_skill", "phases")
JOINT_COLUMNS = r"(q_des|qd_des|e|edot|e_true|q_img|q_des_img|src|fault|residual)\d+"
DYNAMICS_COLUMNS = r"(tau|tau_dist|sat|qdd)\d+"


@pytest.fixture(autouse=True)
def _every_sample(every_sample):
    yield


@pytest.fixture(scope="module")
def runs():
    return {name: vservo.run(vservo.load_scenario(SRC / "scenarios" / f"{name}.yaml",
                                                  set={"simulation.duration": d}))
            for name, d in SCENARIOS.items()}


def joint_count(trace):
    return sum(1 for c in trace.columns if re.fullmatch(r"q\d+", c))


def before(result):
    """The run as the trace's former default columns gave it, whichever the build writes: a
    visual servo, a skill or a grasp with all-zero per-joint columns (e1.., q_des1.., ...)
    and a visual servo without its goal image (CAM_FEAT_u_des, _v_des)."""
    tr = result.trace.copy()
    tr.attrs = {k: dict(v) for k, v in result.trace.attrs.items()}
    if result.param("controller.type") in LAWS_WITHOUT_JOINT_COLUMNS:
        for j in range(1, joint_count(tr) + 1):
            for base in ("q_des", "qd_des", "e", "edot", "q_img", "q_des_img"):
                if f"{base}{j}" not in tr:
                    tr[f"{base}{j}"] = 0.0
                    tr.attrs["units"][f"{base}{j}"] = "rad"
    if result.param("controller.type") == "visual_servo":
        tr = tr.drop(columns=[c for c in tr.columns if c.endswith(("_u_des", "_v_des"))])
    return vservo.Result(tr, result.metrics, parameters=result.parameters)


def after(result):
    """The run as the trace's coming default columns give it: a visual servo, a skill or a
    grasp without the per-joint columns, a kinematic robot (no torque) without tau, sat,
    qdd; a visual servo with its camera's goal image in pixels (when the build does not
    write it: sd_* through the intrinsics)."""
    tr = result.trace
    drop = []
    if result.param("controller.type") in LAWS_WITHOUT_JOINT_COLUMNS:
        drop += [c for c in tr.columns if re.fullmatch(JOINT_COLUMNS, c)]
    taus = [c for c in tr.columns if re.fullmatch(r"tau\d+", c)]
    if taus and not tr[taus].to_numpy().any():
        drop += [c for c in tr.columns if re.fullmatch(DYNAMICS_COLUMNS, c)]
    new = tr.drop(columns=drop)
    new.attrs = {k: dict(v) for k, v in tr.attrs.items()}
    if result.param("controller.type") == "visual_servo" and "sd_p1_x" in tr:
        cam = result.param("cameras.0")
        for p in ("p1", "p2", "p3", "p4"):
            for i, (a, uv) in enumerate((("x", "u"), ("y", "v"))):
                name = f"{cam['name']}_{p}_{uv}_des"
                if name not in new:
                    new[name] = cam["focal_length"][i] * tr[f"sd_{p}_{a}"] + cam["center"][i]
                    new.attrs["units"][name] = "px"
    assert not any(c in new for c in ("e1", "q_des1")) or not drop
    return vservo.Result(new, result.metrics, parameters=result.parameters)


def visible_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"]


def data_artists(ax):
    """The lines and collections of a panel with a finite point in data coordinates (not
    the zero lines, thresholds and marks drawn across the axes, nor the phase bands)."""
    out = []
    for ln in ax.get_lines():
        if ax.name == "3d":
            pts = np.asarray(ln.get_data_3d(), float)
        elif ln.get_transform() == ax.transData:
            pts = np.asarray(ln.get_data(), float)
        else:
            continue
        if pts.size and np.isfinite(pts).all(axis=0).any():
            out.append(ln)
    for c in ax.collections:
        pts = np.asarray(getattr(c, "_offsets3d", None) or c.get_offsets(), float)
        pts = pts.T if ax.name == "3d" else pts
        if pts.size and np.isfinite(pts).all(axis=1).any():
            out.append(c)
    return out


def assert_data_everywhere(fig):
    assert isinstance(fig, vp.Figure)
    axes = visible_axes(fig)
    assert axes
    for ax in axes:
        assert data_artists(ax), f"panel '{ax.get_title(loc='left')}' has no data"


def titles(fig):
    return [ax.get_title(loc="left") for ax in visible_axes(fig)]


def panel(fig, start):
    (ax,) = [ax for ax in visible_axes(fig) if ax.get_title(loc="left").startswith(start)]
    return ax


def nan_equal(a, b):
    return np.array_equal(np.asarray(a, float), np.asarray(b, float), equal_nan=True)


def one_line_naming(exc, plot):
    text = str(exc.value)
    assert "\n" not in text and f"vservo.plot.{plot}" in text, text


# ----------------------------------------------------------------------------- every kind

@pytest.mark.parametrize("columns", [before, after])
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_every_kind_gets_figures_with_data_on_every_panel(runs, name, columns):
    r = columns(runs[name])
    for plot in (vp.error_norm, vp.image_plane, vp.panels):
        if name == "puma_lines" and plot is vp.image_plane:
            with pytest.raises(vp.InputError, match="puma_lines: no camera image columns") as e:
                plot(r)
            one_line_naming(e, "error_norm")
            continue
        fig = plot(r)
        assert_data_everywhere(fig)
    FigureCanvasAgg(fig).draw()  # the kind's panels draw (limits, log axes, 3-D)


def test_panels_dispatch_on_what_the_run_holds(runs):
    assert titles(vp.panels(runs["traj3"]))[0].startswith("(a) trajectory")  # thesis_panels
    fig = vp.panels(runs["vs/ibvs_4points"])  # vs_panels
    assert len(fig.axes) == 6 and "image of camera cam" in titles(fig)[0]
    assert titles(vp.panels(runs["puma_lines"])) == ["joint error norm |e| (e1, e2, e3)"]
    assert titles(vp.panels(runs["puma560_cartesian"])) == titles(
        vp.error_norm(runs["puma560_cartesian"]))
    assert titles(vp.panels(runs["hager/floppy"]))[0] == "true task errors (log scale)"
    assert titles(vp.panels(runs["koch/grasp"]))[0] == "paths and estimates (m)"
    # the servo's panels place the target from the parameters: a bare trace says what fits
    with pytest.raises(vp.InputError, match="need its parameters") as e:
        vp.panels(runs["vs/ibvs_4points"].trace)
    one_line_naming(e, "error_norm")


# ----------------------------------------------------------------------------- image plane

@pytest.mark.parametrize("name,camera,feature", [("vs/ibvs_4points", "cam", "p1"),
                                                 ("hager/floppy", "right", "T"),
                                                 ("koch/grasp", "hand_cam", "box_f3")])
def test_image_plane_without_a_goal_image(runs, name, camera, feature):
    r = before(runs[name])  # a servo's former trace, a skill's and a grasp's: no _des
    tr = r.trace
    fig = vp.image_plane(r)
    ax = panel(fig, f"camera {camera}:")
    seen = tr[f"{camera}_{feature}_seen"].to_numpy() > 0.5
    u = np.where(seen, tr[f"{camera}_{feature}_u"], np.nan)
    v = np.where(seen, tr[f"{camera}_{feature}_v"], np.nan)
    (path,) = [ln for ln in ax.get_lines() if nan_equal(ln.get_xdata(), u)]
    assert nan_equal(path.get_ydata(), v)
    first, last = np.flatnonzero(seen)[[0, -1]]
    marks = {ln.get_marker(): (ln.get_xdata()[0], ln.get_ydata()[0]) for ln in ax.get_lines()
             if len(ln.get_xdata()) == 1 and ln.get_color() == path.get_color()}
    assert marks == {"o": (u[first], v[first]), "s": (u[last], v[last])}  # no goal star
    assert "goal (desired image)" not in [t.get_text() for t in ax.get_legend().get_texts()]


def test_image_plane_goal_where_the_servo_has_one(runs):
    r = after(runs["vs/ibvs_4points"])
    tr = r.trace
    (ax,) = visible_axes(vp.image_plane(r))
    stars = sorted((ln.get_xdata()[0], ln.get_ydata()[0]) for ln in ax.get_lines()
                   if ln.get_marker() == "*")
    assert stars == sorted((tr[f"cam_{p}_u_des"].iloc[-1], tr[f"cam_{p}_v_des"].iloc[-1])
                           for p in ("p1", "p2", "p3", "p4"))
    (frame,) = ax.patches
    assert (frame.get_width(), frame.get_height()) == (640, 480)


# ----------------------------------------------------------------------------- error norm

@pytest.mark.parametrize("name,unit", [("vs/ibvs_4points", "normalised"),
                                       ("vs/puma_pbvs_4points", "m, rad"),
                                       ("hager/floppy", "normalised image units")])
def test_error_norm_draws_the_laws_own_norm_not_its_zero_joint_errors(runs, name, unit):
    r = before(runs[name])
    tr = r.trace
    assert "e1" in tr and not tr["e1"].any()  # the former trace: the joint errors all zero
    fig = vp.error_norm(r)
    assert titles(fig) == [titles(fig)[0]]  # no goal image (former), no joint error
    ax = panel(fig, "the visual servo's" if name.startswith("vs/") else "the skills'")
    (line,) = data_artists(ax)
    e = tr["e_norm"].to_numpy()
    assert nan_equal(line.get_xdata(), tr["t"])
    assert nan_equal(line.get_ydata(), np.where(e == 0, np.nan, e))
    assert ax.get_ylabel() == f"|e| ({unit})" and ax.get_yscale() == "log"


def test_error_norm_of_a_servo_with_its_goal_image(runs):
    r = after(runs["vs/ibvs_4points"])
    tr = r.trace
    fig = vp.error_norm(r)
    assert titles(fig) == ["camera cam: image error norm",
                           "the visual servo's error norm |e| (e_norm)"]
    d2 = sum(np.where(tr[f"cam_{p}_seen"] > 0.5, (tr[f"cam_{p}_u"] - tr[f"cam_{p}_u_des"]) ** 2
                      + (tr[f"cam_{p}_v"] - tr[f"cam_{p}_v_des"]) ** 2, 0.0)
             for p in ("p1", "p2", "p3", "p4"))
    (line,) = data_artists(visible_axes(fig)[0])
    assert nan_equal(line.get_ydata(), np.sqrt(d2)) and np.all(np.sqrt(d2) > 0)


def test_error_norm_of_a_grasp_is_its_estimate_error(runs):
    r = runs["koch/grasp"]
    tr = r.trace
    fig = vp.error_norm(r)
    assert titles(fig) == ["grasp: |estimate - true point|"]
    ax = visible_axes(fig)[0]
    (line,) = data_artists(ax)
    est = tr["estimate_error"].to_numpy()
    assert np.isnan(est[0]) and np.isfinite(est).sum() > 10  # nan before the first estimate
    assert nan_equal(line.get_ydata(), est) and ax.get_ylabel() == "estimate error (m)"
    # before its first estimate a grasp has no error to draw: the message names what fits
    early = vservo.Result(tr[tr["t"] < 2.0], r.metrics, parameters=r.parameters)
    with pytest.raises(vp.InputError, match="no error that holds data") as e:
        vp.error_norm(early)
    one_line_naming(e, "koch.grasp_panels")
    one_line_naming(e, "image_plane")


def test_error_norm_of_joint_errors_only(runs):
    tr = runs["puma_lines"].trace
    (ax,) = visible_axes(vp.error_norm(runs["puma_lines"]))
    (line,) = data_artists(ax)
    e = np.sqrt(tr["e1"] ** 2 + tr["e2"] ** 2 + tr["e3"] ** 2).to_numpy()
    zero = e == 0  # at rest before the reference moves: not drawable on a log axis, counted
    assert 0 < zero.sum() < len(e)
    assert nan_equal(line.get_ydata(), np.where(zero, np.nan, e))
    assert [t.get_text() for t in ax.texts] == [f"{zero.sum()} of {len(e)} samples = 0 not "
                                                "drawn (log scale)"]
    assert ax.get_ylabel() == "|e| (rad)"


# ----------------------------------------------------------------------------- the kinds' panels

@pytest.mark.parametrize("name,screw", [("hager/point_to_point", ["v"]),
                                        ("hager/floppy", ["v", "w"])])
def test_skill_panels(runs, name, screw):
    r = runs[name]
    tr = r.trace
    fig = vp.hager.skill_panels(r)
    assert_data_everywhere(fig)
    # point to point commands no rotation: its w (all zero) gets no panel
    want = {"v": "commanded screw: velocity v", "w": "commanded screw: angular velocity w"}
    assert [t for t in titles(fig) if t.startswith("commanded")] == [want[s] for s in screw]
    ax = panel(fig, "true task errors")
    skills = [c[5:-2] for c in tr.columns if c.startswith("task_") and c.endswith("_x")]
    lines = data_artists(ax)
    assert [ln.get_label() for ln in lines] == [f"|task_{s}|" for s in skills]
    for ln, s in zip(lines, skills):
        want = np.sqrt(sum(tr[f"task_{s}_{a}"] ** 2 for a in "xyz"))
        assert nan_equal(ln.get_ydata(), want)
    tool = panel(fig, "the tool's true path")
    x, y, z = data_artists(tool)[0].get_data_3d()
    assert nan_equal(x, tr["tool_x"]) and nan_equal(z, tr["tool_z"])


def test_grasp_panels_from_a_result_a_trace_and_a_csv(runs, tmp_path):
    r = runs["koch/grasp"]
    fig = koch.grasp_panels(r)
    assert titles(fig) == ["paths and estimates (m)", "the selection centre in the image",
                           "|estimate - true point|"]  # no descent yet at 3 s
    legend = [t.get_text() for t in panel(fig, "the selection centre").get_legend().get_texts()]
    assert legend[-3:] == ["center", "depth", "approach"]  # the phases, named by the parameters
    # a bare trace: the phases by number
    fig = koch.grasp_panels(r.trace)
    legend = [t.get_text() for t in panel(fig, "the selection centre").get_legend().get_texts()]
    assert legend[-3:] == ["phase 0", "phase 1", "phase 2"]
    # the whole grasp from the CLI's CSV: the descent drawn, its threshold the parameters'
    csv = tmp_path / "grasp.csv"
    subprocess.run([SIM, "run", str(SRC / "scenarios" / "koch" / "grasp.yaml"), "-q",
                    "--out", str(csv)], check=True)
    fig = koch.grasp_panels(str(csv))
    assert_data_everywhere(fig)
    assert titles(fig)[-2:] == ["the descent: contact force", "penetration"]
    ax = panel(fig, "the descent")
    assert [ln.get_ydata()[0] for ln in ax.get_lines() if ln.get_linestyle() == "--"] == [3.0]
    assert "grasped" in fig._suptitle.get_text()


def test_koch_helpers_take_a_result_a_trace_or_a_run(runs):
    r = runs["koch/grasp"]
    tr = r.trace
    fig = vp.Figure()
    a, b = fig.subplots(1, 2)
    lines, handles = koch.centre_image(a, r)  # names from the parameters
    assert [h.get_label() for h in handles] == ["center", "depth", "approach"]
    assert nan_equal(lines[0].get_ydata(), tr["centre_u"])
    (line,) = koch.estimate_errors(b, tr)  # one trace, no labels
    assert nan_equal(line.get_ydata(), 100.0 * tr["estimate_error"])
    # the report's call: axes first, a Run and the names
    run = vp.Run.of(r)
    lines, handles = koch.centre_image(a, run, ["A", "B", "C", "D", "E", "F"])
    assert [h.get_label() for h in handles] == ["A", "B", "C"]
    assert koch.phase_spans(tr, ["A", "B", "C"])[0][:2] == ("A", 0.0)
