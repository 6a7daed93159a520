#!/usr/bin/python3
"""Plot visual-servo runs of vservo-sim (IBVS, PBVS, 2.5D): a wrapper over vservo.plot.vs.

Usage:
    scripts/plot_vs.py RUN.csv [-o OUT.png]
    scripts/plot_vs.py A.csv B.csv [C.csv ...] --compare [-o OUT.png] [--labels L1 L2 ...]
                       [--x t|iteration]

One run (vs_panels): a 2 x 3 grid, as Corke's Robotics Toolbox and ViSP's tutorials draw it:
    (a) the scene points in the servo camera's image (px, from CAM_POINT_u/_v as delivered),
        start (circle), end (square), goal (star: IBVS's desired features sd_* converted
        with the intrinsics, u = fx x + cx; PBVS's and 2.5D's the scene points projected at
        controller.goal), the image border
    (b) the camera's true path in 3-D with the target's points placed in the world (the
        first row's camera pose composed with initial.camera_to_target), start and goal
    (c) |e| (e_norm) on a log scale, the stop threshold and the convergence time
    (d) the feature errors e_* (e) the commanded velocity v_* (f) angular velocity w_*
        against t (the twist in the camera frame)
--compare (vs_compare; one run or several): one colour a run, |e| and the image error
|s - s*| (px) on a log scale against t (or the control update: --x iteration), the image
paths, the camera paths in the target's frame. Several runs need --compare.

The geometry (intrinsics, scene, poses) comes from each run's JSON sidecar (RUN.json beside
RUN.csv), which must be there.

Options:
    -o, --out OUT.png   output (the extension picks the format); default: the first CSV's
                        path with .png (one run) or _compare.png (--compare)
    --compare           overlay the runs
    --labels L1 ...     legend labels, one per CSV (default: the scenario names)
    --x t|iteration     the abscissa of --compare's |e| panels (default t)
    --dpi N             resolution of raster outputs (default 110)
    --title TEXT        figure title

Exit codes: 0 done; 1 cannot write the output; 2 bad input (missing file, missing column or
sidecar, not a visual-servo run, bad option): one line on stderr naming the file, nothing
written; 130 interrupted. The figure is written under a temporary name and renamed when
complete. Needs numpy and matplotlib (Debian: python3-matplotlib); without them it says so in
one line and exits 2. Importing the module has no side effect.
"""

import os
import sys

import mpl_env

PROG = "plot_vs.py"
DPI = 110


def build_parser():
    p = mpl_env.parser(PROG, description=__doc__)
    p.add_argument("csv", nargs="+", metavar="RUN.csv", help="visual-servo runs (CSV + .json)")
    p.add_argument("-o", "--out", metavar="OUT.png", help="output file")
    p.add_argument("--compare", action="store_true", help="overlay the runs")
    p.add_argument("--labels", nargs="+", metavar="LABEL", help="one legend label per CSV")
    p.add_argument("--title", help="figure title")
    p.add_argument("--x", choices=("t", "iteration"), default="t",
                   help="abscissa of --compare's |e| panels")
    p.add_argument("--dpi", type=mpl_env.whole_number(10, 1200), metavar="N",
                   help=f"resolution (default {DPI})")
    return p


def main(argv=None):
    mpl_env.require(PROG)
    args = build_parser().parse_args(argv)
    vp = mpl_env.plot(PROG)
    vp.options.dpi = args.dpi or DPI
    if len(args.csv) > 1 and not args.compare:
        return mpl_env.fail(PROG, f"{len(args.csv)} runs: add --compare to overlay them (the "
                            "panels are of one run)", 2)
    if args.labels is not None and len(args.labels) != len(args.csv):
        return mpl_env.fail(PROG, f"--labels: {len(args.labels)} labels for {len(args.csv)} "
                            "CSV files", 2)
    out = args.out or (os.path.splitext(args.csv[0])[0]
                       + ("_compare.png" if args.compare else ".png"))
    ext = os.path.splitext(out)[1].lstrip(".").lower() or "png"
    inputs = {os.path.realpath(p) for c in args.csv
              for p in (c, os.path.splitext(c)[0] + ".json")}
    if os.path.realpath(out) in inputs:
        return mpl_env.fail(PROG, f"{out}: output would overwrite an input file", 2)
    from matplotlib.figure import Figure
    if ext not in Figure().canvas.get_supported_filetypes():
        return mpl_env.fail(PROG, f"{out}: unsupported image format '.{ext}'", 2)

    def work():
        runs = [vp.Run(c) for c in args.csv]
        for r in runs:
            if not r.meta:
                raise vp.InputError(f"{os.path.splitext(r.path)[0]}.json: missing or "
                                    "unreadable sidecar (the camera's intrinsics and the "
                                    "scene come from it)")
        if args.compare:
            fig = vp.vs_compare(runs, labels=args.labels, x=args.x, title=args.title)
        else:
            fig = vp.vs_panels(runs[0], label=(args.labels or [None])[0], title=args.title)
        vp.save_all([(fig, out)], ext)
        print(f"wrote {out}")
        return 0

    return mpl_env.guarded(PROG, work, {vp.InputError: 2, vp.OutputError: 1})


if __name__ == "__main__":
    sys.exit(main())
