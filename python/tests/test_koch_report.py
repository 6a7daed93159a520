"""The Koch 2010 report (vservo.report.koch2010): its pure functions on small synthetic tables,
and one quick run (make(..., quick=True)) from real runs of the simulator whose page is checked
against the run folders, read here independently (pandas for the summaries, the JSON
sidecars)."""
import json
import os
import pathlib
import re
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from vservo.report import koch2010 as K

SRC = pathlib.Path(os.environ.get("VSERVO_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SIM = os.environ.get("VSERVO_SIM", str(SRC / "build" / "vservo-sim"))


# ----------------------------------------------------------------------------- pure functions

def test_level_value_reads_numbers_lists_and_names():
    assert K.level_value("0.5") == 0.5
    assert K.level_value("[1.0e-4, 1.0e-4, 1.0e-4]") == 1e-4
    assert K.level_value("[0, 0, 0, 0, 0, 0, 0]") == 0.0
    assert K.level_value("jacobian") is None


def test_level_stats_per_level_in_the_sweeps_order():
    levels = ["1", "1", "1", "1", "0", "0"]
    err = [0.004, 0.001, 0.003, float("nan"), 0.002, 0.002]
    success = [1, 1, 0, 0, 1, 1]
    failures = ["none", "none", "wrong_estimate", "timeout", "none", "none"]
    rows = K.level_stats(levels, err, success, failures)
    assert [r["level"] for r in rows] == ["1", "0"]
    a = rows[0]
    assert a["runs"] == 4 and a["ok"] == 2 and a["failed"] == 0.5
    assert a["median"] == pytest.approx(0.003)  # the three finite errors 1, 3, 4 mm
    assert a["p10"] == pytest.approx(0.001 + 0.2 * 0.002)  # linear between 1 and 3 mm
    assert a["p90"] == pytest.approx(0.003 + 0.8 * 0.001)
    assert a["modes"] == {"timeout": 1, "wrong_estimate": 1}
    assert rows[1]["failed"] == 0.0 and rows[1]["modes"] == {}


def row(median, failed=0.0):
    return {"median": median, "failed": failed}


def test_growth_to_the_last_level_with_a_median():
    rows = [row(0.001), row(0.002), row(0.004, 0.5), row(float("nan"), 1.0)]
    g, last = K.growth(rows)
    assert g == pytest.approx(0.003) and last is rows[2]
    assert K.growth([row(float("nan")), row(0.002)]) == (None, None)  # no lowest level
    assert K.growth([row(0.001)]) == (None, None)


def test_ranking_by_growth_and_by_failures():
    by_err, by_fail = K.ranking({"a": [row(0.001), row(0.002)],
                                 "b": [row(0.001), row(0.011, 0.25)],
                                 "c": [row(0.002), row(0.001, 1.0)]})
    assert [n for n, _ in by_err] == ["b", "a", "c"]
    assert by_err[0][1] == pytest.approx(0.010) and by_err[2][1] == pytest.approx(-0.001)
    assert by_fail == [("c", 1.0), ("b", 0.25), ("a", 0.0)]


def test_first_reaching_a_magnitude():
    rows = [row(0.01), row(float("nan")), row(0.04), row(0.05)]
    assert K.first_reaching(rows, 0.039) is rows[2]
    assert K.first_reaching(rows, 0.06) is None


def test_not_decreased_lists_the_successful_exceptions():
    # run 2 failed (not counted), run 3 equal (not a decrease), run 4 nan final
    runs = [0, 1, 2, 3, 4]
    ok = [True, True, False, True, True]
    initial = [0.01, 0.02, 0.01, 0.005, 0.01]
    final = [0.001, 0.03, 0.05, 0.005, float("nan")]
    assert K.not_decreased(runs, ok, initial, final) == [1, 3, 4]


def test_best_worst_ignores_missing_estimates():
    initial = [0.5, float("nan"), 0.1, 0.9, 0.3, 0.7]
    best, worst = K.best_worst(initial, n=2)
    assert best == [2, 4] and worst == [3, 5]


def test_penetration_bound():
    # 3 N at 5000 N/m less the damping's 50 N s/m x 2 cm/s, plus 2 cm/s for 1/30 s
    assert K.penetration_bound(3.0, 50.0, 0.02, 5000.0, 1 / 30) == pytest.approx(
        0.0004 + 0.02 / 30)


def test_koch_columns_and_his_summary():
    k = K.koch_columns()
    assert len(k["object"]) == 20 and k["success"].sum() == 15  # his 75 %
    assert k["error_2d"][13] == 12.5  # "10-15" counted as its middle
    assert np.isnan(k["error_3d"][6]) and np.isnan(k["delta_est"][4])
    med, lo, hi, n = K.spread(k["error_3d"])
    assert n == 18 and (med, lo, hi) == pytest.approx((0.039, 0.014, 0.132))
    assert K.spread(k["delta_est"])[3] == 17


def test_phase_spans_from_the_phase_column():
    from vservo.plot import koch as kp
    run = {"t": np.arange(8.0), "phase": np.array([0, 0, 1, 1, 1, 3, 6, 6])}
    assert kp.phase_spans(run, ["a", "b", "c", "d"]) == [("a", 0.0, 2.0), ("b", 2.0, 5.0),
                                                         ("d", 5.0, 6.0)]


# ----------------------------------------------------------------------------- a quick run

@pytest.fixture(scope="module")
def report(tmp_path_factory):
    if not os.access(SIM, os.X_OK):
        pytest.skip(f"no simulator at {SIM} (set VSERVO_SIM)")
    d = tmp_path_factory.mktemp("koch")
    n, runs = K.make(str(SRC), SIM, runs=str(d / "runs"), doc=str(d / "koch.md"),
                     figures=str(d / "fig"), quick=True, jobs=2, progress=None)
    return d, (d / "koch.md").read_text(encoding="utf-8"), n, runs


def tables(text, heading):
    """The tables (header, rows as lists) of the section starting with `heading`, up to the
    next heading of any level."""
    lines = text.splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.startswith(heading))
    out, current = [], None
    for ln in lines[k + 1:]:
        if ln.startswith("#"):
            break
        if ln.startswith("|"):
            cells = [c.strip() for c in ln.strip().strip("|").split("|")]
            if current is None:
                current = (cells, [])
            elif not set("".join(cells)) <= set("-"):
                current[1].append(cells)
        elif current is not None:
            out.append(current)
            current = None
    if current is not None:
        out.append(current)
    return out


def summary(d, name):
    return pd.read_csv(d / "runs" / name / "summary.csv", keep_default_na=False,
                       na_values=["nan"])


def test_the_trials_tables_are_the_summarys(report):
    d, text, _, _ = report
    s = summary(d, "trials")
    (h1, r1), = tables(text, "### Trials 1-10")
    (h2, r2), = tables(text, "### Trials 11-20")
    assert h1[1:] == [f"{k:02d}" for k in range(1, 11)] and h2[-1] == "20"
    rows = {r[0]: r1_ + r2_ for r, r1_, r2_ in ((a, a[1:], b[1:]) for a, b in zip(r1, r2))}
    assert rows["object (simulated)"] == list(s.object)
    assert rows["3-D error (cm)"] == [f"{100 * x:.2f}" for x in s.error_3d]
    assert rows["2-D error (px)"] == [f"{x:.1f}" for x in s.error_2d]
    assert rows["success"] == ["yes" if x else "no" for x in s.success]
    koch = [r for r in r1 if r[0] == "Koch"]
    assert koch[1][1:4] == ["1.4", "10.2", "2.5"] and koch[4][2] == "no"  # 3-D error, success


def test_the_batch_summary_and_the_noise_free_batch(report):
    d, text, _, _ = report
    s = summary(d, "trials")
    (_, rows), = tables(text, "## The batch's summary")
    rate = s.success.mean()
    assert rows[0][1] == f"{100 * rate:.0f} % ({s.success.sum()}/{len(s)})"
    assert rows[0][2] == "75 % (15/20)"
    e = s.error_3d.dropna()
    assert rows[2][1] == (f"{100 * e.median():.2f} ({100 * e.min():.2f} to "
                          f"{100 * e.max():.2f}) cm")
    ex = summary(d, "trials_exact")
    worst = ex.error_3d.max()
    part = text.split("## The noise-free batch")[1].split("##")[0]
    assert f"{ex.success.sum()} of {len(ex)} succeed" in part
    assert f"the largest 3-D error is {1000 * worst:.3f} mm" in part
    holds = bool(ex.success.all() and worst < 1e-3)
    assert ("**Verdict: holds" in part) == holds


def test_the_refinement_counts_the_decreases(report):
    d, text, _, _ = report
    s = summary(d, "trials")
    good = s[s.success == 1]
    dec = int((good.est_error_final < good.est_error_initial).sum())
    part = text.split("## The estimate's refinement")[1].split("##")[0]
    assert f"in {dec} of the {len(good)} successful trials" in part


def test_recovery_and_failures_from_the_sidecars(report):
    d, text, _, _ = report
    g = json.loads((d / "runs" / "recovery.json").read_text())["metrics"]["grasp"]
    part = text.split("## The recovery")[1].split("##")[0]
    assert f"{100 * g['est_error_initial']:.1f} cm off" in part
    assert f"brings it to {1000 * g['est_error_final']:.2f} mm" in part
    (_, rows), = tables(text, "## The failure modes")
    for r, (name, mode, _) in zip(rows, K.FAILURE_RUNS):
        m = json.loads((d / "runs" / f"{name}.json").read_text())["metrics"]["grasp"]
        assert r[0] == f"`scenarios/koch/failures/{name}.yaml`"
        assert r[3] == m["failure"] and r[5] == (m["reason"] or "—")
    fl = json.loads((d / "runs" / "features_lost.json").read_text())["metrics"]
    assert fl["failed"] and fl["grasp"]["failure"] == "features_lost"  # a run-time stop (exit 4)


def test_the_studies_medians_and_failure_rates(report):
    d, text, _, _ = report
    for st in K.STUDIES:
        s = summary(d, f"studies/{st.name}")
        (_, rows), = tables(text, f"### {st.label} (`{st.key}`)")
        levels = list(dict.fromkeys(s[st.key].astype(str)))
        assert len(rows) == len(levels)
        for r, lv in zip(rows, levels):
            g = s[s[st.key].astype(str) == lv]
            e = g.error_3d.dropna()
            assert r[1] == str(len(g))
            assert r[2] == (f"{1000 * e.median():.2f}" if len(e) else "—")
            assert r[4] == f"{100 * (1 - g.success.mean()):.0f} %"


def test_the_ranking_is_by_the_growth_of_the_median(report):
    d, text, _, _ = report
    growth = {}
    for st in (st for st in K.STUDIES if st.source):
        s = summary(d, f"studies/{st.name}")
        med = s.groupby(s[st.key].astype(str), sort=False).error_3d.median().dropna()
        growth[st.what] = med.iloc[-1] - med.iloc[0]
    order = sorted(growth, key=lambda k: -growth[k])
    line = text.split("### The ranking")[1].split("By the largest")[0]
    assert [line.index(w) for w in order] == sorted(line.index(w) for w in order)
    assert f"{order[0]} {1000 * growth[order[0]]:.2f} mm" in line


def test_the_descent_against_its_bound(report):
    d, text, _, _ = report
    meta = json.loads((d / "runs" / "grasp.json").read_text())
    g, p = meta["metrics"]["grasp"], meta["parameters"]
    F = p["controller"]["phases"][3]["until"]["force_above"]
    v = p["controller"]["phases"][3]["speed"]
    bound = (F - p["contact"]["damping"] * v) / p["contact"]["stiffness"] + v * p["controller"]["period"]
    part = text.split("## The guarded descent")[1].split("##")[0]
    assert f"is {1000 * bound:.3f} mm" in part
    assert ("within the bound" in part) == (g["penetration_at_stop"] <= bound)


def test_the_figures_and_the_summary(report):
    d, text, n, runs = report
    figures = re.findall(r"!\[[^]]*\]\(fig/([^)]+)\)", text)
    assert len(figures) == n == len(set(figures)) == 4 + len(K.STUDIES)  # Figs. 4.3-4.5, the recovery, the descent
    for f in figures:
        assert (d / "fig" / f).read_bytes()[:4] == b"\x89PNG"
    verdicts = re.findall(r"^\*\*Verdict: (.*)\.\*\*$", text, re.M)
    (_, rows), = tables(text, "## Summary")
    assert [r[3] for r in rows] == verdicts
    assert "Quick mode" in text and "scripts/reproduce_koch.sh" in text
    total = sum(len(summary(d, x)) for x in ["trials", "trials_exact"]
                + [f"studies/{st.name}" for st in K.STUDIES])
    assert runs == total + len(K.SINGLES)


def test_importing_the_report_reads_writes_and_runs_nothing(tmp_path):
    code = ("import sys\n"
            "import vservo.report.koch2010 as k\n"
            "print(len(k.STUDIES), 'matplotlib.pyplot' in sys.modules)\n")
    path = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC / "python")] + path))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env=env)
    assert p.returncode == 0, p.stderr
    assert p.stdout.split() == ["7", "False"] and os.listdir(tmp_path) == []
