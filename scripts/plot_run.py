#!/usr/bin/python3
"""Plot vservo-sim runs as the figures of W. Tang's 2001 thesis.

Usage:
    scripts/plot_run.py RUN.csv [-o OUT.png] [--time T0:T1] [--no-dynamics] [--image-errors]
                        [--mark T:LABEL ...]
    scripts/plot_run.py A.csv B.csv [C.csv ...] [-o OUT.png] [--labels "dt 0.1 ms" "dt 0.08 ms"]

One run: OUT.png gets figure 1 (as thesis Fig 5.2-1), a 2x3 grid:
    (a)   end point trajectory, desired (dashed) and actual, 3-D, m
    (b,c) O1 and O2 in the overhead camera's image plane, px, desired dashed
    (d-f) joint displacement errors versus time: the image-space error e_i that the
          controller sees and, thinner and lighter, the true error e_true_i = q_des - q
          (rad for joints 1 and 2, mm for joint 3)
and OUT_dynamics.png figure 2 (as thesis Fig 5.2-2), a 3x3 grid: joint velocities,
accelerations and torques/forces, with the disturbance tau_dist overlaid when the CSV has
it and it is not zero, and the time the torque was saturated shaded when it has sat1..3.
With --image-errors also OUT_image_errors.png (as thesis Figs 5.8-2 and 5.9-2): the
coordinate errors of O1 and O2 in the overhead camera's image, I1 - I1_des, J1 - J1_des,
I2 - I2_des, J2 - J2_des (px) versus time.
Default OUT: the CSV path with .png (RUN.png, RUN_dynamics.png).

Several runs: the same figures with every run overlaid, one colour a run, a legend with
the labels (default: the scenario names from the JSON sidecars, or the file stems when the
names are not all different). Panels (a)-(c) show the first run's desired trajectory and
every run's actual one. Default OUT: the first CSV's path with _compare.png.

Titles come from the sidecar (RUN.json beside RUN.csv: scenario name and source) when it
exists, otherwise from the CSV file name.

Options:
    -o, --out OUT.png   figure 1 to OUT.png, figure 2 to OUT_dynamics.png (the extension
                        picks the format: png, pdf, svg, ...)
    --labels L1 L2 ...  one legend label per CSV (put it after the CSV names)
    --time T0:T1        plot only T0 <= t <= T1 (s); either end may be left out ("2:", ":1")
    --no-dynamics       skip figure 2
    --robust-y          limit the dynamics panels' y range to the 0.1-99.9 % quantiles
                        (start-up spikes are then clipped; the panel says by how much)
    --image-errors      also draw the O1/O2 image coordinate errors (OUT_image_errors.png)
    --mark T:LABEL      a vertical line at t = T s on every time panel, named LABEL in the
                        legend (repeatable; e.g. --mark '1.5:joint 2 sensor fails'
                        --mark '1.5061:switch to camera'); LABEL may be left out ("2.5")
    --dpi N             resolution of raster outputs (default 110)
    --full-resolution   draw every row; by default a time series longer than 2 x 1000
                        points is reduced to the minimum and maximum of each of 1000 time
                        buckets (several per pixel column: single-step spikes stay
                        visible) and a path (3-D trajectory, image trajectory) to at most
                        4000 points after dropping repeated pixels

The drawing functions can be used from other scripts (scripts/thesis_report.py does):
Run(path, columns=None), draw_fig1, draw_fig2, draw_image_errors (each with marks=[(T,
LABEL), ...]), save_all, envelope; the
module globals DPI, BUCKETS and PATH_POINTS set the resolution and the decimation, and
LAYOUT = None swaps the constrained layout for fixed margins (faster, for batches).

Exit codes: 0 done; 1 cannot write the output; 2 bad input (missing file, missing column,
unparsable CSV, bad option): one line on stderr naming the file and the column, nothing
written; 130 interrupted. Each figure is written under a temporary name in the output's
folder and renamed when complete, so no truncated image is left under the final name.

Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib); without them it
says so in one line and exits 2. Importing the module has no side effect.
"""

import argparse
import json
import os
import sys
import tempfile

import mpl_env

PROG = "plot_run.py"
try:  # main() checks them first (mpl_env.require): importing works without them
    import numpy as np
    from matplotlib.colors import to_rgb
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (registers the 3-D projection)
except ImportError:
    pass

FIG1_SIZE = (12.0, 7.0)
FIG2_SIZE = (12.0, 8.5)
DPI = 110
DENSE = 20000  # points above which lines are rasterised in vector outputs
BUCKETS = 1000  # time buckets of the min/max decimation of time series (None: draw all)
PATH_POINTS = 4000  # at most this many points of a path (3-D and image trajectories)
LAYOUT = "constrained"  # None: fixed margins (MARGINS), about twice as fast to render
MARGINS = {  # subplots_adjust of each figure when LAYOUT is None
    "fig1": dict(left=0.08, right=0.985, bottom=0.075, top=0.905, wspace=0.3, hspace=0.33),
    "fig2": dict(left=0.075, right=0.985, bottom=0.06, top=0.925, wspace=0.26, hspace=0.22),
    "image_errors": dict(left=0.07, right=0.985, bottom=0.09, top=0.89, wspace=0.16,
                         hspace=0.22),
}

# Columns without which the figures cannot be drawn. Everything else is optional.
REQUIRED_FIG1 = ["t", "x", "y", "z", "I1", "J1", "I2", "J2", "e1", "e2", "e3"]
REQUIRED_FIG2 = ["t"] + [f"{k}{j}" for k in ("qd", "qdd", "tau") for j in (1, 2, 3)]
REQUIRED_IMAGE_ERRORS = ["t"] + [f"{c}{m}{d}" for m in "12" for c in "IJ" for d in ("", "_des")]

ANGLE_UNITS = {"q": "rad", "qd": "rad/s", "qdd": "rad/s$^2$", "tau": "N m"}
LINEAR_UNITS = {"q": "m", "qd": "m/s", "qdd": "m/s$^2$", "tau": "N"}


class InputError(Exception):
    """Bad input: exit code 2."""


class OutputError(Exception):
    """Cannot write: exit code 1."""


def unit(kind, joint):
    return (LINEAR_UNITS if joint == 3 else ANGLE_UNITS)[kind]


# ----------------------------------------------------------------------------- input

class Run:
    """One CSV loaded into arrays, plus its sidecar when there is one."""

    def __init__(self, path, columns=None):
        """columns: read only these (those the file has; faster on long runs)."""
        self.path = path
        self.cols = read_csv(path, columns)
        self.n = len(self.cols["t"]) if "t" in self.cols else 0
        self.meta = read_sidecar(path)
        self.label = None

    def has(self, name):
        return name in self.cols

    def __getitem__(self, name):
        return self.cols[name]

    @property
    def stem(self):
        return os.path.splitext(os.path.basename(self.path))[0]

    @property
    def scenario(self):
        if self.meta and isinstance(self.meta.get("scenario"), str) and self.meta["scenario"]:
            return self.meta["scenario"]
        return None

    @property
    def source(self):
        if self.meta and isinstance(self.meta.get("source"), str) and self.meta["source"]:
            return self.meta["source"]
        return None

    @property
    def diverged(self):
        try:
            return bool(self.meta["metrics"]["diverged"])
        except (TypeError, KeyError):
            return False

    def describe(self):
        """'traj1 (scenarios/traj1.yaml)' from the sidecar, else the CSV file name."""
        if self.scenario:
            text = self.scenario + (f" ({self.source})" if self.source else "")
        else:
            text = os.path.basename(self.path)
        return text + (" [diverged]" if self.diverged else "")

    def window(self, t0, t1):
        t = self.cols["t"]
        keep = np.ones(t.shape, dtype=bool)
        if t0 is not None:
            keep &= t >= t0
        if t1 is not None:
            keep &= t <= t1
        if not keep.any():
            raise InputError(f"{self.path}: no rows with t in the window "
                             f"[{fmt_t(t0)}, {fmt_t(t1)}] s (t spans {t[0]:g} .. {t[-1]:g} s)")
        if not keep.all():
            self.cols = {k: v[keep] for k, v in self.cols.items()}
            self.n = int(keep.sum())


def fmt_t(value):
    return "-inf" if value is None else f"{value:g}"


def read_csv(path, columns=None):
    """Header line of names, then numbers: a dict name -> float array (read once).
    columns: only these names (the ones the header has), in one pass."""
    try:
        with open(path, "r", encoding="utf-8", newline="") as f:
            header = f.readline()
            if not header.strip():
                raise InputError(f"{path}: empty file (no header line)")
            names = [h.strip().strip('"').strip() for h in header.strip().split(",")]
            usecols = None
            if columns is not None:
                want = set(columns)
                usecols = [i for i, n in enumerate(names) if n in want]
            import warnings
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "input contained no data"
                try:
                    data = np.loadtxt(f, delimiter=",", dtype=float, ndmin=2,
                                      usecols=usecols)
                except ValueError as exc:
                    raise InputError(f"{path}: {locate_bad_row(path, names, exc)}")
    except FileNotFoundError:
        raise InputError(f"{path}: no such file")
    except IsADirectoryError:
        raise InputError(f"{path}: is a directory, not a CSV file")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file")
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror or exc}")
    if data.size == 0 or data.shape[0] == 0:
        raise InputError(f"{path}: no data rows after the header")
    if usecols is None and data.shape[1] != len(names):
        raise InputError(f"{path}: header has {len(names)} columns but the rows have "
                         f"{data.shape[1]}")
    data[~np.isfinite(data)] = np.nan  # inf (a diverged run) would break autoscaling
    cols = {}
    for i, name in ((i, names[c]) for i, c in enumerate(usecols)) if usecols is not None \
            else enumerate(names):
        if name and name not in cols:
            cols[name] = data[:, i]
    return cols


def locate_bad_row(path, names, exc):
    """The first line numpy could not read, named by line number and column."""
    with open(path, "r", encoding="utf-8", newline="") as f:
        for lineno, line in enumerate(f, start=1):
            if lineno == 1 or not line.strip():
                continue
            fields = line.rstrip("\r\n").split(",")
            if len(fields) != len(names):
                return (f"line {lineno}: {len(fields)} fields, the header has {len(names)}"
                        + (" (truncated file?)" if len(fields) < len(names) else ""))
            for name, field in zip(names, fields):
                try:
                    float(field)
                except ValueError:
                    return f"line {lineno}, column '{name}': '{field.strip()}' is not a number"
    text = str(exc).strip()
    return text.splitlines()[0] if text else "cannot parse the CSV"


def read_sidecar(csv_path):
    path = os.path.splitext(csv_path)[0] + ".json"
    try:
        with open(path, "r", encoding="utf-8") as f:
            meta = json.load(f)
        return meta if isinstance(meta, dict) else None
    except (OSError, ValueError):
        return None


def check_columns(run, names):
    for name in names:
        if not run.has(name):
            raise InputError(f"{run.path}: missing column '{name}'")


def parse_time(text):
    if ":" not in text:
        raise argparse.ArgumentTypeError(f"'{text}': expected T0:T1 (s), e.g. 0.5:3 or 2:")
    a, b = text.split(":", 1)
    try:
        t0 = float(a) if a.strip() else None
        t1 = float(b) if b.strip() else None
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}': T0 and T1 must be numbers (s)")
    if t0 is not None and t1 is not None and not t0 < t1:
        raise argparse.ArgumentTypeError(f"'{text}': T0 must be less than T1")
    return t0, t1


def default_labels(runs):
    names = [r.scenario for r in runs]
    if all(names) and len(set(names)) == len(names):
        return names
    stems = [r.stem for r in runs]
    if len(set(stems)) == len(stems):
        return stems
    return [r.path for r in runs]


# ----------------------------------------------------------------------------- drawing

def colours(k):
    return f"C{k % 10}"


def true_colour(k, many):
    """Lighter line for e_true: orange over the blue e of one run, else the run's colour
    blended towards white."""
    if not many:
        return "#ffa64d"
    rgb = np.array(to_rgb(colours(k)))
    return tuple(rgb + (1.0 - rgb) * 0.55)


def line_kw(n, vector):
    return {"rasterized": True} if (vector and n > DENSE) else {}


def envelope(t, y, buckets=None):
    """Min/max decimation of a time series for drawing: the samples are cut into `buckets`
    equal runs and each run is replaced by its minimum and its maximum sample, in time
    order, so a one-sample spike survives. Short series are returned as they are.
    buckets: default BUCKETS; None (or BUCKETS None) draws every sample."""
    if buckets is None:
        buckets = BUCKETS
    n = len(y)
    if not buckets or n <= 2 * buckets:
        return t, y
    size = -(-n // buckets)
    nb = n // size
    m = nb * size
    block = y[:m].reshape(nb, size)
    if np.isnan(block).any():  # NaN would win argmin/argmax; it stays visible as a gap
        filled = np.where(np.isnan(block), np.nanmean(y) if np.isfinite(y).any() else 0.0,
                          block)
    else:
        filled = block
    lo = filled.argmin(axis=1)
    hi = filled.argmax(axis=1)
    base = np.arange(nb) * size
    idx = np.empty(2 * nb + (n - m), dtype=np.intp)
    idx[0:2 * nb:2] = base + np.minimum(lo, hi)
    idx[1:2 * nb:2] = base + np.maximum(lo, hi)
    idx[2 * nb:] = np.arange(m, n)
    return t[idx], y[idx]


def thin_path(*arrays, max_points=None):
    """Points of a path for drawing: consecutive repeats dropped (a digital image holds
    still for many steps), then every k-th point so at most max_points remain (the last
    point kept)."""
    if max_points is None:
        max_points = PATH_POINTS
    n = len(arrays[0])
    if not max_points or n <= max_points:
        return arrays
    keep = np.ones(n, dtype=bool)
    same = np.ones(n - 1, dtype=bool)
    for a in arrays:
        same &= a[1:] == a[:-1]
    keep[1:] = ~same
    idx = np.flatnonzero(keep)
    if idx.size > max_points:
        idx = idx[::-(-idx.size // max_points)]
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return tuple(a[idx] for a in arrays)


def new_figure(size, kind):
    fig = Figure(figsize=size, dpi=DPI, layout=LAYOUT)
    if LAYOUT is None:
        fig.subplots_adjust(**MARGINS[kind])
    return fig


def panel_title(ax, text):
    # y fixed: matplotlib's automatic title position (which lifts a title above ticks on
    # top or an offset label) measures every tick label once more at each draw, 15 % of the
    # rendering time; these panels have neither, and the offset labels are checked below
    ax.set_title(text, fontsize=10, loc="left", y=1.0)


def restore_title_positions(fig):
    """Give the automatic title position back to the panels whose y axis will show an
    offset or multiplier label (it would sit under the left title): cheap to predict from
    the tick locations, unlike the measurement matplotlib makes at every draw."""
    for ax in fig.axes:
        if getattr(ax, "name", "") == "3d":
            continue
        fmt = ax.yaxis.get_major_formatter()
        if not hasattr(fmt, "get_offset"):
            continue
        try:
            fmt.set_locs(ax.yaxis.get_majorticklocs())
            shown = bool(fmt.get_offset())
        except Exception:  # noqa: BLE001  (any doubt: let matplotlib place the title)
            shown = True
        if shown:
            ax._autotitlepos = None  # matplotlib's own flag: None = automatic


# Vertical time marks (--mark): one style a mark, in order; drawn above the data.
MARK_STYLES = (dict(color="C3", ls="--"), dict(color="C2", ls="-."), dict(color="C4", ls=":"),
               dict(color="C1", ls="--"), dict(color="C5", ls="-."), dict(color="C6", ls=":"))


def mark_style(k):
    return MARK_STYLES[k % len(MARK_STYLES)]


def visible_marks(runs, marks):
    """The marks inside the time span of the runs (an axvline outside would stretch the
    axis), each with its style index."""
    if not marks:
        return []
    lo = min(float(np.nanmin(r["t"])) for r in runs)
    hi = max(float(np.nanmax(r["t"])) for r in runs)
    return [(k, t, label) for k, (t, label) in enumerate(marks) if lo <= t <= hi]


def draw_marks(ax, marks):
    for k, t, _ in marks:
        ax.axvline(t, lw=1.0, alpha=0.9, zorder=6, **mark_style(k))


def mark_handles(marks):
    return [Line2D([], [], lw=1.0, label=f"{label}, {t:g} s", **mark_style(k))
            for k, t, label in marks]


def mark_legend(ax, marks):
    """The marks' legend, in its own panel (the last time panel of a figure)."""
    if marks:
        ax.legend(handles=mark_handles(marks), fontsize=7, loc="best")


def flat_limits(ax, series):
    """A constant series (a joint at rest, the prismatic joint in a zoom) would be drawn
    at the scale of its rounding noise with an offset label: give it a readable span."""
    finite = [s[np.isfinite(s)] for s in series]
    finite = [s for s in finite if s.size]
    if not finite:
        return
    lo = min(float(s.min()) for s in finite)
    hi = max(float(s.max()) for s in finite)
    scale = max(abs(lo), abs(hi))
    if hi - lo < 1e-9 * max(scale, 1.0):
        pad = max(0.05 * scale, 1e-6)
        ax.set_ylim(lo - pad, hi + pad)


def draw_fig1(runs, title, vector, marks=None):
    """marks: [(t, label), ...] drawn as vertical lines on the time panels (d)-(f)."""
    marks = visible_marks(runs, marks)
    fig = new_figure(FIG1_SIZE, "fig1")
    gs = fig.add_gridspec(2, 3)
    ax_a = fig.add_subplot(gs[0, 0], projection="3d")
    ax_b = fig.add_subplot(gs[0, 1])
    ax_c = fig.add_subplot(gs[0, 2])
    ax_e = [fig.add_subplot(gs[1, 0])]
    ax_e += [fig.add_subplot(gs[1, j], sharex=ax_e[0]) for j in (1, 2)]
    many = len(runs) > 1
    first = runs[0]

    # (a) end point in the base frame
    if all(first.has(c) for c in ("x_des", "y_des", "z_des")):
        ax_a.plot(*thin_path(first["x_des"], first["y_des"], first["z_des"]), "k--", lw=0.8,
                  zorder=5, label="desired" + (f" ({first.label})" if many else ""))
    for k, r in enumerate(runs):
        ax_a.plot(*thin_path(r["x"], r["y"], r["z"]), color=colours(k), lw=1.0,
                  alpha=0.85 if many else 1, label=r.label if many else "actual",
                  **line_kw(r.n, vector))
    i0 = np.flatnonzero(np.isfinite(first["x"]))
    if i0.size:
        i0 = i0[0]
        ax_a.scatter([first["x"][i0]], [first["y"][i0]], [first["z"][i0]], color="k", s=12,
                     depthshade=False, label="start")
    ax_a.set_xlabel("x (m)", labelpad=1)
    ax_a.set_ylabel("y (m)", labelpad=1)
    ax_a.set_zlabel("z (m)", labelpad=1)
    ax_a.tick_params(labelsize=7, pad=0)
    for axis in (ax_a.xaxis, ax_a.yaxis, ax_a.zaxis):
        axis.set_major_locator(MaxNLocator(5))
    ax_a.set_box_aspect(None, zoom=0.85)  # keep the z label inside the panel
    ax_a.legend(fontsize=7, loc="upper left")
    panel_title(ax_a, "(a) trajectory of end point O3")

    # (b), (c) O1 and O2 in the overhead camera's image
    for ax, mark, what in ((ax_b, "1", "(b) O1 (elbow axis) in the image"),
                           (ax_c, "2", "(c) O2 (prismatic axis) in the image")):
        ci, cj = "I" + mark, "J" + mark
        if first.has(ci + "_des") and first.has(cj + "_des"):
            ax.plot(*thin_path(first[ci + "_des"], first[cj + "_des"]), "k--", lw=0.8,
                    zorder=5, label="desired" + (f" ({first.label})" if many else ""))
        for k, r in enumerate(runs):
            ax.plot(*thin_path(r[ci], r[cj]), color=colours(k), lw=1.0,
                    alpha=0.85 if many else 1, label=r.label if many else "actual",
                    **line_kw(r.n, vector))
        ok = np.flatnonzero(np.isfinite(first[ci]) & np.isfinite(first[cj]))
        if ok.size:
            ax.plot(first[ci][ok[0]], first[cj][ok[0]], "ko", ms=3.5, label="start")
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_xlabel("I (px)")
        ax.set_ylabel("J (px)")
        ax.grid(True, lw=0.3, alpha=0.6)
        ax.legend(fontsize=7, loc="best")
        panel_title(ax, what)

    # (d)-(f) joint displacement errors
    for j, ax in enumerate(ax_e, start=1):
        scale, yunit = (1000.0, "mm") if j == 3 else (1.0, "rad")
        for k, r in enumerate(runs):
            c = colours(k)
            ax.plot(*envelope(r["t"], r[f"e{j}"] * scale), color=c, lw=1.1,
                    alpha=0.85 if many else 1, zorder=3, **line_kw(r.n, vector))
            if r.has(f"e_true{j}"):  # on top, thin and light, else the e band hides it
                ax.plot(*envelope(r["t"], r[f"e_true{j}"] * scale), color=true_colour(k, many),
                        lw=0.7, zorder=4, **line_kw(r.n, vector))
        ax.axhline(0.0, color="0.5", lw=0.5, zorder=1)
        draw_marks(ax, marks)
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"e{j} ({yunit})")
        ax.grid(True, lw=0.3, alpha=0.6)
        panel_title(ax, f"({'def'[j - 1]}) joint {j} displacement error")
    style = [Line2D([], [], color="C0" if not many else "0.2", lw=1.1,
                    label="e (image space, what the PD sees)")]
    if any(r.has(f"e_true{j}") for r in runs for j in (1, 2, 3)):
        style.append(Line2D([], [], color=true_colour(0, many) if not many else "0.65",
                            lw=0.7, label="e_true = q_des - q (true error)"))
    ax_e[0].legend(handles=(run_handles(runs) if many else []) + style, fontsize=7, loc="best")
    mark_legend(ax_e[2], marks)
    fig.suptitle(title + ": trajectories and joint displacement errors", fontsize=12)
    return fig


def run_handles(runs):
    return [Line2D([], [], color=colours(k), lw=2, label=r.label) for k, r in enumerate(runs)]


def robust_limits(ax, series):
    """Clip the y range to the 0.1-99.9 % quantiles; say so in the panel if it clips."""
    allv = np.concatenate([s[np.isfinite(s)] for s in series]) if series else np.array([])
    if allv.size < 10:
        return
    lo, hi = np.quantile(allv, [0.001, 0.999])
    vmin, vmax = allv.min(), allv.max()
    pad = 0.08 * (hi - lo if hi > lo else max(abs(hi), 1e-12))
    lo, hi = lo - pad, hi + pad
    if vmin >= lo and vmax <= hi:
        return
    ax.set_ylim(lo, hi)
    ax.text(0.99, 0.02, f"clipped: range {vmin:.4g} .. {vmax:.4g}", transform=ax.transAxes,
            ha="right", va="bottom", fontsize=7, color="0.3")


def draw_fig2(runs, title, vector, robust, marks=None):
    """marks: [(t, label), ...] drawn as vertical lines on every panel."""
    marks = visible_marks(runs, marks)
    fig = new_figure(FIG2_SIZE, "fig2")
    axes = fig.subplots(3, 3, sharex=True)
    many = len(runs) > 1
    first = runs[0]
    rows = (("qd", "velocity", "qd_des"), ("qdd", "acceleration", None),
            ("tau", "torque", None))
    letters = "abcdefghi"
    any_dist = any_sat = any_des = False
    for row, (kind, word, desired) in enumerate(rows):
        for j in (1, 2, 3):
            ax = axes[row, j - 1]
            shown = []
            if desired and first.has(f"{desired}{j}"):
                ax.plot(*envelope(first["t"], first[f"{desired}{j}"]), "k--", lw=0.8, zorder=4)
                any_des = True
            for k, r in enumerate(runs):
                c = colours(k)
                y = r[f"{kind}{j}"]
                shown.append(y)
                ax.plot(*envelope(r["t"], y), color=c, lw=0.9, alpha=0.85 if many else 1,
                        zorder=3, **line_kw(r.n, vector))
                if kind == "tau":
                    d = r.cols.get(f"tau_dist{j}")
                    if d is not None and np.nanmax(np.abs(d), initial=0.0) > 0:
                        ax.plot(*envelope(r["t"], d), color=c if many else "C3", lw=0.8,
                                ls=":", zorder=5, **line_kw(r.n, vector))
                        shown.append(d)
                        any_dist = True
                    s = r.cols.get(f"sat{j}")
                    if s is not None and np.nanmax(s, initial=0.0) > 0.5:
                        ts, ss = envelope(r["t"], s)
                        ax.fill_between(ts, 0, 1, where=ss > 0.5, step="post",
                                        transform=ax.get_xaxis_transform(),
                                        color=c if many else "C3", alpha=0.12, lw=0, zorder=1)
                        any_sat = True
            ax.grid(True, lw=0.3, alpha=0.6)
            name = {"qd": "qd", "qdd": "qdd", "tau": "tau"}[kind]
            u = unit(kind, j)
            if kind == "tau" and j == 3:
                word_j = "force"
            else:
                word_j = word
            ax.set_ylabel(f"{name}{j} ({u})")
            panel_title(ax, f"({letters[row * 3 + j - 1]}) joint {j} {word_j}")
            if robust:
                robust_limits(ax, shown)
            else:
                flat_limits(ax, shown + ([first[f"{desired}{j}"]] if desired and first.has(f"{desired}{j}") else []))
            draw_marks(ax, marks)
            if row == 2:
                ax.set_xlabel("t (s)")
    style = []
    if any_des:
        style.append(Line2D([], [], color="k", ls="--", lw=0.8,
                            label="desired" + (f" ({first.label})" if many else "")))
    if any_dist:
        style.append(Line2D([], [], color="0.2" if many else "C3", ls=":", lw=0.8,
                            label="disturbance tau_dist"))
    if any_sat:
        style.append(Patch(color="0.2" if many else "C3", alpha=0.2, label="torque saturated"))
    runs_or_actual = (run_handles(runs) if many
                      else [Line2D([], [], color="C0", lw=0.9, label="actual")])
    axes[0, 0].legend(handles=runs_or_actual + style, fontsize=7, loc="best")
    mark_legend(axes[2, 2], marks)
    if any_dist or any_sat:
        axes[2, 0].legend(handles=[h for h in style if not h.get_label().startswith("desired")],
                          fontsize=7, loc="best")
    fig.suptitle(title + ": joint velocities, accelerations and torques/forces", fontsize=12)
    return fig


IMAGE_ERRORS_SIZE = (12.0, 6.0)


def draw_image_errors(runs, title, vector, marks=None):
    """Thesis Figs 5.8-2/5.9-2: the coordinate errors of O1 and O2 in the overhead image,
    actual minus desired, in px, a 2x2 grid (I1, J1 / I2, J2). Several runs overlaid.
    marks: [(t, label), ...] drawn as vertical lines on every panel."""
    marks = visible_marks(runs, marks)
    fig = new_figure(IMAGE_ERRORS_SIZE, "image_errors")
    axes = fig.subplots(2, 2, sharex=True)
    many = len(runs) > 1
    panels = (("I", "1", "(a) O1: I1 - I1_des"), ("J", "1", "(b) O1: J1 - J1_des"),
              ("I", "2", "(c) O2: I2 - I2_des"), ("J", "2", "(d) O2: J2 - J2_des"))
    for ax, (c, m, what) in zip(axes.flat, panels):
        for k, r in enumerate(runs):
            d = r[c + m] - r[c + m + "_des"]
            ax.plot(*envelope(r["t"], d), color=colours(k), lw=0.9, alpha=0.8 if many else 1,
                    zorder=3 + (len(runs) - k), drawstyle="steps-post",
                    **line_kw(r.n, vector))
        ax.axhline(0.0, color="0.5", lw=0.5, zorder=1)
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        draw_marks(ax, marks)
        ax.grid(True, lw=0.3, alpha=0.6)
        ax.set_ylabel(f"{c}{m} - {c}{m}_des (px)")
        panel_title(ax, what)
    for ax in axes[1]:
        ax.set_xlabel("t (s)")
    if many:
        axes[0, 0].legend(handles=run_handles(runs), fontsize=7, loc="best")
    mark_legend(axes[1, 1], marks)
    fig.suptitle(title + ": image coordinate errors of O1 and O2 (actual - desired)",
                 fontsize=12)
    return fig


# ----------------------------------------------------------------------------- output

def output_paths(args, runs):
    if args.out:
        out = args.out
    elif len(runs) == 1:
        out = os.path.splitext(runs[0].path)[0] + ".png"
    else:
        out = os.path.splitext(runs[0].path)[0] + "_compare.png"
    root, ext = os.path.splitext(out)
    if not ext:
        ext = ".png"
        out = root + ext
    fmt = ext[1:].lower()
    supported = Figure().canvas.get_supported_filetypes()
    if fmt not in supported:
        raise InputError(f"{out}: unsupported image format '{ext}' "
                         f"(use one of {', '.join('.' + s for s in sorted(supported))})")
    paths = [out] + ([] if args.no_dynamics else [root + "_dynamics" + ext])
    if args.image_errors:
        paths.append(root + "_image_errors" + ext)
    inputs = {os.path.realpath(r.path) for r in runs}
    inputs |= {os.path.realpath(os.path.splitext(r.path)[0] + ".json") for r in runs}
    for p in paths:
        if os.path.realpath(p) in inputs:
            raise InputError(f"{p}: output would overwrite an input file")
        d = os.path.dirname(os.path.abspath(p))
        if not os.path.isdir(d):
            raise OutputError(f"{p}: folder {d} does not exist")
    return paths, fmt


def save_all(figs_and_paths, fmt):
    """Render every figure to a temporary file beside its target, then rename them all."""
    temps = []
    try:
        for fig, path in figs_and_paths:
            d = os.path.dirname(os.path.abspath(path))
            base = os.path.basename(path)
            try:
                fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=".tmp", dir=d)
            except OSError as exc:
                raise OutputError(f"{path}: cannot write: {exc.strerror or exc}")
            temps.append(tmp)
            restore_title_positions(fig)
            try:
                with os.fdopen(fd, "wb") as f:
                    fig.savefig(f, format=fmt, dpi=DPI)
                    f.flush()
                    os.fsync(f.fileno())
            except OSError as exc:
                raise OutputError(f"{path}: cannot write: {exc.strerror or exc}")
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        for (fig, path), tmp in zip(figs_and_paths, temps):
            try:
                os.replace(tmp, path)
            except OSError as exc:
                raise OutputError(f"{path}: cannot write: {exc.strerror or exc}")
        temps = []
    finally:
        for tmp in temps:
            try:
                os.unlink(tmp)
            except OSError:
                pass


# ----------------------------------------------------------------------------- main

class Parser(argparse.ArgumentParser):
    def error(self, message):
        """One line on stderr and exit code 2 (argparse would print the usage first)."""
        self.exit(2, f"{PROG}: error: {message} (see --help)\n")


def build_parser():
    p = Parser(
        prog=PROG,
        description="Plot one vservo-sim run (thesis Figs 5.2-1 and 5.2-2) or overlay "
                    "several runs on the same panels.",
        epilog="Examples: scripts/plot_run.py runs/traj1.csv   |   scripts/plot_run.py "
               "runs/a.csv runs/b.csv --labels 'dt 0.1 ms' 'dt 0.08 ms' -o /tmp/cmp.png",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("csv", nargs="+", metavar="RUN.csv",
                   help="CSV written by vservo-sim (its .json sidecar is read if present); "
                        "two or more: comparison mode")
    p.add_argument("-o", "--out", metavar="OUT.png",
                   help="figure 1 file; figure 2 goes to OUT_dynamics.png (default: the CSV "
                        "path with .png; with several CSVs the first one's with _compare.png)")
    p.add_argument("--labels", nargs="+", metavar="LABEL",
                   help="legend labels, one per CSV (default: scenario names, or file stems "
                        "if those are equal)")
    p.add_argument("--time", type=parse_time, metavar="T0:T1",
                   help="time window in s, either end optional (e.g. 0.5:3, 2:, :1)")
    p.add_argument("--no-dynamics", action="store_true", help="skip figure 2")
    p.add_argument("--robust-y", action="store_true",
                   help="clip the dynamics panels' y range to the 0.1-99.9%% quantiles")
    p.add_argument("--image-errors", action="store_true",
                   help="also draw the O1/O2 image coordinate errors (I - I_des, J - J_des, "
                        "px) to OUT_image_errors.png (thesis Figs 5.8-2, 5.9-2)")
    p.add_argument("--mark", type=parse_mark, action="append", metavar="T:LABEL",
                   help="vertical line at t = T s on every time panel, LABEL in the legend "
                        "(repeatable), e.g. --mark '1.5:joint 2 sensor fails'")
    p.add_argument("--dpi", type=dpi_value, metavar="N",
                   help=f"resolution of raster outputs (default {DPI})")
    p.add_argument("--full-resolution", action="store_true",
                   help="draw every row (no min/max decimation of long runs)")
    return p


def parse_mark(text):
    """T or T:LABEL -> (T, LABEL)."""
    t, _, label = text.partition(":")
    try:
        value = float(t)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}': expected T:LABEL with T a time in s, "
                                         "e.g. '1.5:sensor fails'")
    if not np.isfinite(value):
        raise argparse.ArgumentTypeError(f"'{text}': the time must be finite")
    return value, label.strip() or f"t = {value:g} s"


def dpi_value(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}': expected a whole number")
    if not 10 <= value <= 1200:
        raise argparse.ArgumentTypeError(f"'{text}': expected 10 .. 1200")
    return value


def fail(msg, code):
    sys.stderr.write(f"{PROG}: error: {msg}\n")
    return code


def main(argv=None):
    global DPI, BUCKETS, PATH_POINTS
    mpl_env.require(PROG)
    args = build_parser().parse_args(argv)
    if args.dpi:
        DPI = args.dpi
    if args.full_resolution:
        BUCKETS = PATH_POINTS = None
    if args.labels is not None and len(args.labels) != len(args.csv):
        return fail(f"--labels: {len(args.labels)} labels for {len(args.csv)} CSV files", 2)
    try:
        runs = [Run(path) for path in args.csv]
        required = (REQUIRED_FIG1 + ([] if args.no_dynamics else REQUIRED_FIG2)
                    + (REQUIRED_IMAGE_ERRORS if args.image_errors else []))
        for r in runs:
            check_columns(r, required)
            if args.time:
                r.window(*args.time)
        for r, label in zip(runs, args.labels or default_labels(runs)):
            r.label = label
        paths, fmt = output_paths(args, runs)

        descs = list(dict.fromkeys(r.describe() for r in runs))
        if len(runs) == 1:
            title = descs[0]
        elif len(descs) == 1:
            title = f"{descs[0]}, {len(runs)} runs compared"
        else:
            title = " vs ".join(descs)
        if args.time:
            t0, t1 = args.time
            title += f", t in [{fmt_t(t0)}, {'inf' if t1 is None else f'{t1:g}'}] s"
        vector = fmt in ("pdf", "svg", "svgz", "eps", "ps")

        marks = args.mark or []
        figs = [(draw_fig1(runs, title, vector, marks), paths[0])]
        if not args.no_dynamics:
            figs.append((draw_fig2(runs, title, vector, args.robust_y, marks), paths[1]))
        if args.image_errors:
            figs.append((draw_image_errors(runs, title, vector, marks), paths[-1]))
        save_all(figs, fmt)
    except InputError as exc:
        return fail(str(exc), 2)
    except OutputError as exc:
        return fail(str(exc), 1)
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted, nothing written\n")
        return 130
    print("wrote " + " and ".join(paths))
    return 0


if __name__ == "__main__":
    sys.exit(main())
