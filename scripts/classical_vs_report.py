#!/usr/bin/python3
"""Run the classical visual-servo scenarios and studies and write docs/classical-vs.md.

Usage:
    /usr/bin/python3 scripts/classical_vs_report.py [--sim PATH] [--runs DIR]
        [--doc docs/classical-vs.md] [--figures docs/figures/vs] [--quick] [--jobs N]

Runs the canonical example (Chaumette & Hutchinson, ViSP's tutorial-ibvs-4pts) with the three
schemes, IBVS, PBVS and 2.5D, on the free-flying camera and through the PUMA 560's dynamics
(scenarios/vs/*_4points.yaml: six runs, `vservo-sim run`), and the five error studies of
scenarios/vs/studies/ (image noise, depth scale, focal length, principal point, mount
rotation: `vservo-sim sweep`), every run into --runs; then draws the figures (PNG, the thesis
report's resolution) into --figures with vservo.plot.vs and writes the page --doc in full:
the canonical example's tables (iterations, time, image and camera path lengths, least margin
to the image border, final pose error) and comparisons, each scheme's panels, one table and
one figure per error source, and after each a paragraph computed from the numbers.
The simulator is run with argument vectors (no shell). --quick: the kinematic scenarios and
one study (focal length) with two values only, for a test.

Options:
    --sim PATH        the vservo-sim binary (default: build/vservo-sim of this checkout, else
                      vservo-sim on PATH)
    --runs DIR        the runs and the sweeps' folders (default runs/classical_vs; a sweep's
                      folder from an earlier report is replaced)
    --doc FILE        the page written (default docs/classical-vs.md)
    --figures DIR     the PNGs (default docs/figures/vs)
    --quick           fewer runs (see above)
    --jobs N          parallel runs of a sweep (default 1: the machine is shared)

Exit codes: 0 done; 1 a run failed, a file is missing or cannot be written (one line on
stderr); 2 bad command line, or numpy or matplotlib is not installed (one line on stderr);
130 interrupted. Importing the module has no side effect.
"""
import sys

import mpl_env

PROG = "classical_vs_report.py"


def main(argv=None):
    return mpl_env.report_main(PROG, argv, __doc__, "classical_vs", runs="runs/classical_vs", doc="docs/classical-vs.md",
                               figures="docs/figures/vs", quick_help="kinematic runs and one short study",
                               jobs=1, jobs_flags=("--jobs",))


if __name__ == "__main__":
    sys.exit(main())
