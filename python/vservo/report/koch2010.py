"""The Koch 2010 report, docs/koch2010.md: reproduces the experiments of S. Koch, "Extended
Visual Servoing for Manipulation" (bachelor's thesis, TU Berlin 2010, chapter 4) with the
simulator's phase sequencer (centre, depth from a sideways move, approach with triangulation,
guarded descent, close, lift), draws the figures with vservo.plot.koch and writes the page in
full.

    make(source, sim, runs="runs/koch", doc="docs/koch2010.md", figures="docs/figures/koch",
         quick=False, jobs=2, progress=sys.stderr)

The runs, with the CLI into RUNS: Koch's 20 trials (scenarios/koch/trials.yaml) with the
default error model (RUNS/trials, traces kept) and noise-free (RUNS/trials_exact, EXACT);
the error-source studies (STUDIES: scenarios/koch/studies/, RUNS/studies/NAME); single runs
of the grasp, the recovery (Koch's trial 16) and the failure modes (SINGLES, RUNS/NAME.csv and
.json). Every number of the page comes from those outputs; Koch's numbers are the only
constants (PAPER), and every sentence that asserts something is computed from the numbers.
quick: each study sharded (every QUICK_SHARD-th run), for a test. Importing the module reads,
writes and runs nothing (scripts/koch_report.py is its command line, scripts/reproduce_koch.sh
runs it).
"""

import os
import sys
from dataclasses import dataclass

import numpy as np

from ..plot import _common as C
from ..plot import koch as KP
from .common import DPI, Progress, ReportError, fresh_folder, listing, pct, simulate, table
from .document import write
from .hager1997 import Data, Page, draw  # the page's lines, summary and figures, as Hager's

PROG = "koch_report.py"
COMMAND = "scripts/reproduce_koch.sh"
TRIALS = "scenarios/koch/trials.yaml"
# The noise-free batch: every error source of the default model off.
EXACT = ("tracker.drift=0", "cameras.0.noise.sigma=0", "cameras.0.digitise=false",
         "force_sensor.noise=0", "sensors.noise=[0,0,0,0,0,0,0]")
EXACT_BOUND = 1e-3  # m: the noise-free batch's 3-D errors must stay below this
QUICK_SHARD = 10
BEST_WORST = 4  # trials per panel of Fig. 4.3
G = 9.81  # m/s^2

# Koch's numbers, the only constants of the page: (value, where, what it says). The table's
# rows are his units (px, cm); None: "—" (no data); a pair: a range ("10-15").
KOCH_TRIALS = (  # trial, object, 2-D error (px), 3-D error (cm), Δest (cm), distance (cm), success
    (1, "Box", 1, 1.4, 0.9, 30.9, True), (2, "Box", 3, 10.2, 7.2, 24.3, False),
    (3, "Box", 28, 2.5, 3.0, 26.3, True), (4, "Box", 36, 3.9, 3.3, 25.6, True),
    (5, "Box", 24, 13.2, None, 31.8, False), (6, "Box", 4, 1.8, 3.4, 29.9, True),
    (7, "Box", None, None, None, None, False), (8, "Box", 11, 4.4, 4.6, 35.6, True),
    (9, "Cube", 14, 6.2, 6.1, 32.3, True), (10, "Sph1", 21, 2.8, 3.6, 38.9, True),
    (11, "Fra", 9, 3.7, 2.9, 26.6, True), (12, "Fra", 18, 10.4, 5.6, 40.9, True),
    (13, "Bot", 8, 3.9, 1.0, 37.1, False), (14, "Bot", (10, 15), 2.4, 5.9, 31.9, True),
    (15, "Sph1", None, None, None, None, False), (16, "Sph1", 11, 3.3, 14.8, 29.8, True),
    (17, "Box", None, 7.0, 4.0, 24.1, True), (18, "Box", 7, 4.0, 2.5, 28.6, True),
    (19, "Box", 2, 4.0, 1.7, 24.5, True), (20, "Sph2", None, 2.1, 3.5, 27.9, True),
)
PAPER = {
    "trials": (KOCH_TRIALS, "Tables 4.1-4.2", "20 trials: object, 2-D error (px), 3-D error "
               "(cm), Δest (cm), distance (cm), success"),
    "success_rate": (0.75, "4.2.2", "the total success rate of about 75 %"),
    "remarks": ({4: "features partly out of view, a large 2-D error",
                 5: "a wrong initial estimation",
                 7: "a bad inverse-kinematics solution: all features left the field of view",
                 15: "a bad inverse-kinematics solution: all features left the field of view",
                 13: "the bottle's orientation",
                 12: "large 3-D error, mainly vertical, grasped",
                 17: "large 3-D error, mainly vertical, grasped",
                 16: "a large initial estimation error, recovered"}, "4.2.2", "his remarks"),
    "recovery_trial": (16, "4.2.2, Fig. 4.3", "even for large initial estimation errors (as in "
                       "trial 16) the refinement worked and the object could be grasped"),
    "recovery_delta": (0.148, "Table 4.2", "trial 16's Δest: 14.8 cm"),
    "decreasing": (None, "Fig. 4.3", "the estimation error decreases globally over the time, "
                   "even if it increases locally in some cases"),
    "trajectory_trial": (13, "Fig. 4.4", "the sampled trajectory of trial 13"),
    "error_cause": (None, "4.2.2", "the errors in 3-D space of the successful trials were "
                    "mainly caused by tracking errors of the features"),
    "offset": (0.10, "3", "the intermediate position 10 cm above the object"),
}

# The simulator's failure modes, as the page names them, and Koch's trials of each.
FAILURE_RUNS = (  # (scenario name, failure mode, Koch's trials)
    ("features_lost", "features_lost", (7, 15)),
    ("wrong_estimate", "wrong_estimate", (5,)),
    ("orientation", "orientation", (13,)),
    ("slipped", "slipped", ()),
)


@dataclass(frozen=True)
class Study:
    """A sweep file scenarios/koch/studies/FILE.yaml over one axis key (the summary's column
    of that name); source: an error source of the model (ranked), else a method parameter."""
    name: str
    key: str
    label: str
    what: str  # the short name in a sentence
    source: bool = True

    @property
    def path(self):
        return os.path.join("scenarios", "koch", "studies", self.name + ".yaml")


STUDIES = (
    Study("pixel_noise", "cameras.0.noise.sigma", "pixel noise σ (px)", "the pixel noise"),
    Study("drift", "tracker.drift", "tracker drift (px/√s)", "the tracker's drift"),
    Study("encoder_noise", "sensors.noise", "encoder noise (rad)", "the encoders' noise"),
    Study("calibration", "cameras.0.error.random.rotation", "camera mount rotation error σ (rad)",
          "the camera mount's calibration"),
    Study("baseline", "controller.phases.1.baseline", "sideways baseline (m)",
          "the sideways baseline", source=False),
    Study("excitation", "controller.phases.2.excitation.gain", "excitation gain (m/m)",
          "the excitation", source=False),
    Study("motion", "controller.motion", "joint motion", "the joint motion", source=False),
)

SINGLES = {"grasp": "scenarios/koch/grasp.yaml", "recovery": "scenarios/koch/recovery.yaml"}
SINGLES.update({n: f"scenarios/koch/failures/{n}.yaml" for n, _, _ in FAILURE_RUNS})

TRACE_COLS = (["t", "phase", "centre_u", "centre_v", "true_centre_u", "true_centre_v",
               "estimate_error", "force", "force_true", "penetration"]
              + [f"{k}_{a}" for k in ("estimate", "point", "tcp", "camera") for a in "xyz"])


# ----------------------------------------------------------------------------- reading

class Batch(Data):
    """A sweep's folder (Hager's Data: summary, manifest, traces) with the traces' grasp
    columns."""

    def __init__(self, folder):
        super().__init__(None, folder)

    def trace(self, run):
        r = super().trace(run, TRACE_COLS)
        if r is None:
            raise ReportError(f"{self.trace_path(run)}: no rows")
        return r


def read_single(path):
    """A single run (trace and sidecar) and its metrics.grasp."""
    try:
        r = C.Run(path, TRACE_COLS)
    except C.InputError as exc:
        raise ReportError(str(exc))
    g = ((r.meta or {}).get("metrics") or {}).get("grasp")
    if not g:
        raise ReportError(f"{path[:-4]}.json: missing, or without metrics.grasp")
    return r


def grasp(run):
    return run.meta["metrics"]["grasp"]


# ----------------------------------------------------------------------------- running

def sweep(source, sim, out, path, jobs, say, what, extra=()):
    fresh_folder(out)
    say(what)
    simulate(sim, ["sweep", path, "--out", out, "--jobs", jobs, "-q", *extra], path, source)
    return Batch(out)


def run_all(source, sim, runs, quick, jobs, say):
    data = {"trials": sweep(source, sim, os.path.join(runs, "trials"), TRIALS, jobs, say,
                            f"sweeping {TRIALS}", ["--keep-traces"])}
    exact = [a for kv in EXACT for a in ("--set", kv)]
    data["trials_exact"] = sweep(source, sim, os.path.join(runs, "trials_exact"), TRIALS, jobs,
                                 say, f"sweeping {TRIALS} noise-free", exact)
    shard = ["--shard", f"1/{QUICK_SHARD}"] if quick else []
    for st in STUDIES:
        data[st.name] = sweep(source, sim, os.path.join(runs, "studies", st.name), st.path,
                              jobs, say, f"sweeping {st.path}" + (f" (shard 1/{QUICK_SHARD})"
                                                                  if quick else ""), shard)
    for name, path in SINGLES.items():
        csv = os.path.join(runs, name + ".csv")
        say(f"running {path}")
        simulate(sim, ["run", path, "--out", csv, "-q"], path, source)
        data[name] = read_single(csv)
    return data


# ----------------------------------------------------------------------------- measures

def finite(x):
    x = np.asarray(x, float)
    return x[np.isfinite(x)]


def koch_value(v):
    """A table cell of Koch's as a number: None -> nan, a range -> its middle."""
    if v is None:
        return float("nan")
    if isinstance(v, tuple):
        return 0.5 * (v[0] + v[1])
    return float(v)


def spread(x):
    """(median, min, max, n) of the finite values (nan and 0 when none)."""
    x = finite(x)
    if x.size == 0:
        return float("nan"), float("nan"), float("nan"), 0
    return float(np.median(x)), float(x.min()), float(x.max()), int(x.size)


def koch_columns():
    """Koch's table as columns in SI (2-D error px; 3-D error, Δest, distance m)."""
    rows = PAPER["trials"][0]
    return {"object": [r[1] for r in rows],
            "error_2d": np.array([koch_value(r[2]) for r in rows]),
            "error_3d": np.array([koch_value(r[3]) for r in rows]) / 100.0,
            "delta_est": np.array([koch_value(r[4]) for r in rows]) / 100.0,
            "distance": np.array([koch_value(r[5]) for r in rows]) / 100.0,
            "success": np.array([r[6] for r in rows], bool)}


def level_value(text):
    """A study level's number from the summary's YAML text: '0.5' -> 0.5, a list -> its first
    element ('[1.0e-4, 1.0e-4]' -> 1e-4), other text -> None (a name: categorical)."""
    t = text.strip()
    if t.startswith("[") and t.endswith("]"):
        t = t[1:-1].split(",")[0].strip()
    try:
        return float(t)
    except ValueError:
        return None


def level_stats(levels, err, success, failures):
    """One row per level (in the sweep's order of first appearance): the level's text, its
    number (level_value), runs, successes, the median and 10-90 % of the 3-D error over the
    runs that reached the approach's end (finite error_3d), the failure rate (1 - success
    rate) and the failure modes with their counts."""
    levels, err = list(levels), np.asarray(err, float)
    success, failures = np.asarray(success, float) > 0, list(failures)
    out = []
    for lv in dict.fromkeys(levels):
        at = np.array([x == lv for x in levels])
        e = finite(err[at])
        modes = {}
        for f, ok in zip(np.array(failures, dtype=object)[at], success[at]):
            if not ok:
                modes[f] = modes.get(f, 0) + 1
        q = np.quantile(e, [0.1, 0.5, 0.9]) if e.size else [float("nan")] * 3
        out.append({"level": lv, "value": level_value(lv), "runs": int(at.sum()),
                    "ok": int(success[at].sum()), "median": float(q[1]), "p10": float(q[0]),
                    "p90": float(q[2]), "failed": 1.0 - float(success[at].mean()),
                    "modes": dict(sorted(modes.items()))})
    return out


def growth(rows):
    """The median 3-D error's growth (m) from the first level to the last level with a
    finite median, and that last level's row (None, None: fewer than two)."""
    ok = [r for r in rows if np.isfinite(r["median"])]
    if len(ok) < 2 or ok[0] is not rows[0]:
        return None, None
    return ok[-1]["median"] - ok[0]["median"], ok[-1]


def ranking(studies):
    """{name: rows} of the error sources -> (by the 3-D error's growth, by the largest
    failure rate): lists of (name, value), largest first (ties in the given order)."""
    by_err = [(n, growth(rows)[0]) for n, rows in studies.items()]
    by_err = [(n, g) for n, g in by_err if g is not None]
    by_err.sort(key=lambda x: -x[1])
    by_fail = sorted(((n, max(r["failed"] for r in rows)) for n, rows in studies.items()),
                     key=lambda x: -x[1])
    return by_err, by_fail


def first_reaching(rows, target):
    """The first level whose median 3-D error is at least target, else None."""
    return next((r for r in rows if np.isfinite(r["median"]) and r["median"] >= target), None)


def not_decreased(runs, success, initial, final):
    """The runs that succeeded with final estimate error >= the initial one."""
    return [int(r) for r, ok, a, b in zip(runs, success, initial, final)
            if ok and not (b < a)]


def best_worst(initial, n=BEST_WORST):
    """(indices of the n smallest, of the n largest finite initial estimate errors)."""
    x = np.asarray(initial, float)
    idx = np.flatnonzero(np.isfinite(x))
    order = idx[np.argsort(x[idx], kind="stable")]
    return [int(i) for i in order[:n]], [int(i) for i in order[::-1][:n]]


def penetration_bound(force, damping, speed, stiffness, period):
    """The deepest penetration a guarded descent can stop at: the threshold's force is
    reached at (F - c v) / k, and the descent goes on for at most one control period."""
    return (force - damping * speed) / stiffness + speed * period


def batch_measure(b):
    success = b.num("success") > 0
    cols = {c: b.num(c) for c in ("error_2d", "error_3d", "delta_est", "distance",
                                  "est_error_initial", "est_error_final", "failed")}
    return {"n": b.n, "runs": b.num("run").astype(int), "success": success,
            "object": b.text("object"), "failure": b.text("failure"), "reason": b.text("reason"),
            **cols, "rate": float(success.mean()) if b.n else float("nan")}


# ----------------------------------------------------------------------------- formatting

def cm(x, digits=2):
    return "—" if x is None or not np.isfinite(x) else f"{100.0 * x:.{digits}f}"


def mm(x, digits=2):
    return "—" if x is None or not np.isfinite(x) else f"{1000.0 * x:.{digits}f}"


def px(x, digits=1):
    return "—" if x is None or not np.isfinite(x) else f"{x:.{digits}f}"


def koch_cell(v, digits=None):
    """A cell of Koch's table as he printed it (digits: his decimals of a cm column)."""
    if v is None:
        return "—"
    if isinstance(v, tuple):
        return f"{v[0]:g}-{v[1]:g}"
    if isinstance(v, bool):
        return "yes" if v else "no"
    return f"{v:g}" if digits is None else f"{v:.{digits}f}"


def yes(ok):
    return "yes" if ok else "no"


def says(key):
    value, where, text = PAPER[key]
    return f"{text} ({where})"


def span_text(stat, unit, fmt):
    med, lo, hi, n = stat
    return "—" if n == 0 else f"{fmt(med)} ({fmt(lo)} to {fmt(hi)}) {unit}"


def level_text(r):
    return r["level"] if r["value"] is None else f"{r['value']:g}"


def modes_text(modes):
    return ", ".join(f"{k} {v}" for k, v in modes.items()) or "—"


# ----------------------------------------------------------------------------- the page

def new_figure(size, n=1, rows=1, **kw):
    fig = C.Figure(figsize=size, dpi=C.options.dpi, layout="constrained")
    return fig, [fig.add_subplot(rows, n, k + 1, **kw) for k in range(n * rows)]


def section_setup(page, b):
    p = b.param
    ph = p("controller.phases")
    cam = p("cameras.0")
    urdf = os.path.normpath(os.path.join(os.path.dirname(b.manifest.get("scenario") or TRIALS),
                                         p("robot.file"))).replace(os.sep, "/")
    page.add("## The simulated set-up",
             "`scenarios/koch/grasp.yaml` (its comments and `docs/grasping.md` describe the "
             f"model): a {len(p('sensors.noise'))}-joint arm (`{urdf}`, "
             "velocity-resolved), a parallel gripper at the flange "
             f"({100 * p('hand.opening'):g} cm opening), one camera on the side of the hand "
             f"({cam['size'][0]} x {cam['size'][1]} px, f = {cam['focal_length'][0]:g} px, "
             f"{cam['frame_rate']:g} frames/s). The phases: "
             + listing(f"`{x['name']}`" for x in ph) + "; the depth from a sideways move of "
             f"{100 * ph[1]['baseline']:g} cm (Z = b f / d), the approach to "
             f"{100 * ph[2]['offset'][2]:g} cm above the estimate with a sideways excitation "
             f"({ph[2]['excitation']['gain']:g} of the distance left, at most "
             f"{100 * ph[2]['excitation']['max']:g} cm, {ph[2]['excitation']['frequency']:g} Hz) "
             f"while each new ray is triangulated, the descent at {100 * ph[3]['speed']:g} cm/s "
             f"until the force sensor reads {ph[3]['until']['force_above']:g} N. The default "
             f"error model: {cam['noise']['sigma']:g} px of pixel noise (clipped at "
             f"{cam['noise']['max']:g} px), "
             + ("digitised pixels" if cam.get("digitise") else "analog pixels")
             + f", {p('tracker.drift'):g} px/√s of tracker drift, {p('sensors.noise')[0]:g} rad "
             f"of encoder noise, {p('force_sensor.noise'):g} N of force noise.",
             "The measures (the simulator's `metrics.grasp`): the 2-D error (`error_2d`) is the "
             "tracked selection centre against the true one (px; Koch's is "
             "the centre before and after the movement, re-selected by hand); the 3-D error "
             "the TCP at the approach's end against the true tracked point plus the "
             f"{100 * PAPER['offset'][0]:g} cm offset (Koch's: the optimal grasp position "
             "against the reached one); Δest the distance between the first and the last "
             "estimate; the distance is the TCP's travel from its start to where the hand closed "
             "(a straight line); "
             "success: lifted.")


def trials_table(sim, lo, hi):
    rows_k = PAPER["trials"][0][lo:hi]
    idx = range(lo, hi)

    def simrow(fmt, col):
        return [fmt(sim[col][i]) for i in idx]

    header = ["", *[f"{r[0]:02d}" for r in rows_k]]
    body = [["object (simulated)", *[sim["object"][i] for i in idx]],
            ["object (Koch)", *[r[1] for r in rows_k]],
            ["2-D error (px)", *simrow(px, "error_2d")],
            ["Koch", *[koch_cell(r[2]) for r in rows_k]],
            ["3-D error (cm)", *simrow(cm, "error_3d")],
            ["Koch", *[koch_cell(r[3], 1) for r in rows_k]],
            ["Δest (cm)", *simrow(cm, "delta_est")],
            ["Koch", *[koch_cell(r[4], 1) for r in rows_k]],
            ["distance (cm)", *simrow(lambda v: cm(v, 1), "distance")],
            ["Koch", *[koch_cell(r[5], 1) for r in rows_k]],
            ["success", *[yes(sim["success"][i]) for i in idx]],
            ["Koch", *[koch_cell(r[6]) for r in rows_k]],
            ["failure", *[sim["failure"][i] if not sim["success"][i] else "—" for i in idx]]]
    return table(header, body)


def section_trials(page, t):
    n = t["n"]
    if n != len(PAPER["trials"][0]):
        raise ReportError(f"{TRIALS}: {n} trials, Koch's tables have {len(PAPER['trials'][0])}")
    page.add("## The 20 trials (Tables 4.1-4.2)",
             f"`{TRIALS}`: Koch's objects in his order, each at its own place and turn and "
             "seen from its own start pose, with the default error model. Each quantity's "
             "simulated row, Koch's below it (— : no data; his 2-D error of trial 14 is the "
             "range 10-15 px).",
             "### Trials 1-10 (Table 4.1)", trials_table(t, 0, 10),
             "### Trials 11-20 (Table 4.2)", trials_table(t, 10, 20))
    failed = [i for i in range(n) if not t["success"][i]]
    if failed:
        page.add("The simulated failures: " + "; ".join(
            f"trial {i + 1:02d}: {t['failure'][i]} ({t['reason'][i]})" for i in failed) + ".")


def summary_rows(t):
    k = koch_columns()
    rows = [("success rate", f"{pct(t['rate'])} ({int(t['success'].sum())}/{t['n']})",
             f"{pct(k['success'].mean())} ({int(k['success'].sum())}/{len(k['success'])})")]
    for col, name, unit, fmt in (("error_2d", "2-D error", "px", px),
                                 ("error_3d", "3-D error", "cm", cm),
                                 ("delta_est", "Δest", "cm", cm),
                                 ("distance", "distance", "cm", lambda v: cm(v, 1))):
        rows.append((f"{name}: median (min to max)", span_text(spread(t[col]), unit, fmt),
                     span_text(spread(k[col]), unit, fmt)))
    return rows


def section_summary(page, t, ex):
    k = koch_columns()
    stated = PAPER["success_rate"][0]
    page.add("## The batch's summary",
             "Over the trials with data (Koch's range 10-15 px counted as its middle, 12.5 px).",
             table(("quantity", "simulated", "Koch"), summary_rows(t)))
    koch_rate = float(k["success"].mean())
    if abs(koch_rate - stated) > 0.005:
        raise ReportError(f"Koch's table gives {pct(koch_rate)} success, his text {pct(stated)}")
    ratio = spread(k["error_3d"])[0] / spread(t["error_3d"])[0]
    page.verdict("success rate (4.2.2)", f"{pct(stated)}", pct(t["rate"]),
                 ("differs" if t["rate"] != koch_rate else "the same")
                 + f": {int(t['success'].sum())} of {t['n']} simulated trials succeed, "
                 f"{int(k['success'].sum())} of {len(k['success'])} of Koch's")
    page.verdict("3-D error (Tables 4.1-4.2)", f"median {cm(spread(k['error_3d'])[0], 1)} cm",
                 f"median {mm(spread(t['error_3d'])[0])} mm",
                 f"differs: the simulated median is {ratio:.0f} times smaller than Koch's")
    # the noise-free batch
    n_ok = int(ex["success"].sum())
    e3 = finite(ex["error_3d"])
    worst = float(e3.max()) if e3.size else float("nan")
    holds = n_ok == ex["n"] and e3.size == ex["n"] and worst < EXACT_BOUND
    page.add("## The noise-free batch",
             f"The same {ex['n']} trials with every error source of the default model off ("
             + ", ".join(f"`{kv}`" for kv in EXACT) + f"): {n_ok} of {ex['n']} succeed, the "
             f"largest 3-D error is {mm(worst, 3)} mm (median {mm(spread(ex['error_3d'])[0], 3)} "
             f"mm), " + ("below" if worst < EXACT_BOUND else "not below")
             + f" {mm(EXACT_BOUND, 0)} mm. What remains is the method's own error (the "
             "triangulation's convergence and the approach's stopping band).")
    page.verdict("noise-free batch (not in Koch)", "-",
                 f"{n_ok}/{ex['n']}, max {mm(worst, 3)} mm",
                 ("holds" if holds else "fails") + f": {n_ok} of {ex['n']} succeed, every 3-D "
                 f"error {'below' if worst < EXACT_BOUND else 'not below'} "
                 f"{mm(EXACT_BOUND, 0)} mm")


def section_estimates(page, t, traces, names):
    bad = not_decreased(range(t["n"]), t["success"], t["est_error_initial"],
                        t["est_error_final"])
    ok = int(t["success"].sum())
    ratio = finite(t["est_error_final"] / t["est_error_initial"])
    page.add("## The estimate's refinement (Fig. 4.3)",
             f"Koch: {says('decreasing')}. Simulated: the estimate's error (against the true "
             f"tracked point) at the first estimate and at the approach's end (drawn up to the "
             f"close: the held object moves after it); in "
             f"{ok - len(bad)} of the {ok} successful trials the final error is below the "
             "initial one" + (" (every one)." if not bad else ", not in trial(s) "
                              + ", ".join(f"{i + 1:02d}" for i in bad) + ".")
             + (f" The final error is {np.median(ratio):.2g} of the initial one (median; "
                f"{ratio.min():.2g} to {ratio.max():.2g})." if ratio.size else ""))
    best, worst = best_worst(t["est_error_initial"])
    page.img("estimate_errors.png", "Fig. 4.3: the estimate's error over time, the 4 best and "
             "the 4 worst initial estimates", lambda: draw_estimates(t, traces, best, worst, names))
    page.verdict("estimate refinement (Fig. 4.3)", "decreases globally",
                 f"{ok - len(bad)}/{ok} decreased",
                 ("reproduced" if not bad else "partly reproduced")
                 + f": the final estimate error is below the initial one in {ok - len(bad)} of "
                 f"{ok} successful trials")
    return best, worst


def until_close(run, names):
    """The run's time and estimate error up to the close: after it the true point moves with
    the held object and the error would measure the lift, not the estimate."""
    t, ph = np.asarray(run["t"], float), np.asarray(run["phase"], float)
    keep = ph < names.index("close")
    return C.Run.of({"t": t[keep], "estimate_error": np.asarray(run["estimate_error"])[keep],
                     "phase": ph[keep]})


def draw_estimates(t, traces, best, worst, names):
    fig, (a, b) = new_figure((12.0, 4.2), 2)
    for ax, sel, what in ((a, best, "best"), (b, worst, "worst")):
        KP.estimate_errors(ax, [until_close(traces[i], names) for i in sel],
                           [f"trial {i + 1:02d} ({t['object'][i]})" for i in sel])
        KP.titled(ax, f"the {len(sel)} {what} initial estimates")
        ax.legend(fontsize=C.options.legend)
    return fig


def section_trajectory(page, t, traces, names):
    k = PAPER["trajectory_trial"][0] - 1
    run = traces[k]
    page.add("## A trajectory (Figs. 4.4-4.5)",
             f"Trial {k + 1:02d} ({t['object'][k]}), Koch's example: the TCP's and the "
             "camera's paths, the estimates over time and the true point; the selection "
             "centre in the image over time, the phases shaded.")
    page.img("trajectory.png", f"Trial {k + 1:02d}: the 3-D paths and the selection centre",
             lambda: draw_trajectory(run, names, f"trial {k + 1:02d} ({t['object'][k]})"))


def draw_trajectory(run, names, what):
    fig = C.Figure(figsize=(13.0, 5.2), dpi=C.options.dpi, layout="constrained")
    a = fig.add_subplot(1, 2, 1, projection="3d")
    b = fig.add_subplot(1, 2, 2)
    KP.trajectory_3d(a, run, every=5)
    a.legend(fontsize=C.options.legend, loc="upper left")
    KP.titled(a, f"{what}: paths and estimates")
    lines, handles = KP.centre_image(b, run, names)
    b.legend(handles=lines + handles, fontsize=C.options.legend, ncol=2)
    KP.titled(b, f"{what}: the selection centre")
    return fig


def section_recovery(page, r, names):
    g = grasp(r)
    koch = koch_columns()
    k = PAPER["recovery_trial"][0] - 1
    jumps = r.param("tracker.jumps") or []
    page.add("## The recovery (trial 16)",
             f"Koch: {says('recovery_trial')}; {says('recovery_delta')}. Simulated: "
             f"`{SINGLES['recovery']}`: "
             + (f"every track off by {jumps[0]['shift'][0]:g} px along u from "
                f"{jumps[0]['time']:g} s to {jumps[1]['time']:g} s, across the end of the "
                "sideways move, " if len(jumps) >= 2 else "")
             + f"so the first estimate is {cm(g['est_error_initial'], 1)} cm off; the "
             f"approach's triangulation brings it to {mm(g['est_error_final'])} mm (Δest "
             f"{cm(g['delta_est'], 1)} cm against Koch's {cm(koch['delta_est'][k], 1)} cm), "
             f"the 3-D error is {mm(g['error_3d'])} mm and the trial "
             + ("succeeds." if g["success"] else f"fails ({g['failure']})."))
    page.img("recovery.png", "The recovery: the estimate's error over time",
             lambda: draw_recovery(r, names))
    ok = bool(g["success"]) and g["est_error_final"] < g["est_error_initial"]
    page.verdict("recovery (trial 16)", f"Δest {cm(koch['delta_est'][k], 1)} cm, grasped",
                 f"{cm(g['est_error_initial'], 1)} cm → {mm(g['est_error_final'])} mm",
                 ("reproduced" if ok else "differs")
                 + f": the initial error of {cm(g['est_error_initial'], 1)} cm recovered to "
                 f"{mm(g['est_error_final'])} mm" + (", grasped" if g["success"] else ""))


def draw_recovery(r, names):
    fig, (a,) = new_figure((8.0, 4.2))
    handles = KP.shade_phases(a, r, names)
    lines = KP.estimate_errors(a, [until_close(r, names)], ["estimate error"])
    a.legend(handles=lines + handles, fontsize=C.options.legend)
    KP.titled(a, "recovery.yaml: a tracker glitch during the sideways move")
    return fig


def failure_cause(name, r):
    """What the scenario does to make the failure, from its parameters."""
    p = r.param
    if name == "features_lost":
        return ("each update's inverse kinematics seeded from the fixed posture "
                f"{p('controller.ik_seed')} rad (`controller.ik_seed`), far from the arm's")
    if name == "wrong_estimate":
        j = (p("tracker.jumps") or [{}])[0]
        return (f"the tracker slips for good by {j.get('shift', [0])[0]:g} px along u at "
                f"{j.get('time', float('nan')):g} s")
    if name == "orientation":
        o = p("objects.0")
        return (f"a {o['label']} of {100 * max(o['size']):g} cm lying at yaw {o['yaw']:g} rad, "
                f"longer than the hand opens ({100 * p('hand.opening'):g} cm)")
    if name == "slipped":
        o = p("objects.0")
        grip = 2 * p("hand.friction") * p("hand.grip_force")
        return (f"a {o['mass']:g} kg {o['label']}: 2 μ F = {grip:g} N of friction against "
                f"{o['mass'] * G:.1f} N of weight")
    return ""


def section_failures(page, data):
    rows = []
    got = []
    for name, mode, trials in FAILURE_RUNS:
        r = data[name]
        g = grasp(r)
        hit = g["failure"] == mode and not g["success"]
        got.append((name, hit, g["failure"]))
        rows.append((f"`{SINGLES[name]}`", ", ".join(f"{k:02d}" for k in trials) or "—",
                     failure_cause(name, r), g["failure"], g["phase_reached"],
                     g["reason"] or "—"))
    remarks = PAPER["remarks"][0]
    page.add("## The failure modes",
             "Koch's failures (4.2.2): " + "; ".join(
                 f"trial {k}: {remarks[k]}" for k in (5, 7, 13, 15)) + ". Each simulated "
             "mode is one run of a scenario that makes it; the failure and the reason are the "
             "simulator's (`metrics.grasp`). A run stopped at run time (exit 4) keeps its "
             "rows and its sidecar.",
             table(("scenario", "Koch's trials", "cause", "failure", "phase reached",
                    "the simulator's reason"), rows))
    wrong = [(n, f) for n, hit, f in got if not hit]
    page.verdict("failure modes (4.2.2)", "wrong estimate, IK, orientation",
                 f"{len(got) - len(wrong)}/{len(got)} as designed",
                 ("reproduced" if not wrong else "differs")
                 + f": {len(got) - len(wrong)} of {len(got)} scenarios end with their failure"
                 + ("" if not wrong else " (" + ", ".join(f"{n} ended {f}" for n, f in wrong)
                    + ")"))


def study_rows(data):
    return {st.name: level_stats(data[st.name].text(st.key), data[st.name].num("error_3d"),
                                 data[st.name].num("success"), data[st.name].text("failure"))
            for st in STUDIES}


def section_studies(page, data):
    stats = study_rows(data)
    page.add("## The error sources",
             "Each study of `scenarios/koch/studies/` varies one thing of "
             "`scenarios/koch/grasp.yaml` (the box, its start pose, every other source at its "
             "default) over its seeds. The 3-D error's median and 10-90 % range over the runs "
             "that reached the approach's end; failed: the runs that did not lift the box.")
    for st in STUDIES:
        rows = [(level_text(r), r["runs"], mm(r["median"]), f"{mm(r['p10'])} - "
                 f"{mm(r['p90'])}", pct(r["failed"]), modes_text(r["modes"]))
                for r in stats[st.name]]
        page.add(f"### {st.label} (`{st.key}`)",
                 table((st.label, "runs", "median 3-D error (mm)", "10-90 % (mm)", "failed",
                        "failures"), rows))
        page.img(f"study_{st.name}.png", f"{st.label}: the 3-D error and the failures",
                 lambda st=st: draw_study(st, stats[st.name]))
    sources = {st.name: stats[st.name] for st in STUDIES if st.source}
    by_err, by_fail = ranking(sources)
    label = {st.name: st.what for st in STUDIES}
    page.add("### The ranking",
             "The error sources by the growth of the median 3-D error from their lowest to "
             "their highest level (the highest with a run that reached the approach's end): "
             + ", ".join(f"{label[n]} {mm(g)} mm" for n, g in by_err) + ". By the largest "
             "failure rate of a level: " + ", ".join(f"{label[n]} {pct(f)}" for n, f in by_fail)
             + ".")
    # the method's parameters: the error at their ends
    for st in STUDIES:
        if st.source or st.name == "motion":
            continue
        rows = stats[st.name]
        page.add(f"{st.what.capitalize()}: the median 3-D error is {mm(rows[0]['median'])} mm at "
                 f"{level_text(rows[0])} and {mm(rows[-1]['median'])} mm at "
                 f"{level_text(rows[-1])}.")
    top_e, top_f = by_err[0] if by_err else (None, None), by_fail[0]
    page.verdict("error sources (4.2.2)", "mainly the features' tracking errors",
                 f"{label.get(top_e[0], '-')} first",
                 f"the 3-D error grows most with {label.get(top_e[0], '-')} "
                 f"(+{mm(top_e[1])} mm over its levels)"
                 + (f", the failures with {label[top_f[0]]} (up to {pct(top_f[1])})"
                    if top_f[1] > 0 else ", no error source makes a run fail"))
    return stats, by_err


def draw_study(st, rows):
    fig, (a, b) = new_figure((10.0, 3.6), 2)
    numeric = all(r["value"] is not None for r in rows)
    x = [r["value"] for r in rows] if numeric else list(range(len(rows)))
    KP.study(a, b, x, [r["median"] for r in rows], [r["p10"] for r in rows],
             [r["p90"] for r in rows], [r["failed"] for r in rows],
             None if numeric else [r["level"] for r in rows])
    for ax in (a, b):
        ax.set_xlabel(st.label, fontsize=C.options.label)
    a.legend(fontsize=C.options.legend)
    KP.titled(a, f"{st.name}: 3-D error")
    KP.titled(b, f"{st.name}: failures")
    return fig


def section_motion(page, data, stats):
    d = data["motion"]
    lv, exc, path, tend = (d.text("controller.motion"), d.num("max_excursion"),
                           d.num("tcp_path"), d.num("t_end"))
    rows = []
    med = {}
    for r in stats["motion"]:
        at = np.array([x == r["level"] for x in lv])
        med[r["level"]] = r["median"]
        rows.append((r["level"], r["runs"], mm(r["median"]), pct(r["failed"]),
                     f"{np.median(exc[at]):.3g}", f"{np.median(path[at]):.3f}",
                     f"{np.median(tend[at]):.2f}"))
    page.add("## Inverse kinematics against the Jacobian",
             "Koch moved the arm by inverse kinematics (the hand's pose a period ahead, solved "
             "for the joints); `scenarios/koch/studies/motion.yaml` runs the same grasp with "
             "that and with the differential law through the Jacobian (medians over the "
             "seeds).",
             table(("joint motion", "runs", "median 3-D error (mm)", "failed",
                    "largest joint step of an IK update (rad)", "TCP path (m)", "t_end (s)"), rows))
    keys = list(med)
    if len(keys) == 2:
        diff = med[keys[1]] - med[keys[0]]
        page.verdict("IK against the Jacobian (not in Koch)", "-",
                     f"{mm(med[keys[0]])} / {mm(med[keys[1]])} mm",
                     f"{keys[1]} minus {keys[0]}: {1000 * diff:+.3f} mm of median 3-D error, "
                     f"failures {pct(stats['motion'][0]['failed'])} and "
                     f"{pct(stats['motion'][1]['failed'])}")


def section_descent(page, r):
    g = grasp(r)
    p = r.param
    d = p("controller.phases.3")
    F, v = float(d["until"]["force_above"]), float(d["speed"])
    k, c = float(p("contact.stiffness")), float(p("contact.damping"))
    period = float(p("controller.period"))
    bound = penetration_bound(F, c, v, k, period)
    delay = g["t_descent_end"] - g["t_force_cross"]
    within = g["penetration_at_stop"] <= bound and delay <= period * (1 + 1e-9)
    page.add("## The guarded descent",
             f"`{SINGLES['grasp']}`: the descent at {100 * v:g} cm/s stops at the first "
             f"control update whose force reading is above {F:g} N. The true force crosses "
             f"the threshold at {g['t_force_cross']:.3f} s, the descent ends at "
             f"{g['t_descent_end']:.3f} s ({1000 * delay:.0f} ms later; a control period is "
             f"{1000 * period:.1f} ms); the penetration at the stop is "
             f"{mm(g['penetration_at_stop'], 3)} mm, the largest {mm(g['penetration_max'], 3)} "
             f"mm, the largest force {g['force_max']:.2f} N. The bound (F - c v)/k + v T with "
             f"k = {k:g} N/m, c = {c:g} N s/m, T = 1/{1 / period:g} s is {mm(bound, 3)} mm.")
    page.img("descent.png", "The descent: the force and the penetration",
             lambda: draw_descent(r, F, g))
    page.verdict("guarded descent (not in Koch)", "-",
                 f"{mm(g['penetration_at_stop'], 3)} mm at the stop",
                 ("within the bound" if within else "beyond the bound")
                 + f": {mm(g['penetration_at_stop'], 3)} mm against {mm(bound, 3)} mm, stopped "
                 f"{1000 * delay:.0f} ms after the crossing")


def draw_descent(r, F, g):
    fig, (a, b) = new_figure((12.0, 4.0), 2)
    t = r["t"]
    names = list(g["phases"])
    ph = np.asarray(r["phase"], float)
    idx = np.flatnonzero(ph == names.index("descend"))
    t0, t1 = float(t[idx[-1]]) - 0.5, float(t[idx[-1]]) + 0.6
    w = C.Run.of({c: r[c] for c in ("t", "force", "force_true", "penetration")})
    w.window(t0, t1)
    KP.descent(a, b, w, F, [(g["t_force_cross"], "true force above the threshold"),
                            (g["t_descent_end"], "descent ended")])
    a.legend(fontsize=C.options.legend)
    KP.titled(a, "grasp.yaml: force during the descent's end")
    KP.titled(b, "penetration")
    return fig


def section_differs(page, t, stats):
    k = koch_columns()
    target = spread(k["error_3d"])[0]
    sim = spread(t["error_3d"])[0]
    reach = []
    for st in STUDIES:
        if not st.source:
            continue
        r = first_reaching(stats[st.name], target)
        big = max((x for x in stats[st.name] if np.isfinite(x["median"])),
                  key=lambda x: x["median"])
        reach.append(f"{st.what}: " + (f"reaches it at {level_text(r)}" if r else
                                        f"at most {mm(big['median'])} mm (at "
                                        f"{level_text(big)})"))
    page.add("## What differs from Koch",
             f"The simulated errors are millimetres where Koch's are centimetres: with the "
             f"default error model the median 3-D error is {mm(sim)} mm against his "
             f"{cm(target, 1)} cm, and {pct(t['rate'])} of the trials succeed against his "
             f"{pct(k['success'].mean())}. Koch's median ({cm(target, 1)} cm), level by level "
             "of the error sources: " + "; ".join(reach) + ". His failures came from a real "
             "tracker on weakly textured objects, an inverse-kinematics solver and a "
             "hand-selected centre; here each is a scenario of its own (the failure modes), "
             "and the 2-D error is measured against the true centre, not re-selected by hand.")


def write_page(page, data, quick):
    t = batch_measure(data["trials"])
    ex = batch_measure(data["trials_exact"])
    traces = [data["trials"].trace(int(r)) for r in t["runs"]]
    names = list(grasp(data["grasp"])["phases"])
    body = Page(page.figures, "x")
    body.rel = page.rel
    section_setup(body, data["trials"])
    section_trials(body, t)
    section_summary(body, t, ex)
    section_estimates(body, t, traces, names)
    section_trajectory(body, t, traces, names)
    section_recovery(body, data["recovery"], names)
    section_failures(body, data)
    stats, _ = section_studies(body, data)
    section_motion(body, data, stats)
    section_descent(body, data["grasp"])
    section_differs(body, t, stats)
    page.add("# Koch 2010: extended visual servoing for grasping, reproduced",
             "S. Koch, \"Extended Visual Servoing for Manipulation\", bachelor's thesis, TU "
             "Berlin 2010: its experiments (chapter 4, Tables 4.1-4.2, Figs. 4.3-4.5) run with "
             "the simulator's phase sequencer.",
             "This page is generated: every table, figure and sentence below comes from the "
             "runs the report makes with the simulator (the trials of `scenarios/koch/`, "
             "the studies of `scenarios/koch/studies/` and the failure scenarios, into "
             "`runs/koch/`); Koch's numbers are the only constants (`PAPER` in "
             "`python/vservo/report/koch2010.py`). Do not edit it by hand. Regenerate it and "
             f"its figures (`docs/figures/koch/`) from the checkout's top folder with "
             f"`{COMMAND}` (`scripts/koch_report.py` with the repository's paths)."
             + (f" **Quick mode** (`--quick`): every study sharded (every {QUICK_SHARD}th run "
                "only)." if quick else ""))
    page.add("## Summary", table(("what", "Koch", "simulated", "verdict"), body.summary))
    page.lines += body.lines
    page.plots += body.plots
    return sum(data[k].n for k in ["trials", "trials_exact"] + [s.name for s in STUDIES]) \
        + len(SINGLES)


def make(source, sim, runs="runs/koch", doc="docs/koch2010.md", figures="docs/figures/koch",
         quick=False, jobs=2, progress=sys.stderr):
    """Runs the trials, the studies and the single runs, measures, draws and writes doc;
    returns (figures drawn, runs made). Raises ReportError (one line). progress: a stream for
    a line per step, or None."""
    say = Progress(progress, PROG)
    runs, sim = os.path.abspath(runs), (os.path.abspath(sim) if os.sep in sim else sim)
    try:
        os.makedirs(os.path.join(runs, "studies"), exist_ok=True)
    except OSError as exc:
        raise ReportError(f"{runs}: cannot create ({exc.strerror or exc})")
    old = C.options.dpi, C.options.layout
    C.options.dpi = DPI
    try:
        data = run_all(source, sim, runs, quick, jobs, say)
        page = Page(figures, doc)
        say("measuring")
        try:
            n = write_page(page, data, quick)
            draw(page, say)
        except C.InputError as exc:
            raise ReportError(str(exc))
        write(doc, page.text())
    finally:
        C.options.dpi, C.options.layout = old
    return len(page.plots), n
