"""vservo.plot: each figure rendered with Agg, and its panels checked to hold the trace's data
(the right number of axes and lines, the lines' points equal to the columns they draw)."""
import io
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgba

import vservo
import vservo.plot as vp
from vservo.plot import _common

SRC = pathlib.Path(os.environ.get("VSERVO_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SIM = os.environ.get("VSERVO_SIM", str(SRC / "build" / "vservo-sim"))
TRAJ3 = SRC / "scenarios" / "traj3.yaml"
SHORT = {"simulation.duration": 0.5}


@pytest.fixture(autouse=True)
def _every_sample(every_sample):
    yield


@pytest.fixture(scope="module")
def traj3():
    return vservo.run(vservo.load_scenario(TRAJ3, set=SHORT))


@pytest.fixture(scope="module")
def gains():
    # three runs that differ by one gain: a sweep's points, in memory
    return [vservo.run(vservo.load_scenario(TRAJ3, set={**SHORT, "controller.kp.0": kp}))
            for kp in (2000, 4000, 8000)]


@pytest.fixture(scope="module")
def camera():
    return vservo.run(vservo.load_scenario(SRC / "scenarios" / "free_camera.yaml",
                                           set={"simulation.duration": 2.0}))


def render(fig):
    """Draws the figure with Agg and returns the PNG bytes."""
    FigureCanvasAgg(fig)  # the figure drawn by Agg (savefig draws it)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    png = buf.getvalue()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 10000
    return png


def data_lines(ax):
    """The lines of a panel that draw data (not the zero line, the marks or the legend's)."""
    return [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]


def visible_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"]


def nan_equal(a, b):
    return np.array_equal(np.asarray(a, float), np.asarray(b, float), equal_nan=True)


# ----------------------------------------------------------------------------- import

def test_importing_vservo_plot_and_report_has_no_side_effect():
    # a fresh interpreter: nothing printed, no re-exec (the line before the import is printed
    # once), no pyplot, no backend chosen, rcParams as they were, sys.argv untouched
    code = (
        "import sys, os\n"
        "print('before', os.getpid())\n"
        "import matplotlib\n"
        "rc, backend = dict(matplotlib.rcParams), matplotlib.rcParams._get_backend_or_none()\n"
        "argv = list(sys.argv)\n"
        "import vservo, vservo.plot, vservo.report\n"
        "print('pyplot' , 'matplotlib.pyplot' in sys.modules)\n"
        "print('backend', matplotlib.rcParams._get_backend_or_none() == backend,\n"
        "      [m for m in sys.modules if m.startswith('matplotlib.backends.backend_')])\n"
        "print('same', dict(matplotlib.rcParams) == rc, sys.argv == argv)\n"
        "print('native', 'vservo._vservo' in sys.modules)\n")
    env = {k: v for k, v in os.environ.items() if k != "MPLBACKEND"}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert p.returncode == 0 and p.stderr == ""
    lines = p.stdout.splitlines()
    assert len(lines) == 5 and lines[0].startswith("before ")
    assert lines[1:] == ["pyplot False", "backend True []", "same True True", "native False"]


def test_the_package_without_its_compiled_part(tmp_path):
    # the source folder (python/, no _vservo): read_run, sweep and vservo.plot work; run says
    # what is missing
    code = ("import sys, vservo, vservo.plot\n"
            "assert vservo.__file__.startswith(sys.argv[3]), vservo.__file__\n"
            "r = vservo.read_run(sys.argv[1])\n"
            "print(len(r.trace) == len(open(sys.argv[1]).readlines()) - 1,\n"
            "      type(vservo.plot.thesis_panels(r)).__name__)\n"
            "try:\n"
            "    vservo.run(sys.argv[2])\n"
            "except ImportError as e:\n"
            "    print('ImportError', 'build' in str(e))\n")
    csv = tmp_path / "r.csv"
    subprocess.run([SIM, "run", str(TRAJ3), "-q", "--out", str(csv), "--set", "simulation.duration=0.1"],
                   check=True)
    env = dict(os.environ, PYTHONPATH=str(SRC / "python"))
    p = subprocess.run([sys.executable, "-c", code, str(csv), str(TRAJ3), str(SRC / "python")],
                       capture_output=True, text=True, env=env, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert p.stdout.splitlines() == ["True Figure", "ImportError True"]


# ----------------------------------------------------------------------------- thesis

def test_thesis_trajectory_panels_hold_the_trace(traj3):
    fig = vp.thesis_panels(traj3)
    render(fig)
    axes = visible_axes(fig)
    assert len(axes) == 6 and axes[0].name == "3d"
    tr = traj3.trace
    # (b) O1 in the image: desired dashed, then the actual path
    lines = data_lines(axes[1])
    assert nan_equal(lines[0].get_xdata(), tr["I1_des"]) and lines[0].get_linestyle() == "--"
    assert nan_equal(lines[1].get_xdata(), tr["I1"]) and nan_equal(lines[1].get_ydata(), tr["J1"])
    # (d)-(f) the errors e (mm for joint 3) and e_true
    for j, ax in enumerate(axes[3:], start=1):
        scale = 1000.0 if j == 3 else 1.0
        e, e_true = data_lines(ax)
        assert nan_equal(e.get_xdata(), tr["t"]) and nan_equal(e.get_ydata(), tr[f"e{j}"] * scale)
        assert nan_equal(e_true.get_ydata(), tr[f"e_true{j}"] * scale)
        assert ax.get_ylabel() == f"e{j} ({'mm' if j == 3 else 'rad'})"
    assert "traj3" in fig._suptitle.get_text()


def test_thesis_dynamics_and_image_errors(traj3, tmp_path):
    fig = vp.thesis_panels(traj3, figure="dynamics")
    render(fig)
    axes = visible_axes(fig)
    assert len(axes) == 9
    tr = traj3.trace
    desired, qd1 = data_lines(axes[0])
    assert nan_equal(desired.get_ydata(), tr["qd_des1"]) and nan_equal(qd1.get_ydata(), tr["qd1"])
    assert nan_equal(data_lines(axes[8])[0].get_ydata(), tr["tau3"])
    fig = vp.thesis_panels(traj3, figure="image_errors", time=(0.1, 0.3))
    axes = visible_axes(fig)
    assert len(axes) == 4
    keep = (tr["t"] >= 0.1) & (tr["t"] <= 0.3)
    (line,) = data_lines(axes[1])
    assert nan_equal(line.get_ydata(), (tr["J1"] - tr["J1_des"])[keep])
    # a CSV path gives the same figure as the Result
    csv = tmp_path / "r.csv"
    subprocess.run([SIM, "run", str(TRAJ3), "-q", "--out", str(csv), "--set", "simulation.duration=0.5"],
                   check=True)
    a = vp.thesis_panels(str(csv))
    b = vp.thesis_panels(vservo.read_run(csv))
    assert nan_equal(data_lines(a.axes[3])[0].get_ydata(), data_lines(b.axes[3])[0].get_ydata())
    with pytest.raises(vp.InputError, match="missing column 'x'"):
        vp.thesis_panels(tr.drop(columns=["x"]))
    with pytest.raises(ValueError, match="figure 'nope'"):
        vp.thesis_panels(traj3, figure="nope")


def test_overlaid_thesis_panels_one_colour_a_run(gains):
    fig = vp.thesis_panels(gains)
    render(fig)
    ax = visible_axes(fig)[3]
    lines = data_lines(ax)  # per run: e, then e_true lighter
    assert [ln.get_color() for ln in lines[0::2]] == ["C0", "C1", "C2"]
    for k, r in enumerate(gains):
        assert nan_equal(lines[2 * k].get_ydata(), r.trace["e1"])
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert labels[:3] == [f"controller.kp.0 = {kp:g}" for kp in (2000, 4000, 8000)]


# ----------------------------------------------------------------------------- servo plots

def test_error_norm_on_a_log_scale(traj3, camera):
    fig = vp.error_norm(traj3)
    render(fig)
    axes = visible_axes(fig)
    # the overhead camera's image error, |e| over the revolute joints (rad), over the prismatic (m)
    assert len(axes) == 3 and all(ax.get_yscale() == "log" for ax in axes)
    tr = traj3.trace
    img = np.sqrt((tr["I1"] - tr["I1_des"]) ** 2 + (tr["J1"] - tr["J1_des"]) ** 2
                  + (tr["I2"] - tr["I2_des"]) ** 2 + (tr["J2"] - tr["J2_des"]) ** 2)
    rad = np.sqrt(tr["e1"] ** 2 + tr["e2"] ** 2)
    for ax, want, unit in zip(axes, (img, rad, np.abs(tr["e3"])), ("px", "rad", "m")):
        (line,) = data_lines(ax)
        zero = want.to_numpy() == 0  # not drawable on a log axis: left out, and counted
        assert nan_equal(line.get_ydata(), np.where(zero, np.nan, want))
        assert unit in ax.get_ylabel()
        if zero.any():
            assert any(f"{zero.sum()} of {len(tr)} samples = 0" in t.get_text() for t in ax.texts)
    # a listed camera: |s - s*| over its four points, and two joint groups (m, rad)
    fig = vp.error_norm(camera, true=True)
    axes = visible_axes(fig)
    assert [ax.get_title(loc="left") for ax in axes][0] == "camera cam: image error norm"
    assert len(axes) == 3
    tr = camera.trace
    # the features the camera sees (p4 starts outside the image)
    seen = {i: tr[f"cam_p{i}_seen"].to_numpy() > 0.5 for i in range(1, 5)}
    assert not seen[4].all() and seen[4][-1]
    s = sum(np.where(seen[i], (tr[f"cam_p{i}_u"] - tr[f"cam_p{i}_u_des"]) ** 2
                     + (tr[f"cam_p{i}_v"] - tr[f"cam_p{i}_v_des"]) ** 2, 0.0) for i in range(1, 5)) ** 0.5
    assert nan_equal(data_lines(axes[0])[0].get_ydata(), np.where(s == 0, np.nan, s))
    e, e_true = data_lines(axes[2])
    assert nan_equal(e.get_ydata(), np.sqrt(sum(tr[f"e{j}"] ** 2 for j in (4, 5, 6))))
    assert nan_equal(e_true.get_ydata(), np.sqrt(sum(tr[f"e_true{j}"] ** 2 for j in (4, 5, 6))))


def test_image_plane_start_goal_path(camera):
    fig = vp.image_plane(camera)
    render(fig)
    (ax,) = visible_axes(fig)
    assert ax.yaxis_inverted()  # pixel rows go down
    tr = camera.trace
    lines = ax.get_lines()
    for i in range(1, 5):
        u, v = tr[f"cam_p{i}_u"], tr[f"cam_p{i}_v"]
        seen = tr[f"cam_p{i}_seen"] > 0.5
        path = [ln for ln in lines if len(ln.get_xdata()) == len(tr)
                and nan_equal(ln.get_xdata(), np.where(seen, u, np.nan))]
        assert len(path) == 1 and nan_equal(path[0].get_ydata(), np.where(seen, v, np.nan))
        colour = path[0].get_color()
        marks = {ln.get_marker(): (ln.get_xdata()[0], ln.get_ydata()[0]) for ln in lines
                 if len(ln.get_xdata()) == 1 and to_rgba(ln.get_color()) == to_rgba(colour)}
        first = np.flatnonzero(seen)[0]
        assert marks["o"] == (u[first], v[first])                                # start
        assert marks["*"] == (tr[f"cam_p{i}_u_des"].iloc[-1], tr[f"cam_p{i}_v_des"].iloc[-1])  # goal
    # the image frame: the camera's size from the parameters
    (frame,) = ax.patches
    assert (frame.get_width(), frame.get_height()) == (640, 480)
    with pytest.raises(vp.InputError, match="camera 'x'"):
        vp.image_plane(camera, cameras="x")


def test_image_plane_of_the_thesis_overhead_camera(traj3, gains):
    # O1 (I1, J1) and O2 (I2, J2), J up as the thesis draws it
    (ax,) = visible_axes(vp.image_plane(traj3))
    assert not ax.yaxis_inverted() and ax.get_xlabel() == "I (px)"
    tr = traj3.trace
    paths = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == len(tr) and ln.get_linestyle() == "-"]
    assert [nan_equal(p.get_xdata(), tr[c]) for p, c in zip(paths, ("I1", "I2"))] == [True, True]
    # several runs: one colour a run, whatever the feature
    fig = vp.image_plane(gains)
    render(fig)
    paths = [ln for ln in fig.axes[0].get_lines() if len(ln.get_xdata()) == len(tr) and ln.get_linestyle() == "-"]
    assert [p.get_color() for p in paths] == ["C0", "C1", "C2"] * 2


def test_overlay_colours_labels_and_difference(gains):
    cols = ["e1", "tau1", "q1"]
    fig = vp.overlay(gains, columns=cols)
    render(fig)
    axes = visible_axes(fig)
    assert len(axes) == 3
    for ax, c in zip(axes, cols):
        lines = data_lines(ax)
        assert [ln.get_color() for ln in lines] == ["C0", "C1", "C2"]  # each run its colour, every panel
        for ln, r in zip(lines, gains):
            assert nan_equal(ln.get_ydata(), r.trace[c])
    assert axes[1].get_ylabel() == "tau1 (N m)"
    legend = [t.get_text() for t in axes[0].get_legend().get_texts()]
    assert legend == ["controller.kp.0 = 2000", "controller.kp.0 = 4000", "controller.kp.0 = 8000"]
    # difference from the reference run (the first): the others' columns minus its
    fig = vp.overlay(gains, columns=["e1"], difference=True)
    (ax,) = visible_axes(fig)
    lines = data_lines(ax)
    assert [ln.get_color() for ln in lines] == ["C1", "C2"]
    for ln, r in zip(lines, gains[1:]):
        assert nan_equal(ln.get_ydata(), r.trace["e1"] - gains[0].trace["e1"])
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert legend[0] == "controller.kp.0 = 2000 (reference)"
    # labels given, or from chosen keys
    fig = vp.overlay(gains, labels=["a", "b", "c"])
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["a", "b", "c"]
    fig = vp.overlay(gains, label_keys=["controller.kp.0", "controller.kd.0"])
    assert fig.axes[0].get_legend().get_texts()[0].get_text() == "controller.kp.0 = 2000, controller.kd.0 = 100"
    with pytest.raises(vp.InputError, match="2 labels for 3 runs"):
        vp.overlay(gains, labels=["a", "b"])
    with pytest.raises(vp.InputError, match="needs two runs"):
        vp.overlay(gains[0], difference=True)
    # the caller's data is left alone
    vp.overlay(gains, time=(0.1, 0.2))
    assert len(gains[0].trace) == 625 and gains[0].trace["t"].iloc[0] == 0


def test_decimation_keeps_every_spike():
    t = np.arange(100000) * 1e-4
    y = np.zeros_like(t)
    y[12345], y[70001] = 5.0, -3.0
    vp.options.buckets = 1000
    td, yd = _common.envelope(t, y)
    assert len(td) <= 2000 + 100 and yd.max() == 5.0 and yd.min() == -3.0
    assert np.all(np.diff(td) >= 0)  # in time order (a flat bucket gives one sample twice)


# ----------------------------------------------------------------------------- sweeps

@pytest.fixture(scope="module")
def summary():
    return vservo.sweep(TRAJ3, grid={"controller.kp.0": [2000, 4000, 8000],
                                     "controller.kd.0": [50, 100]},
                        seeds=2, set={"simulation.duration": 0.3})


def test_sweep_heatmap_cells_are_the_means(summary):
    fig = vp.sweep_heatmap(summary, "controller.kp.0", "controller.kd.0", "rms_e1")
    render(fig)
    ax = fig.axes[0]
    grid = ax.get_images()[0].get_array()
    want = summary.groupby(["controller.kd.0", "controller.kp.0"])["rms_e1"].mean().unstack()
    assert grid.shape == (2, 3)
    assert np.allclose(np.asarray(grid), want.to_numpy(), rtol=1e-15, atol=0)
    assert [t.get_text() for t in ax.get_xticklabels()] == ["2000", "4000", "8000"]
    assert len(ax.texts) == 6  # every cell annotated
    assert "mean over 2 runs per cell" in ax.get_title()


def test_sweep_lines_histogram_and_figure(summary, tmp_path):
    fig = vp.sweep_lines(summary, "controller.kp.0", "rms_e1", group="controller.kd.0")
    render(fig)
    ax = fig.axes[0]
    means = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == 3]
    assert len(means) == 2  # one line per kd
    for ln, kd in zip(means, (50, 100)):
        want = summary[summary["controller.kd.0"] == kd].groupby("controller.kp.0")["rms_e1"].mean()
        assert list(ln.get_xdata()) == [2000.0, 4000.0, 8000.0]
        assert np.allclose(ln.get_ydata(), want.to_numpy(), rtol=1e-15, atol=0)
    fig = vp.sweep_histogram(summary, "max_abs_e1")
    render(fig)
    assert sum(p.get_height() for p in fig.axes[0].patches if hasattr(p, "get_height")) >= 0
    warnings = []
    fig = vp.sweep_figure(summary, ["rms_e1", "rms_e2"], x="controller.kp.0",
                          where=[("controller.kd.0", 100)], warn=warnings.append)
    assert len(visible_axes(fig)) == 2 and warnings == []
    assert "controller.kd.0 = 100" in fig._suptitle.get_text()
    fig = vp.sweep_figure(summary, "rms_e1", x="controller.kp.0", warn=warnings.append)
    assert warnings and "controller.kd.0" in warnings[0]
    path = vp.save(fig, tmp_path / "s.png")
    assert pathlib.Path(path).read_bytes()[:4] == b"\x89PNG" and os.listdir(tmp_path) == ["s.png"]
    with pytest.raises(vp.InputError, match="did you mean 'rms_e1'"):
        vp.sweep_heatmap(summary, "controller.kp.0", "controller.kd.0", "rms_e_1")


def test_fonts_are_readable(traj3):
    # at the default 110 dpi, no text below 8 pt: ticks, labels, legends, notes
    fig = vp.error_norm(traj3)
    render(fig)
    sizes = [t.get_fontsize() for ax in fig.axes for t in
             ax.get_xticklabels() + ax.get_yticklabels() + [ax.xaxis.label, ax.yaxis.label] + ax.texts]
    assert min(sizes) >= 8
    fig = vp.overlay([traj3, traj3], labels=["a", "b"])
    assert min(t.get_fontsize() for t in fig.axes[0].get_legend().get_texts()) >= 8
