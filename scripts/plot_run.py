#!/usr/bin/python3
"""Plot vservo-sim runs as the figures of W. Tang's 2001 thesis (a wrapper over vservo.plot).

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
the labels (default: the scenario names from the JSON sidecars; when they are the same, the
parameters that differ between the runs, e.g. "controller.kp.0 = 2000" for a sweep's kept
traces, when at most three do; else the file stems). Panels (a)-(c) show the first run's
desired trajectory and every run's actual one. Default OUT: the first CSV's path with _compare.png.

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

The drawing is the package's: vservo.plot.thesis_panels (and vservo.plot.error_norm,
image_plane, overlay for any robot), from this checkout's python/ folder, put first on
sys.path by main() (scripts/mpl_env.py); the package needs no build for it.

Exit codes: 0 done; 1 cannot write the output; 2 bad input (missing file, missing column,
unparsable CSV, bad option): one line on stderr naming the file and the column, nothing
written; 130 interrupted. Each figure is written under a temporary name in the output's
folder and renamed when complete, so no truncated image is left under the final name.

Needs numpy and matplotlib (Debian: python3-numpy, python3-matplotlib); without them it
says so in one line and exits 2. Importing the module has no side effect.
"""

import argparse
import math
import os
import sys

import mpl_env

PROG = "plot_run.py"
DPI = 110  # default resolution of raster outputs (--dpi)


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


def fmt_t(value):
    return "-inf" if value is None else f"{value:g}"


def parse_mark(text):
    """T or T:LABEL -> (T, LABEL)."""
    t, _, label = text.partition(":")
    try:
        value = float(t)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}': expected T:LABEL with T a time in s, "
                                         "e.g. '1.5:sensor fails'")
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"'{text}': the time must be finite")
    return value, label.strip() or f"t = {value:g} s"


def build_parser():
    p = mpl_env.parser(
        PROG, usage=None,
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
                   help="legend labels, one per CSV (default: scenario names, else the "
                        "parameters that differ, else file stems)")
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
    p.add_argument("--dpi", type=mpl_env.whole_number(10, 1200), metavar="N",
                   help=f"resolution of raster outputs (default {DPI})")
    p.add_argument("--full-resolution", action="store_true",
                   help="draw every row (no min/max decimation of long runs)")
    return p


def output_paths(args, runs, C):
    """The output files (figure 1, then 2 and the image errors when asked) and their format;
    C is vservo.plot._common (its InputError, OutputError)."""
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
    from matplotlib.figure import Figure
    supported = Figure().canvas.get_supported_filetypes()
    if fmt not in supported:
        raise C.InputError(f"{out}: unsupported image format '{ext}' "
                           f"(use one of {', '.join('.' + s for s in sorted(supported))})")
    paths = [out] + ([] if args.no_dynamics else [root + "_dynamics" + ext])
    if args.image_errors:
        paths.append(root + "_image_errors" + ext)
    inputs = {os.path.realpath(r.path) for r in runs}
    inputs |= {os.path.realpath(os.path.splitext(r.path)[0] + ".json") for r in runs}
    for p in paths:
        if os.path.realpath(p) in inputs:
            raise C.InputError(f"{p}: output would overwrite an input file")
        d = os.path.dirname(os.path.abspath(p))
        if not os.path.isdir(d):
            raise C.OutputError(f"{p}: folder {d} does not exist")
    return paths, fmt


def main(argv=None):
    mpl_env.require(PROG)
    args = build_parser().parse_args(argv)
    vp = mpl_env.plot(PROG)
    from vservo.plot import _common as C
    from vservo.plot import thesis as T
    vp.options.dpi = args.dpi or DPI
    if args.full_resolution:
        vp.options.buckets = vp.options.path_points = None
    if args.labels is not None and len(args.labels) != len(args.csv):
        return mpl_env.fail(PROG, f"--labels: {len(args.labels)} labels for {len(args.csv)} "
                            "CSV files", 2)

    def work():
        runs = [C.Run(path) for path in args.csv]
        required = (T.REQUIRED_FIG1 + ([] if args.no_dynamics else T.REQUIRED_FIG2)
                    + (T.REQUIRED_IMAGE_ERRORS if args.image_errors else []))
        for r in runs:
            C.check_columns(r, required)
            if args.time:
                r.window(*args.time)
        for r, label in zip(runs, args.labels or C.default_labels(runs)):
            r.label = label
        paths, fmt = output_paths(args, runs, C)

        title = T.title_of(runs)
        if args.time:
            t0, t1 = args.time
            title += f", t in [{fmt_t(t0)}, {'inf' if t1 is None else f'{t1:g}'}] s"
        vector = fmt in ("pdf", "svg", "svgz", "eps", "ps")

        marks = args.mark or []
        figs = [(T.draw_fig1(runs, title, vector, marks), paths[0])]
        if not args.no_dynamics:
            figs.append((T.draw_fig2(runs, title, vector, args.robust_y, marks), paths[1]))
        if args.image_errors:
            figs.append((T.draw_image_errors(runs, title, vector, marks), paths[-1]))
        C.save_all(figs, fmt)
        print("wrote " + " and ".join(paths))
        return 0

    return mpl_env.guarded(PROG, work, {C.InputError: 2, C.OutputError: 1})


if __name__ == "__main__":
    sys.exit(main())
