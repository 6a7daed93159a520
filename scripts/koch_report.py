#!/usr/bin/python3
"""Reproduce the experiments of Koch 2010 (extended visual servoing for grasping) and write
docs/koch2010.md.

Usage:
    /usr/bin/python3 scripts/koch_report.py [--sim PATH] [--runs DIR]
        [--doc docs/koch2010.md] [--figures docs/figures/koch] [--quick] [--jobs N]

Runs Koch's 20 trials (scenarios/koch/trials.yaml: with the default error model, the traces
kept, and noise-free), the error-source studies of scenarios/koch/studies/ (pixel noise,
tracker drift, encoder noise, calibration, the sideways baseline, the excitation, inverse
kinematics against the Jacobian) and single runs of scenarios/koch/grasp.yaml, recovery.yaml
and the failure scenarios of scenarios/koch/failures/ (`vservo-sim sweep` and `run`), every
output into --runs; then computes every number of the page from those outputs, draws the
figures (PNG) into --figures with vservo.plot.koch and writes the page --doc in full: the
simulated Tables 4.1-4.2 next to Koch's, the batch's summary, the noise-free batch, the
estimate's refinement, the recovery, the failure modes, the error sources, the guarded
descent, with computed verdicts. The simulator is run with argument vectors (no shell).
--quick: every study sharded (every 10th run only), for a test. scripts/reproduce_koch.sh
runs this with the repository's paths.

Options:
    --sim PATH        the vservo-sim binary (default: build/vservo-sim of this checkout, else
                      vservo-sim on PATH)
    --runs DIR        the sweeps' folders and the single runs (default runs/koch; a sweep's
                      folder from an earlier report is replaced)
    --doc FILE        the page written (default docs/koch2010.md)
    --figures DIR     the PNGs (default docs/figures/koch)
    --quick           a few runs of each study (see above)
    --jobs N          parallel runs of a sweep (default 2)

Exit codes: 0 done; 1 a run failed, a file is missing or cannot be written (one line on
stderr); 2 bad command line, or numpy or matplotlib is not installed (one line on stderr);
130 interrupted. Importing the module has no side effect.
"""
import sys

import mpl_env

PROG = "koch_report.py"


def main(argv=None):
    return mpl_env.report_main(PROG, argv, __doc__, "koch2010", runs="runs/koch",
                               doc="docs/koch2010.md", figures="docs/figures/koch",
                               quick_help="a few runs of each study", jobs=2,
                               jobs_flags=("-j", "--jobs"))


if __name__ == "__main__":
    sys.exit(main())
