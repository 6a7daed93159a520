"""Figures of a sweep's summary (vservo.sweep's DataFrame or DIR/summary.csv): a heat map of a
metric over two axes, a metric against one axis (mean over the seeds with spread bands, one
line per value of a group axis), a histogram over the runs (a Monte Carlo). scripts/
plot_sweep.py draws them.
"""
import csv
import difflib
import json
import math
import os
import re
import tempfile

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.ticker import NullFormatter

from ._common import Figure, InputError, OutputError, options, reading


def cell_text(v):
    """A summary value as the CSV writes it: integers without a decimal point."""
    if isinstance(v, float) and v.is_integer():
        return str(int(v))
    if isinstance(v, float):
        return repr(v)
    return str(v)


METRICS = {
    "max_abs_e": ("max |e| (image)", "e"),
    "rms_e": ("RMS e (image)", "e"),
    "max_abs_e_true": ("max |e_true|", "e"),
    "max_abs_e_true_after": ("max |e_true|, t >= transient", "e"),
    "peak_abs_tau": ("peak |tau|", "tau"),
    "peak_abs_tau_after": ("peak |tau|, t >= transient", "tau"),
    "fault_detected_at": ("fault detected at", "s"),
    "settling_time": ("settling time", "s"),
    "saturated_time": ("saturated time", "s"),
}


# The visual servo's metrics (metrics.servo of a run's sidecar, columns of a sweep summary)
SERVO_METRICS = {
    "converged": "converged (fraction of runs)",
    "iterations": "control updates",
    "converged_at": "converged at [s]",
    "e_norm_initial": "initial |e|",
    "e_norm_final": "final |e|",
    "image_path": "image path, all points [px]",
    "camera_path": "camera path [m]",
    "min_margin": "least margin to the image border [px]",
    "position_error": "final position error [m]",
    "rotation_error": "final rotation error [rad]",
    "failed": "failed (fraction of runs)",
}


JOINT_UNITS = {"e": ("rad", "rad", "m"), "tau": ("N m", "N m", "N"), "s": ("s", "s", "s")}


def metric_label(col):
    """'max_abs_e_true_after2' -> 'max |e_true|, t >= transient, joint 2 [rad]'."""
    m = re.fullmatch(r"(.+?)([123])", col)
    if m and m.group(1) in METRICS:
        text, kind = METRICS[m.group(1)]
        j = int(m.group(2))
        return f"{text}, joint {j} [{JOINT_UNITS[kind][j - 1]}]"
    if col == "false_alarms":
        return "false alarms (per run)"
    if col == "diverged":
        return "diverged (fraction of runs)"
    if col == "steps":
        return "steps integrated"
    return SERVO_METRICS.get(col, col)


def key_label(key):
    """A sweep axis key path -> a short name with its unit."""
    m = re.fullmatch(r"controller\.(kp|kd)\.([012])", key)
    if m:
        j = int(m.group(2)) + 1
        if m.group(1) == "kp":
            return f"Kp{j} [{'N/m' if j == 3 else 'N m/rad'}]  ({key})"
        return f"Kd{j} [{'N s/m' if j == 3 else 'N m s/rad'}]  ({key})"
    m = re.fullmatch(r"errors\.disturbance\.amplitude\.([012])", key)
    if m:
        return f"disturbance A{int(m.group(1)) + 1} [{'N' if m.group(1) == '2' else 'N m'}]  ({key})"
    m = re.fullmatch(r"robot\.masses\.([012])", key)
    if m:
        return f"m{int(m.group(1)) + 1} [kg]  ({key})"
    fixed = {
        "simulation.step": "dt [s]  (simulation.step)",
        "simulation.duration": "duration [s]  (simulation.duration)",
        "simulation.integrator": "integrator",
        "controller.filter_time_constant": "tau_f [s]  (controller.filter_time_constant)",
        "cameras.overhead.pixel_size": "overhead pixel size [m/px]",
        "cameras.side.pixel_size": "side pixel size [m/px]",
        "trajectory.angular_velocity": "w [rad/s]  (trajectory.angular_velocity)",
        "trajectory.z_velocity": "v [m/s]  (trajectory.z_velocity)",
        "metrics.transient": "transient [s]  (metrics.transient)",
        "errors.link_length.redraw_period": "link error redraw period [s]",
        "seed": "seed",
        "controller.scheme": "scheme",
        "controller.depth_scale": "depth scale  (controller.depth_scale)",
        "controller.gain": "gain lambda [1/s]  (controller.gain)",
    }
    m = re.fullmatch(r"cameras\.(\w+)\.(noise\.sigma|error\.(fx|fy|cx|cy))", key)
    if m:
        what = {"noise.sigma": "image noise sigma", "error.fx": "focal length error fx",
                "error.fy": "focal length error fy", "error.cx": "principal point error cx",
                "error.cy": "principal point error cy"}[m.group(2)]
        return f"{what} [px]  ({key})"
    if re.fullmatch(r"\|cameras\.\w+\.error\.mount\.rotation\|", key):
        return f"mount rotation error [rad]  ({key[1:-1]}, its norm)"
    return fixed.get(key, key)


def digits_for(values):
    """Significant digits that tell the values apart: 3, more when they are close together
    relative to their size (a spread of 1e-5 on 0.0119 needs 5)."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size < 2:
        return 3
    spread = v.max() - v.min()
    size = np.abs(v).max()
    if spread <= 0 or size <= 0:
        return 3
    return int(min(8, max(3, math.ceil(math.log10(size / spread)) + 2)))


def fmt(v, digits=3):
    if v is None or not np.isfinite(v):
        return "-"
    return f"{v:.{digits}g}"


def span_note(values):
    """'values 72.27 .. 72.65 (0.52 % of the largest)': the autoscaled axis hides how small
    a difference is."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return ""
    d = digits_for(v)
    lo, hi = v.min(), v.max()
    if lo == hi:
        return f"all {fmt(lo, d)}"
    rel = (hi - lo) / max(abs(lo), abs(hi)) * 100
    return f"means {fmt(lo, d)} .. {fmt(hi, d)} ({rel:.2g} % of the largest)"


class Summary:
    """summary.csv as columns of strings, plus which are the sweep's axes: read from the file
    (or its folder), or made from the DataFrame vservo.sweep returns (Summary.of)."""

    @classmethod
    def of(cls, data):
        """A Summary from a path (summary.csv or its folder), a DataFrame (vservo.sweep's, or
        pandas.read_csv of a summary), or a Summary."""
        if isinstance(data, Summary):
            return data
        if isinstance(data, (str, os.PathLike)):
            return cls(os.fspath(data))
        s = cls.__new__(cls)
        s.path = data.attrs.get("path", "(in memory)") if hasattr(data, "attrs") else "(in memory)"
        s.header = [str(c) for c in data.columns]
        if not s.header or s.header[0] != "run" or "seed" not in s.header:
            raise InputError("not a sweep summary (the columns must start with 'run' and have "
                             "a 'seed' column)")
        s.axes = s.header[1:s.header.index("seed")]
        s.n = len(data)
        if s.n == 0:
            raise InputError("no runs in the summary")
        s.cols = {h: [cell_text(v) for v in data[h].tolist()] for h in s.header}
        s.manifest = data.attrs.get("manifest") if hasattr(data, "attrs") else None
        return s

    def __init__(self, path):
        if os.path.isdir(path):
            path = os.path.join(path, "summary.csv")
        self.path = path
        with reading(path), open(path, "r", encoding="utf-8", newline="") as f:
            rows = list(csv.reader(f))
        if not rows or not rows[0]:
            raise InputError(f"{path}: empty file (no header line)")
        self.header = [h.strip() for h in rows[0]]
        if self.header[0] != "run" or "seed" not in self.header:
            raise InputError(f"{path}: not a sweep summary (the header must start with 'run' "
                             "and have a 'seed' column)")
        dups = sorted({h for h in self.header if self.header.count(h) > 1})
        if dups:
            raise InputError(f"{path}: column '{dups[0]}' appears more than once (the same key "
                             "given as two axes?): cannot tell the values apart")
        self.axes = self.header[1:self.header.index("seed")]
        body = [r for r in rows[1:] if r]
        if not body:
            raise InputError(f"{path}: no runs after the header")
        for lineno, r in enumerate(rows[1:], start=2):
            if r and len(r) != len(self.header):
                raise InputError(f"{path}: line {lineno}: {len(r)} fields, the header has "
                                 f"{len(self.header)}")
        self.cols = {h: [r[i].strip() for r in body] for i, h in enumerate(self.header)}
        self.n = len(body)
        self.manifest = None
        try:
            with open(os.path.join(os.path.dirname(os.path.abspath(path)), "manifest.json"),
                      "r", encoding="utf-8") as f:
                m = json.load(f)
            self.manifest = m if isinstance(m, dict) else None
        except (OSError, ValueError):
            pass

    def require(self, name, what):
        if name not in self.cols:
            near = difflib.get_close_matches(name, self.header, n=1)
            hint = f" (did you mean '{near[0]}'?)" if near else ""
            raise InputError(f"{self.path}: {what} '{name}': no such column{hint}")

    def numbers(self, name):
        out = np.empty(self.n)
        for i, text in enumerate(self.cols[name]):
            try:
                out[i] = float(text)
            except ValueError:
                raise InputError(f"{self.path}: line {i + 2}, column '{name}': '{text}' is "
                                 "not a number")
        return out

    def keep(self, mask):
        self.cols = {k: [v for v, m in zip(vals, mask) if m] for k, vals in self.cols.items()}
        self.n = int(sum(mask))


def as_float(text):
    try:
        return float(text)
    except ValueError:
        return None


def ordered_values(texts):
    """Distinct values in plotting order: numeric order when all are numbers, else the order
    of first appearance (the sweep's own order)."""
    distinct = list(dict.fromkeys(texts))
    nums = [as_float(t) for t in distinct]
    if all(v is not None for v in nums):
        return [t for _, t in sorted(zip(nums, distinct))], True
    return distinct, False


def stats(v):
    v = v[np.isfinite(v)]
    if v.size == 0:
        return None
    p10, p50, p90 = np.percentile(v, [10, 50, 90])
    return {"n": v.size, "mean": v.mean(), "min": v.min(), "max": v.max(), "p10": p10,
            "p50": p50, "p90": p90, "std": v.std(ddof=1) if v.size > 1 else 0.0}


def draw_heatmap(ax, fig, s, x, y, metric, values):
    xs, _ = ordered_values(s.cols[x])
    ys, _ = ordered_values(s.cols[y])
    grid = np.full((len(ys), len(xs)), np.nan)
    counts = np.zeros((len(ys), len(xs)), dtype=int)
    for i, yv in enumerate(ys):
        for j, xv in enumerate(xs):
            sel = np.array([a == xv and b == yv for a, b in zip(s.cols[x], s.cols[y])])
            st = stats(values[sel])
            counts[i, j] = int(sel.sum())
            if st:
                grid[i, j] = st["mean"]
    finite = grid[np.isfinite(grid)]
    im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis",
                   vmin=finite.min() if finite.size else None,
                   vmax=finite.max() if finite.size else None)
    lo, hi = (finite.min(), finite.max()) if finite.size else (0, 1)
    digits = digits_for(finite)
    for i in range(len(ys)):
        for j in range(len(xs)):
            v = grid[i, j]
            if not np.isfinite(v):
                text, colour = ("diverged" if counts[i, j] else "no run"), "red"
            else:
                text = fmt(v, digits)
                frac = 0.5 if hi == lo else (v - lo) / (hi - lo)
                colour = "black" if frac > 0.6 else "white"
            ax.text(j, i, text, ha="center", va="center", color=colour, fontsize=9)
    ax.set_xticks(range(len(xs)), xs)
    ax.set_yticks(range(len(ys)), ys)
    ax.set_xlabel(key_label(x))
    ax.set_ylabel(key_label(y))
    cb = fig.colorbar(im, ax=ax)
    cb.set_label("mean " + metric_label(metric))
    n = counts.max()
    ax.set_title(metric_label(metric) + (f"\nmean over {n} runs per cell" if n > 1 else ""),
                 fontsize=options.title)


def draw_lines(ax, s, x, group, metric, values, log_x, log_y):
    xs, numeric = ordered_values(s.cols[x])
    groups = ordered_values(s.cols[group])[0] if group else [None]
    if log_x and not numeric:
        raise InputError(f"--log-x: '{x}' has values that are not numbers")
    pos = {v: (float(v) if numeric else k) for k, v in enumerate(xs)}
    if log_x and min(pos.values()) <= 0:
        raise InputError(f"--log-x: '{x}' has values <= 0")
    most = 0
    handles = []
    all_means = []
    for k, g in enumerate(groups):
        colour = f"C{k % 10}"
        marker = "osD^v<>ph*"[k % 10]
        style = ("-", "--", "-.", ":")[k % 4]
        px, mean, lo, hi, p10, p90 = [], [], [], [], [], []
        for xv in xs:
            sel = np.array([a == xv and (g is None or b == g)
                            for a, b in zip(s.cols[x], s.cols[group] if group else s.cols[x])])
            st = stats(values[sel])
            if st is None:
                continue
            most = max(most, st["n"])
            px.append(pos[xv])
            mean.append(st["mean"])
            lo.append(st["min"])
            hi.append(st["max"])
            p10.append(st["p10"])
            p90.append(st["p90"])
        if not px:
            continue
        ax.fill_between(px, lo, hi, color=colour, alpha=0.13, linewidth=0)
        ax.fill_between(px, p10, p90, color=colour, alpha=0.30, linewidth=0)
        all_means += mean
        # later groups drawn smaller and dashed: a group that coincides with another stays visible
        size = max(3.0, 7.0 - 2.0 * k)
        ax.plot(px, mean, linestyle=style, marker=marker, color=colour, markersize=size,
                linewidth=1.4, markerfacecolor="none" if k else colour)
        handles.append(Line2D([], [], color=colour, linestyle=style, marker=marker,
                              markersize=size, markerfacecolor="none" if k else colour,
                              label=(f"{g}" if g is not None else "mean")))
    if most > 1:
        handles += [Patch(color="0.5", alpha=0.3, label="10-90 %"),
                    Patch(color="0.5", alpha=0.13, label="min-max")]
    if log_x:
        ax.set_xscale("log")
    if log_y:
        ax.set_yscale("log")
    if numeric:
        vals = [pos[v] for v in xs]
        if len(vals) <= 12:
            ax.set_xticks(vals, xs)
            if log_x:
                ax.xaxis.set_minor_formatter(NullFormatter())
    else:
        ax.set_xticks(range(len(xs)), xs)
    ax.set_xlabel(key_label(x))
    ax.set_ylabel(metric_label(metric))
    ax.grid(True, alpha=0.3)
    title = metric_label(metric)
    title += f"\nmean of {most} runs per point" if most > 1 else "\none run per point"
    title += "; " + span_note(all_means)
    ax.set_title(title, fontsize=options.title)
    if handles and (group or most > 1):
        ax.legend(handles=handles, fontsize=options.legend, title=group, title_fontsize=options.legend)


def draw_histogram(ax, s, group, metric, values, bins):
    groups = ordered_values(s.cols[group])[0] if group else [None]
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        raise InputError(f"'{metric}': no finite values to plot")
    edges = np.histogram_bin_edges(finite, bins=bins or "auto")
    if len(edges) > 81 and not bins:
        edges = np.histogram_bin_edges(finite, bins=80)
    lines = []
    d = digits_for(finite)
    for k, g in enumerate(groups):
        colour = f"C{k % 10}"
        sel = np.ones(s.n, bool) if g is None else np.array([b == g for b in s.cols[group]])
        st = stats(values[sel])
        if st is None:
            continue
        v = values[sel]
        v = v[np.isfinite(v)]
        ax.hist(v, bins=edges, color=colour, alpha=0.55 if g is None else 0.9,
                histtype="stepfilled" if g is None else "step", linewidth=1.5,
                label=(f"{g}" if g is not None else None))
        ax.axvline(st["mean"], color="black" if g is None else colour, linewidth=1.8,
                   label=f"mean {fmt(st['mean'], d)}" + (f" ({g})" if g is not None else ""))
        if g is None:
            for q, style in (("p10", ":"), ("p50", "--"), ("p90", ":")):
                ax.axvline(st[q], color="C3", linestyle=style, linewidth=1.3,
                           label=f"{q[1:]} %: {fmt(st[q], d)}")
        lines.append(f"{'' if g is None else str(g) + ': '}n {st['n']}, mean {fmt(st['mean'], d)}, "
                     f"std {fmt(st['std'])}, min {fmt(st['min'], d)}, 10/50/90 % "
                     f"{fmt(st['p10'], d)} / {fmt(st['p50'], d)} / {fmt(st['p90'], d)}, "
                     f"max {fmt(st['max'], d)}")
    ax.set_xlabel(metric_label(metric))
    ax.set_ylabel("runs")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=options.legend)
    distinct = np.unique(finite).size
    note = "\n".join(lines)
    if distinct <= 5:
        note += f"\nonly {distinct} distinct value{'s' if distinct > 1 else ''} (pixel-quantised?)"
    ax.set_title(metric_label(metric) + "\n" + note, fontsize=options.note)


def safe(name):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name)


def save(fig, path):
    d = os.path.dirname(os.path.abspath(path))
    base = os.path.basename(path)
    ext = os.path.splitext(base)[1].lstrip(".").lower() or "png"
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{base}.", suffix=".tmp", dir=d)
    except OSError as exc:
        raise OutputError(f"{path}: cannot write: {exc.strerror or exc}")
    try:
        try:
            with os.fdopen(fd, "wb") as f:
                fig.savefig(f, format=ext, dpi=options.dpi)
                f.flush()
                os.fsync(f.fileno())
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
            os.replace(tmp, path)
            tmp = None
        except OSError as exc:
            raise OutputError(f"{path}: cannot write: {exc.strerror or exc}")
        except ValueError as exc:  # unknown format
            raise InputError(f"{path}: {exc}")
    finally:
        if tmp is not None:
            try:
                os.unlink(tmp)
            except OSError:
                pass



def _one_axes(ax, size):
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=size, dpi=options.dpi, layout="constrained")
    return fig, fig.add_subplot()


def _metric_values(s, metric):
    s.require(metric, "metric")
    v = s.numbers(metric)
    if metric != "diverged" and "diverged" in s.cols:
        v[s.numbers("diverged") > 0] = np.nan  # diverged runs are left out of the statistics
    v[~np.isfinite(v)] = np.nan
    return v


def sweep_heatmap(summary, x, y, metric, ax=None):
    """Heat map of `metric`'s mean over the seeds at each (x, y) grid point, each cell
    annotated ("diverged" in red when every run of it diverged). Returns the Figure (the
    one `ax` is on when given)."""
    s = Summary.of(summary)
    for name in (x, y):
        s.require(name, "axis")
    fig, ax = _one_axes(ax, (7.0, 5.6))
    draw_heatmap(ax, fig, s, x, y, metric, _metric_values(s, metric))
    return fig


def sweep_lines(summary, x, metric, group=None, log_x=False, log_y=False, ax=None):
    """`metric`'s mean over the seeds against axis `x`, with min-max and 10-90 % bands when
    there are several seeds, one line per value of `group`. Returns the Figure."""
    s = Summary.of(summary)
    for name in (x, group):
        if name:
            s.require(name, "axis")
    fig, ax = _one_axes(ax, (7.0, 5.0))
    draw_lines(ax, s, x, group, metric, _metric_values(s, metric), log_x, log_y)
    return fig


def sweep_histogram(summary, metric, group=None, bins=None, ax=None):
    """Histogram of `metric` over the runs (a Monte Carlo's seeds), mean and 10/50/90 %
    marked; one outlined histogram per value of `group`. Returns the Figure."""
    s = Summary.of(summary)
    if group:
        s.require(group, "group")
    fig, ax = _one_axes(ax, (7.0, 5.0))
    draw_histogram(ax, s, group, metric, _metric_values(s, metric), bins)
    return fig


def sweep_figure(summary, metrics, x=None, y=None, group=None, where=(), log_x=False,
                 log_y=False, bins=None, title=None, warn=None):
    """scripts/plot_sweep.py's figure: one panel per metric, a heat map (x and y), lines (x)
    or histograms (neither); where: [(key, value), ...] keeps only those rows; warn(text) is
    told about axes pooled with the seeds. Returns the Figure."""
    metrics = [metrics] if isinstance(metrics, str) else list(metrics)
    if y and not x:
        raise InputError("--y needs --x (a heat map has two axes)")
    if y and group:
        raise InputError("--group does not combine with a heat map (--x and --y); use "
                         "--where to pick one value")
    s = copy_summary(Summary.of(summary))
    for name, what in ((x, "--x"), (y, "--y"), (group, "--group")):
        if name:
            s.require(name, what)
    for m in metrics:
        s.require(m, "--metric")
        if m in s.axes or m in ("run", "seed"):
            raise InputError(f"--metric '{m}': is a sweep axis, not a metric")
    select_rows(s, where)
    used = {x, y, group} | {k for k, _ in where}
    for a in s.axes:
        if a not in used and len(set(s.cols[a])) > 1 and warn:
            warn(f"axis '{a}' takes {len(set(s.cols[a]))} values and is pooled with the seeds "
                 "(use --group or --where)")
    diverged = (s.numbers("diverged") > 0) if "diverged" in s.cols else np.zeros(s.n, bool)
    n = len(metrics)
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    w = {True: 6.4, False: 7.0}[bool(y)]
    fig = Figure(figsize=(w * ncols, 4.8 * nrows + 0.5), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax, m in zip(axes, metrics):
        values = _metric_values(s, m)
        if x and y:
            draw_heatmap(ax, fig, s, x, y, m, values)
        elif x:
            draw_lines(ax, s, x, group, m, values, log_x, log_y)
        else:
            draw_histogram(ax, s, group, m, values, bins)
    if not title:
        scen = (s.manifest or {}).get("scenario") or os.path.dirname(str(s.path))
        title = f"sweep of {scen}: {s.n} runs"
        if where:
            title += ", " + ", ".join(f"{k} = {v}" for k, v in where)
    nd = int(diverged.sum())
    if nd:
        title += f"  [{nd} diverged run{'s' if nd > 1 else ''} left out]"
    fig.suptitle(title, fontsize=options.suptitle - 1)
    return fig


def select_rows(s, where):
    """Keep (in s) only the rows whose column KEY holds VALUE, for each (KEY, VALUE) of
    where (a number matches its other spellings: 0.5 and 5e-1); returns s."""
    for k, v in where:
        s.require(k, "--where")
        v = cell_text(v) if not isinstance(v, str) else v
        fv = as_float(v)
        mask = [t == v or (fv is not None and as_float(t) == fv) for t in s.cols[k]]
        if not any(mask):
            raise InputError(f"--where {k}={v}: no run has that value (values: "
                             f"{', '.join(ordered_values(s.cols[k])[0][:10])})")
        s.keep(mask)
    return s


def copy_summary(s):
    new = Summary.__new__(Summary)
    new.__dict__.update(s.__dict__)
    return new


def default_name(metrics, x=None, y=None):
    """METRIC[+METRIC][_vs_X[_Y]].png, as plot_sweep.py names its output."""
    stem = "+".join(metrics)
    if x:
        stem += "_vs_" + x + (f"_{y}" if y else "")
    return safe(stem) + ".png"
