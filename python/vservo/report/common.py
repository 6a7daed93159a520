"""What every chapter of the thesis report shares: the runs, the measures, the formatting,
and the two records a chapter lists its figures with (Entry, Plot) and the generic functions
that turn an Entry into its document section, summary row and figures.

Imported by vservo.report (numpy and matplotlib through vservo.plot); no side effect.
"""

import os
import time
from dataclasses import dataclass, replace

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from ..plot import thesis as P

PROG = "thesis_report.py"
DPI = 90
TRANSIENT = 0.5  # s: start-up window excluded from the "after start-up" numbers
INITIAL = 0.1  # s: window of the "initial spikes" (the thesis' start-up torque/acceleration)
TRAJ3_EXCL = (4.0, 4.5)  # s: TRAJ3's desired qd2 jumps at t = 4 s (back at full extension)
BAND = 0.003  # rad: the thesis' tracking bound, the scenarios' settling band
SPIKE_WINDOW = 0.002  # s: running median a spike is measured against
SPIKE_TAU = 20.0  # N m: a torque sample this far from the running median is a spike
SPIKE_QDD = 100.0  # rad/s^2: the same for the joint accelerations
EDOT_SOURCES = ("reference", "difference", "filtered")
TOL_BOUND = 1.1  # a thesis bound "< x" is met by <= 1.1 x (its figures are read by eye)
TOL_VALUE = 0.3  # a thesis value is met within +-30 % (+-30 % of the ends of a range)
COMMON_PERIOD = 0.0008  # s: sampling on which toggle rates are compared (8 steps of 0.1 ms)
FAULT_TRANSIENT = 0.1  # s: the switch transient; "after the switch" starts this long after the failure
ACCEPT_E2 = 0.01  # rad: the project's acceptance for joint 2's true error after the switch transient
ACCEPT_LATENCY = 0.05  # s: the project's acceptance for the detection latency
REST_SPEED = 0.001  # rad/s, m/s: a joint at rest (the thesis' stop speed of the partial recovery)
ZOOM_BEFORE = 0.02  # s shown before the failure in the zoomed figures of the detected failures
FALSE_ALARMS = "false_alarms"  # sweep folder under --runs
# Sidecar metrics under their new names (the old names are read as long as sidecars have them)
METRIC_ALIASES = {"max_abs_e_true_after": "max_abs_e_true_after_transient",
                  "peak_abs_tau_after": "peak_abs_tau_after_transient"}

BASE_COLS = (["t"] + [f"{k}{j}" for k in ("e", "e_true", "tau", "qdd", "qd", "sat")
                      for j in (1, 2, 3)]
             + [f"{c}{m}{d}" for m in "12" for c in "IJ" for d in ("", "_des")]
             + ["a1_true", "a2_true"])
SPIKE_COLS = ["t"] + [f"{k}{j}" for k in ("e_true", "tau", "qdd") for j in (1, 2)]
# a study variant's columns (the CSV has 72; reading fewer is faster); a column outside the
# set makes the run be read again in full (Loaded.__getitem__), so the sets only save time
LEAN_COLS = ["t"] + [f"{k}{j}" for k in ("e", "e_true", "tau", "qd") for j in (1, 2, 3)]
COORD_VARIANTS = ("fig5_8__", "fig5_9__")  # variants measured on the image coordinates too
# the main runs' columns: BASE_COLS and the figures'
PLOT_COLS = sorted(set(BASE_COLS + P.REQUIRED_FIG1 + P.REQUIRED_FIG2
                       + ["x_des", "y_des", "z_des"]
                       + [f"{k}{j}" for k in ("qd_des", "tau_dist") for j in (1, 2, 3)]))



class ReportError(Exception):
    pass




# The simulator's exit codes that leave a run's outputs behind (3 diverged, 4 failed).
ACCEPTED_EXITS = (0, 3, 4)


def simulate(sim, args, what, cwd, accepted=ACCEPTED_EXITS):
    """Runs vservo-sim with an argument vector (no shell) in cwd (the checkout: the sidecars
    name the scenarios by their paths in it); its exit code. Another exit: ReportError."""
    import subprocess

    try:
        p = subprocess.run([sim, *map(str, args)], capture_output=True, text=True, cwd=cwd)
    except OSError as exc:
        raise ReportError(f"{sim}: cannot run ({exc.strerror or exc})")
    if p.returncode not in accepted:
        last = (p.stderr.strip().splitlines() or [f"exit code {p.returncode}"])[-1]
        raise ReportError(f"{what}: vservo-sim failed (exit {p.returncode}): {last}")
    return p.returncode


def fresh_folder(path):
    """A sweep's output folder, emptied when it holds an earlier sweep (vservo-sim will not
    write over one); anything else there is an error."""
    import shutil

    if os.path.exists(path):
        if not os.path.isfile(os.path.join(path, "manifest.json")):
            raise ReportError(f"{path}: exists and is not a sweep folder: choose another runs "
                              "folder")
        shutil.rmtree(path)


def listing(items):
    """a, b and c"""
    items = list(items)
    if len(items) < 2:
        return "".join(items)
    return ", ".join(items[:-1]) + " and " + items[-1]


# ----------------------------------------------------------------------------- runs

class Loaded:
    """One run: the columns asked for, the sidecar's parameters and metrics."""

    def __init__(self, name, scenario, sets, path, columns):
        self.name, self.scenario, self.sets = name, scenario, sets
        self.path, self.partial = path, columns is not None
        try:
            self.run = P.Run(path, columns)
        except P.InputError as exc:
            raise ReportError(str(exc))
        if not self.run.meta:
            raise ReportError(f"{os.path.splitext(path)[0]}.json: missing or unreadable sidecar")
        self.meta = self.run.meta
        self.params = self.meta.get("parameters", {})
        self.metrics = self.meta.get("metrics", {})
        if self.metrics.get("diverged"):
            raise ReportError(f"{path}: the run diverged ({self.metrics.get('divergence')})")
        self.t = self.run["t"]
        self.dt = float(self.params["simulation"]["step"])
        self.log_every = int(self.params["output"]["log_every"])
        self.traj = self.params["trajectory"]["type"]

    def __getitem__(self, col):
        if not self.run.has(col) and self.partial:
            try:  # read with a column subset that lacks this one: read every column
                full = P.Run(self.path)
            except P.InputError as exc:
                raise ReportError(str(exc))
            self.run.cols, self.partial = full.cols, False
        if not self.run.has(col):
            raise ReportError(f"{self.run.path}: missing column '{col}'")
        return self.run[col]

    def steady(self, t0=TRANSIENT):
        """t >= t0, and for TRAJ3 without its t = 4 s transient."""
        m = self.t >= t0
        if self.traj == "traj3":
            m &= ~((self.t >= TRAJ3_EXCL[0]) & (self.t < TRAJ3_EXCL[1]))
        return m

    def startup(self):
        return self.t < TRANSIENT

    def initial(self):
        return self.t < INITIAL

    def metric(self, key, j):
        if key not in self.metrics:
            key = METRIC_ALIASES.get(key, key)
        v = self.metrics[key][j - 1]
        return None if v is None else float(v)


class Store:
    def __init__(self, folder):
        self.folder = folder
        path = os.path.join(folder, "manifest.tsv")
        try:
            with open(path, encoding="utf-8") as f:
                lines = [ln.rstrip("\n") for ln in f if ln.strip()]
        except OSError as exc:
            raise ReportError(f"{path}: cannot read ({exc.strerror or exc}); run "
                              "scripts/reproduce_thesis.sh")
        self.entries = {}
        for ln in lines:
            parts = ln.split("\t")
            if len(parts) != 3:
                raise ReportError(f"{path}: bad line '{ln}'")
            self.entries[parts[0]] = (parts[1], parts[2])
        self.cache = {}

    def has(self, name):
        return name in self.entries

    def get(self, name, columns=None):
        if name in self.cache:
            return self.cache[name]
        if name not in self.entries:
            raise ReportError(f"run '{name}' is not in {self.folder}/manifest.tsv "
                              "(scripts/reproduce_thesis.sh makes it)")
        scenario, sets = self.entries[name]
        if columns is None:
            full = "output.log_every=1" in sets.split()
            main = "__" not in name or name.endswith("__zoom")  # __zoom runs are drawn
            lean = BASE_COLS if name.startswith(COORD_VARIANTS) else LEAN_COLS
            columns = PLOT_COLS if main else (SPIKE_COLS if full else lean)
        r = Loaded(name, scenario, sets, os.path.join(self.folder, name + ".csv"), columns)
        self.cache[name] = r
        return r

    def main_names(self):
        return sorted(n for n in self.entries if "__" not in n)


# ----------------------------------------------------------------------------- measures

def max_abs(r, col, mask):
    x = r[col][mask]
    return float(np.max(np.abs(x))) if x.size else float("nan")


def quantile_abs(r, col, mask, q):
    x = r[col][mask]
    return float(np.quantile(np.abs(x), q)) if x.size else float("nan")


def rms(r, col, mask):
    x = r[col][mask]
    return float(np.sqrt(np.mean(x * x))) if x.size else float("nan")


def peak_signed(r, col, mask):
    """(value with sign, time) of the largest |col| in mask."""
    x = r[col]
    idx = np.flatnonzero(mask)
    k = idx[np.argmax(np.abs(x[idx]))]
    return float(x[k]), float(r.t[k])


def e3_shares(r, mask):
    """Joint 3 image error values (mm, multiples of the 0.5 mm pixel) and their time
    shares after start-up, largest share first."""
    v = np.round(r["e3"][mask] * 2000.0) / 2.0
    vals, counts = np.unique(v, return_counts=True)
    share = counts / counts.sum()
    order = np.argsort(-share)
    return [(float(vals[i]), float(share[i])) for i in order]


def band_share(r, mask, lo_mm, hi_mm):
    v = r["e3"][mask] * 1000.0
    return float(np.mean((v >= lo_mm - 1e-6) & (v <= hi_mm + 1e-6)))


def subsample_step(r):
    """Row stride that brings the run to the common comparison period."""
    period = r.dt * r.log_every
    return max(1, int(round(COMMON_PERIOD / period)))


def toggles_per_s(r, j, mask):
    """How often the image-space error e_j changes value, per second, on the common
    sampling (every 0.8 ms): the visible digitisation activity."""
    k = subsample_step(r)
    idx = np.flatnonzero(mask)[::k]
    e = r[f"e{j}"][idx]
    span = r.t[idx[-1]] - r.t[idx[0]]
    return float(np.count_nonzero(np.diff(e)) / span) if span > 0 else float("nan")


def events(mask):
    m = mask.astype(np.int8)
    return int(np.count_nonzero(np.diff(m) == 1) + m[0])


def first_above(r, col, threshold, t0):
    """First logged time >= t0 with |col| > threshold (None: never)."""
    idx = np.flatnonzero((r.t >= t0) & (np.abs(r[col]) > threshold))
    return float(r.t[idx[0]]) if idx.size else None


def first_below_after(r, col, threshold, t0):
    """First logged time >= t0 with |col| < threshold (None: never)."""
    idx = np.flatnonzero((r.t >= t0) & (np.abs(r[col]) < threshold))
    return float(r.t[idx[0]]) if idx.size else None


def first_rest(r, t0):
    """First logged time >= t0 at which every joint is below REST_SPEED (None: never)."""
    idx = np.flatnonzero(~moving(r) & (r.t >= t0))
    return float(r.t[idx[0]]) if idx.size else None


def moving(r, joints=(1, 2, 3)):
    m = np.zeros(r.t.shape, dtype=bool)
    for j in joints:
        m |= np.abs(r[f"qd{j}"]) >= REST_SPEED
    return m


def rest_time(r, t0, joints=(1, 2, 3)):
    """First logged time from which every joint of `joints` stays below REST_SPEED, from t0
    on (t0 if already at rest; None: still moving at the end of the run)."""
    idx = np.flatnonzero(moving(r, joints) & (r.t >= t0))
    if idx.size == 0:
        return t0
    if idx[-1] == len(r.t) - 1:
        return None
    return float(r.t[idx[-1] + 1])


RESTART_SPEED = 0.01  # rad/s, m/s: a burst of motion after a standstill this fast is a restart


def restarts(r, t0):
    """Motion after the first standstill of every joint after t0: (number of bursts of
    |qd| >= REST_SPEED reaching RESTART_SPEED on some joint, largest |qd1|, |qd2| in
    them). Bursts below RESTART_SPEED are the last of the settling, not restarts."""
    mv = moving(r) & (r.t >= t0)
    still = np.flatnonzero(~mv & (r.t >= t0))
    if still.size == 0:
        return 0, 0.0, 0.0
    later = mv & (np.arange(len(r.t)) > still[0])
    idx = np.flatnonzero(later)
    if idx.size == 0:
        return 0, 0.0, 0.0
    fast = np.zeros(r.t.shape, dtype=bool)
    for part in np.split(idx, np.flatnonzero(np.diff(idx) > 1) + 1):
        if max(max_abs(r, f"qd{j}", part) for j in (1, 2, 3)) >= RESTART_SPEED:
            fast[part] = True
    if not fast.any():
        return 0, 0.0, 0.0
    return events(fast), max_abs(r, "qd1", fast), max_abs(r, "qd2", fast)


def speed_before(r, t0, j):
    """|qd_j| at the last logged sample before t0."""
    k = max(0, int(np.searchsorted(r.t, t0)) - 1)
    return abs(float(r[f"qd{j}"][k]))


def fault_list(r):
    return r.params.get("faults") or []


def fault_time(r):
    fl = fault_list(r)
    if not fl:
        raise ReportError(f"{r.name}: no fault in the sidecar's parameters")
    return min(float(f["time"]) for f in fl)


def fault_joint(r):
    return int(min(fault_list(r), key=lambda f: float(f["time"]))["joint"])


def switch_time(r):
    v = r.metrics.get("recovery_started_at")
    return None if v is None else float(v)


def detected_at(r, j):
    v = (r.metrics.get("fault_detected_at") or [None] * 3)[j - 1]
    return None if v is None else float(v)


def after_metric(r, key, j):
    """Every-step metric of a KEY__after run (metrics.transient moved to the failure)."""
    return r.metric(key, j)


def fault_marks(r, suffix=""):
    """[(t, label)] of the faults and of the start of the recovery in a run's sidecar."""
    marks = [(float(f["time"]), f"joint {f['joint']} sensor fails ({f['mode']})")
             for f in fault_list(r)]
    ts = switch_time(r)
    if ts is not None:
        rc = r.params["recovery"]
        what = {"stop": "stop command", "full": "switch to camera",
                "partial": "switch + harmonic stop"}.get(rc["policy"], rc["policy"])
        if rc["policy"] == "stop" and rc.get("stop_uses_camera"):
            what += " + switch to camera"
        if rc.get("trigger") == "detection":
            what = "detected: " + what
        marks.append((ts, what + suffix))
    return marks


def marks_for(runs, labels):
    """The first run's faults, and the recovery start of every run (named by its label
    when several runs are overlaid)."""
    if not runs:
        return []
    marks = [m for m in fault_marks(runs[0]) if "sensor fails" in m[1]]
    many = len(runs) > 1
    for r, lab in zip(runs, labels):
        detected = r.params["recovery"].get("trigger") == "detection"
        marks += [m for m in fault_marks(r, f" ({lab})" if many and not detected else "")
                  if "sensor fails" not in m[1]]
    return marks


_SPIKES = {}


def spikes(r, col, threshold, t0=TRANSIENT):
    """(number of spike events after t0, largest deviation after t0): samples farther than
    threshold from the running median over SPIKE_WINDOW. Needs every step logged."""
    key = (r.name, col, threshold, t0)
    if key not in _SPIKES:
        _SPIKES[key] = _spikes(r, col, threshold, t0)
    return _SPIKES[key]


def _spikes(r, col, threshold, t0):
    if r.log_every != 1:
        raise ReportError(f"{r.name}: spike counts need every step logged (output.log_every=1)")
    x = r[col]
    w = int(round(SPIKE_WINDOW / r.dt)) | 1
    med = np.median(sliding_window_view(np.pad(x, w // 2, mode="edge"), w), axis=1)
    dev = np.abs(x - med)
    after = r.t >= t0
    return events((dev > threshold) & after), float(dev[after].max())


# ----------------------------------------------------------------------------- formatting

def g(x, digits=2):
    if x is None:
        return "not settled"
    if not np.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"


def s_(x):
    """seconds"""
    return "not settled" if x is None else f"{x:.2f} s"


def settle_short(r, j):
    v = r.metric("settling_time", j)
    return "never" if v is None else f"{v:.2f}"


def mm(x):
    return f"{x * 1000.0:+.2f} mm"


def pct(x):
    return f"{100.0 * x:.0f} %"


def shares_text(shares, minimum=0.005):
    shown = [f"{v:+.1f} mm ({pct(s)})" for v, s in shares if s >= minimum]
    rest = sum(s for v, s in shares if s < minimum)
    return ", ".join(shown) + (f", other values {100 * rest:.1f} %" if rest > 0 else "")


def below(x, bound):
    """A thesis bound "< bound", read off a figure: met up to TOL_BOUND x bound."""
    return x is not None and x <= TOL_BOUND * bound


def near(x, value):
    """A thesis value: met within +-TOL_VALUE (relative)."""
    return x is not None and abs(x - value) <= TOL_VALUE * abs(value)


def in_range(x, lo, hi):
    """A thesis range "lo-hi": met within +-TOL_VALUE of its ends."""
    return x is not None and (1 - TOL_VALUE) * lo <= x <= (1 + TOL_VALUE) * hi


def ratio(a, b):
    return a / b if b else float("inf")


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def img(name, alt):
    return f"![{alt}](figures/{name})"


def edot_of(r):
    return r.params["controller"]["edot"]


def run_line(r):
    extra = f", `--set {r.sets}`" if r.sets else ""
    return (f"Run: `scenarios/{r.scenario}.yaml`{extra}; edot source `{edot_of(r)}`, "
            f"step {r.dt * 1000:g} ms, rounding `{r.params['cameras']['overhead']['rounding']}`.")



def parts_verdict(parts):
    """'matches' if every (name, ok, detail) holds, else 'partly reproduced' / 'differs',
    with each claim's yes/no."""
    n_ok = sum(bool(ok) for _, ok, _ in parts)
    head = "matches" if n_ok == len(parts) else ("partly reproduced" if n_ok else "differs")
    return head + " (" + "; ".join(f"{name}: {'yes' if ok else 'no'}" + (f", {d}" if d else "")
                                   for name, ok, d in parts) + ")"


def fault_line(r):
    f = min(fault_list(r), key=lambda x: float(x["time"]))
    rc = r.params["recovery"]
    pol = f"`{rc['policy']}`" + (f" (trigger `{rc['trigger']}`)" if rc["policy"] != "none" else "")
    kd, kp = r.params["controller"]["kd"], r.params["controller"]["kp"]
    src = "/".join(r.params["sensors"]["source"])
    return (f"Sources before the failure: {src}; fault: joint {f['joint']} `{f['mode']}` at "
            f"{float(f['time']):g} s; recovery {pol}; Kp = ({', '.join(f'{x:g}' for x in kp)}), "
            f"Kd = ({', '.join(f'{x:g}' for x in kd)}).")


def unit_of(j):
    """(unit, factor from SI) of joint j's error: joint 3 is prismatic, shown in mm."""
    return ("mm", 1000.0) if j == 3 else ("rad", 1.0)


def coord_errors(r, mask=None):
    """{I1, J1, I2, J2: (max, RMS)} of the image coordinate errors (px)."""
    if mask is None:
        mask = r.t >= 0.0
    out = {}
    for mk in "12":
        for c in "IJ":
            d = r[f"{c}{mk}"][mask] - r[f"{c}{mk}_des"][mask]
            out[c + mk] = (float(np.max(np.abs(d))), float(np.sqrt(np.mean(d * d))))
    return out


def edot_runs(store, key):
    """The run of each edot source: the scenario's own run for its source, the
    KEY__SOURCE variants for the two others."""
    main = store.get(key)
    out = {}
    for e in EDOT_SOURCES:
        out[e] = main if edot_of(main) == e else store.get(f"{key}__{e}")
        if edot_of(out[e]) != e:
            raise ReportError(f"{out[e].name}: edot is '{edot_of(out[e])}', expected '{e}'")
    return out


def has_edot_variants(store, key):
    main = store.get(key)
    return all(store.has(f"{key}__{e}") for e in EDOT_SOURCES if e != edot_of(main))


def edot_alternative(store, key):
    """The `difference` run of the edot study for a figure run with another source."""
    main = store.get(key)
    name = f"{key}__difference"
    if edot_of(main) == "difference" or not store.has(name):
        return None
    return store.get(name)


# ----------------------------------------------------------------------------- entries

@dataclass
class Plot:
    """A PNG of the report: `kind` fig1 (the thesis' trajectory panels), fig2 (dynamics),
    imgerr (image coordinate errors) or a study's own drawing (vservo.report.draw.KINDS),
    of the runs `runs` (overlaid; the first's scenario and --set go into the title).
    `alt`: the caption in its section (None: not shown there). `window` "fault": from
    ZOOM_BEFORE before the first run's failure to the end of the switch transient; the
    title is formatted with its ends t0, t1, the labels with the first run's seed."""
    kind: str
    runs: tuple
    file: str
    title: str
    alt: str = None
    labels: tuple = None
    window: str = None


@dataclass
class Measured:
    """What an Entry's measure returns: the table rows, the verdict (text, or claims
    (name, holds, detail) for parts_verdict), the summary's "we measure", and a paragraph
    after the figures."""
    rows: list
    verdict: object
    summary: str = ""
    after: str = ""


@dataclass
class Entry:
    """A figure of the thesis in the report: its section `key` (the document's marker and
    the summary's scenario), its number `label` in the summary (None: no summary row),
    the runs measured (the first is the section's own: its run line), the trace columns the
    measures read, the thesis' claim (the summary's "thesis says"), the table's header,
    the function that measures it (measure(report, *runs) -> Measured), its figures and
    the text around its table."""
    key: str
    label: str
    runs: tuple
    columns: tuple
    thesis: str
    header: tuple
    measure: object
    plots: tuple = ()
    note: str = ""  # a paragraph between the run line and the table
    fault_line: bool = False  # the sources and the fault under the run line (Chapter 6)


def joint_cols(*kinds, joints=(1, 2, 3)):
    return tuple(f"{k}{j}" for k in kinds for j in joints)


class Report:
    """The sections (document key -> text), the summary rows and the figures to draw, as
    the chapters' entries are measured; `ctx` holds what one figure passes to a later one."""

    def __init__(self, store, progress=None):
        self.S = store
        self.sections = {}
        self.summary = []  # (figure, scenario, thesis, measured, verdict)
        self.plots = []  # (group, Plot, window)
        self.ctx = {}
        self.entries = []
        self.progress = progress or (lambda text: None)

    def add(self, key, text):
        self.sections[key] = text

    def plot(self, p, group="", window=None):
        self.plots.append((group, p, window))

    def covered(self):
        """The runs the report draws or measures as a figure's own."""
        return ({n for _, p, _ in self.plots for n in p.runs}
                | {e.runs[0] for e in self.entries})

    def measure(self, entries, group):
        """Each entry's section, summary row and figures."""
        for e in entries:
            self.entries.append(e)
            runs = [self.S.get(n) for n in e.runs]
            m = e.measure(self, *runs)
            verdict = m.verdict if isinstance(m.verdict, str) else parts_verdict(m.verdict)
            body = [run_line(runs[0])] + ([fault_line(runs[0])] if e.fault_line else [])
            if e.note:
                body += ["", e.note]
            body += ["", table(e.header, m.rows), "",
                     "\n".join(img(p.file, p.alt) for p in e.plots if p.alt is not None), ""]
            if m.after:
                body += [m.after, ""]
            body.append(f"**Verdict: {verdict}.**")
            self.add(e.key, "\n".join(body))
            if e.label is not None:
                self.summary.append((e.label, f"`{e.key}`", e.thesis, m.summary, verdict))
            for p in e.plots:
                window = None
                if p.window == "fault":
                    tf = fault_time(self.S.get(p.runs[0]))
                    window = (tf - ZOOM_BEFORE, tf + FAULT_TRANSIENT)
                if p.labels:
                    seed = self.S.get(p.runs[0]).meta.get("seed", 0)
                    p = replace(p, labels=tuple(x.format(seed=seed) for x in p.labels))
                if window:
                    p = replace(p, title=p.title.format(t0=window[0], t1=window[1]))
                self.plot(p, group, window)


class Progress:
    """One line on stderr per chapter or figure group: the report takes a minute. prog: the
    script named at the start of each line."""

    def __init__(self, stream, prog=PROG):
        self.stream, self.t0, self.prog = stream, time.monotonic(), prog

    def __call__(self, text):
        if self.stream is not None:
            self.stream.write(f"{self.prog}: [{time.monotonic() - self.t0:.0f} s] {text}\n")
            self.stream.flush()
