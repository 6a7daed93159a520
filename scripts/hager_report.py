#!/usr/bin/python3
"""Reproduce the experiments of Hager 1997 (stereo positioning skills) and write docs/hager1997.md.

Usage:
    /usr/bin/python3 scripts/hager_report.py [--sim PATH] [--runs DIR]
        [--doc docs/hager1997.md] [--figures docs/figures/hager] [--quick] [--jobs N]

Runs the sweeps of scenarios/hager/studies/ (E1 accuracy, E2 repeatability and calibration
levels, E3 and E4 gains and their underdamping thresholds, E5 calibration sensitivity, the
screwdriver, floppy and stacking tasks; `vservo-sim sweep`, the traces kept where the page
needs them) and one run of scenarios/hager/puma_point_to_point.yaml, every output into --runs;
then computes every number of the page from those folders and from vservo.analysis.hager
(the 2-D model of section IV-D), draws the figures (PNG) into --figures with
vservo.plot.hager and writes the page --doc in full: per experiment the paper's statement, the
simulated numbers, a computed verdict and a figure. The simulator is run with argument
vectors (no shell). --quick: every sweep sharded (every N-th run only), for a test.
scripts/reproduce_hager.sh runs this with the repository's paths.

Options:
    --sim PATH        the vservo-sim binary (default: build/vservo-sim of this checkout, else
                      vservo-sim on PATH)
    --runs DIR        the sweeps' folders and the PUMA run (default runs/hager; a sweep's
                      folder from an earlier report is replaced)
    --doc FILE        the page written (default docs/hager1997.md)
    --figures DIR     the PNGs (default docs/figures/hager)
    --quick           a few runs of each sweep (see above)
    --jobs N          parallel runs of a sweep (default 2)

Exit codes: 0 done; 1 a run failed, a file is missing or cannot be written (one line on
stderr); 2 bad command line, or numpy or matplotlib is not installed (one line on stderr);
130 interrupted. Importing the module has no side effect.
"""
import sys

import mpl_env

PROG = "hager_report.py"


def main(argv=None):
    return mpl_env.report_main(PROG, argv, __doc__, "hager1997", runs="runs/hager", doc="docs/hager1997.md",
                               figures="docs/figures/hager", quick_help="a few runs of each sweep",
                               jobs=2, jobs_flags=("-j", "--jobs"))


if __name__ == "__main__":
    sys.exit(main())
