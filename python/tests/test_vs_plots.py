"""vservo.plot.vs (the classical visual servo's figures), scripts/plot_vs.py and the classical
visual-servo report (scripts/classical_vs_report.py --quick), from real runs of the simulator:
the figures' geometry against computations made here (a quaternion for the rotations, the
pinhole projection written out), the report's tables against the sidecars and summaries."""
import io
import json
import math
import os
import pathlib
import re
import subprocess

import numpy as np
import pandas as pd
import pytest

import vservo.plot as vp

SRC = pathlib.Path(os.environ.get("VSERVO_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SIM = os.environ.get("VSERVO_SIM", str(SRC / "build" / "vservo-sim"))
PY = "/usr/bin/python3"  # Debian's, where matplotlib is (the scripts' first line)
VS = SRC / "scenarios" / "vs"
SCHEMES = "controller.scheme=ibvs,pbvs,2.5d,controller.depth=current,current,estimated"


def sim(*args):
    p = subprocess.run([SIM, *map(str, args)], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return p


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The kinematic IBVS, PBVS, 2.5D runs and the PUMA's IBVS: {name: CSV path}."""
    d = tmp_path_factory.mktemp("vs")
    out = {}
    for name in ("ibvs_4points", "pbvs_4points", "ibvs25d_4points", "puma_ibvs_4points"):
        sim("run", VS / f"{name}.yaml", "-q", "--out", d / f"{name}.csv")
        out[name] = str(d / f"{name}.csv")
    return out


@pytest.fixture(scope="module")
def summary(tmp_path_factory):
    """A sweep: the principal point offset x the three schemes x 2 seeds (12 runs)."""
    d = tmp_path_factory.mktemp("sweep") / "pp"
    sim("sweep", VS / "ibvs_4points.yaml", "-q", "-j", "1", "--out", d, "--grid",
        "cameras.0.error.cx=0,10", "--zip", SCHEMES, "--seeds", "2")
    return d / "summary.csv"


def render(fig):
    fig.savefig(io.BytesIO(), format="png")


def sidecar(path):
    return json.loads(pathlib.Path(path).with_suffix(".json").read_text())


def rotation(w):
    """The rotation of a theta-u vector through its unit quaternion (not Rodrigues' form)."""
    w = np.asarray(w, float)
    theta = np.linalg.norm(w)
    if theta == 0:
        return np.eye(3)
    x, y, z = np.sin(theta / 2) * w / theta
    s = np.cos(theta / 2)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - s * z), 2 * (x * z + s * y)],
                     [2 * (x * y + s * z), 1 - 2 * (x * x + z * z), 2 * (y * z - s * x)],
                     [2 * (x * z - s * y), 2 * (y * z + s * x), 1 - 2 * (x * x + y * y)]])


def goal_markers(fig):
    """{point: (u, v)} of the goal stars in the image panel."""
    return {ln.get_gid()[5:]: (ln.get_xdata()[0], ln.get_ydata()[0])
            for ax in fig.axes for ln in ax.get_lines()
            if (ln.get_gid() or "").startswith("goal ")}


def target_line(fig):
    lines = [ln for ax in fig.axes if ax.name == "3d" for ln in ax.get_lines()
             if ln.get_gid() == "target points"]
    assert len(lines) == 1
    return np.column_stack(lines[0].get_data_3d())


# ----------------------------------------------------------------------------- figures

def test_each_figure_builds_from_real_runs(runs):
    for name, path in runs.items():
        fig = vp.vs_panels(path)
        render(fig)
        assert len(fig.axes) == 6 and sum(ax.name == "3d" for ax in fig.axes) == 1
        assert name in fig._suptitle.get_text()
    kin = [runs[n] for n in ("ibvs_4points", "pbvs_4points", "ibvs25d_4points")]
    fig = vp.vs_compare(kin, labels=["IBVS", "PBVS", "2.5D"])
    render(fig)
    assert len(fig.axes) == 4
    assert [t.get_text() for t in fig.axes[0].get_legend().get_texts()] == ["IBVS", "PBVS", "2.5D"]
    # |e| of each run on a log axis: one line a run, e_norm's values
    ax = fig.axes[0]
    assert ax.get_yscale() == "log"
    lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) > 2]
    assert len(lines) == 3
    for ln, path in zip(lines, kin):
        d = pd.read_csv(path, float_precision="round_trip")
        assert np.array_equal(ln.get_ydata(), d["e_norm"].to_numpy())
    fig = vp.vs_compare([runs["ibvs_4points"], runs["puma_ibvs_4points"]], x="iteration")
    render(fig)
    assert fig.axes[0].get_xlabel().startswith("control update")


def test_goal_markers_lie_on_the_final_pixels_of_the_converged_ibvs(runs):
    path = runs["ibvs_4points"]
    meta = sidecar(path)
    assert meta["metrics"]["servo"]["converged"]
    last = pd.read_csv(path).iloc[-1]
    goals = goal_markers(vp.vs_panels(path))
    assert sorted(goals) == ["p1", "p2", "p3", "p4"]
    for p, (u, v) in goals.items():
        assert math.hypot(u - last[f"cam_{p}_u"], v - last[f"cam_{p}_v"]) < 1.0
    # PBVS's goal image is the scene projected at controller.goal: the same pixels as IBVS's
    # desired features converted with the intrinsics, by the pinhole written out here
    cam = meta["parameters"]["cameras"][0]
    goal = meta["parameters"]["controller"]["goal"]
    pbvs = goal_markers(vp.vs_panels(runs["pbvs_4points"]))
    for item in meta["parameters"]["scene"]:
        pc = rotation(goal["rotation"]) @ np.array(item["point"]) + np.array(goal["translation"])
        u = cam["focal_length"][0] * pc[0] / pc[2] + cam["center"][0]
        v = cam["focal_length"][1] * pc[1] / pc[2] + cam["center"][1]
        for g in (goals, pbvs):
            assert math.hypot(g[item["name"]][0] - u, g[item["name"]][1] - v) < 1e-6


@pytest.mark.parametrize("name,tolerance", [("ibvs_4points", 1e-6),
                                            ("puma_ibvs_4points", 0.5 + 1e-9)])  # rounded px
def test_the_target_placed_in_3d_projects_onto_the_first_image(runs, name, tolerance):
    path = runs[name]
    meta = sidecar(path)
    cam = meta["parameters"]["cameras"][0]
    first = pd.read_csv(path).iloc[0]
    world = target_line(vp.vs_panels(path))
    R = rotation([first["camera_tux"], first["camera_tuy"], first["camera_tuz"]])
    t = np.array([first["camera_x"], first["camera_y"], first["camera_z"]])
    pc = (world - t) @ R  # R^T (p - t) for each row
    u = cam["focal_length"][0] * pc[:, 0] / pc[:, 2] + cam["center"][0]
    v = cam["focal_length"][1] * pc[:, 1] / pc[:, 2] + cam["center"][1]
    names = [s["name"] for s in meta["parameters"]["scene"]]
    du = u - np.array([first[f"cam_{n}_u"] for n in names])
    dv = v - np.array([first[f"cam_{n}_v"] for n in names])
    assert np.abs(du).max() <= tolerance and np.abs(dv).max() <= tolerance


def test_vs_study_one_line_per_scheme_holding_the_means(summary):
    fig = vp.vs_study(summary, "cameras.0.error.cx", metrics=("position_error", "converged_at"))
    render(fig)
    s = pd.read_csv(summary)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 2
    for ax, metric in zip(axes, ("position_error", "converged_at")):
        lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) >= 2]
        assert len(lines) == 3
        labels = [t.get_text() for t in ax.get_legend().get_texts()][:3]
        assert labels == ["ibvs", "pbvs", "2.5d"]
        for ln, scheme in zip(lines, labels):
            rows = s[s["controller.scheme"] == scheme]
            want = rows.groupby("cameras.0.error.cx")[metric].mean()
            assert np.allclose(ln.get_xdata(), want.index.to_numpy(float))
            assert np.allclose(ln.get_ydata(), want.to_numpy(), rtol=1e-12, atol=0)


def test_vs_study_draws_a_vector_axis_against_its_norm(tmp_path):
    sim("sweep", VS / "ibvs_4points.yaml", "-q", "-j", "1", "--out", tmp_path / "m", "--grid",
        "cameras.0.error.mount.rotation=[0,0,0],[0.03,0.04,0]", "--zip", SCHEMES)
    fig = vp.vs_study(tmp_path / "m", "cameras.0.error.mount.rotation", metrics="iterations")
    lines = [ln for ln in fig.axes[0].get_lines() if len(ln.get_xdata()) >= 2]
    assert len(lines) == 3
    for ln in lines:
        assert np.allclose(ln.get_xdata(), [0.0, 0.05])  # |(0.03, 0.04, 0)|


def test_bad_input_is_one_line_naming_the_file(runs, tmp_path):
    with pytest.raises(vp.InputError, match="missing column 'e_norm'"):
        vp.vs_panels({"t": np.arange(3.0)})
    csv = tmp_path / "alone.csv"
    csv.write_text(pathlib.Path(runs["ibvs_4points"]).read_text())
    with pytest.raises(vp.InputError, match=r"alone\.csv: no cameras in the sidecar"):
        vp.vs_panels(str(csv))
    with pytest.raises(vp.InputError, match="expected 't' or 'iteration'"):
        vp.vs_compare([runs["ibvs_4points"]], x="k")


# ----------------------------------------------------------------------------- scripts

def script(name, *args, cwd):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # they find the package
    return subprocess.run([PY, str(SRC / "scripts" / name), *map(str, args)],
                          capture_output=True, text=True, env=env, cwd=cwd)


def test_plot_vs_draws_panels_and_comparisons(runs, tmp_path):
    p = script("plot_vs.py", "--help", cwd=tmp_path)
    assert p.returncode == 0 and p.stderr == "" and "plot_vs.py" in p.stdout
    p = script("plot_vs.py", runs["ibvs_4points"], "-o", "one.png", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    p = script("plot_vs.py", runs["ibvs_4points"], runs["puma_ibvs_4points"], "--compare",
               "-o", "two.png", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    for png in ("one.png", "two.png"):
        assert (tmp_path / png).read_bytes()[:4] == b"\x89PNG"
    before = sorted(os.listdir(tmp_path))
    for args in ([runs["ibvs_4points"], runs["pbvs_4points"], "-o", "x.png"],  # needs --compare
                 ["missing.csv", "-o", "x.png"], [runs["ibvs_4points"], "--x", "k"]):
        p = script("plot_vs.py", *args, cwd=tmp_path)
        assert p.returncode == 2 and p.stderr.count("\n") == 1
        assert p.stderr.startswith("plot_vs.py: error: ")
    assert sorted(os.listdir(tmp_path)) == before


def table_rows(text, heading):
    """The rows (lists of cells) of the first table after a heading line."""
    lines = text.splitlines()
    k = lines.index(heading)
    rows = []
    for ln in lines[k + 1:]:
        if ln.startswith("|"):
            rows.append([c.strip() for c in ln.strip("|").split("|")])
        elif rows:
            break
    return rows[0], rows[2:]


def test_the_quick_report_writes_the_sidecars_numbers(tmp_path):
    p = script("classical_vs_report.py", "--sim", SIM, "--runs", "runs", "--doc", "vs.md",
               "--figures", "fig", "--quick", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    text = (tmp_path / "vs.md").read_text()
    assert "scripts/classical_vs_report.py" in text and "Quick mode" in text
    header, rows = table_rows(text, "### Free-flying camera (kinematic)")
    assert [r[0] for r in rows] == ["IBVS", "PBVS", "2.5D"]
    for row, name in zip(rows, ("ibvs_4points", "pbvs_4points", "ibvs25d_4points")):
        cell = dict(zip(header, row))
        servo = sidecar(tmp_path / "runs" / f"{name}.csv")["metrics"]["servo"]
        assert int(cell["iterations"]) == servo["iterations"]
        assert abs(float(cell["image path (px)"]) - servo["image_path"]) <= 0.05
        assert abs(float(cell["least margin (px)"]) - servo["min_margin"]) <= 0.05
        assert abs(float(cell["final position error (mm)"]) - 1000 * servo["position_error"]) <= 0.005
    # the study's table: the summary's numbers
    heading = next(ln for ln in text.splitlines() if ln.startswith("### Focal length"))
    header, rows = table_rows(text, heading)
    s = pd.read_csv(tmp_path / "runs" / "focal_length" / "summary.csv")
    for row in rows:
        cell = dict(zip(header, row))
        sel = s[(s["cameras.0.error.fx"] == float(row[0]))
                & (s["controller.scheme"] == cell["scheme"].lower())]
        assert int(cell["runs"]) == len(sel) == 1
        assert abs(float(cell["final position error (mm)"]) - 1000 * sel["position_error"].iloc[0]) <= 0.005
    figures = re.findall(r"!\[[^]]*\]\(fig/([^)]+)\)", text)
    assert len(figures) == 5
    for f in figures:
        assert (tmp_path / "fig" / f).read_bytes()[:4] == b"\x89PNG"
