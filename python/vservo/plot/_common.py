"""What the figures share: the options, the runs as columns of numbers (read from a CSV, a
DataFrame or a vservo.Result), decimation for drawing, marks, panel titles, and writing
figures under temporary names. Importing it has no side effect (no backend is chosen: the
figures are matplotlib.figure.Figure objects, drawn by whatever canvas saves or shows them).
"""
import contextlib
import csv
import io
import json
import os
import re
import tempfile

import numpy as np
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure as _MplFigure
from matplotlib.lines import Line2D


class Options:
    """Resolution, decimation, layout and font sizes of every figure of vservo.plot; change
    them on `vservo.plot.options` (e.g. options.dpi = 150, options.buckets = None)."""

    def __init__(self):
        self.dpi = 110           # raster outputs (savefig), and the figures' own dpi
        self.dense = 20000       # points above which lines are rasterised in vector outputs
        self.buckets = 1000      # time buckets of the min/max decimation of time series (None: all)
        self.path_points = 4000  # at most this many points of a path (3-D and image paths; None: all)
        self.layout = "constrained"  # None: fixed margins (about twice as fast, for batches)
        # font sizes (points): panel titles, axis labels, tick labels, legends, notes, figure titles
        self.title = 10.5
        self.label = 10
        self.tick = 9
        self.legend = 8.5
        self.note = 8
        self.suptitle = 12


options = Options()


class Figure(_MplFigure):
    """A matplotlib Figure that shows itself in Jupyter (IPython asks for _repr_png_): no
    pyplot, no backend chosen, nothing registered anywhere."""

    def _repr_png_(self):
        buf = io.BytesIO()
        self.savefig(buf, format="png")
        return buf.getvalue()

class InputError(ValueError):
    """Bad input (a missing column, a bad option): the scripts' exit code 2."""


@contextlib.contextmanager
def reading(path, directory="is a directory"):
    """A file's reading errors as the scripts' one-line InputError, naming the file."""
    try:
        yield
    except FileNotFoundError:
        raise InputError(f"{path}: no such file")
    except IsADirectoryError:
        raise InputError(f"{path}: {directory}")
    except UnicodeDecodeError:
        raise InputError(f"{path}: not a text CSV file")
    except (OSError, csv.Error) as exc:
        raise InputError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}")


class OutputError(Exception):
    """Cannot write: exit code 1."""


class Run:
    """One run as columns of float arrays (`cols`), its sidecar (`meta`, or None) and a legend
    `label`: read from a CSV (Run(path)), or made from a DataFrame or a vservo.Result
    (Run.of(data))."""

    def __init__(self, path, columns=None):
        """columns: read only these (those the file has; faster on long runs)."""
        self.path = path
        self.cols = read_csv(path, columns)
        self.n = len(self.cols["t"]) if "t" in self.cols else 0
        self.meta = read_sidecar(path)
        self.label = None
        self.units = {c["name"]: c.get("unit", "") for c in (self.meta or {}).get("columns", [])
                      if isinstance(c, dict) and "name" in c}

    @classmethod
    def of(cls, data, label=None):
        """A Run from a path (str or os.PathLike: the CSV and its sidecar), a vservo.Result
        (its trace, metrics and parameters), a pandas DataFrame (attrs["units"] read when
        there), a dict of arrays, or a Run (returned as it is, its label set if given)."""
        if isinstance(data, Run):
            run = data
        elif isinstance(data, (str, os.PathLike)):
            run = cls(os.fspath(data))
        else:
            run = cls.__new__(cls)
            frame, meta = data, None
            if hasattr(data, "trace") and hasattr(data, "metrics"):  # a vservo.Result
                frame = data.trace
                meta = dict(data.sidecar) if getattr(data, "sidecar", None) else {}
                meta.setdefault("scenario", getattr(data, "name", None))
                meta.setdefault("metrics", data.metrics)
                meta.setdefault("parameters", getattr(data, "parameters", {}))
            units = dict(getattr(frame, "attrs", {}).get("units", {}))
            try:
                cols = {str(k): np.asarray(frame[k], dtype=float) for k in frame.keys()}
            except (TypeError, ValueError) as exc:
                raise InputError(f"not a run's columns of numbers ({exc})") from None
            for k, v in cols.items():
                if v.ndim != 1:
                    raise InputError(f"column '{k}': not one value per row")
                if not np.isfinite(v).all():  # inf (a diverged run) would break autoscaling
                    v = v.copy()
                    v[~np.isfinite(v)] = np.nan
                    cols[k] = v
            run.path = getattr(data, "path", None) or (meta or {}).get("csv") or "(in memory)"
            run.cols, run.meta, run.units, run.label = cols, meta, units, None
            run.n = len(cols["t"]) if "t" in cols else 0
        if label is not None:
            run.label = label
        return run

    @property
    def parameters(self):
        p = (self.meta or {}).get("parameters")
        return p if isinstance(p, dict) else {}

    def param(self, key):
        """A resolved parameter by key path ("controller.kp.0"), None when absent."""
        node = self.parameters
        for part in key.split("."):
            if isinstance(node, list) and part.lstrip("-").isdigit() and -len(node) <= int(part) < len(node):
                node = node[int(part)]
            elif isinstance(node, dict) and part in node:
                node = node[part]
            else:
                return None
        return node

    def has(self, name):
        return name in self.cols

    def __getitem__(self, name):
        return self.cols[name]

    @property
    def stem(self):
        return os.path.splitext(os.path.basename(str(self.path)))[0]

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
            text = os.path.basename(str(self.path))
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
    with reading(path, "is a directory, not a CSV file"), \
            open(path, "r", encoding="utf-8", newline="") as f:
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


def grid_figure(n, width, height):
    """A figure for n panels, at most 3 a row, each width x height inches: (fig, rows, cols)."""
    ncols = min(n, 3)
    nrows = -(-n // ncols)
    fig = Figure(figsize=(width * ncols, height * nrows + 0.5), dpi=options.dpi, layout="constrained")
    return fig, nrows, ncols


def holds_data(run, name):
    """Whether the run has column `name` with a finite value other than 0: a column the law
    does not use is all zeros (today's joint errors of a visual servo) or all NaN."""
    if not run.has(name):
        return False
    v = run[name]
    return bool(np.any(np.isfinite(v) & (v != 0)))


def kind_of(run):
    """What a run holds, from its columns: "thesis" (the SCARA's overhead image I1, J1, ...),
    "skill" (Hager's stereo skills: task_*), "grasp" (Koch's phases: phase, estimate_error),
    "servo" (a classical visual servo: sd_* or iteration and gain, with the twist v_x ...),
    "joints" (joint errors e1.. that hold data), else None."""
    names = run.cols
    if all(run.has(c) for c in ("I1", "J1", "I2", "J2")):
        return "thesis"
    if any(c.startswith("task_") for c in names):
        return "skill"
    if run.has("phase") and run.has("estimate_error"):
        return "grasp"
    if run.has("v_x") and (any(c.startswith("sd_") for c in names)
                           or (run.has("iteration") and run.has("gain"))):
        return "servo"
    if any(re.fullmatch(r"e\d+", c) and holds_data(run, c) for c in names):
        return "joints"
    return None


def run_name(run):
    """The CSV's path, else (in memory) the scenario's name, for one-line messages."""
    return run.path if run.path != "(in memory)" else (run.scenario or run.path)


def check_columns(run, names):
    for name in names:
        if not run.has(name):
            raise InputError(f"{run.path}: missing column '{name}'")


def default_labels(runs):
    """The scenario names when they differ; else the parameters that differ between the runs
    (a sweep's axis values: "controller.kp.0 = 2000"), when at most three do; else the file
    stems, the paths, or "run 1", "run 2", ..."""
    names = [r.scenario for r in runs]
    if all(names) and len(set(names)) == len(names):
        return names
    by_params = parameter_labels(runs)
    if by_params:
        return by_params
    for texts in ([r.stem for r in runs], [str(r.path) for r in runs]):
        if len(set(texts)) == len(texts) and "(in memory)" not in texts:
            return texts
    return [f"run {k + 1}" for k in range(len(runs))]


def flat_parameters(tree, prefix=""):
    """{"controller.kp.0": 4000.0, ...}: every leaf of a resolved parameter tree by key path."""
    out = {}
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.update(flat_parameters(v, f"{prefix}{k}."))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            out.update(flat_parameters(v, f"{prefix}{i}."))
    else:
        out[prefix[:-1]] = tree
    return out


IGNORED_PARAMETERS = ("output.", "name", "description")


def value_text(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def parameter_labels(runs, keys=None, most=3):
    """Labels "key = value, ..." from the runs' parameters: of `keys` (key paths, e.g. a
    sweep's axes), or of the keys whose values differ between the runs when at most `most`
    do. None when the runs have no parameters or too many differ."""
    flats = [flat_parameters(r.parameters) for r in runs]
    if keys is None:
        if len(runs) < 2 or not all(flats):
            return None
        every = sorted(set().union(*flats))
        keys = [k for k in every if not k.startswith(IGNORED_PARAMETERS)
                and len({repr(f.get(k)) for f in flats}) > 1]
        if not keys or len(keys) > most:
            return None
    elif isinstance(keys, str):
        keys = [keys]
    labels = [", ".join(f"{k} = {value_text(f[k]) if k in f else '?'}" for k in keys)
              for f in flats]
    return labels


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
    return {"rasterized": True} if (vector and n > options.dense) else {}


def envelope(t, y, buckets=None):
    """Min/max decimation of a time series for drawing: the samples are cut into `buckets`
    equal runs and each run is replaced by its minimum and its maximum sample, in time
    order, so a one-sample spike survives. Short series are returned as they are.
    buckets: default options.buckets; None (or options.buckets None) draws every sample."""
    if buckets is None:
        buckets = options.buckets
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
        max_points = options.path_points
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


def panel_title(ax, text):
    # y fixed: matplotlib's automatic title position (which lifts a title above ticks on
    # top or an offset label) measures every tick label once more at each draw, 15 % of the
    # rendering time; these panels have neither, and the offset labels are checked below
    ax.set_title(text, fontsize=options.title, loc="left", y=1.0)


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
        ax.legend(handles=mark_handles(marks), fontsize=options.legend, loc="best")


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
            ha="right", va="bottom", fontsize=options.note, color="0.3")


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
                    fig.savefig(f, format=fmt, dpi=options.dpi)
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



def as_runs(data, labels=None, label_keys=None):
    """One run or several (a list) as a list of new Runs (the caller's are left alone) with
    labels: `labels` (one per run), or the values of the parameters `label_keys` (a key path
    or a list of them), else default_labels."""
    many = list(data) if isinstance(data, (list, tuple)) else [data]
    if not many:
        raise InputError("no run to plot")
    runs = [copy_run(Run.of(d)) for d in many]
    if labels is not None:
        labels = [labels] if isinstance(labels, str) else list(labels)
        if len(labels) != len(runs):
            raise InputError(f"{len(labels)} labels for {len(runs)} runs")
    elif label_keys is not None:
        labels = parameter_labels(runs, label_keys)
    for r, lab in zip(runs, labels or default_labels(runs)):
        r.label = str(lab)
    return runs


def copy_run(run):
    new = Run.__new__(Run)
    new.__dict__.update(run.__dict__)
    return new
