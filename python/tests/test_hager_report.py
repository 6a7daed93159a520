"""The Hager 1997 report (vservo.report.hager1997, scripts/hager_report.py --quick) from real
runs of the simulator: the page has a section per experiment, and its numbers are the run
folders', read here independently (pandas for the summaries, the JSON sidecars, rotations
through quaternions rather than the module's Rodrigues formula)."""
import json
import math
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

SRC = pathlib.Path(os.environ.get("VSERVO_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SIM = os.environ.get("VSERVO_SIM", str(SRC / "build" / "vservo-sim"))
THRESHOLD = 1e-6  # the page's underdamping criterion (overshoot above it)



@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """make(..., quick=True) into a fresh folder: (folder, page text, figures drawn)."""
    if not os.access(SIM, os.X_OK):
        pytest.skip(f"no simulator at {SIM} (set VSERVO_SIM)")
    from vservo.report import hager1997
    d = tmp_path_factory.mktemp("hager")
    n, runs = hager1997.make(str(SRC), SIM, runs=str(d / "runs"), doc=str(d / "hager.md"),
                             figures=str(d / "fig"), quick=True, jobs=2, progress=None)
    assert runs > 100
    return d, (d / "hager.md").read_text(encoding="utf-8"), n


# ----------------------------------------------------------------------------- reading

def summary(d, name):
    return pd.read_csv(d / "runs" / name / "summary.csv")


def manifest(d, name):
    return json.loads((d / "runs" / name / "manifest.json").read_text())["parameters"]


def sidecar(d, name, run):
    return json.loads((d / "runs" / name / "traces" / f"run_{run:06d}.json").read_text())


def trace(d, name, run):
    return pd.read_csv(d / "runs" / name / "traces" / f"run_{run:06d}.csv")


def rotation(w):
    """The rotation of a theta-u vector through its unit quaternion."""
    w = np.asarray(w, float)
    theta = np.linalg.norm(w)
    if theta == 0:
        return np.eye(3)
    x, y, z = np.sin(theta / 2) * w / theta
    s = np.cos(theta / 2)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - s * z), 2 * (x * z + s * y)],
                     [2 * (x * y + s * z), 1 - 2 * (x * x + z * z), 2 * (y * z - s * x)],
                     [2 * (x * z - s * y), 2 * (y * z + s * x), 1 - 2 * (x * x + y * y)]])


def last_pose(tr):
    row = tr.iloc[-1]
    return (rotation([row["tool_tux"], row["tool_tuy"], row["tool_tuz"]]),
            np.array([row["tool_x"], row["tool_y"], row["tool_z"]]))


def scene(params, name):
    return next(item for item in params["scene"] if item["name"] == name)


def world(item):
    pose = item.get("pose") or {"rotation": [0, 0, 0], "translation": [0, 0, 0]}
    return rotation(pose["rotation"]) @ np.array(item["point"]) + np.array(pose["translation"])


def angle(a, b):
    return math.acos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))


def tables(text, heading):
    """The tables (header, rows as dicts) of the section that starts with `heading`, up to
    the next heading of the same or a higher level."""
    lines = text.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith(heading))
    level = len(heading) - len(heading.lstrip("#"))
    out, current = [], None
    for ln in lines[k + 1:]:
        if ln.startswith("#") and len(ln) - len(ln.lstrip("#")) <= level:
            break
        if ln.startswith("|"):
            cells = [c.strip() for c in ln.strip().strip("|").split("|")]
            if current is None:
                current = (cells, [])
            elif not set("".join(cells)) <= set("-"):
                current[1].append(dict(zip(current[0], cells)))
        elif current is not None:
            out.append(current)
            current = None
    if current is not None:
        out.append(current)
    return out


def quantity(rows, name):
    return next(r["value"] for r in rows if r["quantity"].startswith(name))


def mm(x, digits=2):
    return f"{1000 * x:.{digits}f}"


# ----------------------------------------------------------------------------- the page

def test_a_section_per_experiment_and_the_summary_repeats_the_verdicts(report):
    d, text, n = report
    for k in range(1, 9):
        assert re.search(rf"^## E{k}[:-]", text, re.M), f"no section E{k}"
    assert "scripts/reproduce_hager.sh" in text and "Quick mode" in text
    (header, rows), = tables(text, "## Summary")
    assert header == ["experiment", "paper", "simulated", "verdict"]
    assert [r["experiment"].split()[0] for r in rows] == [f"E{k}" for k in range(1, 9)] + ["PUMA"]
    for r in rows:  # each summary verdict is its section's, said once
        assert text.count(f"**Verdict: {r['verdict']}.**") == 1
    figures = re.findall(r"!\[[^]]*\]\(fig/([^)]+)\)", text)
    assert len(figures) == n == len(set(figures)) >= 10
    for f in figures:
        assert (d / "fig" / f).read_bytes()[:4] == b"\x89PNG"


def test_e1_the_errors_and_the_predictions(report):
    d, text, _ = report
    s = summary(d, "e1")
    ok = s[(s.failed == 0) & (s.diverged == 0)]
    (_, rows), = tables(text, "## E1")
    rig = manifest(d, "e1")["stereo_rig"]
    Z, b, f = rig["distance"], rig["baseline"], rig["focal_length"][0]
    for row, col, pred in ((rows[0], "lateral_error", Z * 0.5 / f),
                           (rows[1], "depth_error", Z * Z / (b * f))):
        x = ok[col].to_numpy()
        assert row["trials"] == str(len(x))
        assert row["max (mm)"] == mm(x.max())
        assert row["95th percentile (mm)"] == mm(np.percentile(x, 95))
        assert row["RMS (mm)"] == mm(math.sqrt(np.mean(x * x)))
        assert row["median (mm)"] == mm(np.median(x))
        assert row["recomputed ± (mm)"] == mm(pred)
    assert rows[0]["paper's ± (mm)"] == "0.32" and rows[1]["paper's ± (mm)"] == "1.75"


def test_e2_the_medians_of_both_feedbacks(report):
    d, text, _ = report
    s = summary(d, "e2")
    (_, rows), (_, levels) = tables(text, "## E2")
    for row, fb in zip(rows, ("image", "position")):
        sel = s[s["controller.feedback"] == fb]
        good = sel[sel.failed == 0]
        assert row["trials"] == str(len(sel)) and row["failed"] == str(int(sel.failed.sum()))
        assert row["median (mm)"] == mm(good.task_error.median())
        assert row["max (mm)"] == mm(good.task_error.max())
    s = summary(d, "e2_levels")
    assert len(levels) == s["stereo_rig.error.random.rotation"].nunique()
    for row, (rot, g) in zip(levels, s.groupby("stereo_rig.error.random.rotation")):
        assert row["rotation sigma (deg)"] == f"{math.degrees(rot):.2f}"
        for fb, who in (("image", "skill"), ("position", "comparator")):
            good = g[(g["controller.feedback"] == fb) & (g.failed == 0)]
            assert row[f"{who}: median (mm)"] == mm(good.task_error.median())
    # the verdict's rule, recomputed: the skill under a millimetre and ten times better
    # than the comparator, the comparator's median growing at every level, the skill's flat
    med = s[s.failed == 0].groupby(["stereo_rig.error.random.rotation",
                                    "controller.feedback"]).task_error.median().unstack()
    e2 = summary(d, "e2")
    e2 = e2[e2.failed == 0].groupby("controller.feedback").task_error.median()
    holds = (e2["image"] < 1e-3 and e2["position"] / e2["image"] >= 10
             and bool(np.all(np.diff(med["position"].to_numpy()) > 0))
             and bool(np.all(med["image"].to_numpy() < 2e-3)))
    verdict = re.search(r"^\*\*Verdict: (.*)\.\*\*$", text.split("## E2")[1], re.M).group(1)
    assert verdict.startswith("reproduced") == holds


def onset(x, o, largest=False):
    over = x[o > THRESHOLD]
    return over.max() if largest else over.min()


def test_e3_fig3_overshoots_and_the_onset(report):
    d, text, _ = report
    s = summary(d, "e3").sort_values("controller.gain")
    (_, fig3), (_, thr) = tables(text, "## E3")
    for row, (_, r) in zip(fig3, s.iterrows()):
        assert row["gain k (1/s)"] == f"{r['controller.gain']:g}"
        assert row["overshoot"] == f"{r.overshoot:.3g}"
        assert row["final task error (mm)"] == mm(r.task_error)
    t = summary(d, "e3_threshold")
    k = onset(t["controller.gain"].to_numpy(), t.overshoot.to_numpy())
    assert quantity(thr, "simulated onset") == f"{k:.4g} 1/s"
    assert quantity(thr, "sampled-and-delayed model (critical gain)") == "3.761 1/s"
    assert quantity(thr, "paper's prediction") == "3.18 1/s"


def test_e4_alignment_from_the_traces_and_the_onset(report):
    d, text, _ = report
    s = summary(d, "e4").sort_values("controller.gain")
    (_, rows), (_, thr) = tables(text, "## E4")
    params = manifest(d, "e4")
    edge = np.array(scene(params, "T")["point"]) - np.array(scene(params, "S")["point"])
    target = world(scene(params, "Q")) - world(scene(params, "P"))
    for row, (_, r) in zip(rows, s.iterrows()):
        R, _ = last_pose(trace(d, "e4", int(r.run)))
        a = angle(R @ edge, target)
        assert row["final alignment error (deg)"] == f"{math.degrees(a):.2f}"
        assert a < math.radians(1.0)  # the paper's "within 1 degree"
    t = summary(d, "e4_threshold")
    k = onset(t["controller.gain"].to_numpy(), t.overshoot.to_numpy())
    assert quantity(thr, "simulated onset") == f"{k:.4g} 1/s"
    assert quantity(thr, "sampled-and-delayed model") == "1.806 1/s"


def test_e4_figure_angles_are_the_planes_of_the_turned_edge(report):
    from vservo.plot import hager as hp
    d, _, _ = report
    params = manifest(d, "e4")
    edge = np.array(scene(params, "T")["point"]) - np.array(scene(params, "S")["point"])
    tr = trace(d, "e4", 0)
    xz, yz = hp.edge_angles({c: tr[c].to_numpy() for c in tr.columns}, edge)
    for i in (0, len(tr) // 2, len(tr) - 1):
        row = tr.iloc[i]
        v = rotation([row["tool_tux"], row["tool_tuy"], row["tool_tuz"]]) @ edge
        v /= np.linalg.norm(v)
        assert xz[i] == pytest.approx(math.asin(v[1]), abs=1e-12)
        assert yz[i] == pytest.approx(math.asin(v[0]), abs=1e-12)


def test_e5_onsets_of_the_left_turn_and_the_baseline(report):
    d, text, _ = report
    left = tables(text, "### The left camera turned inward")[0][1]
    s = summary(d, "e5_left")
    a = onset(s["stereo_rig.error.left_rotation"].to_numpy(), s.overshoot.to_numpy())
    assert quantity(left, "simulated onset") == f"{math.degrees(a):.4g} deg"
    base = tables(text, "### A shorter true baseline")[0][1]
    s = summary(d, "e5_baseline")
    nominal = manifest(d, "e5_baseline")["stereo_rig"]["baseline"]
    # the list ascends: the onset is the largest baseline that still swings
    b = nominal + onset(s["stereo_rig.error.baseline"].to_numpy(), s.overshoot.to_numpy(), True)
    assert quantity(base, "simulated onset") == f"{100 * b:.4g} cm"
    assert quantity(base, "sampled model") == f"{100 * nominal * 2 / 3.7607676441336086:.4g} cm"
    out = tables(text, "### Both cameras outward")[0][1]
    s = summary(d, "e5_outward")
    assert [r["stable, not underdamped"] for r in out] == [
        "yes" if (o <= THRESHOLD and not f) else "no" for o, f in zip(s.overshoot, s.failed)]


def test_e6_e8_success_recomputed_from_the_final_poses(report):
    d, text, _ = report
    # screwdriver: the tip A near the axis S-T and the head S, the shaft A->B along it
    p = manifest(d, "screwdriver")
    A, B = (np.array(scene(p, n)["point"]) for n in ("A", "B"))
    S, T = world(scene(p, "S")), world(scene(p, "T"))
    axis = (S - T) / np.linalg.norm(S - T)
    rows = tables(text, "## E6:")[0][1]
    s = summary(d, "screwdriver")
    assert [r["run"] for r in rows] == [str(r) for r in s.run]
    for row, (_, r) in zip(rows, s.iterrows()):
        R, t = last_pose(trace(d, "screwdriver", int(r.run)))
        v = R @ A + t - S
        along = v @ axis
        lateral = np.linalg.norm(v - along * axis)
        ok = (lateral <= 1.5e-3 and abs(along) <= 1e-3 and angle(R @ (B - A), axis)
              <= math.radians(2) and not r.failed)
        assert row["tip to axis (mm)"] == mm(lateral)
        assert row["success"] == ("yes" if ok else "no")
    # floppy: both corners across the slot (perpendicular to P->Q and to the rig's direction)
    # within half the slot's clearance
    params = manifest(d, "floppy")
    P, Q = world(scene(params, "P")), world(scene(params, "Q"))
    n = np.cross(Q - P, params["stereo_rig"]["direction"])
    n /= np.linalg.norm(n)
    rows = tables(text, "## E7:")[0][1]
    s = summary(d, "floppy")
    for row, (_, r) in zip(rows, s.iterrows()):
        if not sidecar(d, "floppy", int(r.run))["rows"]:
            assert row["success"] == "no"
            continue
        last = trace(d, "floppy", int(r.run)).iloc[-1]
        across = max(abs(n @ np.array([last[f"task_slot_{k}_{a}"] for a in "xyz"])) for k in (1, 2))
        ok = across < 0.5 * (4e-3 - 2.5e-3) and not r.failed
        assert row["success"] == ("yes" if ok else "no"), row
    # stacking: the tool frame onto the target's frame, 3 mm and 2 degrees
    pose = scene(manifest(d, "stacking"), "P")["pose"]
    Rg, tg = rotation(pose["rotation"]), np.array(pose["translation"])
    rows = tables(text, "## E8:")[0][1]
    s = summary(d, "stacking")
    for row, (_, r) in zip(rows, s.iterrows()):
        meta = sidecar(d, "stacking", int(r.run))
        if not meta["rows"]:  # stopped at t = 0: no pose, a failure
            assert row["success"] == "no" and row["position error (mm)"] == "-"
            continue
        R, t = last_pose(trace(d, "stacking", int(r.run)))
        rot = math.acos(np.clip((np.trace(Rg.T @ R) - 1) / 2, -1, 1))
        pos = np.linalg.norm(t - tg)
        assert row["position error (mm)"] == mm(pos)
        assert row["success"] == ("yes" if pos <= 3e-3 and rot <= math.radians(2)
                                  and not r.failed else "no")
        if r.failed:
            assert meta["metrics"]["failure"] in row["note"]
    for name, heading in (("screwdriver", "## E6:"), ("floppy", "## E7:"), ("stacking", "## E8:")):
        rows = tables(text, heading)[0][1]
        ok = sum(r["success"] == "yes" for r in rows)
        assert f"{ok} of {len(rows)} trials succeed" in text.split(heading)[1]


def test_puma_next_to_the_kinematic_run(report):
    d, text, _ = report
    meta = json.loads((d / "runs" / "puma_point_to_point.json").read_text())["metrics"]["skill"]
    (_, rows), = tables(text, "## The PUMA 560")
    puma = next(r for r in rows if r["plant"].startswith("PUMA"))
    assert puma["final task error (mm)"] == mm(meta["task_error"])
    assert puma["converged at (s)"] == f"{meta['converged_at']:.2f}"
    kin = summary(d, "e3")
    kin = kin[kin["controller.gain"] == 2.0].iloc[0]
    body = next(r for r in rows if r["plant"].startswith("free body"))
    assert body["final task error (mm)"] == mm(kin.task_error)


def test_fig3_lines_are_the_task_errors_in_mm(report):
    from matplotlib.figure import Figure
    from vservo.plot import hager as hp
    d, _, _ = report
    runs = [trace(d, "e3", k) for k in (0, 1)]
    ax = Figure().add_subplot()
    lines = hp.positioning(ax, [{c: r[c].to_numpy() for c in r.columns} for r in runs], "z",
                           labels=["a", "b"])
    for ln, r in zip(lines, runs):
        assert np.array_equal(ln.get_xdata(), r["t"].to_numpy())
        assert np.allclose(ln.get_ydata(), 1000 * r["task_pp1_z"].to_numpy(), rtol=0, atol=1e-12)


def test_importing_the_report_reads_writes_and_runs_nothing(tmp_path):
    code = ("import sys\n"
            "import vservo.report.hager1997 as h\n"
            "print(len(h.SWEEPS), 'matplotlib.pyplot' in sys.modules)\n")
    path = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC / "python")] + path))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env=env)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["13", "False"] and os.listdir(tmp_path) == []
