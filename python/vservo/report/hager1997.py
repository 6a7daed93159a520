"""The Hager 1997 report, docs/hager1997.md: reproduces the experiments of G. Hager, "A Modular
System for Robust Positioning Using Feedback from Stereo Vision" (IEEE T-RA 13(4), 1997,
sections IV-D and V) with the simulator's stereo skills, draws the figures with
vservo.plot.hager and writes the page in full.

    make(source, sim, runs="runs/hager", doc="docs/hager1997.md",
         figures="docs/figures/hager", quick=False, jobs=2, progress=sys.stderr)

The sweeps are data (SWEEPS: the files of scenarios/hager/studies/), run with the CLI into
RUNS/NAME/ (summary.csv, and traces/run_NNNNNN.csv with their .json sidecars where the page
needs a trace), plus one run of the PUMA 560 scenario. Every number of the page comes from
those folders or from vservo.analysis.hager; the paper's numbers are the only constants
(PAPER), the page's success criteria are stated with it (CRITERIA), and every sentence that
asserts something is computed from the numbers. quick: every sweep sharded (every N-th run
only), for a test. Importing the module reads, writes and runs nothing
(scripts/hager_report.py is its command line, scripts/reproduce_hager.sh runs it).
"""

import math
import os
import shutil
import sys
from dataclasses import dataclass

import numpy as np

from ..analysis import hager as H
from ..plot import _common as C
from ..plot import hager as HP
from ..plot import sweep as S
from .common import DPI, Progress, ReportError, fresh_folder, listing, pct, simulate, table
from .document import write

PROG = "hager_report.py"
COMMAND = "scripts/reproduce_hager.sh"
THRESHOLD = 1e-6  # overshoot above this: underdamped (below, ~1e-10: rounding of the solver)
ROUNDING = 1e-9  # an overshoot this small, away from the onset, is the integrator's rounding
TOLERANCE = 0.05  # a prediction is "reproduced" within 5 % (or one step of the swept grid)
PUMA = "scenarios/hager/puma_point_to_point.yaml"
DEG = math.pi / 180.0

# The paper's numbers, the only constants of the page: (value in SI, where, what it says).
PAPER = {
    "e1_lateral": (0.32e-3, "V-A", "one pixel of edge localisation at 80 cm with 12.5 mm "
                   "lenses: expected vertical and horizontal accuracy ±0.32 mm"),
    "e1_depth": (1.75e-3, "V-A", "expected accuracy in depth ±1.75 mm"),
    "e2_typical": (1e-3, "V-A", "typical accuracy usually less than a millimeter"),
    "e2_ratio": (10.0, "V-A", "an order of magnitude better than the absolute positioning "
                 "precision; independent of the fidelity of the calibration"),
    "e3_predicted": (3.18, "V-A", "first underdamped at a proportional gain of 3.18"),
    "e3_delay": (0.079, "V-A", "worst-case delay 1/30 + 1/27 + 1/1000 + 1/140 = 0.079 s"),
    "e3_fine": (3.0, "V-A", "well behaved up to 3.0"),
    "e3_slightly": (4.0, "V-A", "slightly underdamped at 4.0"),
    "e3_clearly": (5.0, "V-A", "clearly underdamped at 5.0"),
    "e3_corrections": (0.6e-3, "V-A", "small corrections of ±0.6 mm about the setpoint"),
    "e4_predicted": (1.7, "V-B", "at 9.5 Hz overdamped up to a gain of 1.7"),
    "e4_good": (1.5, "V-B", "well behaved at 1.5"),
    "e4_minor": (2.0, "V-B", "minor oscillation at 2.0"),
    "e4_clear": (3.0, "V-B", "clear oscillation at 3.0"),
    "e4_alignment": (1.0 * DEG, "V-B", "alignment of the disks' sides within 1°"),
    "e4_cyclic_yz": (0.6 * DEG, "V-B", "cyclic motion ±0.6° relative to the y-z plane"),
    "e4_cyclic_xz": (0.05 * DEG, "V-B", "±0.05° relative to the x-z plane"),
    "e5_gain": (2.0, "V-C", "the proportional gain set to 2.0, the physical cameras perturbed "
                "until clearly underdamped behaviour followed a small step (a jostled target)"),
    "e5_inward": (7.0 * DEG, "V-C", "left camera turned inward: observably underdamped after 7°"),
    "e5_outward_left": (12.5 * DEG, "V-C", "both outward, left 12.5°"),
    "e5_outward_right": (14.5 * DEG, "V-C", "right 14.5°, with no observable instability"),
    "e5_baseline_predicted": (0.18, "V-C", "underdamped at a baseline of 30 (2.0/3.24) = 18 cm"),
    "e5_baseline_observed": (0.16, "V-C", "observed underdamped at 16 cm"),
    "e5_wide": (0.60, "V-C", "a baseline of 60 cm with no apparent effect"),
    "e6_screwdriver": (None, "V-D.1", "placed near the centre of the screwhead in all but a few "
                       "trials; no discernible error in the alignment"),
    "e7_slot": (4e-3, "V-D.2", "the disk slot is 4 mm wide"),
    "e7_disk": (2.5e-3, "V-D.2", "the floppy disk is 2.5 mm wide"),
    "e7_floppy": (None, "V-D.2", "over several trials, missed the slot only once (feature "
                  "mistracking)"),
    "e8_rotation": (2.0 * DEG, "V-D.3", "orientation typically within ±2°"),
    "e8_position": (None, "V-D.3", "positioning within a few millimeters"),
}

# The page's success criteria (this report's reading of the paper's statements; stated there)
CRITERIA = {
    "screw_lateral": 1.5e-3,  # m: the tip within this of the screw's axis (head 8 mm wide)
    "screw_along": 1e-3,  # m: and of the head's top along the axis
    "screw_angle": 2.0 * DEG,  # the shaft within this of the screw's axis
    "stack_position": 3e-3,  # m: the tool frame within this of the goal (a few mm)
    "stack_rotation": 2.0 * DEG,
    "most": 0.8,  # "all but a few", "only once over several": at least this share of trials
    "e2_flat": 2e-3,  # m: the skill's median at every calibration level below this
}


@dataclass(frozen=True)
class Sweep:
    """A sweep file scenarios/hager/studies/FILE.yaml, run into RUNS/NAME; traces: kept (the
    page reads them); quick: the shard 1/quick of it in quick mode."""
    name: str
    file: str
    traces: bool = False
    quick: int = 1

    @property
    def path(self):
        return os.path.join("scenarios", "hager", "studies", self.file + ".yaml")


SWEEPS = (
    Sweep("e1", "e1_accuracy", quick=10),
    Sweep("e2", "e2_repeatability", quick=10),
    Sweep("e2_levels", "e2_calibration_levels", quick=5),
    Sweep("e3", "e3_gains", traces=True),
    Sweep("e3_threshold", "e3_threshold", quick=6),
    Sweep("e4", "e4_gains", traces=True),
    Sweep("e4_threshold", "e4_threshold", quick=6),
    Sweep("e5_left", "e5_left_inward", quick=4),
    Sweep("e5_baseline", "e5_baseline", quick=3),
    Sweep("e5_outward", "e5_outward"),
    Sweep("screwdriver", "e_screwdriver", traces=True, quick=5),
    Sweep("floppy", "e_floppy", traces=True, quick=5),
    Sweep("stacking", "e_stacking", traces=True, quick=5),
)

# The 2-D model's maps (section IV-D): the grids drawn (display choices, not results)
MAP_VERGENCE = np.linspace(-15.0, 15.0, 121) * DEG  # theta_hat - theta
MAP_BASELINE = np.linspace(-0.20, 0.30, 51)  # m, l_hat - l
REGION_ERROR = 10.0 * DEG  # theta_hat of the stable-set panels (the true cameras straight)
ONSET_STEP = 0.01 * DEG  # the vergence-error grid the model's onset is found on

TOOL_COLS = ["t", "tool_x", "tool_y", "tool_z", "tool_tux", "tool_tuy", "tool_tuz"]


# ----------------------------------------------------------------------------- running

class Data:
    """A sweep's folder: its summary (one row per run), the manifest's resolved scenario, and
    the kept traces by run number."""

    def __init__(self, sweep, folder):
        self.sweep, self.folder = sweep, folder
        try:
            self.summary = S.Summary(folder)
        except S.InputError as exc:
            raise ReportError(str(exc))
        manifest = self.summary.manifest or {}
        if not manifest.get("parameters"):
            raise ReportError(f"{folder}/manifest.json: missing, or without the scenario's "
                              "parameters")
        # the resolved scenario (the sweep file's `set` applied), read by key path as a run's
        self.params = C.Run.of({"t": []})
        self.params.meta = {"parameters": manifest["parameters"]}
        self.manifest = manifest
        self.n = self.summary.n
        self._traces = {}
        self.reasons = {}  # run -> why it failed, from a rerun (a summary keeps no reason)

    def num(self, col):
        try:
            self.summary.require(col, "column")
            return self.summary.numbers(col)
        except S.InputError as exc:
            raise ReportError(str(exc))

    def text(self, col):
        if col not in self.summary.cols:
            raise ReportError(f"{self.summary.path}: no column '{col}'")
        return list(self.summary.cols[col])

    def param(self, key):
        v = self.params.param(key)
        if v is None:
            raise ReportError(f"{self.folder}/manifest.json: no parameter {key}")
        return v

    @property
    def runs(self):
        return self.num("run").astype(int)

    def trace_path(self, run):
        return os.path.join(self.folder, "traces", f"run_{run:06d}.csv")

    def sidecar(self, run):
        meta = C.read_sidecar(self.trace_path(run))
        if meta is None:
            raise ReportError(f"{self.trace_path(run)[:-4]}.json: missing or unreadable "
                              "sidecar (was the sweep run with --keep-traces?)")
        return meta

    def trace(self, run, columns=None):
        """The run's trace (a vservo.plot Run), None when it has no rows (failed at t = 0)."""
        key = (run, tuple(columns) if columns else None)
        if key not in self._traces:
            meta = self.sidecar(run)
            if not meta.get("rows"):
                self._traces[key] = None
            else:
                try:
                    self._traces[key] = C.Run(self.trace_path(run), columns)
                except C.InputError as exc:
                    raise ReportError(str(exc))
        return self._traces[key]


def run_sweep(source, sim, runs, sw, quick, jobs, say):
    out = os.path.join(runs, sw.name)
    fresh_folder(out)
    args = ["sweep", sw.path, "--out", out, "-q", "-j", jobs]
    if sw.traces:
        args.append("--keep-traces")
    if quick and sw.quick > 1:
        args += ["--shard", f"1/{sw.quick}"]
    say(f"sweeping {sw.file}" + (f" (shard 1/{sw.quick})" if quick and sw.quick > 1 else ""))
    simulate(sim, args, sw.path, source)
    return Data(sw, out)


def rerun_failed(source, sim, runs, d, say):
    """A summary says that a run failed, not why: each failed run of a sweep without traces
    is run again alone (`vservo-sim run` with the sweep's `set`, its axis values and its
    seed, into RUNS/failed/) and the reason read from that sidecar, d.reasons. A rerun that
    does not fail the same way is an error (the sweep and the run would disagree)."""
    failed = np.flatnonzero(d.num("failed") > 0)
    if d.sweep.traces or failed.size == 0:
        return
    out = os.path.join(runs, "failed")
    os.makedirs(out, exist_ok=True)
    say(f"running the {failed.size} failed runs of {d.sweep.file} again for their reasons")
    scenario = d.manifest.get("scenario")
    for i in failed:
        run = int(d.runs[i])
        sets = list(d.manifest.get("set") or [])
        sets += [f"{a}={d.summary.cols[a][i]}" for a in d.summary.axes]
        sets.append(f"seed={d.summary.cols['seed'][i]}")
        csv = os.path.join(out, f"{d.sweep.name}_run_{run:06d}.csv")
        args = ["run", scenario, "--out", csv, "-q"]
        for kv in sets:
            args += ["--set", kv]
        simulate(sim, args, f"{d.sweep.file} run {run} again", source)
        meta = C.read_sidecar(csv) or {}
        m = meta.get("metrics") or {}
        if not m.get("failed"):
            raise ReportError(f"{csv}: run {run} of {d.sweep.path} did not fail when run alone")
        d.reasons[run] = str(m.get("failure") or "")


def run_puma(source, sim, runs, say):
    csv = os.path.join(runs, "puma_point_to_point.csv")
    say(f"running {PUMA}")
    simulate(sim, ["run", PUMA, "--out", csv, "-q"], PUMA, source)
    try:
        run = C.Run(csv)
    except C.InputError as exc:
        raise ReportError(str(exc))
    if not run.meta:
        raise ReportError(f"{csv[:-4]}.json: missing or unreadable sidecar")
    return run


# ----------------------------------------------------------------------------- formatting

def mm(x, digits=2):
    return "-" if x is None or not np.isfinite(x) else f"{1000.0 * x:.{digits}f}"


def mm_g(x):
    """mm with 2 significant digits (the tiny errors of an analog image)."""
    return "-" if x is None or not np.isfinite(x) else f"{1000.0 * x:.2g}"


def deg(x, digits=2):
    return "-" if x is None or not np.isfinite(x) else f"{math.degrees(x):.{digits}f}"


def count(n, word):
    """'1 trial', '3 trials'."""
    return f"{n} {word}" + ("" if n == 1 else "s")


def g4(x):
    return f"{x:.4g}"


def paper(key):
    return PAPER[key][0]


def says(key):
    value, where, text = PAPER[key]
    return f"{text} ({where})"


def rms(x):
    return float(np.sqrt(np.mean(np.square(x)))) if len(x) else float("nan")


def stats(x):
    x = np.asarray(x, float)
    if x.size == 0:
        return {"n": 0, "max": float("nan"), "p95": float("nan"), "rms": float("nan"),
                "median": float("nan")}
    return {"n": int(x.size), "max": float(x.max()), "p95": float(np.quantile(x, 0.95)),
            "rms": rms(x), "median": float(np.median(x))}


def relative(value, reference):
    return (value - reference) / reference


def near(value, reference, step=0.0):
    """value reproduces reference: within TOLERANCE of it, or within one grid step."""
    return abs(value - reference) <= max(TOLERANCE * abs(reference), step * (1 + 1e-9))


def signed_pct(r):
    return f"{100 * r:+.1f} %"


# ----------------------------------------------------------------------------- geometry

def world_point(item):
    """A world point of the sidecar's scene: pose (translation, theta-u) applied to point."""
    pose = item.get("pose") or {}
    R = HP.rotations(pose.get("rotation", [0.0, 0.0, 0.0]))[0]
    return R @ np.asarray(item["point"], float) + np.asarray(pose.get("translation", [0.0] * 3),
                                                             float)


def scene_item(params, name):
    for item in params.param("scene") or []:
        if item.get("name") == name:
            return item
    raise ReportError(f"no scene point '{name}' in the sidecar's parameters")


def final_pose(run):
    """(R, t) of the tool frame at the run's last row."""
    tu = [run[f"tool_tu{a}"][-1] for a in "xyz"]
    return HP.rotations(tu)[0], np.array([run[f"tool_{a}"][-1] for a in "xyz"])


def angle_between(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    c = float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
    return math.acos(max(-1.0, min(1.0, c)))


def rotation_angle(R):
    return math.acos(max(-1.0, min(1.0, (float(np.trace(R)) - 1.0) / 2.0)))


# ----------------------------------------------------------------------------- measures

def onset(x, overshoot, largest=False):
    """The smallest (largest) x with overshoot > THRESHOLD; None: none."""
    x, o = np.asarray(x, float), np.asarray(overshoot, float)
    over = x[o > THRESHOLD]
    if over.size == 0:
        return None
    return float(over.max() if largest else over.min())


def step_size(params):
    """The distance (m) from the tool's start to the target point P of a point-to-point
    scenario's parameters (the threshold sweeps' small step)."""
    q = np.asarray(params.param("initial.q"), float)[:3]
    return float(np.linalg.norm(q - world_point(scene_item(params, "P"))))


def grid_step(x):
    v = np.unique(np.round(np.asarray(x, float), 12))
    return float(np.min(np.diff(v))) if v.size > 1 else 0.0


def rig(params):
    """The rig of a scenario's stereo_rig section (distance, baseline, f, size, vergence,
    rate) and its loop (gain, delay)."""
    p = params.param
    return {"distance": float(p("stereo_rig.distance")),
            "baseline": float(p("stereo_rig.baseline")),
            "f": float(p("stereo_rig.focal_length.0")), "size": p("stereo_rig.size"),
            "vergence": float(p("stereo_rig.vergence")), "rate": float(p("stereo_rig.frame_rate")),
            "digitise": bool(p("stereo_rig.digitise")), "gain": float(p("controller.gain")),
            "delay": float(p("controller.delay")), "max_speed": float(p("controller.max_speed"))}


def e1_measure(d):
    g = rig(d.params)
    ok = (d.num("failed") == 0) & (d.num("diverged") == 0)
    lat, dep = d.num("lateral_error")[ok], d.num("depth_error")[ok]
    pred_lat = g["distance"] * 0.5 / g["f"]  # half a pixel per image coordinate
    pred_dep = g["distance"] ** 2 * 1.0 / (g["baseline"] * g["f"])  # a pixel of disparity
    # tool and target are each rounded: per axis the loop can stop up to twice the half-pixel
    # figure away, and the lateral error is the norm of two axes
    bound_lat, bound_dep = 2.0 * math.sqrt(2.0) * pred_lat, 2.0 * pred_dep
    return {"rig": g, "n": d.n, "bad": int((~ok).sum()), "converged": int(d.num("converged").sum()),
            "lat": stats(lat), "dep": stats(dep), "pred_lat": pred_lat, "pred_dep": pred_dep,
            "bound_lat": bound_lat, "bound_dep": bound_dep,
            "in_lat": float(np.mean(lat <= paper("e1_lateral"))) if lat.size else float("nan"),
            "in_dep": float(np.mean(dep <= paper("e1_depth"))) if dep.size else float("nan"),
            "lat_values": lat, "dep_values": dep,
            "jitter": float(d.param("scene.1.jitter"))}


FEEDBACK = {"image": "image feedback (the skill)", "position": "position-based comparator"}


def e2_failures(d, step):
    fb = d.text("controller.feedback")
    out = []
    for i in np.flatnonzero(d.num("failed") > 0):
        run = int(d.runs[i])
        out.append({"run": run, "seed": d.text("seed")[i], "feedback": fb[i],
                    "t": float(d.num("steps")[i]) * step, "why": d.reasons.get(run, ""),
                    "level": (float(d.num("stereo_rig.error.random.rotation")[i])
                              if "stereo_rig.error.random.rotation" in d.summary.cols else None)})
    return out


def e2_measure(rep, levels):
    fb = np.array(rep.text("controller.feedback"))
    failed, err, conv = rep.num("failed") > 0, rep.num("task_error"), rep.num("converged") > 0
    groups = {}
    for name in ("image", "position"):
        sel = fb == name
        good = sel & ~failed
        groups[name] = dict(stats(err[good]), runs=int(sel.sum()), failed=int((sel & failed).sum()),
                            converged=int((good & conv).sum()), values=err[good])
    ratio = groups["position"]["median"] / groups["image"]["median"]
    # the levels
    lfb = np.array(levels.text("controller.feedback"))
    rot = levels.num("stereo_rig.error.random.rotation")
    tra = levels.num("stereo_rig.error.random.translation")
    lfailed, lerr, lconv = (levels.num("failed") > 0, levels.num("task_error"),
                            levels.num("converged") > 0)
    rows = []
    for r in sorted(set(rot.tolist())):
        at = rot == r
        row = {"rotation": r, "translation": float(tra[at][0])}
        for name in ("image", "position"):
            sel = at & (lfb == name)
            good = sel & ~lfailed
            row[name] = {"runs": int(sel.sum()), "failed": int((sel & lfailed).sum()),
                         "converged": int((good & lconv).sum()),
                         "median": float(np.median(lerr[good])) if good.any() else float("nan"),
                         "max": float(lerr[good].max()) if good.any() else float("nan")}
        rows.append(row)
    med = {n: np.array([r[n]["median"] for r in rows]) for n in ("image", "position")}
    growing = bool(len(rows) > 1 and np.all(np.diff(med["position"]) > 0))
    flat = bool(np.all(med["image"] < CRITERIA["e2_flat"]))
    step = float(rep.param("simulation.step"))
    calibration = (float(rep.param("stereo_rig.error.random.rotation")),
                   float(rep.param("stereo_rig.error.random.translation")))
    return {"groups": groups, "ratio": ratio, "levels": rows, "growing": growing, "flat": flat,
            "medians": med, "calibration": calibration,
            "failures": e2_failures(rep, step) + e2_failures(levels, float(
                levels.param("simulation.step")))}


def gain_runs(d):
    """The runs of a gains sweep, ascending gain: (gain, row index, trace)."""
    gains = d.num("controller.gain")
    out = []
    for i in np.argsort(gains, kind="stable"):
        out.append((float(gains[i]), int(i), d.trace(int(d.runs[i]))))
    return out


def initial_task(run, prefix):
    cols = [c for c in run.cols if c.startswith(prefix)]
    return float(np.linalg.norm([run[c][0] for c in cols]))


def threshold_measure(d, key, largest=False):
    x, o = d.num(key), d.num("overshoot")
    bad = (d.num("failed") > 0) | (d.num("diverged") > 0)
    first_any = x[o > 0]
    at = onset(x[~bad], o[~bad], largest)
    before = ((x > at) if largest else (x < at)) if at is not None else np.zeros(x.shape, bool)
    below = float(o[before].max()) if before.any() else 0.0
    below_at = float(x[before][np.argmax(o[before])]) if before.any() else None
    tiny = before & (o > 0) & (o <= ROUNDING)
    return {"x": x, "overshoot": o, "onset": at, "below": below, "below_at": below_at,
            "tiny": (float(o[tiny].max()), float(x[tiny].min()), float(x[tiny].max()))
            if tiny.any() else None,
            "step": grid_step(x), "runs": d.n, "bad": int(bad.sum()),
            "first_any": (float(first_any.max() if largest else first_any.min())
                          if first_any.size else None),
            "range": (float(x.min()), float(x.max())),
            "not_converged": int((d.num("converged") == 0).sum())}


def e3_measure(gains, thr):
    g = rig(gains.params)
    T, tau = 1.0 / g["rate"], g["delay"]
    rows = []
    for k, i, run in gain_runs(gains):
        e0 = initial_task(run, "task_pp1_")
        o = float(gains.num("overshoot")[i])
        rows.append({"gain": k, "converged": bool(gains.num("converged")[i]),
                     "at": float(gains.num("converged_at")[i]),
                     "error": float(gains.num("task_error")[i]), "overshoot": o,
                     "overshoot_m": o * e0, "run": run, "e0": e0})
    t = threshold_measure(thr, "controller.gain")
    by = {r["gain"]: r for r in rows}
    return {"rig": g, "rows": rows, "by": by, "thr": t, "T": T, "tau": tau,
            "step_size": step_size(thr.params),
            "sampled": H.critical_gain(T, tau), "stability": H.stability_gain(T, tau),
            "paper_model": H.paper_critical_gain(paper("e3_delay")),
            "thr_rig": rig(thr.params)}


def e4_geometry(params):
    """(tool edge in the tool frame, target edge in the world) of the positioned alignment:
    S->T on the tool, P->Q on the target."""
    S, T = (np.asarray(scene_item(params, n)["point"], float) for n in ("S", "T"))
    P, Q = (world_point(scene_item(params, n)) for n in ("P", "Q"))
    return T - S, Q - P


def e4_measure(gains, thr):
    g = rig(gains.params)
    T, tau = 1.0 / g["rate"], g["delay"]
    edge, target = e4_geometry(gains.params)
    txz, tyz = (float(a[0]) for a in HP.plane_angles(target))
    rows = []
    for k, i, run in gain_runs(gains):
        d = HP.edge_directions(run, edge)
        axz, ayz = HP.plane_angles(d)
        rows.append({"gain": k, "converged": bool(gains.num("converged")[i]),
                     "at": float(gains.num("converged_at")[i]),
                     "overshoot": float(gains.num("overshoot")[i]),
                     "pp": math.hypot(float(gains.num("lateral_error")[i]),
                                      float(gains.num("depth_error")[i])),
                     "alignment": angle_between(d[-1], target),
                     "xz": float(axz[-1]) - txz, "yz": float(ayz[-1]) - tyz, "run": run})
    t = threshold_measure(thr, "controller.gain")
    return {"rig": g, "rows": rows, "by": {r["gain"]: r for r in rows}, "thr": t, "T": T,
            "tau": tau, "sampled": H.critical_gain(T, tau),
            "paper_model": H.paper_critical_gain(tau), "edge": edge, "target": target,
            "target_angles": (txz, tyz)}


def model_onset(g):
    """The 2-D model's vergence error (both cameras, theta_hat - theta < 0: the true cameras
    turned inward) where the loop at the rig's set point stops being overdamped, and the
    min Re / max of M's eigenvalues there."""
    dth = -np.arange(0.0, 15.0 * DEG, ONSET_STEP)
    res = H.vergence_baseline_map((0.0, g["distance"]), g["baseline"], g["vergence"], dth,
                                  np.array([0.0]), g["gain"], 1.0 / g["rate"], g["delay"])
    over = res.code[0] == 2
    k = int(np.argmax(~over)) if (~over).any() else None
    return None if k is None else float(-dth[k])


def e5_measure(left, base, outward):
    g = rig(left.params)
    T, tau = 1.0 / g["rate"], g["delay"]
    kc = H.critical_gain(T, tau)
    lt = threshold_measure(left, "stereo_rig.error.left_rotation")
    bt = threshold_measure(base, "stereo_rig.error.baseline", largest=True)
    nominal = float(base.param("stereo_rig.baseline"))
    # a shorter true baseline l with the calibration's l_hat is the gain l_hat / l: the
    # sampled loop is underdamped below l = l_hat k / k_crit
    sampled_baseline = nominal * g["gain"] / kc
    rows = []
    lr, rr, bl = (outward.num(k) for k in ("stereo_rig.error.left_rotation",
                                            "stereo_rig.error.right_rotation",
                                            "stereo_rig.error.baseline"))
    for i in range(outward.n):
        rows.append({"left": float(lr[i]), "right": float(rr[i]),
                     "baseline": nominal + float(bl[i]),
                     "converged": bool(outward.num("converged")[i]),
                     "at": float(outward.num("converged_at")[i]),
                     "error": float(outward.num("task_error")[i]),
                     "overshoot": float(outward.num("overshoot")[i]),
                     "bad": bool(outward.num("failed")[i] or outward.num("diverged")[i])})
    # the 2-D model (IV-D): the map, the symmetric inward onset, the stable sets
    res = H.vergence_baseline_map((0.0, g["distance"]), g["baseline"], g["vergence"],
                                  MAP_VERGENCE, MAP_BASELINE, g["gain"], T, tau)
    cy, R = H.disc_boundary(g["baseline"], -REGION_ERROR)
    py, pR = H.paper_disc_boundary(g["baseline"], -REGION_ERROR)
    ys = np.linspace(0.005, 1.2 * (py + pR), 2401)
    v = H.stable_region(g["baseline"], 0.0, g["baseline"], -REGION_ERROR, [0.0], ys)[:, 0]
    stable_top = float(ys[np.flatnonzero(v > 0)].max()) if (v > 0).any() else float("nan")
    outward_rows = [r for r in rows if r["left"] < 0 and r["right"] < 0]
    lam = None
    if outward_rows:  # the model's eigenvalues with both cameras out by their mean turn
        mean = -0.5 * (outward_rows[0]["left"] + outward_rows[0]["right"])
        lam = np.sort(H.eigenvalues(np.array([0.0, g["distance"]]), g["baseline"],
                                    g["vergence"] - mean, g["baseline"], g["vergence"]).real)
        lam = (mean, lam)
    return {"rig": g, "kc": kc, "left": lt, "base": bt, "nominal": nominal,
            "sampled_baseline": sampled_baseline, "outward": rows, "map": res,
            "model_onset": model_onset(g), "disc": (cy, R), "paper_disc": (py, pR),
            "stable_top": stable_top, "outward_lambda": lam, "step_size": step_size(left.params)}


@dataclass
class Trial:
    run: int
    seed: str
    failed: bool
    failure: str
    converged: bool
    values: dict
    ok: bool


def trials(d, judge, columns=TOOL_COLS):
    """Each trial of an application's sweep: its final pose judged by judge(run, i, sidecar)
    -> (values, ok); a failed run (the modelled system stopped) is a failure."""
    out = []
    failed, conv = d.num("failed") > 0, d.num("converged") > 0
    for i, run_id in enumerate(d.runs):
        meta = d.sidecar(int(run_id))
        m = meta.get("metrics") or {}
        trace = d.trace(int(run_id), columns)
        values, ok = ({}, False) if trace is None else judge(trace, i, meta)
        out.append(Trial(int(run_id), d.text("seed")[i], bool(failed[i]),
                         str(m.get("failure") or ""), bool(conv[i]), values,
                         bool(ok and not failed[i])))
    return out


def screwdriver_measure(d):
    A, B = (np.asarray(scene_item(d.params, n)["point"], float) for n in ("A", "B"))
    S_, T_ = (world_point(scene_item(d.params, n)) for n in ("S", "T"))
    axis = (S_ - T_) / np.linalg.norm(S_ - T_)

    def judge(run, i, meta):
        R, t = final_pose(run)
        tip = R @ A + t
        r = tip - S_
        along = float(r @ axis)
        lateral = float(np.linalg.norm(r - along * axis))
        angle = angle_between(R @ (B - A), axis)
        v = {"lateral": lateral, "along": along, "angle": angle}
        return v, (lateral <= CRITERIA["screw_lateral"] and abs(along) <= CRITERIA["screw_along"]
                   and angle <= CRITERIA["screw_angle"])

    ts = trials(d, judge)
    poses = {tuple(np.round([t.values[k] for k in ("lateral", "along", "angle")], 12))
             for t in ts if t.values}
    return {"trials": ts, "distinct": len(poses), "rig": rig(d.params), "random": randomness(d),
            "true_rig": (float(d.param("stereo_rig.error.distance")),
                         float(d.param("stereo_rig.error.baseline")))}


def slot_width_direction(params):
    """The unit vector across the slot: perpendicular to the slot's line P->Q and to the
    insertion direction (into the drive, whose face looks at the cameras: minus the rig's
    `direction`)."""
    P, Q = (world_point(scene_item(params, k)) for k in ("P", "Q"))
    toward = np.asarray(params.param("stereo_rig.direction") or [1.0, 0.0, 0.0], float)
    n = np.cross(Q - P, toward)
    return n / np.linalg.norm(n)


def floppy_measure(d):
    clearance = 0.5 * (paper("e7_slot") - paper("e7_disk"))
    err = d.num("task_error")
    n = slot_width_direction(d.params)
    columns = TOOL_COLS + [f"task_slot_{k}_{a}" for k in (1, 2) for a in "xyz"]

    def judge(run, i, meta):
        # each primitive's true error (the corner S to P; the corner T off the slot's line)
        # across the slot: the disk enters when both are within the clearance; along the slot
        # and along the insertion the error does not stop it
        across = [abs(float(n @ np.array([run[f"task_slot_{k}_{a}"][-1] for a in "xyz"])))
                  for k in (1, 2)]
        v = {"task": float(err[i]), "part0": across[0], "part1": across[1], "across": max(across)}
        return v, max(across) < clearance

    return {"trials": trials(d, judge, columns), "clearance": clearance, "random": randomness(d),
            "width": n}


def stacking_measure(d):
    pose = scene_item(d.params, "P").get("pose") or {}
    Rg = HP.rotations(pose.get("rotation", [0.0, 0.0, 0.0]))[0]
    tg = np.asarray(pose.get("translation", [0.0] * 3), float)

    def judge(run, i, meta):
        R, t = final_pose(run)
        pos, rot = float(np.linalg.norm(t - tg)), rotation_angle(Rg.T @ R)
        return {"position": pos, "rotation": rot}, (pos <= CRITERIA["stack_position"]
                                                     and rot <= CRITERIA["stack_rotation"])

    return {"trials": trials(d, judge), "goal": (tg, pose.get("rotation")), "rig": rig(d.params),
            "random": randomness(d)}


def randomness(d):
    """What a seed draws in a sweep's scenario: the random calibration error's sigmas (rad,
    m, per axis and camera) and the trackers' noise (px); zeros: nothing."""
    p = d.params.param
    return {"rotation": float(p("stereo_rig.error.random.rotation") or 0.0),
            "translation": float(p("stereo_rig.error.random.translation") or 0.0),
            "noise": float(p("stereo_rig.noise.sigma") or 0.0)}


def random_text(r):
    parts = []
    if r["rotation"] or r["translation"]:
        parts.append(f"its own random calibration error of each true camera "
                     f"({math.degrees(r['rotation']):.2g}° and {100 * r['translation']:.2g} cm "
                     "per axis, the calibration unchanged)")
    if r["noise"]:
        parts.append(f"tracker noise ({r['noise']:g} px)")
    return ("each trial with " + " and ".join(parts)) if parts else (
        "nothing drawn at random (no calibration draw, no tracker noise)")


# ----------------------------------------------------------------------------- the page

class Page:
    def __init__(self, figures, doc):
        self.rel = os.path.relpath(os.path.abspath(figures),
                                   os.path.dirname(os.path.abspath(doc))).replace(os.sep, "/")
        self.figures = figures
        self.plots = []  # (file, callable returning a Figure)
        self.lines = []
        self.summary = []  # (experiment, paper, simulated, verdict)

    def img(self, file, alt, draw):
        self.plots.append((file, draw))
        self.lines += [f"![{alt}]({self.rel}/{file})", ""]

    def add(self, *paragraphs):
        for p in paragraphs:
            self.lines += [p, ""]

    def verdict(self, name, claim, simulated, text):
        self.summary.append((name, claim, simulated, text))
        self.add(f"**Verdict: {text}.**")

    def text(self):
        return "\n".join(self.lines).rstrip("\n") + "\n"


def new_figure(size, n):
    fig = C.Figure(figsize=size, dpi=C.options.dpi, layout="constrained")
    return fig, [fig.add_subplot(1, n, k + 1) for k in range(n)]


def titled(ax, text):
    C.panel_title(ax, text)


def gains_text(rows):
    return listing(format(r["gain"], "g") for r in rows)


def gain_label(k):
    return f"k = {k:g}"


def fig_positioning(runs, labels, title):
    def draw():
        fig, axes = new_figure((13.0, 4.2), 3)
        for ax, comp in zip(axes, HP.COMPONENTS):
            HP.positioning(ax, runs, comp, labels)
            titled(ax, f"{comp}")
        axes[0].legend(fontsize=C.options.legend)
        fig.suptitle(title, fontsize=C.options.suptitle)
        return fig
    return draw


def section_setup(page, e3, data):
    g = e3["rig"]
    step = step_size(data["e5_left"].params)
    noisy = [(d.sweep.file, float(d.params.param("stereo_rig.noise.sigma") or 0.0))
             for d in data.values()]
    noisy = [(n, s) for n, s in noisy if s > 0]
    meta = e3["rows"][0]["run"].meta
    page.add("## The simulated set-up",
             f"The scenarios of `scenarios/hager/` and the sweeps of `scenarios/hager/studies/`. "
             f"Two fixed cameras (the `stereo_rig` section) {100 * g['distance']:g} cm from the "
             f"workspace, {100 * g['baseline']:g} cm apart, each turned inward "
             f"{math.degrees(g['vergence']):.2f}° so that the optical axes cross at the target; "
             f"f = {g['f']:g} px, {g['size'][0]:g} x "
             f"{g['size'][1]:g} px, pixels {'rounded' if g['digitise'] else 'analog'}; "
             f"{g['rate']:g} frames/s, {1000 * g['delay']:g} ms from image to motion. The robot "
             f"(`robot.type: free_body`) is Hager's Cartesian velocity integrator: it executes "
             f"the commanded screw, at most {100 * g['max_speed']:g} cm/s. The controller "
             "(`controller.type: stereo_skill`, `sim/control/stereo_skill.cpp`, the primitives "
             "in `sim/skills/`; `docs/stereo-skills.md` describes it) servoes the stacked stereo image errors of its primitive skills "
             "(point-to-point, point-to-line, their compositions) with u = -k J⁺ e, J at the "
             "points triangulated with the nominal calibration. The errors judged here are the "
             "true ones (the scene, not the images): `task_error` is the largest primitive's "
             "kinematic error (m); `overshoot` the largest swing of the task error past the "
             "goal, along where it started, as a fraction of the start (0: never past).",
             f"Underdamped means here: overshoot > {THRESHOLD:g}. A smaller value is either "
             f"the integrator's rounding (up to about {ROUNDING:g}, at any value of the swept "
             "parameter) or the tiny swing of a loop just past its critical gain, whose "
             "dominant roots are barely complex. A sweep's onset is "
             "its first value past which the runs are underdamped; it is known to one step of "
             f"the swept grid. A prediction is called reproduced within {pct(TOLERANCE)} or "
             "one grid step.",
             "Not modelled: the edge trackers' systematic bias (the \"blooming\" of the CCD "
             "cameras the paper blames for its occasional failures), feature mistracking, "
             "the Zebra Zero's backlash and hysteresis and its kinematic errors (the body "
             "executes the commanded screw exactly; the PUMA run below adds an arm's dynamics "
             "but no kinematic error), the resolved-rate controller other than as a part of the "
             "delay, and the operator's hand: the paper's \"jostled target\" is a "
             f"{mm(step, 2)} mm step, "
             "its cameras turned by hand are set angles, its \"observably underdamped\" is an "
             "overshoot criterion. The trackers' noise (`stereo_rig.noise.sigma`, before the "
             "rounding) is modelled only where a scenario sets it: "
             + (listing(f"`{n}` ({s:g} px)" for n, s in noisy) if noisy else "none") + ".",
             f"Made with {meta.get('program', 'vservo-sim')} {meta.get('version', '?')} "
             f"(commit {meta.get('commit', '?')}).")


def section_e1(page, m):
    g = m["rig"]
    page.add("## E1: accuracy from one pixel (V-A)",
             f"Paper: {says('e1_lateral')}, and {says('e1_depth')}. With the simulated rig "
             f"(Z = {100 * g['distance']:g} cm, b = {100 * g['baseline']:g} cm, "
             f"f = {g['f']:g} px) half a pixel per image coordinate is Z (0.5 px) / f = "
             f"{mm(m['pred_lat'], 3)} mm laterally and a pixel of disparity Z² (1 px) / (b f) "
             f"= {mm(m['pred_dep'], 3)} mm in depth.",
             f"Simulated: `scenarios/hager/studies/e1_accuracy.yaml`, the point-to-point skill "
             f"on rounded pixels, {m['n']} trials, each placing the target at random within "
             f"±{1000 * m['jitter']:g} mm per axis; the final true error split into depth (along "
             "the cameras' mean axis) and the rest. The loop stops once the tool's pixels and "
             "the target's coincide: both are rounded, so per image coordinate it can stop up "
             "to a pixel apart, twice the half-pixel figure (and the lateral error is the norm "
             f"of two axes): the bounds are {mm(m['bound_lat'])} mm laterally and "
             f"{mm(m['bound_dep'])} mm in depth.")
    header = ("error", "trials", "max (mm)", "95th percentile (mm)", "RMS (mm)", "median (mm)",
              "paper's ± (mm)", "recomputed ± (mm)", "closed-loop bound (mm)",
              "within the paper's ±")
    rows = [("lateral", m["lat"]["n"], mm(m["lat"]["max"]), mm(m["lat"]["p95"]),
             mm(m["lat"]["rms"]), mm(m["lat"]["median"]), mm(paper("e1_lateral")),
             mm(m["pred_lat"]), mm(m["bound_lat"]), pct(m["in_lat"])),
            ("depth", m["dep"]["n"], mm(m["dep"]["max"]), mm(m["dep"]["p95"]),
             mm(m["dep"]["rms"]), mm(m["dep"]["median"]), mm(paper("e1_depth")),
             mm(m["pred_dep"]), mm(m["bound_dep"]), pct(m["in_dep"]))]
    page.add(table(header, rows))
    page.img("e1_accuracy.png", "E1: final lateral and depth errors of the trials",
             lambda: draw_e1(m))
    inside = m["lat"]["max"] <= m["bound_lat"] and m["dep"]["max"] <= m["bound_dep"]
    ratio = m["dep"]["rms"] / m["lat"]["rms"]
    text = (f"Every trial converged ({m['converged']} of {m['n']}). " if m["converged"] == m["n"]
            else f"{m['converged']} of {m['n']} trials converged. ")
    text += (f"The depth error is {ratio:.1f}x the lateral one (RMS), as the geometry makes it "
             f"larger; {pct(m['in_lat'])} of the trials end within the paper's "
             f"±{mm(paper('e1_lateral'))} mm laterally and {pct(m['in_dep'])} within "
             f"±{mm(paper('e1_depth'))} mm in depth, ")
    text += ("and every trial within the closed-loop bounds." if inside else
             "but some trials exceed the closed-loop bounds.")
    if m["bad"]:
        text += f" {m['bad']} trials failed or diverged and are left out."
    page.add(text)
    if inside:
        verdict = (f"reproduced: the errors are those of one pixel (RMS {mm(m['lat']['rms'])} "
                   f"mm lateral, {mm(m['dep']['rms'])} mm depth; max {mm(m['lat']['max'])} and "
                   f"{mm(m['dep']['max'])} mm, within twice the half-pixel figures as both tool "
                   "and target are rounded)")
    else:
        verdict = (f"differs: the largest errors ({mm(m['lat']['max'])} mm lateral, "
                   f"{mm(m['dep']['max'])} mm depth) exceed the one-pixel bounds")
    page.verdict("E1 accuracy (V-A)", f"±{mm(paper('e1_lateral'))} mm lateral, "
                 f"±{mm(paper('e1_depth'))} mm depth from one pixel",
                 f"max {mm(m['lat']['max'])} / {mm(m['dep']['max'])} mm, RMS "
                 f"{mm(m['lat']['rms'])} / {mm(m['dep']['rms'])} mm", verdict)


def draw_e1(m):
    fig, (a, b) = new_figure((12.0, 4.4), 2)
    for ax, key, pred, bound, what in ((a, "lat", "e1_lateral", "bound_lat", "lateral"),
                                       (b, "dep", "e1_depth", "bound_dep", "depth")):
        marks = [(paper(pred), f"paper ±{mm(paper(pred))} mm", "--"),
                 (m["pred_" + key], f"recomputed ±{mm(m['pred_' + key])} mm", ":"),
                 (m[bound], f"closed-loop bound {mm(m[bound])} mm", "-.")]
        HP.error_histogram(ax, m[key + "_values"], f"{m[key]['n']} trials", bins=20, marks=marks)
        ax.set_xlabel(f"final {what} error (mm)", fontsize=C.options.label)
        ax.legend(fontsize=C.options.legend)
        titled(ax, f"E1: {what} error, point-to-point on rounded pixels")
    return fig


def section_e2(page, m):
    rot, tra = m["calibration"]
    g = m["groups"]
    page.add("## E2: repeatability and calibration (V-A)",
             f"Paper: {says('e2_typical')}, {says('e2_ratio')}.",
             f"Simulated: `scenarios/hager/studies/e2_repeatability.yaml`, each trial a random "
             f"calibration error of each true camera ({math.degrees(rot):.2g}° per axis, "
             f"{100 * tra:.2g} cm per axis, the calibration unchanged) and a random target; the "
             "skill (image feedback) against a position-based comparator on the same trials "
             "(the target triangulated with the nominal calibration, the tool where the robot's "
             "kinematics put it: its error is the calibration's). The errors are the true final "
             "task errors of the runs that did not fail.")
    header = ("feedback", "trials", "failed", "converged", "median (mm)", "95th percentile (mm)",
              "max (mm)")
    rows = [(FEEDBACK[n], g[n]["runs"], g[n]["failed"], g[n]["converged"], mm(g[n]["median"]),
             mm(g[n]["p95"]), mm(g[n]["max"])) for n in ("image", "position")]
    page.add(table(header, rows))
    page.add("The calibration error's size (`scenarios/hager/studies/e2_calibration_levels.yaml`"
             "): the median final error of each feedback at each level of the random "
             "calibration error.")
    header = ("rotation sigma (deg)", "translation sigma (cm)", "skill: runs", "skill: failed",
              "skill: median (mm)", "skill: max (mm)", "comparator: runs", "comparator: failed",
              "comparator: converged", "comparator: median (mm)", "comparator: max (mm)")
    rows = [(f"{math.degrees(r['rotation']):.2f}", f"{100 * r['translation']:.2g}",
             r["image"]["runs"], r["image"]["failed"], mm(r["image"]["median"]),
             mm(r["image"]["max"]), r["position"]["runs"], r["position"]["failed"],
             r["position"]["converged"], mm(r["position"]["median"]), mm(r["position"]["max"]))
            for r in m["levels"]]
    page.add(table(header, rows))
    page.img("e2_repeatability.png", "E2: final errors of the skill and the comparator",
             lambda: draw_e2(m))
    med = m["medians"]
    typical = g["image"]["median"] < paper("e2_typical")
    order = m["ratio"] >= paper("e2_ratio")
    growth = med["position"][-1] / med["position"][0] if len(med["position"]) > 1 else 1.0
    spread = float(np.nanmax(med["image"]) / np.nanmin(med["image"]))
    text = (f"The skill's median error is {mm(g['image']['median'])} mm "
            f"({'below' if typical else 'above'} the paper's millimetre), the comparator's "
            f"{mm(g['position']['median'])} mm: {m['ratio']:.0f}x larger. Over the calibration "
            f"levels the comparator's median grows {growth:.1f}x"
            f"{' (at every step)' if m['growing'] else ' (not at every step)'}; the skill's "
            f"stays within a factor {spread:.1f} ({listing(mm(x) for x in med['image'])} mm), "
            f"{'below' if m['flat'] else 'not always below'} {mm(CRITERIA['e2_flat'], 0)} mm at "
            "every level.")
    page.add(text)
    fails = m["failures"]
    if fails:
        def where(f):
            lvl = (f", rotation sigma {math.degrees(f['level']):.2f}°" if f["level"] is not None
                   else "")
            return (f"run {f['run']} (seed {f['seed']}, {f['feedback']}{lvl}): "
                    + (f["why"] or f"at t = {f['t']:.3g} s"))
        at0 = sum(f["t"] == 0 and "outside the image" in f["why"] for f in fails)
        page.add(f"{count(len(fails), 'run')} failed, left out of the errors (the reasons from "
                 "each run made again alone with its seed, into the runs' `failed/` folder)"
                 + (f"; {at0} at t = 0 with a point outside a camera's image from the start, "
                    "the random calibration error's doing" if at0 else "") + ": "
                 + listing(where(f) for f in fails) + ".")
    else:
        page.add("No run failed.")
    holds = [typical, order, m["growing"], m["flat"]]
    if all(holds):
        verdict = (f"reproduced: the skill's median {mm(g['image']['median'])} mm, "
                   f"{m['ratio']:.0f}x better than the position-based comparator, and flat "
                   "over the calibration error while the comparator's grows")
    else:
        parts = [("typical error below 1 mm", typical), ("an order of magnitude better", order),
                 ("the comparator's error grows with the calibration error", m["growing"]),
                 ("the skill's stays flat", m["flat"])]
        verdict = ("partly reproduced: " + "; ".join(f"{n}: {'yes' if ok else 'no'}"
                                                      for n, ok in parts))
    page.verdict("E2 repeatability (V-A)", f"< {mm(paper('e2_typical'), 0)} mm, "
                 f"{paper('e2_ratio'):g}x better than absolute, calibration-free",
                 f"median {mm(g['image']['median'])} mm vs {mm(g['position']['median'])} mm",
                 verdict)


def draw_e2(m):
    fig, (a, b) = new_figure((12.0, 4.4), 2)
    g = m["groups"]
    both = np.concatenate([g[n]["values"] for n in ("image", "position")])
    both = 1000.0 * both[np.isfinite(both) & (both > 0)]
    # shared logarithmic bins (mm) over both feedbacks' errors
    bins = np.geomspace(both.min(), both.max(), 25) if both.size > 1 else 10
    for k, n in enumerate(("image", "position")):
        HP.error_histogram(a, g[n]["values"], f"{FEEDBACK[n]} ({len(g[n]['values'])})",
                           bins=bins, log=True, colour=f"C{k}")
    a.set_xlabel("final task error (mm)", fontsize=C.options.label)
    a.legend(fontsize=C.options.legend)
    rot, tra = m["calibration"]
    titled(a, f"E2: {math.degrees(rot):.2g}° / {100 * tra:.2g} cm random calibration error")
    x = [math.degrees(r["rotation"]) for r in m["levels"]]
    HP.median_lines(b, x, {FEEDBACK[n]: 1000.0 * m["medians"][n] for n in ("image", "position")})
    b.set_xlabel("random calibration error: rotation sigma per axis (deg)",
                 fontsize=C.options.label)
    b.set_ylabel("median final task error (mm)", fontsize=C.options.label)
    b.legend(fontsize=C.options.legend)
    titled(b, "E2: the calibration error's size")
    return fig


def threshold_rows(t, unit, scale, extra):
    rows = [(f"simulated onset (overshoot > {THRESHOLD:g})", f"{scale * t['onset']:.4g} {unit}"
             if t["onset"] is not None else "none in the range"),
            ("first value with a nonzero overshoot",
             f"{scale * t['first_any']:.4g} {unit}" if t["first_any"] is not None else "none"),
            ("largest overshoot before the onset", f"{t['below']:.2g}"),
            ("swept", f"{scale * t['range'][0]:.4g} .. {scale * t['range'][1]:.4g} {unit}, step "
                      f"{scale * t['step']:.3g} {unit}, {t['runs']} runs")]
    return rows + extra


def e3_claim():
    return (f"underdamped from {paper('e3_predicted'):g} (predicted); fine at "
            f"{paper('e3_fine'):g}, slightly at {paper('e3_slightly'):g}, clearly at "
            f"{paper('e3_clearly'):g}")


def e4_claim():
    return (f"alignment within {deg(paper('e4_alignment'), 0)}°; overdamped to "
            f"{paper('e4_predicted'):g}; {paper('e4_good'):g} good, {paper('e4_minor'):g} minor, "
            f"{paper('e4_clear'):g} clear oscillation")


def section_e3(page, m):
    t = m["thr"]
    g = m["rig"]
    page.add("## E3: gain and underdamping, Fig. 3 (V-A)",
             f"Paper: {says('e3_delay')}; with its discrete-time model e(n+1) = e(n) - t k "
             f"e(n-1) (IV-D) the system is {says('e3_predicted')}; in the trials (Fig. 3) "
             f"{says('e3_fine')}, {says('e3_slightly')}, {says('e3_clearly')}.",
             f"Simulated: `scenarios/hager/studies/e3_gains.yaml`, the point-to-point motion "
             f"of `scenarios/hager/point_to_point.yaml` from its fixed start, rounded pixels, "
             f"{g['rate']:g} Hz, {1000 * g['delay']:g} ms, the gains "
             f"{gains_text(m['rows'])}: the traces are Fig. 3 (the tool "
             "point relative to the target).")
    header = ("gain k (1/s)", "converged at (s)", "final task error (mm)", "overshoot",
              "overshoot (mm)")
    rows = [(f"{r['gain']:g}", f"{r['at']:.2f}" if r["converged"] else "not converged",
             mm(r["error"]), f"{r['overshoot']:.3g}", mm(r["overshoot_m"], 3)) for r in m["rows"]]
    page.add(table(header, rows))
    page.img("e3_fig3.png", "E3 (Fig. 3): the tool point relative to the target for each gain",
             fig_positioning([r["run"] for r in m["rows"]],
                             [gain_label(r["gain"]) for r in m["rows"]],
                             "E3, Fig. 3: point-to-point from a fixed start, one colour a gain"))
    page.add(f"Where underdamping begins (`scenarios/hager/studies/e3_threshold.yaml`): a "
             f"{mm(m['step_size'], 2)} mm step, analog pixels (the rounding would hide a small "
             "swing), the gain swept. The "
             "predictions: the paper's printed value; its model 1/(4t) with t = "
             f"{paper('e3_delay'):g} s (`paper_critical_gain`; the printed "
             f"{paper('e3_predicted'):g} is 1/(4t) for t = "
             f"{1 / (4 * paper('e3_predicted')):.4f} s, the unrounded sum of the listed delays); "
             "and the sampled loop with the delay split into "
             f"frame periods, T = 1/{g['rate']:g} s, tau = {g['delay']:g} s "
             "(`vservo.analysis.hager.critical_gain`: where the dominant roots turn complex).")
    rows = threshold_rows(t, "1/s", 1.0, [
        ("paper's prediction (printed)", f"{paper('e3_predicted'):g} 1/s"),
        ("paper's model 1/(4t)", f"{m['paper_model']:.4g} 1/s"),
        ("sampled-and-delayed model (critical gain)", f"{m['sampled']:.4g} 1/s"),
        ("sampled-and-delayed model (stability limit)", f"{m['stability']:.4g} 1/s")])
    page.add(table(("quantity", "value"), rows))
    page.img("e3_threshold.png", "E3: overshoot against the gain", lambda: draw_threshold(
        t, 1.0, "gain k (1/s)", f"E3: where underdamping begins ({mm(m['step_size'], 2)} mm "
                                "step, analog pixels)",
        [(m["sampled"], f"sampled model {m['sampled']:.4g}", "--"),
         (paper("e3_predicted"), f"paper {paper('e3_predicted'):g}", ":")]))
    by = m["by"]
    fine, slight, clear = (by.get(paper(k)) for k in ("e3_fine", "e3_slightly", "e3_clearly"))
    obs = []
    if fine and slight and clear:
        obs = [(f"well behaved at {paper('e3_fine'):g}", fine["overshoot"] <= THRESHOLD),
               (f"underdamped at {paper('e3_slightly'):g}", slight["overshoot"] > THRESHOLD),
               (f"more at {paper('e3_clearly'):g}", clear["overshoot"] > slight["overshoot"])]
        page.add(f"The Fig. 3 runs (rounded pixels, a {mm(fine['e0'], 0)} mm move at up to "
                 f"{100 * g['max_speed']:g} cm/s): overshoot {fine['overshoot']:.3g} at k = 3, "
                 f"{slight['overshoot']:.3g} ({mm(slight['overshoot_m'], 3)} mm) at 4, "
                 f"{clear['overshoot']:.3g} ({mm(clear['overshoot_m'], 3)} mm) at 5. Their final "
                 f"errors ({listing(mm(r['error']) for r in m['rows'])} mm) are a rounded pixel's: "
                 "without tracker noise the tool stops once the pixels coincide, so the paper's "
                 f"±{mm(paper('e3_corrections'), 1)} mm corrections about the setpoint do not "
                 "appear.")
    if t["onset"] is None:
        page.verdict("E3 gain (V-A, Fig. 3)", e3_claim(), "no onset in the range",
                     "differs: no run of the sweep is underdamped")
        return
    rs, rp = relative(t["onset"], m["sampled"]), relative(t["onset"], paper("e3_predicted"))
    ok_model = near(t["onset"], m["sampled"], t["step"])
    page.add(f"The simulated onset, k = {t['onset']:.4g}, is {signed_pct(rs)} from the sampled "
             f"model's {m['sampled']:.4g} and {signed_pct(rp)} from the paper's "
             f"{paper('e3_predicted'):g}: the paper's model counts the whole "
             f"{paper('e3_delay'):g} s as one sample period, while the loop samples every "
             f"{1000 * m['T']:.1f} ms with a delay of {m['tau'] / m['T']:.2f} periods."
             + (f" From k = {t['first_any']:.4g} to the onset the runs swing by less than the "
                f"criterion (at most {t['below']:.2g}: past the critical gain the dominant roots "
                "are barely complex)." if t["first_any"] is not None and t["first_any"] < t["onset"]
                else ""))
    head = "reproduced" if ok_model else "differs"
    verdict = (f"{head}: the onset {t['onset']:.4g} is within {abs(100 * rs):.1f} % of the "
               f"sampled-and-delayed model's {m['sampled']:.4g}; the paper's "
               f"{paper('e3_predicted'):g} "
               f"is {abs(100 * rp):.0f} % low (its model takes the delay as one sample)")
    if obs:
        verdict += ("; the Fig. 3 observations: " + "; ".join(
            f"{n}: {'yes' if ok else 'no'}" for n, ok in obs))
    page.verdict("E3 gain (V-A, Fig. 3)", e3_claim(), f"onset {t['onset']:.4g} (model "
                 f"{m['sampled']:.4g})", verdict)


def draw_threshold(t, scale, xlabel, title, marks):
    fig, (ax,) = new_figure((8.0, 4.6), 1)
    HP.overshoot_sweep(ax, t["x"], t["overshoot"], THRESHOLD, onset=t["onset"], marks=marks,
                       scale=scale)
    ax.set_xlabel(xlabel, fontsize=C.options.label)
    ax.legend(fontsize=C.options.legend, loc="lower right")
    titled(ax, title)
    return fig


def section_e4(page, m):
    t = m["thr"]
    g = m["rig"]
    txz, tyz = m["target_angles"]
    page.add("## E4: position and orientation, Fig. 4 (V-B)",
             f"Paper: point-to-point combined with point-to-line, rotations about the tool "
             f"disk's corner; {says('e4_alignment')}; {says('e4_predicted')}; Fig. 4: "
             f"{says('e4_good')}, {says('e4_minor')}, {says('e4_clear')}; "
             f"{says('e4_cyclic_yz')} and {says('e4_cyclic_xz')}.",
             f"Simulated: `scenarios/hager/studies/e4_gains.yaml` "
             f"(`scenarios/hager/positioned_alignment.yaml`: {g['rate']:g} Hz, "
             f"{1000 * g['delay']:g} ms, rounded pixels), the gains "
             f"{gains_text(m['rows'])}. The tool edge S->T "
             f"({', '.join(f'{100 * v:g}' for v in m['edge'])} cm in the tool frame) turned by "
             "the trace's tool_tux, tool_tuy, tool_tuz (theta-u, world); the alignment error is "
             "its angle to the target edge P->Q; Fig. 4 draws its angles with the world X-Z "
             f"and Y-Z planes (the target edge's: {deg(txz)}° and {deg(tyz)}°).")
    header = ("gain k (1/s)", "converged at (s)", "overshoot", "final corner error (mm)",
              "final alignment error (deg)", "vs Y-Z plane (deg)", "vs X-Z plane (deg)")
    rows = [(f"{r['gain']:g}", f"{r['at']:.2f}" if r["converged"] else "not converged",
             f"{r['overshoot']:.3g}", mm(r["pp"]), deg(r["alignment"]), deg(r["yz"]),
             deg(r["xz"])) for r in m["rows"]]
    page.add(table(header, rows))
    page.img("e4_fig4.png", "E4 (Fig. 4): the tool edge's angles with the X-Z and Y-Z planes",
             lambda: draw_e4(m))
    rows = threshold_rows(t, "1/s", 1.0, [
        ("paper's prediction (printed)", f"{paper('e4_predicted'):g} 1/s"),
        ("paper's model 1/(4t), t = the delay", f"{m['paper_model']:.4g} 1/s"),
        ("sampled-and-delayed model (critical gain)", f"{m['sampled']:.4g} 1/s")])
    page.add(f"Where underdamping begins (`scenarios/hager/studies/e4_threshold.yaml`: a small "
             f"step of the corner and a small turn, analog pixels), against the paper's "
             f"prediction and critical_gain(T = 1/{g['rate']:g} s, tau = {g['delay']:g} s).",
             table(("quantity", "value"), rows))
    page.img("e4_threshold.png", "E4: overshoot against the gain", lambda: draw_threshold(
        t, 1.0, "gain k (1/s)", f"E4: where underdamping begins ({g['rate']:g} Hz)",
        [(m["sampled"], f"sampled model {m['sampled']:.4g}", "--"),
         (paper("e4_predicted"), f"paper {paper('e4_predicted'):g}", ":")]))
    worst = max(m["rows"], key=lambda r: r["alignment"])
    align_ok = worst["alignment"] <= paper("e4_alignment")
    yz = max(abs(r["yz"]) for r in m["rows"])
    xz = max(abs(r["xz"]) for r in m["rows"])
    by = m["by"]
    good, minor, clear = (by.get(paper(k)) for k in ("e4_good", "e4_minor", "e4_clear"))
    obs = []
    if good and minor and clear:
        obs = [(f"well behaved at {paper('e4_good'):g}", good["overshoot"] <= THRESHOLD),
               (f"oscillation at {paper('e4_minor'):g}", minor["overshoot"] > THRESHOLD),
               (f"more at {paper('e4_clear'):g}", clear["overshoot"] > minor["overshoot"])]
    page.add(f"The final alignment errors are at most {deg(worst['alignment'])}° (k = "
             f"{worst['gain']:g}); their larger part is about the Y-Z plane (up to {deg(yz)}°, "
             f"against {deg(xz)}° about X-Z){', as in the paper' if yz > xz else ''}: the "
             "cameras look along x, the depth direction, where a rounded pixel moves the "
             "reconstructed corner most. Here it is a constant offset where the rounded pixels "
             "stopped the loop, not a cyclic motion (no tracker noise, no backlash).")
    if t["onset"] is None:
        page.verdict("E4 orientation (V-B, Fig. 4)", e4_claim(), "no onset in the range",
                     "differs: no run of the sweep is underdamped")
        return
    rs, rp = relative(t["onset"], m["sampled"]), relative(t["onset"], paper("e4_predicted"))
    head = "reproduced" if (near(t["onset"], m["sampled"], t["step"]) and align_ok) else (
        "partly reproduced")
    verdict = (f"{head}: alignment within {deg(worst['alignment'])}° "
               f"({'within' if align_ok else 'beyond'} the paper's "
               f"{deg(paper('e4_alignment'), 0)}°); the onset "
               f"{t['onset']:.4g} is {signed_pct(rs)} from the sampled model's {m['sampled']:.4g} "
               f"and {signed_pct(rp)} from the paper's {paper('e4_predicted'):g}")
    if obs:
        verdict += "; the Fig. 4 observations: " + "; ".join(
            f"{n}: {'yes' if ok else 'no'}" for n, ok in obs)
    page.verdict("E4 orientation (V-B, Fig. 4)", e4_claim(),
                 f"alignment ≤ {deg(worst['alignment'])}°, onset {t['onset']:.4g} (model "
                 f"{m['sampled']:.4g})", verdict)


def draw_e4(m):
    fig, axes = new_figure((12.0, 4.4), 2)
    runs = [r["run"] for r in m["rows"]]
    labels = [gain_label(r["gain"]) for r in m["rows"]]
    for ax, plane in zip(axes, ("xz", "yz")):
        HP.alignment(ax, runs, m["edge"], plane, labels, target=m["target"])
        titled(ax, f"E4, Fig. 4: the tool edge vs the {HP.PLANES[plane]} plane")
    axes[0].legend(fontsize=C.options.legend)
    return fig


def section_e5(page, m):
    g = m["rig"]
    lt, bt = m["left"], m["base"]
    page.add("## E5: calibration sensitivity (V-C, IV-D)",
             f"Paper: {says('e5_gain')}: {says('e5_inward')}; "
             f"{says('e5_outward_left')}, {says('e5_outward_right')}; a shorter baseline: "
             f"predicted {says('e5_baseline_predicted')}, {says('e5_baseline_observed')}; "
             f"{says('e5_wide')}.",
             "Simulated: the point-to-point skill at k = "
             f"{g['gain']:g}, a {mm(m['step_size'], 2)} mm step, analog pixels, the true rig "
             "changed while the "
             "calibration stays (`scenarios/hager/studies/e5_left_inward.yaml`, "
             "`e5_baseline.yaml`, `e5_outward.yaml`).")
    nominal = m["nominal"]
    sb = m["sampled_baseline"]
    rows = threshold_rows(lt, "deg", 180.0 / math.pi, [
        ("paper observed", f"{math.degrees(paper('e5_inward')):g} deg"),
        ("2-D model, both cameras turned inward (each)",
         f"{math.degrees(m['model_onset']):.3g} deg" if m["model_onset"] is not None
         else "none up to 15 deg")])
    page.add("### The left camera turned inward", table(("quantity", "value"), rows))
    text = []
    if lt["onset"] is not None and lt["below"] > ROUNDING:
        text.append(f"Just before the onset, at {deg(lt['below_at'])}°, the overshoot is "
                    f"{lt['below']:.2g}: a swing, under the criterion.")
    if lt["tiny"] is not None:
        text.append(f"The overshoots of at most {lt['tiny'][0]:.1g} between "
                    f"{deg(lt['tiny'][1])}° and {deg(lt['tiny'][2])}° are the integrator's "
                    "rounding, not a swing.")
    if text:
        page.add(" ".join(text))
    # baseline: the onset is the largest baseline with overshoot (the sweep is ascending)
    brows = [(f"simulated onset (the largest true baseline with overshoot > {THRESHOLD:g})",
              f"{100 * (nominal + bt['onset']):.4g} cm" if bt["onset"] is not None
              else "none in the range"),
             ("largest with a nonzero overshoot", f"{100 * (nominal + bt['first_any']):.4g} cm"
              if bt["first_any"] is not None else "none"),
             ("swept (true baseline)", f"{100 * (nominal + bt['range'][0]):.4g} .. "
                                       f"{100 * (nominal + bt['range'][1]):.4g} cm, step "
                                       f"{100 * bt['step']:.3g} cm, {bt['runs']} runs"),
             ("paper's prediction", f"{100 * paper('e5_baseline_predicted'):g} cm"),
             ("paper observed", f"{100 * paper('e5_baseline_observed'):g} cm"),
             (f"sampled model: {100 * nominal:g} cm x k / k_crit", f"{100 * sb:.4g} cm")]
    page.add("### A shorter true baseline",
             f"The calibration's baseline l̂ = {100 * nominal:g} cm over a true l makes M = "
             "(l̂/l) I (IV-D): a pure gain, so the sampled loop is underdamped once k l̂/l "
             f"exceeds critical_gain = {m['kc']:.4g} 1/s.", table(("quantity", "value"), brows))
    page.img("e5_sensitivity.png", "E5: overshoot against the left camera's turn and the "
             "baseline", lambda: draw_e5(m))
    header = ("true rig", "left turn (deg)", "right turn (deg)", "true baseline (cm)",
              "converged at (s)", "final task error (mm)", "overshoot", "stable, not underdamped")
    rows = []
    names = []
    for r in m["outward"]:
        name = ("nominal" if r["left"] == 0 and r["right"] == 0 and abs(r["baseline"] - nominal)
                < 1e-12 else "both outward" if r["left"] < 0 and r["right"] < 0 else
                f"baseline {100 * r['baseline']:g} cm")
        names.append(name)
        ok = not r["bad"] and r["overshoot"] <= THRESHOLD
        rows.append((name, deg(r["left"], 1), deg(r["right"], 1), f"{100 * r['baseline']:g}",
                     f"{r['at']:.2f}" if r["converged"] else "still converging",
                     mm_g(r["error"]), f"{r['overshoot']:.3g}", "yes" if ok else "no"))
    page.add("### Both cameras outward, a wider baseline",
             "The paper's outward turns, and the wider baseline (the right camera moved out "
             "and turned further in to see the target again), the nominal rig for reference.",
             table(header, rows))
    nominal_row = next((r for r in m["outward"] if r["left"] == 0 and r["right"] == 0
                        and abs(r["baseline"] - nominal) < 1e-12), None)
    out_ok = all(not r["bad"] and r["overshoot"] <= THRESHOLD for r in m["outward"])
    texts = []
    lam = m["outward_lambda"]
    outward = next((r for r in m["outward"] if r["left"] < 0 and r["right"] < 0), None)
    if nominal_row and outward and nominal_row["converged"] and outward["converged"]:
        texts.append(f"Turned outward, the loop converges {outward['at'] / nominal_row['at']:.1f}x "
                     "slower than the nominal rig")
        if lam is not None:
            texts[-1] += (f" (the 2-D model with both cameras out by their mean "
                          f"{math.degrees(lam[0]):.1f}° gives M the eigenvalues "
                          f"{lam[1][0]:.2f} and {lam[1][1]:.2f}: a lower effective gain)")
        texts[-1] += "."
    texts.append("Every one of these runs is stable and not underdamped." if out_ok else
                 "Not every one of these runs is stable and overdamped.")
    page.add(" ".join(texts))
    # the model
    cy, R = m["disc"]
    py, pR = m["paper_disc"]
    page.add("### The 2-D model of section IV-D",
             f"`vservo.analysis.hager`: the planar rig (l = {100 * g['baseline']:g} cm, "
             f"vergence {math.degrees(g['vergence']):.2f}°) at its set point "
             f"{100 * g['distance']:g} cm away, the estimated rig off by a vergence error "
             "(both cameras, θ̂ - θ) and a baseline error (l̂ - l); de/dt = -k M e with "
             f"M = J Ĵ⁻¹; k = {g['gain']:g} 1/s, T = 1/{g['rate']:g} s, tau = {g['delay']:g} s. "
             "The map's solid line is min Re eig M = 0 (the continuous loop's stability), the "
             "dashed one the onset of underdamping of the sampled loop. The stable sets "
             f"(right) are the paper's case: the true cameras straight ahead (θ = 0) and "
             f"θ̂ = ±{math.degrees(REGION_ERROR):g}°, with its boundaries: the lines (51)-(52) "
             "for an inward estimate, the disc (53) for an outward one.",
             f"The module's finding: (53) as printed, (y + cot θ̂)² + x² = cosec²θ̂, is not "
             "the stable disc; the stable set is the disc through the camera centres on which "
             "the baseline subtends 2|θ̂|. At θ̂ = "
             f"-{math.degrees(REGION_ERROR):g}° the printed disc reaches y = {py + pR:.3g} m, "
             f"the corrected one {cy + R:.3g} m; the computed stable set along x = 0 ends at "
             f"y = {m['stable_top']:.3g} m"
             + (", the corrected disc's." if abs(m["stable_top"] - (cy + R)) < 0.01 else
                ", neither disc's.")
             + (f" In the model both cameras turned inward by "
                f"{math.degrees(m['model_onset']):.3g}° "
                f"each (a total vergence error of {2 * math.degrees(m['model_onset']):.3g}°) "
                "end the overdamped set at this point; the experiment turns one camera, which "
                "the symmetric model does not represent exactly." if m["model_onset"] else ""))
    page.img("e5_model.png", "E5: the eigenvalue map and the stable sets of the 2-D model",
             lambda: draw_e5_model(m))
    # verdicts
    parts = []
    if lt["onset"] is not None:
        r = relative(lt["onset"], paper("e5_inward"))
        same = near(lt["onset"], paper("e5_inward"), lt["step"])
        parts.append(f"left inward {'reproduced' if same else 'differs'}: underdamped from "
                     f"{deg(lt['onset'])}° against the paper's "
                     f"{math.degrees(paper('e5_inward')):g}° ({signed_pct(r)})")
    else:
        parts.append("left inward differs: no onset in the range")
    if bt["onset"] is not None:
        onset_b = nominal + bt["onset"]
        to_model = near(onset_b, sb, bt["step"])
        to_obs = near(onset_b, paper("e5_baseline_observed"), bt["step"])
        parts.append(f"baseline {'reproduced' if to_model else 'differs'}: underdamped from "
                     f"{100 * onset_b:.4g} cm down (grid step {100 * bt['step']:.3g} cm), the "
                     f"sampled model's {100 * sb:.4g} cm "
                     f"({signed_pct(relative(onset_b, sb))}), the paper observed "
                     f"{100 * paper('e5_baseline_observed'):g} cm"
                     f"{' (also matched)' if to_obs else ''} and predicted "
                     f"{100 * paper('e5_baseline_predicted'):g} cm")
    else:
        parts.append("baseline differs: no onset in the range")
    parts.append(f"outward and wide baseline "
                 f"{'reproduced: stable, not underdamped' if out_ok else 'differ'}")
    heads = [p.split(":")[0] for p in parts]
    n_ok = sum("reproduced" in h for h in heads)
    head = ("reproduced" if n_ok == len(parts) else "partly reproduced" if n_ok else "differs")
    extra = ""
    if lt["onset"] is not None and lt["onset"] > paper("e5_inward"):
        extra = ("; the one-camera turn tolerates more here than the paper saw (its \"observably "
                 "underdamped\" was judged by eye on a real rig with tracker noise and backlash, "
                 f"after a jostle of unknown size; here an overshoot criterion after a "
                 f"{mm(m['step_size'], 2)} mm step)")
    claim = (f"left inward {deg(paper('e5_inward'), 0)}°; baseline "
             f"{100 * paper('e5_baseline_predicted'):g} cm predicted, "
             f"{100 * paper('e5_baseline_observed'):g} observed; outward "
             f"{deg(paper('e5_outward_left'), 1)}/{deg(paper('e5_outward_right'), 1)}° and "
             f"{100 * paper('e5_wide'):g} cm fine")
    simulated = (f"left {deg(lt['onset']) if lt['onset'] is not None else '-'}°, baseline "
                 + (f"{100 * (nominal + bt['onset']):.4g} cm" if bt["onset"] is not None
                    else "no onset"))
    page.verdict("E5 calibration (V-C)", claim, simulated, f"{head} ({'; '.join(parts)}){extra}")


def draw_e5(m):
    fig, (a, b) = new_figure((12.0, 4.6), 2)
    lt, bt, nominal = m["left"], m["base"], m["nominal"]
    HP.overshoot_sweep(a, lt["x"], lt["overshoot"], THRESHOLD, onset=lt["onset"],
                       scale=180.0 / math.pi,
                       marks=[(paper("e5_inward"), f"paper {math.degrees(paper('e5_inward')):g}°",
                               ":")])
    a.set_xlabel("true left camera turned inward (deg)", fontsize=C.options.label)
    a.legend(fontsize=C.options.legend, loc="lower right")
    titled(a, f"E5: the left camera turned inward, k = {m['rig']['gain']:g}")
    x = nominal + bt["x"]
    HP.overshoot_sweep(b, x, bt["overshoot"], THRESHOLD,
                       onset=None if bt["onset"] is None else nominal + bt["onset"], scale=100.0,
                       marks=[(m["sampled_baseline"],
                               f"sampled model {100 * m['sampled_baseline']:.4g}", "--"),
                              (paper("e5_baseline_predicted"), "paper predicted "
                               f"{100 * paper('e5_baseline_predicted'):g}", ":"),
                              (paper("e5_baseline_observed"), "paper observed "
                               f"{100 * paper('e5_baseline_observed'):g}", "-.")])
    b.set_xlabel(f"true baseline (cm), the calibration's {100 * nominal:g} cm",
                 fontsize=C.options.label)
    b.legend(fontsize=C.options.legend, loc="upper right")
    titled(b, f"E5: a shorter true baseline, k = {m['rig']['gain']:g}")
    return fig


def draw_e5_model(m):
    g = m["rig"]
    fig = C.Figure(figsize=(17.0, 5.2), dpi=C.options.dpi, layout="constrained")
    axes = [fig.add_subplot(1, 3, k + 1) for k in range(3)]
    HP.eigen_map(axes[0], m["map"])
    HP.stable_region(axes[1], g["baseline"], 0.0, g["baseline"], REGION_ERROR)
    HP.stable_region(axes[2], g["baseline"], 0.0, g["baseline"], -REGION_ERROR)
    return fig


def trial_table(ts, columns):
    """columns: [(header, function of a Trial's values -> text)]."""
    header = ["run", "seed"] + [h for h, _ in columns] + ["success", "note"]
    rows = []
    for t in ts:
        cells = [f(t.values) if t.values else "-" for _, f in columns]
        note = t.failure if t.failed else ("" if t.converged else "not converged")
        rows.append([t.run, t.seed] + cells + ["yes" if t.ok else "no", note])
    return table(header, rows)


def success_text(ts):
    n = len(ts)
    ok = sum(t.ok for t in ts)
    failed = [t for t in ts if t.failed]
    started = [t for t in ts if not (t.failed and not t.values)]
    text = f"{ok} of {n} trials succeed"
    if failed:
        text += (f"; the simulator stopped {count(len(failed), 'trial')} ("
                 + listing(f"run {t.run}: {t.failure}" for t in failed) + ")")
        at0 = [t for t in failed if not t.values]
        outside = sum("outside the image" in t.failure for t in at0)
        if at0:
            text += (f"; {len(at0)} of them at t = 0"
                     + (", a tracked point outside an image of the randomly miscalibrated rig "
                        "(which an operator would have re-aimed)" if outside == len(at0) else "")
                     + f": {ok} of the {len(started)} trials that started succeed")
    return text + "."


CAUSES = (("outside the image", "a point out of an image"),
          ("singular configuration", "a singular configuration"))


def causes(ts):
    """The kinds of the failures' reasons, as a phrase ('a point out of an image or ...')."""
    kinds = [what for key, what in CAUSES if any(key in t.failure for t in ts)]
    other = any(not any(key in t.failure for key, _ in CAUSES) for t in ts)
    return " or ".join(kinds + (["another stop"] if other else []))


def claim_rate(ts):
    return sum(t.ok for t in ts) / len(ts) if ts else 0.0


def section_apps(page, sd, fl, st):
    page.add("## E6-E8: the three applications (V-D)",
             "Each task is a sweep of seeded trials "
             "(`scenarios/hager/studies/e_screwdriver.yaml`, `e_floppy.yaml`, `e_stacking.yaml`, "
             "the traces kept to read the final tool pose). "
             "A trial the simulator stopped (`failed`: a point left an image, or a singular "
             "configuration) is a failure. The success criteria are this page's reading of "
             f"the paper (\"all but a few\", \"only once\": at least {pct(CRITERIA['most'])} of "
             "the trials):")
    page.add(f"- screwdriver: the tip (the tool frame's origin, point A) within "
             f"{mm(CRITERIA['screw_lateral'], 1)} mm of the screw's axis laterally and within "
             f"{mm(CRITERIA['screw_along'], 0)} mm of the head's top S along it, the shaft "
             f"(A->B, the tool's z) within {deg(CRITERIA['screw_angle'], 0)}° of the screw's "
             "axis (T->S);\n"
             f"- floppy: both corners' true errors across the slot (along "
             f"({', '.join(f'{x:.3f}' for x in fl['width'])}), perpendicular to the slot's line "
             "and to the insertion into the drive, whose face looks at the cameras) below "
             f"{mm(fl['clearance'], 2)} mm, half the slot's clearance "
             f"(({mm(paper('e7_slot'), 0)} - {mm(paper('e7_disk'), 1)}) / 2 mm);\n"
             f"- stacking: the tool frame within {mm(CRITERIA['stack_position'], 0)} mm and "
             f"{deg(CRITERIA['stack_rotation'], 0)}° of the goal pose, the target disk's frame "
             "(where the three line-to-point constraints put the tool).")
    # E6
    ts = sd["trials"]
    tr = sd["true_rig"]
    page.add("## E6: screwdriver placement (V-D.1)",
             f"Paper: {says('e6_screwdriver')}. Simulated: `scenarios/hager/screwdriver.yaml`: "
             "two line-to-point skills align the shaft with the screw, then the approach along "
             "the estimated axis once aligned; the true cameras "
             f"{100 * (sd['rig']['distance'] + tr[0]):g} cm away with a "
             f"{100 * (sd['rig']['baseline'] + tr[1]):g} cm baseline run on the "
             f"{100 * sd['rig']['distance']:g} cm / {100 * sd['rig']['baseline']:g} cm "
             f"calibration, as in the paper; {random_text(sd['random'])}.",
             trial_table(ts, [("tip to axis (mm)", lambda v: mm(v["lateral"])),
                              ("tip along the axis (mm)", lambda v: mm(v["along"])),
                              ("shaft to axis (deg)", lambda v: deg(v["angle"]))]))
    text = success_text(ts)
    identical = sd["distinct"] == 1 and len(ts) > 1
    if identical:
        text += (f" The {len(ts)} trials end in the same pose: the scenario draws nothing at "
                 "random, so the seeds change nothing and the trials are one trial repeated.")
    page.add(text)
    good = [t for t in ts if t.values]
    detail = ""
    if good:
        lat = np.array([t.values["lateral"] for t in good])
        ang = np.array([t.values["angle"] for t in good])
        detail = (f", the tip {mm(float(np.median(lat)))} mm from the axis (median; max "
                  f"{mm(float(lat.max()))}), the shaft {deg(float(np.median(ang)))}° (max "
                  f"{deg(float(ang.max()))})")
    verdict = (("reproduced" if claim_rate(ts) >= CRITERIA["most"] else "differs")
               + f": {sum(t.ok for t in ts)} of {len(ts)} placed" + detail
               + ("; the trials are identical (the scenario has no random element)"
                  if identical else ""))
    page.verdict("E6 screwdriver (V-D.1)", "near the head's centre in all but a few trials",
                 f"{sum(t.ok for t in ts)}/{len(ts)} placed", verdict)
    # E7
    ts = fl["trials"]
    page.add("## E7: floppy disk insertion (V-D.2)",
             f"Paper: {says('e7_floppy')}; {says('e7_slot')}, {says('e7_disk')}. Simulated: "
             "`scenarios/hager/floppy.yaml`: a positioned alignment of the disk's corner S onto "
             "the slot's end P and of a second corner T onto the slot's line, "
             f"{random_text(fl['random'])}.",
             trial_table(ts, [("corner S across the slot (mm)", lambda v: mm(v.get("part0"))),
                              ("corner T across the slot (mm)", lambda v: mm(v.get("part1"))),
                              ("task error, all directions (mm)", lambda v: mm(v["task"]))]),
             success_text(ts))
    ran = [t for t in ts if t.values and not t.failed]
    over = [t for t in ran if not t.ok]
    errs = np.array([t.values["across"] for t in ran])
    edge = sum(t.values.get("part1", 0.0) > t.values.get("part0", 0.0) for t in over)
    started_fail = [t for t in ts if t.failed and not t.values]
    if over:
        page.add(f"{count(len(over), 'trial')} end{'s' if len(over) == 1 else ''} beyond the "
                 f"criterion (up to {mm(max(t.values['across'] for t in over))} mm across the "
                 f"slot); in {'all ' if edge == len(over) and edge > 1 else ''}{edge} of them the "
                 "larger error is the second corner's, T's.")
    verdict = (("reproduced" if claim_rate(ts) >= CRITERIA["most"] else "differs")
               + f": {sum(t.ok for t in ts)} of {len(ts)} inserted"
               + (f", the error across the slot median {mm(float(np.median(errs)))} mm, max "
                  f"{mm(float(errs.max()))} mm" if errs.size else "")
               + (f"; {count(len(over), 'trial')} beyond the slot's clearance" if over else "")
               + (f"; {len(started_fail)} could not start ({causes(started_fail)} of the "
                  "randomly miscalibrated rig)" if started_fail else "")
               + "; mistracking, the paper's cause, is not modelled")
    page.verdict("E7 floppy (V-D.2)", "missed the slot once over several trials",
                 f"{sum(t.ok for t in ts)}/{len(ts)} inserted", verdict)
    # E8
    ts = st["trials"]
    page.add("## E8: stacking, six degrees of freedom (V-D.3)",
             f"Paper: three point-to-line regulators as a rigid link; {says('e8_rotation')} "
             f"and {says('e8_position')}, less accurate than the other tasks as the third "
             "point is far from the corners that define the second line. Simulated: "
             f"`scenarios/hager/stacking.yaml` ({st['rig']['rate']:g} Hz, the disks tilted off "
             f"the epipolar planes), {random_text(st['random'])}.",
             trial_table(ts, [("position error (mm)", lambda v: mm(v["position"])),
                              ("rotation error (deg)", lambda v: deg(v["rotation"]))]),
             success_text(ts))
    conv = [t for t in ts if t.values and not t.failed and t.converged]
    within = False
    if conv:
        pos = np.array([t.values["position"] for t in conv])
        rot = np.array([t.values["rotation"] for t in conv])
        within = bool(rot.max() <= paper("e8_rotation") and pos.max() <= CRITERIA["stack_position"])
        page.add(f"The {len(conv)} trials that converged end within {mm(float(pos.max()))} mm "
                 f"(median {mm(float(np.median(pos)))}) and {deg(float(rot.max()))}° (median "
                 f"{deg(float(np.median(rot)))})"
                 + (", within the paper's ±2° and a few mm." if within else
                    ", not all within the paper's ±2° and a few mm."))
    rate = claim_rate(ts)
    head = ("reproduced" if rate >= CRITERIA["most"] and within else
            "partly reproduced" if within else "differs")
    others = [t for t in ts if not t.ok]
    verdict = (f"{head}: {sum(t.ok for t in ts)} of {len(ts)} stacked"
               + (f"; the converged trials within {mm(float(pos.max()))} mm and "
                  f"{deg(float(rot.max()))}°" if conv else "")
               + (f"; {sum(t.failed for t in others)} stopped by the simulator "
                  f"({causes([t for t in others if t.failed])})"
                  if any(t.failed for t in others) else "")
               + (f", {sum(not t.failed for t in others)} did not reach the goal"
                  if any(not t.failed for t in others) else ""))
    page.verdict("E8 stacking (V-D.3)", f"within ±{deg(paper('e8_rotation'), 0)}° and a few mm",
                 f"{sum(t.ok for t in ts)}/{len(ts)} stacked", verdict)
    page.img("applications.png", "E6-E8: each trial's final errors against the criteria",
             lambda: draw_apps(sd, fl, st))


def draw_apps(sd, fl, st):
    fig, (a, b, c) = new_figure((15.0, 4.4), 3)
    ts = [t for t in sd["trials"] if t.values]
    HP.trial_errors(a, [1000 * t.values["lateral"] for t in ts],
                    [math.degrees(t.values["angle"]) for t in ts], [t.ok for t in ts],
                    box=(1000 * CRITERIA["screw_lateral"], math.degrees(CRITERIA["screw_angle"])),
                    labels=("tip to the screw's axis (mm)", "shaft to the axis (deg)"))
    titled(a, f"E6 screwdriver: {len(sd['trials'])} trials")
    ts = fl["trials"]
    x = np.arange(len(ts))
    HP.trial_errors(b, x, [1000 * t.values["across"] if t.values else np.nan for t in ts],
                    [t.ok for t in ts], labels=("trial", "final error across the slot (mm)"))
    b.axhline(1000 * fl["clearance"], color="0.3", ls="--", lw=1.0, label="criterion")
    titled(b, f"E7 floppy: {len(ts)} trials")
    ts = [t for t in st["trials"] if t.values]
    HP.trial_errors(c, [1000 * t.values["position"] for t in ts],
                    [math.degrees(t.values["rotation"]) for t in ts], [t.ok for t in ts],
                    box=(1000 * CRITERIA["stack_position"],
                         math.degrees(CRITERIA["stack_rotation"])),
                    labels=("position error (mm)", "rotation error (deg)"), log=True)
    titled(c, f"E8 stacking: {len(st['trials'])} trials (started: {len(ts)})")
    for ax in (a, b, c):
        ax.legend(fontsize=C.options.legend)
    return fig


def section_puma(page, e3, puma):
    kin = e3["by"].get(e3["rig"]["gain"])
    pm = (puma.meta.get("metrics") or {}).get("skill") or {}
    page.add("## The PUMA 560 (a second plant)",
             f"`{PUMA}`: the point-to-point skill with the same rig, timing and gain through "
             "a PUMA 560 with its dynamics (the screw mapped through the nominal Jacobian to "
             "joint velocities that an inner PI loop tracks, the torques limited), next to the "
             "kinematic run of `scenarios/hager/point_to_point.yaml` (E3's k = "
             f"{e3['rig']['gain']:g} run). Its start differs: the PUMA's tool is "
             f"{mm(initial_task(puma, 'task_pp1_'), 0)} mm from the target, the body's "
             f"{mm(kin['e0'], 0) if kin else '-'} mm.")
    header = ("plant", "converged at (s)", "control updates", "final task error (mm)",
              "overshoot", "tool path (m)")
    rows = []
    if kin:
        rows.append(("free body (kinematic)", f"{kin['at']:.2f}" if kin["converged"] else
                     "not converged", int(kin["run"].meta["metrics"]["skill"]["iterations"]),
                     mm(kin["error"]), f"{kin['overshoot']:.3g}",
                     f"{kin['run'].meta['metrics']['skill']['tool_path']:.4f}"))
    conv = bool(pm.get("converged"))
    rows.append(("PUMA 560 (dynamics)", f"{pm.get('converged_at'):.2f}" if conv else
                 "not converged", int(pm.get("iterations", -1)), mm(pm.get("task_error")),
                 f"{pm.get('overshoot', float('nan')):.3g}", f"{pm.get('tool_path', 0.0):.4f}"))
    page.add(table(header, rows))
    runs = [kin["run"], puma] if kin else [puma]
    labels = ["free body", "PUMA 560"] if kin else ["PUMA 560"]
    page.img("puma.png", "The point-to-point skill: the free body and the PUMA 560",
             fig_positioning(runs, labels, f"point-to-point, k = {e3['rig']['gain']:g}: the free "
                                           "body and the PUMA 560"))
    if conv and kin and kin["converged"]:
        text = (f"converged in {pm['converged_at']:.2f} s against the body's {kin['at']:.2f} s "
                f"(for a {mm(initial_task(puma, 'task_pp1_'), 0)} mm move against "
                f"{mm(kin['e0'], 0)} mm), final error {mm(pm['task_error'])} mm against "
                f"{mm(kin['error'])} mm, overshoot {pm.get('overshoot', 0):.3g}")
        verdict = "the skill works through the arm's dynamics: " + text
    elif conv:
        verdict = f"the skill converges through the arm's dynamics ({pm['converged_at']:.2f} s)"
    else:
        verdict = "differs: the PUMA run did not converge"
    when = f"converged at {pm['converged_at']:.2f} s" if conv else "not converged"
    page.verdict("PUMA 560 (not in the paper)", "-", f"final {mm(pm.get('task_error'))} mm, {when}",
                 verdict)


def write_page(page, data, puma, quick):
    e1 = e1_measure(data["e1"])
    e2 = e2_measure(data["e2"], data["e2_levels"])
    e3 = e3_measure(data["e3"], data["e3_threshold"])
    e4 = e4_measure(data["e4"], data["e4_threshold"])
    e5 = e5_measure(data["e5_left"], data["e5_baseline"], data["e5_outward"])
    sd = screwdriver_measure(data["screwdriver"])
    fl = floppy_measure(data["floppy"])
    st = stacking_measure(data["stacking"])
    body = Page(page.figures, "x")  # the sections, written after the summary
    body.rel = page.rel
    section_setup(body, e3, data)
    section_e1(body, e1)
    section_e2(body, e2)
    section_e3(body, e3)
    section_e4(body, e4)
    section_e5(body, e5)
    section_apps(body, sd, fl, st)
    section_puma(body, e3, puma)
    page.add("# Hager 1997: stereo positioning skills, reproduced",
             "G. Hager, \"A Modular System for Robust Positioning Using Feedback from Stereo "
             "Vision\", IEEE Transactions on Robotics and Automation 13(4), 1997: its "
             "experiments (section V) and the stability analysis of section IV-D, run with the "
             "simulator's stereo skills.",
             "This page is generated: every table, figure and sentence below comes from the "
             "runs the report makes with the simulator (the sweeps of "
             "`scenarios/hager/studies/` and one run of the PUMA scenario, into `runs/hager/`) "
             "and from `vservo.analysis.hager`; the paper's numbers are the only constants "
             "(`PAPER` in `python/vservo/report/hager1997.py`). Do not edit it by hand. "
             "Regenerate it and its figures (`docs/figures/hager/`) from the checkout's top "
             f"folder with `{COMMAND}` (`scripts/hager_report.py` with the repository's paths)."
             + (" **Quick mode** (`--quick`): every sweep sharded, a few of its runs only."
                if quick else ""))
    page.add("## Summary", table(("experiment", "paper", "simulated", "verdict"), body.summary))
    page.lines += body.lines
    page.plots += body.plots
    n = sum(d.n + len(d.reasons) for d in data.values()) + 1  # the sweeps, reruns, the PUMA
    return n


def draw(page, say):
    try:
        os.makedirs(page.figures, exist_ok=True)
    except OSError as exc:
        raise ReportError(f"{page.figures}: cannot create ({exc.strerror or exc})")
    say(f"drawing {len(page.plots)} figures")
    for file, make_figure in page.plots:
        fig = make_figure()
        try:
            C.save_all([(fig, os.path.join(page.figures, file))], "png")
        except C.OutputError as exc:
            raise ReportError(str(exc))
        fig.clear()


def make(source, sim, runs="runs/hager", doc="docs/hager1997.md", figures="docs/figures/hager",
         quick=False, jobs=2, progress=sys.stderr):
    """Runs the sweeps and the PUMA run, measures, draws and writes doc; returns (figures
    drawn, runs made). Raises ReportError (one line). progress: a stream for a line per step,
    or None."""
    say = Progress(progress, PROG)
    runs, sim = os.path.abspath(runs), (os.path.abspath(sim) if os.sep in sim else sim)
    try:
        os.makedirs(runs, exist_ok=True)
    except OSError as exc:
        raise ReportError(f"{runs}: cannot create ({exc.strerror or exc})")
    old = C.options.dpi, C.options.layout
    C.options.dpi = DPI
    try:
        data = {sw.name: run_sweep(source, sim, runs, sw, quick, jobs, say) for sw in SWEEPS}
        failed = os.path.join(runs, "failed")
        if os.path.isdir(failed):  # the reruns of an earlier report
            shutil.rmtree(failed)
        for d in data.values():
            rerun_failed(source, sim, runs, d, say)
        puma = run_puma(source, sim, runs, say)
        page = Page(figures, doc)
        say("measuring")
        try:
            n = write_page(page, data, puma, quick)
            draw(page, say)
        except C.InputError as exc:
            raise ReportError(str(exc))
        write(doc, page.text())
    finally:
        C.options.dpi, C.options.layout = old
    return len(page.plots), n
