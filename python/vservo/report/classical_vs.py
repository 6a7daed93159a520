"""The classical visual-servo report, docs/classical-vs.md: runs the canonical example's six
scenarios (IBVS, PBVS, 2.5D; the free-flying camera and the PUMA 560) and the five error
studies with the simulator, draws the figures with vservo.plot.vs and writes the page in full.

    make(source, sim, runs="runs/classical_vs", doc="docs/classical-vs.md",
         figures="docs/figures/vs", quick=False, jobs=1, progress=sys.stderr)

The runs and the studies are data (CASES, STUDIES); every number of the page comes from the
runs' sidecars, traces and sweep summaries, and every sentence of "what the numbers say" is
computed from them. quick: the kinematic scenarios and one study with fewer values (a test).
Importing the module reads, writes and runs nothing (scripts/classical_vs_report.py is its
command line).
"""

import math
import os
import sys
from dataclasses import dataclass

import numpy as np

from ..plot import _common as C
from ..plot import sweep as S
from ..plot import vs as V
from .common import DPI, Progress, ReportError, fresh_folder, listing, simulate, table
from .document import write

PROG = "classical_vs_report.py"
COMMAND = "/usr/bin/python3 scripts/classical_vs_report.py --sim build/vservo-sim"
SAMPLED = 0.5  # s: the image path of rounded pixels sampled this often
SHIFT = 1e-3  # m: an error "shifts the final pose" when it moves it more than this
ROTATION_SHIFT = 1e-3  # rad: the same for the final rotation
SCHEMES = (("ibvs", "current"), ("pbvs", "current"), ("2.5d", "estimated"))  # scheme, depth
ROBOTS = {"kinematic": "free-flying camera (kinematic)", "puma": "PUMA 560 (dynamics)"}


@dataclass(frozen=True)
class Case:
    """A scenario of scenarios/vs/ (its file stem), its scheme and its robot."""
    name: str
    scheme: str
    robot: str


CASES = (Case("ibvs_4points", "ibvs", "kinematic"), Case("pbvs_4points", "pbvs", "kinematic"),
         Case("ibvs25d_4points", "2.5d", "kinematic"),
         Case("puma_ibvs_4points", "ibvs", "puma"), Case("puma_pbvs_4points", "pbvs", "puma"),
         Case("puma_ibvs25d_4points", "2.5d", "puma"))


@dataclass(frozen=True)
class Study:
    """A sweep of scenarios/vs/studies/NAME.yaml: the error source, the summary column drawn
    along x (keys: every key it sweeps together), the unit shown, the error-free value, and
    the values and seeds of the quick mode (the study's scenario swept on the command line)."""
    name: str
    title: str
    what: str  # the table's first column: what the value is
    keys: tuple
    unit: str
    nominal: float
    quick: tuple = ()
    quick_seeds: int = 1
    scenario: str = "scenarios/vs/ibvs_4points.yaml"
    degrees: bool = False  # x is an angle (rad) shown in degrees

    @property
    def x(self):
        return self.keys[0]


STUDIES = (
    Study("noise", "image noise", "noise sigma", ("cameras.0.noise.sigma",), "px", 0.0,
          (0, 0.5), 2),
    Study("depth_scale", "depth scale", "depth scale of the law", ("controller.depth_scale",),
          "", 1.0, (0.5, 1.0)),
    Study("focal_length", "focal length error", "fx and fy offset",
          ("cameras.0.error.fx", "cameras.0.error.fy"), "px", 0.0, (0, 40)),
    Study("principal_point", "principal point error", "cx and cy offset",
          ("cameras.0.error.cx", "cameras.0.error.cy"), "px", 0.0, (0, 10)),
    Study("mount_rotation", "mount rotation error", "mount turned about the camera's x",
          ("cameras.0.error.mount.rotation",), "deg", 0.0, degrees=True),
)
QUICK_STUDY = "focal_length"


# ----------------------------------------------------------------------------- running

def run_cases(source, sim, runs, cases, progress):
    out = {}
    for c in cases:
        yaml = os.path.join("scenarios", "vs", c.name + ".yaml")
        csv = os.path.join(runs, c.name + ".csv")
        progress(f"running {c.name}")
        simulate(sim, ["run", yaml, "--out", csv, "-q"], yaml, source)
        out[c.name] = Measured(c, csv)
    return out


def run_study(source, sim, runs, st, quick, jobs, progress):
    out = os.path.join(runs, st.name)
    fresh_folder(out)
    progress(f"sweeping {st.name}")
    schemes = ("controller.scheme=" + ",".join(s for s, _ in SCHEMES) + ",controller.depth="
               + ",".join(d for _, d in SCHEMES))
    if quick:
        values = ",".join(f"{v:g}" for v in st.quick)
        axis = ["--grid" if len(st.keys) == 1 else "--zip",
                ",".join(f"{k}={values}" for k in st.keys)]
        args = ["sweep", st.scenario, *axis, "--zip", schemes, "--seeds", st.quick_seeds]
    else:
        args = ["sweep", os.path.join("scenarios", "vs", "studies", st.name + ".yaml")]
    simulate(sim, args + ["--out", out, "-q", "-j", jobs], st.name, source)
    try:
        return S.Summary(out)
    except S.InputError as exc:
        raise ReportError(str(exc))


# ----------------------------------------------------------------------------- one run

class Measured:
    """One run of a Case: its trace (vservo.plot Run), sidecar metrics and what the tables
    and the sentences need, measured."""

    def __init__(self, case, csv):
        self.case = case
        try:
            self.run = C.Run(csv)
            if not self.run.meta:
                raise ReportError(f"{os.path.splitext(csv)[0]}.json: missing or unreadable "
                                  "sidecar")
            self.points = V.point_columns(self.run)
            self.goal = V.goal_pixels(self.run)
            start = np.array([self.run[k][0] for k in V.POSE[:3]])
            self.straight_camera = float(np.linalg.norm(
                V.goal_camera(self.run)[0] - start))
        except C.InputError as exc:
            raise ReportError(str(exc))
        self.metrics = self.run.meta.get("metrics", {})
        self.servo = self.metrics.get("servo", {})
        if not self.servo:
            raise ReportError(f"{csv}: the sidecar has no metrics.servo (not a visual servo?)")

    def __getattr__(self, key):  # the servo metrics by name
        servo = self.__dict__.get("servo", {})
        if key in servo:
            v = servo[key]
            return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else v
        raise AttributeError(key)

    @property
    def scheme(self):
        return V.SCHEMES.get(self.case.scheme, self.case.scheme)

    def left(self):
        """The points the camera lost at some row (seen = 0), or whose least margin < 0."""
        out = [p for p, _, _, seen in self.points if seen and (self.run[seen] < 0.5).any()]
        if not out and self.min_margin < 0:
            out = ["a point"]
        return out

    def start_margin(self):
        """The least distance of a point to the image border in the first row (px)."""
        w, h = V.Camera(self.run).size
        u = np.array([V.delivered(self.run, c)[0][0] for c in self.points])
        v = np.array([V.delivered(self.run, c)[1][0] for c in self.points])
        return float(np.nanmin(np.minimum(np.minimum(u, w - u), np.minimum(v, h - v))))

    def straight_image(self):
        """Sum over the points of the straight distance from the start pixel to the goal."""
        total = 0.0
        for cols in self.points:
            u, v = V.delivered(self.run, cols)
            total += math.dist((u[0], v[0]), self.goal[cols[0]])
        return total

    def point_ratio(self, name):
        """One point's image path over its straight distance from the start to the goal."""
        cols = next(c for c in self.points if c[0] == name)
        u, v = V.delivered(self.run, cols)
        ok = np.isfinite(u) & np.isfinite(v)
        path = float(np.sum(np.hypot(np.diff(u[ok]), np.diff(v[ok]))))
        return path / max(math.dist((u[ok][0], v[ok][0]), self.goal[name]), 1e-12)

    @property
    def digitised(self):
        return bool(V.Camera(self.run).digitise)

    def image_ratio(self):
        """The image path over the straight lines to the goal; of the path sampled every
        SAMPLED s when the pixels are rounded (each one-pixel step would count)."""
        path = self.sampled_image_path(SAMPLED) if self.digitised else self.image_path
        return path / self.straight_image()

    def sampled_image_path(self, every):
        """The points' image paths from the rows every `every` seconds (and the last)."""
        t = self.run["t"]
        idx = np.unique(np.append(np.searchsorted(t, np.arange(t[0], t[-1], every)),
                                  len(t) - 1))
        total = 0.0
        for cols in self.points:
            u, v = V.delivered(self.run, cols)
            u, v = u[idx], v[idx]
            ok = np.isfinite(u) & np.isfinite(v)
            total += float(np.sum(np.hypot(np.diff(u[ok]), np.diff(v[ok]))))
        return total

    def e_norm_before_stop(self):
        """|e| of the control update before the last one (None: a single update)."""
        k = self.run["iteration"]
        prev = np.flatnonzero(k == k[-1] - 1)
        return float(self.run["e_norm"][prev[-1]]) if prev.size else None

    def period(self):
        """The control period: a frame of a camera with a frame rate, else the step."""
        rate = self.run.param("cameras.0.frame_rate")
        return 1.0 / float(rate) if rate else float(self.run.param("simulation.step"))

    def ideal_updates(self):
        """Control updates e(k+1) = (1 - lambda T) e(k) takes from |e(0)| to the stop
        threshold (None: no constant gain, or lambda T outside (0, 1))."""
        lam, stop = self.run.param("controller.gain"), self.run.param("controller.stop.e_norm")
        if not isinstance(lam, (int, float)) or not isinstance(stop, (int, float)):
            return None
        q = 1.0 - lam * self.period()
        if not 0.0 < q < 1.0 or self.e_norm_initial <= stop:
            return None
        return math.ceil(math.log(stop / self.e_norm_initial) / math.log(q))

    def outcome(self):
        if self.metrics.get("failed"):
            return f"failed ({self.metrics.get('failure') or 'the modelled system failed'})"
        if self.metrics.get("diverged"):
            return f"diverged ({self.metrics.get('divergence')})"
        return ""


# ----------------------------------------------------------------------------- formatting

def mm(x):
    return f"{1000.0 * x:.2f}"


def g3(x):
    return f"{x:.3g}"


CASE_HEADER = ("scheme", "iterations", "time (s)", "image path (px)", "camera path (m)",
               "least margin (px)", "a point left the image", "final position error (mm)",
               "final rotation error (mrad)")


def case_row(m):
    ok = m.converged
    left = m.left()
    n = int(m.iterations)
    return (m.scheme, n if ok else f"not converged ({n})",
            f"{m.converged_at:.2f}" if ok else "-", f"{m.image_path:.1f}",
            f"{m.camera_path:.3f}", f"{m.min_margin:.1f}",
            ("yes: " + ", ".join(left)) if left else "no", mm(m.position_error),
            f"{1000.0 * m.rotation_error:.2f}")


def case_table(ms):
    rows = [case_row(m) for m in ms]
    notes = [f"{m.scheme}: {m.outcome()}" for m in ms if m.outcome()]
    return table(CASE_HEADER, rows) + ("\n\n" + "; ".join(notes) + "." if notes else "")


def vec(v, scale=1.0, digits=3):
    return "(" + ", ".join(f"{scale * float(x):.{digits}g}" for x in v) + ")"


def example_text(m):
    """The canonical example as the sidecar resolves it."""
    r = m.run
    names, pts = V.scene_points(r)
    start = r.param("initial.camera_to_target")
    goal = r.param("controller.goal")
    cam = V.Camera(r)
    return (f"{len(names)} points of the target at "
            f"{', '.join(vec(p) for p in pts)} m (target frame); the desired pose c*_T_o: "
            f"translation {vec(goal['translation'])} m, rotation (theta-u) "
            f"{vec(goal['rotation'], 180 / math.pi)} deg; the start c_T_o: translation "
            f"{vec(start['translation'])} m, rotation {vec(start['rotation'], 180 / math.pi)} "
            f"deg; lambda = {r.param('controller.gain'):g} 1/s; the camera "
            f"{cam.size[0]:g} x {cam.size[1]:g} px, f = {cam.fx:g} px, principal point "
            f"({cam.cx:g}, {cam.cy:g}) px.")


def robot_text(m):
    r = m.run
    period = m.period() * 1000.0
    if m.case.robot == "kinematic":
        return (f"The free-flying camera (robot.type {r.param('robot.type')}) holds each "
                f"commanded twist over a {period:.3g} ms control period; the image is analog "
                f"(no rounding, no latency); the run stops at |e| < "
                f"{r.param('controller.stop.e_norm'):g}.")
    cam = r.param("cameras.0")
    torque = "torques limited" if r.param("limits.torque.enabled") else "torques unlimited"
    latency = int(cam.get("latency") or 0)
    return (f"The PUMA 560 ({os.path.basename(str(r.param('robot.file')))}, dynamics, {torque}) "
            f"carries the camera on its tool: {cam.get('frame_rate'):g} Hz "
            f"({period:.3g} ms a control update), {latency} frame{'s' if latency != 1 else ''} "
            f"of latency, pixels {'rounded' if cam.get('digitise') else 'analog'}; each twist goes "
            f"through the nominal Jacobian to the inner joint-velocity loop (step "
            f"{1000.0 * float(r.param('simulation.step')):g} ms); the run stops at |e| < "
            f"{r.param('controller.stop.e_norm'):g}.")


# ----------------------------------------------------------------------------- sentences

def ordered(ms, key):
    return sorted(ms, key=key)


def canonical_says(kin, puma):
    """The paragraphs after the canonical example's tables: each robot's, the comparison."""
    paragraphs = []
    for group, where in ((kin, "On the free-flying camera"),
                         (puma, "Through the PUMA's dynamics")):
        if not group:
            continue
        out = []
        conv = [m for m in group if m.converged]
        if conv:
            first = ordered(conv, lambda m: m.converged_at)
            text = (f"{where} {first[0].scheme} converges first: {first[0].iterations:.0f} "
                    f"control updates ({first[0].converged_at:.2f} s)")
            if len(first) > 1:
                text += ", then " + listing(f"{m.scheme} {m.iterations:.0f} "
                                            f"({m.converged_at:.2f} s)" for m in first[1:])
            out.append(text + ".")
        lost = [m for m in group if not m.converged]
        if lost:
            out.append(f"{listing(m.scheme for m in lost)} did not converge.")
        by_margin = ordered(group, lambda m: -m.min_margin)
        best = [m for m in by_margin if m.min_margin >= by_margin[0].min_margin - 0.05]
        text = (f"{listing(m.scheme for m in best)} keep{'s' if len(best) == 1 else ''} the "
                f"points furthest from the image border ({by_margin[0].min_margin:.1f} px at "
                f"the closest)")
        if all(abs(m.min_margin - m.start_margin()) < 0.05 for m in best):
            text += (", the start image's: their points never come closer to the border than "
                     "at the start")
        if len(best) < len(group):
            text += (f"; {by_margin[-1].scheme} brings them within "
                     f"{by_margin[-1].min_margin:.1f} px")
        left = [m for m in group if m.left()]
        text += ("; " + listing(f"{m.scheme} lost {', '.join(m.left())}" for m in left)
                 if left else "; no point left the image")
        out.append(text + ".")
        straight = group[0].straight_camera
        cams = ordered(group, lambda m: m.camera_path)
        imgs = ordered(group, lambda m: m.image_ratio())
        out.append(f"The straight line from the start to the goal is {straight:.3f} m: the "
                   "camera's path is " + listing(f"{m.camera_path / straight:.2f}x it "
                                                 f"({m.scheme})" for m in cams)
                   + "; the points' paths in the image"
                   + (f" (sampled every {SAMPLED:g} s: the pixels are rounded)"
                      if group[0].digitised else "") + " are "
                   + listing(f"{m.image_ratio():.2f}x ({m.scheme})" for m in imgs)
                   + " their straight lines from the start to the goal.")
        worst_p = max(group, key=lambda m: m.position_error)
        worst_r = max(group, key=lambda m: m.rotation_error)
        out.append(f"At the stop the true camera is at most {mm(worst_p.position_error)} mm "
                   f"({worst_p.scheme}) and {1000 * worst_r.rotation_error:.2f} mrad "
                   f"({worst_r.scheme}) from the goal.")
        paragraphs.append(" ".join(out))
    if kin and puma:
        pairs = [(a, b) for a in kin for b in puma if a.case.scheme == b.case.scheme
                 and a.converged and b.converged]
        if pairs:
            stop_k = kin[0].run.param("controller.stop.e_norm")
            stop_p = puma[0].run.param("controller.stop.e_norm")
            paragraphs.append(
                "Through the PUMA (its stop threshold " + f"{stop_p:g} against {stop_k:g}"
                + ") the time to converge is "
                + listing(f"{b.converged_at / a.converged_at:.2f}x the free camera's "
                          f"({a.scheme})" for a, b in pairs)
                + ", the final position error "
                + listing(f"{mm(b.position_error)} mm against {mm(a.position_error)} "
                          f"({a.scheme})" for a, b in pairs) + ".")
    return paragraphs


def panel_says(m):
    """A sentence about one run's panels."""
    parts = [f"{m.scheme} ({ROBOTS[m.case.robot]}): the points travel "
             f"{m.image_path / m.straight_image():.2f}x their straight lines to the goal in "
             "the image"]
    ref = m.run.param("controller.reference_point")
    if m.case.scheme == "2.5d" and isinstance(ref, str) and any(c[0] == ref for c in m.points):
        parts.append(f"the reference point {ref} {m.point_ratio(ref):.2f}x its own")
    straightest = min((c[0] for c in m.points), key=m.point_ratio)
    parts.append(f"the straightest point is {straightest} "
                 f"({m.point_ratio(straightest):.2f}x)")
    parts.append(f"the camera {m.camera_path / m.straight_camera:.2f}x the straight line in "
                 "space")
    text = "; ".join(parts) + ". "
    if m.digitised:
        sampled = m.sampled_image_path(SAMPLED)
        text += (f"The pixels are rounded: the image path adds up every one-pixel step; "
                 f"sampled every {SAMPLED:g} s the points' paths are {sampled:.1f} px, "
                 f"{sampled / m.straight_image():.2f}x the straight lines. ")
    ideal = m.ideal_updates()
    text += (f"|e| falls from {g3(m.e_norm_initial)} to {g3(m.e_norm_final)} in "
             f"{m.iterations:.0f} control updates")
    if ideal is not None and m.converged:
        text += (f"; the ideal decay e(k+1) = (1 - lambda T) e(k), T = "
                 f"{1000 * m.period():.3g} ms, reaches the stop threshold in {ideal} updates")
        before = m.e_norm_before_stop()
        stop = m.run.param("controller.stop.e_norm")
        if before is not None and before > 2 * stop:
            text += (f". The update before the stop had |e| = {g3(before)}, "
                     f"{before / stop:.1f}x the threshold: the run stopped on one update's "
                     "dip below it")
    return text + "."


# ----------------------------------------------------------------------------- studies

class StudyData:
    """A study's summary as numbers: x (vectors as their norms), the scheme, the metrics."""

    def __init__(self, st, summary):
        self.st, self.summary = st, summary
        try:
            s, x = V.vector_norms(summary, st.x)
            self.x = s.numbers(x)
            self.scheme = list(s.cols["controller.scheme"])
            self.m = {k: s.numbers(k) for k in ("position_error", "rotation_error",
                                                 "converged_at", "converged", "failed",
                                                 "diverged")}
        except (S.InputError, KeyError) as exc:
            raise ReportError(f"{summary.path}: {exc}")
        self.bad = (self.m["failed"] > 0) | (self.m["diverged"] > 0)
        self.values = sorted(set(self.x.tolist()))
        self.schemes = [s for s, _ in SCHEMES if s in self.scheme]

    def cell(self, x, scheme):
        sel = (self.x == x) & np.array([s == scheme for s in self.scheme])
        good = sel & ~self.bad
        conv = good & (self.m["converged"] > 0)
        return {"runs": int(sel.sum()), "failed": int((sel & self.bad).sum()),
                "not_converged": int((good & ~(self.m["converged"] > 0)).sum()),
                "pe": self.m["position_error"][good], "re": self.m["rotation_error"][good],
                "t": self.m["converged_at"][conv]}

    def show(self, x):
        if self.st.degrees:
            return f"{math.degrees(x):.3g}"
        return f"{x:g}"

    def label(self):
        unit = f" ({self.st.unit})" if self.st.unit else ""
        return self.st.what + unit


def spread(values, scale, digits=2):
    if values.size == 0:
        return "-"
    text = f"{scale * values.mean():.{digits}f}"
    if values.size > 1 and values.max() > values.min():
        text += f" ({scale * values.min():.{digits}f} - {scale * values.max():.{digits}f})"
    return text


STUDY_HEADER = ("scheme", "runs", "final position error (mm)", "final rotation error (mrad)",
                "converged at (s)", "not converged", "failed")


def study_table(d):
    rows = []
    for x in d.values:
        for s in d.schemes:
            c = d.cell(x, s)
            rows.append((d.show(x), V.SCHEMES[s], c["runs"], spread(c["pe"], 1000.0),
                         spread(c["re"], 1000.0), spread(c["t"], 1.0), c["not_converged"],
                         c["failed"]))
    return table((d.label(),) + STUDY_HEADER, rows)


def mean_or_nan(v):
    return float(v.mean()) if v.size else float("nan")


def study_says(d, limit, distance):
    """The study's paragraph; limit: the runs' most control updates; distance: the goal's
    distance to the target (m)."""
    st = d.st
    nominal = min(d.values, key=lambda v: abs(v - st.nominal))
    out, shifts, rot = [], [], []
    for s in d.schemes:
        name = V.SCHEMES[s]
        base = d.cell(nominal, s)
        p0, r0 = mean_or_nan(base["pe"]), mean_or_nan(base["re"])
        means = [(x, mean_or_nan(d.cell(x, s)["pe"]), mean_or_nan(d.cell(x, s)["re"]))
                 for x in d.values]
        finite = [t for t in means if np.isfinite(t[1])]
        if not finite:
            continue
        worst = max(finite, key=lambda t: t[1])
        worst_r = max(finite, key=lambda t: t[2])
        shifts.append((worst[1] - p0, name, worst[0], p0, worst[1]))
        rot.append((worst_r[2] - r0, name, worst_r[0], r0, worst_r[2]))
    unit = f" {st.unit}" if st.unit else ""
    if shifts:
        biggest = max(shifts)
        detail = listing(f"{name} {mm(p0)} mm with {d.show(nominal)}{unit}, "
                         + (f"{mm(pw)} mm at {d.show(x)}{unit}" if x != nominal else
                            "its largest")
                         for _, name, x, p0, pw in shifts)
        if biggest[0] > SHIFT:
            least = min(shifts)
            text = (f"The {st.title} shifts the final position: by up to {mm(biggest[0])} mm, "
                    f"{100 * biggest[0] / distance:.2g} % of the goal's {distance:g} m from "
                    f"the target ({biggest[1]} at {d.show(biggest[2])}{unit}; {detail})")
            if least[0] < 0.5 * biggest[0]:
                text += (f"; {least[1]} is the least affected "
                         f"({mm(max(least[0], 0.0))} mm)")
            else:
                text += "; the three schemes are alike (within a factor of 2)"
            out.append(text + ".")
        else:
            out.append(f"The {st.title} does not move the final position by more than "
                       f"{mm(SHIFT)} mm ({detail}).")
    if rot:
        big = max(rot)
        if big[0] > ROTATION_SHIFT:
            out.append(f"The final rotation error grows by up to {1000 * big[0]:.2f} mrad "
                       f"({big[1]} at {d.show(big[2])}{unit}: {1000 * big[4]:.2f} mrad).")
        else:
            out.append(f"The final rotation error stays within {1000 * ROTATION_SHIFT:.0f} "
                       f"mrad of the error-free run's (largest {1000 * big[4]:.2f} mrad, "
                       f"{big[1]}).")
    times = []
    for s in d.schemes:
        ts = [(x, mean_or_nan(d.cell(x, s)["t"])) for x in d.values]
        ts = [t for t in ts if np.isfinite(t[1])]
        if ts:
            lo, hi = min(ts, key=lambda t: t[1]), max(ts, key=lambda t: t[1])
            if hi[1] - lo[1] < 0.005:
                times.append(f"{V.SCHEMES[s]} {lo[1]:.2f} s at every value")
            else:
                times.append(f"{V.SCHEMES[s]} {lo[1]:.2f} s ({d.show(lo[0])}{unit}) to "
                             f"{hi[1]:.2f} s ({d.show(hi[0])}{unit})")
    if times:
        out.append("Time to converge: " + listing(times) + ".")
    trouble = []
    for s in d.schemes:
        nc = [(x, d.cell(x, s)) for x in d.values]
        n_nc = sum(c["not_converged"] for _, c in nc)
        n_f = sum(c["failed"] for _, c in nc)
        n = sum(c["runs"] for _, c in nc)
        if n_nc or n_f:
            where = sorted({d.show(x) for x, c in nc if c["not_converged"] or c["failed"]},
                           key=float)
            what = [f"{n_nc} did not converge" if n_nc else "",
                    f"{n_f} failed" if n_f else ""]
            trouble.append(f"of {n} {V.SCHEMES[s]} runs {' and '.join(w for w in what if w)} "
                           f"(at {', '.join(where)}{unit})")
    out.append((f"Within the {limit} control updates, " + "; ".join(trouble) + ".")
               if trouble else "Every run converged, none failed.")
    return " ".join(out)


# ----------------------------------------------------------------------------- the page

class Page:
    def __init__(self, figures, doc):
        self.rel = os.path.relpath(os.path.abspath(figures),
                                   os.path.dirname(os.path.abspath(doc))).replace(os.sep, "/")
        self.figures = figures
        self.plots = []  # (file, callable returning a Figure)
        self.lines = []

    def img(self, file, alt, draw):
        self.plots.append((file, draw))
        self.lines += [f"![{alt}]({self.rel}/{file})", ""]

    def add(self, *paragraphs):
        for p in paragraphs:
            self.lines += [p, ""]

    def text(self):
        return "\n".join(self.lines).rstrip("\n") + "\n"


def compare_figure(ms, title):
    return lambda: V.vs_compare([m.run for m in ms], labels=[
        f"{m.scheme}, {m.case.robot}" for m in ms], title=title)


def version_line(ms):
    meta = ms[0].run.meta
    return (f"Made with {meta.get('program', 'vservo-sim')} {meta.get('version', '?')} "
            f"(commit {meta.get('commit', '?')}).")


def write_page(page, measured, studies, quick):
    kin = [measured[c.name] for c in CASES if c.robot == "kinematic" and c.name in measured]
    puma = [measured[c.name] for c in CASES if c.robot == "puma" and c.name in measured]
    page.add("# Classical visual servoing: IBVS, PBVS and 2.5D",
             "This page is generated: every table, figure and sentence below comes from the "
             "runs the report makes with the simulator (the scenarios of `scenarios/vs/` and "
             "the sweeps of `scenarios/vs/studies/`); do not edit it by hand. Regenerate it "
             "(the runs go to `runs/classical_vs/`, the figures to `docs/figures/vs/`) from "
             "the checkout's top folder with", f"    {COMMAND}",
             version_line(kin or puma) + (" **Quick mode** (`--quick`): the kinematic runs and "
                                          "one study with fewer values only." if quick else ""))
    page.add("## The canonical example",
             "Chaumette and Hutchinson's example, as ViSP's tutorial-ibvs-4pts and Corke's "
             "Robotics Toolbox run it: " + example_text((kin or puma)[0]),
             "IBVS servoes the four points' normalised image coordinates (the interaction "
             "matrix at the current features and depths); PBVS the pose estimated from the "
             "four points (s = (c*t_c, theta-u of c*R_c)); 2.5D the image point of the "
             "reference point, the log of its depth ratio and the rotation (Malis). The "
             "image path is the summed length of the four points' paths in the image; the "
             "camera path the length of the camera's path relative to the target; the least "
             "margin the closest any point came to the image border; the final errors are "
             "the true camera against the goal pose.")
    for group, robot in ((kin, "kinematic"), (puma, "puma")):
        if group:
            title = ROBOTS[robot]
            page.add(f"### {title[0].upper()}{title[1:]}", robot_text(group[0]),
                     case_table(group))
            page.img(f"compare_{robot}.png", f"IBVS, PBVS and 2.5D overlaid: {ROBOTS[robot]}",
                     compare_figure(group, f"the canonical example, {ROBOTS[robot]}: "
                                           "IBVS, PBVS and 2.5D"))
    for a in kin:
        b = next((m for m in puma if m.case.scheme == a.case.scheme), None)
        if b is not None:
            page.img(f"compare_{a.case.name}_robots.png",
                     f"{a.scheme}: the free camera and the PUMA",
                     compare_figure([a, b], f"{a.scheme}: the free-flying camera and the PUMA "
                                            "560"))
    page.add("### What the numbers say", *canonical_says(kin, puma))
    page.add("## Each scheme's panels",
             "For each run: the points in the image (start circle, end square, goal star: "
             "IBVS's desired features in pixels, PBVS's and 2.5D's the scene projected at "
             "the goal pose), the camera's path in the world with the target, |e| on a log "
             "scale, the feature errors and the commanded twist in the camera frame.")
    for m in kin + puma:
        page.add(f"### {m.scheme}, {ROBOTS[m.case.robot]} (`scenarios/vs/{m.case.name}.yaml`)")
        page.img(f"panels_{m.case.name}.png", f"{m.scheme} panels, {m.case.robot}",
                 lambda m=m: V.vs_panels(m.run))
        page.add("What the numbers say: " + panel_says(m))
    ref = (kin or puma)[0].run
    limit = ref.param("controller.stop.iterations")
    distance = float(np.linalg.norm(ref.param("controller.goal.translation")))
    page.add("## Errors in the loop",
             "Each study sweeps one error source over the three schemes on the free-flying "
             "camera's canonical example (`scenarios/vs/studies/NAME.yaml`; the scheme and its "
             "depth source zipped: IBVS and PBVS `current`, 2.5D `estimated`). The table "
             "gives each value's mean over the seeds (min - max in brackets when they differ), "
             "the time to converge over the runs that converged, and the runs that did not "
             f"converge within the {limit} control updates or failed (those are left out of "
             f"the errors). A shift of the final pose is a change of more than {mm(SHIFT)} mm "
             "from the error-free run's.")
    for d in studies:
        st = d.st
        source = ("the command line's axes" if quick else
                  f"`scenarios/vs/studies/{st.name}.yaml`")
        page.add(f"### {st.title.capitalize()} ({source}, {d.summary.n} runs)", study_table(d))
        page.img(f"study_{st.name}.png", f"{st.title} study",
                 lambda d=d: V.vs_study(d.summary, d.st.x, metrics=(
                     "position_error", "rotation_error", "converged_at"),
                     title=f"{d.st.title}: {d.summary.n} runs of the canonical example"))
        page.add("What the numbers say: " + study_says(d, limit, distance))


def draw(page, progress):
    os.makedirs(page.figures, exist_ok=True)
    progress(f"drawing {len(page.plots)} figures")
    for file, make_figure in page.plots:
        fig = make_figure()
        try:
            C.save_all([(fig, os.path.join(page.figures, file))], "png")
        except C.OutputError as exc:
            raise ReportError(str(exc))
        fig.clear()


def make(source, sim, runs="runs/classical_vs", doc="docs/classical-vs.md",
         figures="docs/figures/vs", quick=False, jobs=1, progress=sys.stderr):
    """Runs, measures, draws and writes doc; returns (figures drawn, runs made). Raises
    ReportError (one line). progress: a stream for a line per step, or None."""
    say = Progress(progress, PROG)
    runs, sim = os.path.abspath(runs), (os.path.abspath(sim) if os.sep in sim else sim)
    cases = [c for c in CASES if c.robot == "kinematic" or not quick]
    studies = [s for s in STUDIES if s.name == QUICK_STUDY or not quick]
    try:
        os.makedirs(runs, exist_ok=True)
    except OSError as exc:
        raise ReportError(f"{runs}: cannot create ({exc.strerror or exc})")
    old = C.options.dpi, C.options.layout
    C.options.dpi, C.options.layout = DPI, None
    try:
        measured = run_cases(source, sim, runs, cases, say)
        data = [StudyData(st, run_study(source, sim, runs, st, quick, jobs, say))
                for st in studies]
        page = Page(figures, doc)
        try:
            write_page(page, measured, data, quick)
            draw(page, say)
        except C.InputError as exc:
            raise ReportError(str(exc))
        write(doc, page.text())
    finally:
        C.options.dpi, C.options.layout = old
    return len(page.plots), len(cases) + sum(d.summary.n for d in data)
