#!/usr/bin/python3
"""Plot a vservo-sim sweep summary (DIR/summary.csv of `vservo-sim sweep` or `merge`).

Usage:
    scripts/plot_sweep.py DIR/summary.csv --x KEY --y KEY --metric COLUMN [-o OUT.png]
    scripts/plot_sweep.py DIR/summary.csv --x KEY --metric COLUMN [--group KEY] [--log-x]
    scripts/plot_sweep.py DIR/summary.csv --metric COLUMN [--group KEY] [--bins N]

Three kinds of figure, chosen by the axes given:
    --x and --y   heat map of the metric's mean over the seeds of each (x, y) point, every
                  cell annotated with its value
    --x only      the metric's mean over seeds against x (a line with markers), with two
                  spread bands per x: min-max (light) and 10-90 % (darker); one line per
                  value of --group (e.g. --group simulation.integrator)
    neither       histogram of the metric over all runs (e.g. the max errors of a noise
                  Monte Carlo), with the mean and the 10/50/90 % percentiles marked; one
                  outlined histogram per --group value if given

KEY is a summary column: a sweep axis (its key path, e.g. controller.kp.0, simulation.step)
or `seed`. COLUMN is a metric column: max_abs_e1..3, rms_e1..3, max_abs_e_true1..3,
max_abs_e_true_after1..3, settling_time1..3, peak_abs_tau1..3, peak_abs_tau_after1..3,
saturated_time1..3, fault_detected_at1..3, false_alarms,
diverged, steps. --metric may be repeated: one panel per metric in the same figure.
Units come from the metric name: errors (e) rad for joints 1-2 and m for joint 3, tau N m
for joints 1-2 and N for joint 3, times s.

Sweep axes that vary but are neither --x, --y nor --group are pooled with the seeds (a
warning says so); --where KEY=VALUE (repeatable) keeps only the rows with that value.
Diverged runs (diverged = 1) are left out of the statistics; the figure says how many.

Options:
    -o, --out OUT.png   output (the extension picks the format); default: beside the
                        summary, METRIC[_vs_X[_Y]].png
    --log-x             logarithmic x axis (line plot); for a heat map: nothing (cells are
                        equally spaced anyway)
    --log-y             logarithmic metric axis (line plot, histogram counts stay linear)
    --bins N            histogram bins (default: numpy's 'auto')
    --title TEXT        figure title (default: from DIR/manifest.json)

Exit codes: 0 done; 1 cannot write the output; 2 bad input (missing file, missing column,
not a sweep summary, bad option): one line on stderr, nothing written; 130 interrupted.
The figure is written under a temporary name beside the output and renamed when complete.

Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib); without them it
says so in one line and exits 2. Importing the module has no side effect.
"""

import argparse
import csv
import difflib
import json
import math
import os
import re
import sys
import tempfile

import mpl_env

PROG = "plot_sweep.py"
try:  # main() checks them first (mpl_env.require): importing works without them
    import numpy as np
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch
    from matplotlib.lines import Line2D
    from matplotlib.ticker import NullFormatter
except ImportError:
    pass

DPI = 110


class InputError(Exception):
    """Bad input: exit code 2."""


class OutputError(Exception):
    """Cannot write: exit code 1."""


# ----------------------------------------------------------------------------- names, units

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
    return col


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
    }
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


# ----------------------------------------------------------------------------- input

class Summary:
    """summary.csv as columns of strings, plus which are the sweep's axes."""

    def __init__(self, path):
        if os.path.isdir(path):
            path = os.path.join(path, "summary.csv")
        self.path = path
        try:
            with open(path, "r", encoding="utf-8", newline="") as f:
                rows = list(csv.reader(f))
        except FileNotFoundError:
            raise InputError(f"{path}: no such file")
        except IsADirectoryError:
            raise InputError(f"{path}: is a directory")
        except UnicodeDecodeError:
            raise InputError(f"{path}: not a text CSV file")
        except (OSError, csv.Error) as exc:
            raise InputError(f"{path}: cannot read: {getattr(exc, 'strerror', None) or exc}")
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


# ----------------------------------------------------------------------------- drawing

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
                 fontsize=10)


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
    ax.set_title(title, fontsize=10)
    if handles and (group or most > 1):
        ax.legend(handles=handles, fontsize=8, title=group, title_fontsize=8)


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
    ax.legend(fontsize=8)
    distinct = np.unique(finite).size
    note = "\n".join(lines)
    if distinct <= 5:
        note += f"\nonly {distinct} distinct value{'s' if distinct > 1 else ''} (pixel-quantised?)"
    ax.set_title(metric_label(metric) + "\n" + note, fontsize=8)


# ----------------------------------------------------------------------------- main

def parse_where(text):
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"'{text}': expected KEY=VALUE")
    k, v = text.split("=", 1)
    return k.strip(), v.strip()


def positive_int(text):
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}': expected a whole number")
    if value < 1:
        raise argparse.ArgumentTypeError(f"'{text}': expected >= 1")
    return value


class Parser(argparse.ArgumentParser):
    def error(self, message):
        """One line on stderr and exit code 2 (argparse would print the usage first)."""
        self.exit(2, f"{PROG}: error: {message} (see --help)\n")


def build_parser():
    p = Parser(prog=PROG, description=__doc__, usage=argparse.SUPPRESS,
               formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("summary", metavar="DIR/summary.csv", help="sweep summary (or its folder)")
    p.add_argument("--x", metavar="KEY", help="column along x (a sweep axis)")
    p.add_argument("--y", metavar="KEY", help="column along y: heat map (needs --x)")
    p.add_argument("--metric", metavar="COLUMN", action="append", required=True,
                   help="metric column to plot (repeatable: one panel each)")
    p.add_argument("--group", metavar="KEY", help="one line (histogram) per value of KEY")
    p.add_argument("--where", metavar="KEY=VALUE", action="append", type=parse_where,
                   default=[], help="keep only rows with KEY == VALUE (repeatable)")
    p.add_argument("-o", "--out", metavar="OUT.png", help="output file")
    p.add_argument("--log-x", action="store_true", help="logarithmic x axis")
    p.add_argument("--log-y", action="store_true", help="logarithmic metric axis (line plot)")
    p.add_argument("--bins", type=positive_int, metavar="N", help="histogram bins")
    p.add_argument("--title", help="figure title")
    return p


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
                fig.savefig(f, format=ext, dpi=DPI)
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


def main(argv=None):
    mpl_env.require(PROG)
    args = build_parser().parse_args(argv)
    try:
        if args.y and not args.x:
            raise InputError("--y needs --x (a heat map has two axes)")
        if args.y and args.group:
            raise InputError("--group does not combine with a heat map (--x and --y); use "
                             "--where to pick one value")
        s = Summary(args.summary)
        for name, what in ((args.x, "--x"), (args.y, "--y"), (args.group, "--group")):
            if name:
                s.require(name, what)
        for m in args.metric:
            s.require(m, "--metric")
            if m in s.axes or m in ("run", "seed"):
                raise InputError(f"--metric '{m}': is a sweep axis, not a metric")
        for k, v in args.where:
            s.require(k, "--where")
            fv = as_float(v)
            mask = [t == v or (fv is not None and as_float(t) == fv) for t in s.cols[k]]
            if not any(mask):
                raise InputError(f"--where {k}={v}: no run has that value (values: "
                                 f"{', '.join(ordered_values(s.cols[k])[0][:10])})")
            s.keep(mask)
        used = {args.x, args.y, args.group} | {k for k, _ in args.where}
        for a in s.axes:
            if a not in used and len(set(s.cols[a])) > 1:
                sys.stderr.write(f"{PROG}: warning: axis '{a}' takes {len(set(s.cols[a]))} "
                                 "values and is pooled with the seeds (use --group or "
                                 "--where)\n")

        diverged = (s.numbers("diverged") > 0) if "diverged" in s.cols else np.zeros(s.n, bool)
        data = {}
        for m in args.metric:
            v = s.numbers(m)
            if m != "diverged":
                v[diverged] = np.nan
            v[~np.isfinite(v)] = np.nan
            data[m] = v

        if args.out:
            out = args.out
        else:
            stem = "+".join(args.metric)
            if args.x:
                stem += "_vs_" + args.x + (f"_{args.y}" if args.y else "")
            out = os.path.join(os.path.dirname(os.path.abspath(s.path)), safe(stem) + ".png")

        n = len(args.metric)
        ncols = min(n, 3)
        nrows = math.ceil(n / ncols)
        w = {True: 6.4, False: 7.0}[bool(args.y)]
        fig = Figure(figsize=(w * ncols, 4.8 * nrows + 0.5), layout="constrained")
        axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
        for ax in axes[n:]:
            ax.set_visible(False)
        for ax, m in zip(axes, args.metric):
            if args.x and args.y:
                draw_heatmap(ax, fig, s, args.x, args.y, m, data[m])
            elif args.x:
                draw_lines(ax, s, args.x, args.group, m, data[m], args.log_x, args.log_y)
            else:
                draw_histogram(ax, s, args.group, m, data[m], args.bins)

        if args.title:
            title = args.title
        else:
            scen = (s.manifest or {}).get("scenario") or os.path.dirname(s.path)
            title = f"sweep of {scen}: {s.n} runs"
            if args.where:
                title += ", " + ", ".join(f"{k} = {v}" for k, v in args.where)
        nd = int(diverged.sum())
        if nd:
            title += f"  [{nd} diverged run{'s' if nd > 1 else ''} left out]"
        fig.suptitle(title, fontsize=11)
        save(fig, out)
    except InputError as exc:
        sys.stderr.write(f"{PROG}: error: {exc}\n")
        return 2
    except OutputError as exc:
        sys.stderr.write(f"{PROG}: error: {exc}\n")
        return 1
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted, nothing written\n")
        return 130
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
