#!/usr/bin/python3
"""Plot a vservo-sim sweep summary (DIR/summary.csv of `vservo-sim sweep` or `merge`): a
wrapper over vservo.plot.sweep_figure.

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

The drawing is the package's (vservo.plot.sweep_figure; sweep_heatmap, sweep_lines and
sweep_histogram draw one panel), from this checkout's python/ folder, put first on sys.path
by main() (scripts/mpl_env.py).

Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib); without them it
says so in one line and exits 2. Importing the module has no side effect.
"""

import argparse
import os
import sys

import mpl_env

PROG = "plot_sweep.py"
DPI = 110


def parse_where(text):
    if "=" not in text:
        raise argparse.ArgumentTypeError(f"'{text}': expected KEY=VALUE")
    k, v = text.split("=", 1)
    return k.strip(), v.strip()


def build_parser():
    p = mpl_env.parser(PROG, description=__doc__)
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
    p.add_argument("--bins", type=mpl_env.whole_number(1), metavar="N", help="histogram bins")
    p.add_argument("--title", help="figure title")
    return p



def main(argv=None):
    mpl_env.require(PROG)
    args = build_parser().parse_args(argv)
    vp = mpl_env.plot(PROG)
    from vservo.plot import sweep as S
    vp.options.dpi = DPI

    def work():
        s = S.Summary(args.summary)
        out = args.out or os.path.join(os.path.dirname(os.path.abspath(s.path)),
                                       S.default_name(args.metric, args.x, args.y))
        fig = S.sweep_figure(s, args.metric, x=args.x, y=args.y, group=args.group,
                             where=args.where, log_x=args.log_x, log_y=args.log_y,
                             bins=args.bins, title=args.title,
                             warn=lambda text: sys.stderr.write(f"{PROG}: warning: {text}\n"))
        S.save(fig, out)
        print(f"wrote {out}")
        return 0

    return mpl_env.guarded(PROG, work, {S.InputError: 2, S.OutputError: 1})


if __name__ == "__main__":
    sys.exit(main())
