"""The plotting scripts' set-up, made by their main() before they draw anything.

Importing this module does nothing. Each script's main() calls require(PROG) first, so
that without numpy or matplotlib it says so in one line and exits 2 (no traceback), then
plot(PROG) for the drawing code: the package vservo.plot of this checkout's python/ folder
(pure Python; the scripts need no build of the package's compiled part, and always draw with
the package of their own checkout, whatever else PYTHONPATH holds).
"""

import os
import sys

SOURCE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python")


def require(prog):
    """Exit 2 with one line on stderr when numpy or matplotlib cannot be imported."""
    try:
        import numpy  # noqa: F401
        import matplotlib.figure  # noqa: F401
        import mpl_toolkits.mplot3d  # noqa: F401
    except ImportError as exc:
        # Debian's python3-matplotlib brings python3-numpy along
        name = "numpy" if (exc.name or "").split(".")[0] == "numpy" else "matplotlib"
        sys.stderr.write(f"{prog}: error: {name} is not installed "
                         "(Debian: apt-get install python3-matplotlib)\n")
        sys.exit(2)


def plot(prog):
    """The package vservo.plot from SOURCE (put first on sys.path); exit 2 with one line
    when it is not there."""
    if SOURCE not in sys.path:
        sys.path.insert(0, SOURCE)
    try:
        import vservo.plot
    except ImportError as exc:
        sys.stderr.write(f"{prog}: error: cannot import vservo.plot from {SOURCE} ({exc})\n")
        sys.exit(2)
    return vservo.plot


def parser(prog, **kwargs):
    """The script's argparse parser (description: its docstring as written, no usage line,
    unless kwargs say otherwise) whose command-line errors are one line on stderr, exit 2
    (argparse would print the usage first)."""
    import argparse

    class Parser(argparse.ArgumentParser):
        def error(self, message):
            self.exit(2, f"{prog}: error: {message} (see --help)\n")

    options = dict(usage=argparse.SUPPRESS, formatter_class=argparse.RawDescriptionHelpFormatter)
    options.update(kwargs)
    return Parser(prog=prog, **options)


def whole_number(low, high=None):
    """An argparse type: a whole number from low (to high)."""
    import argparse

    def convert(text):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"'{text}': expected a whole number")
        if value < low or (high is not None and value > high):
            raise argparse.ArgumentTypeError(f"'{text}': expected "
                                             + (f"{low} .. {high}" if high is not None
                                                else f">= {low}"))
        return value

    return convert


def fail(prog, message, code):
    """One line on stderr; returns the exit code."""
    sys.stderr.write(f"{prog}: error: {message}\n")
    return code


def guarded(prog, work, errors, interrupted="interrupted, nothing written"):
    """work()'s exit code; an exception of `errors` ({class: exit code}) is one line on
    stderr and its code, an interrupt (Ctrl-C) one line and 130."""
    try:
        return work()
    except tuple(errors) as exc:
        return fail(prog, exc, next(c for k, c in errors.items() if isinstance(exc, k)))
    except KeyboardInterrupt:
        sys.stderr.write(f"{prog}: {interrupted}\n")
        return 130


def report_main(prog, argv, description, module, runs, doc, figures, quick_help, jobs, jobs_flags):
    """The command line of a report script (scripts/*_report.py): --sim, --runs, --doc,
    --figures, --quick, the jobs flag; runs vservo.report.MODULE.make with the checkout's top
    folder and prints what it wrote. Exit codes as the scripts' docstrings say."""
    import shutil

    top = os.path.dirname(SOURCE)
    require(prog)
    p = parser(prog, description=description)
    p.add_argument("--sim", metavar="PATH", help="the vservo-sim binary")
    p.add_argument("--runs", metavar="DIR", default=runs, help="runs folder")
    p.add_argument("--doc", metavar="FILE", default=doc, help="page written")
    p.add_argument("--figures", metavar="DIR", default=figures, help="PNG folder")
    p.add_argument("--quick", action="store_true", help=quick_help)
    p.add_argument(*jobs_flags, dest="jobs", metavar="N", type=whole_number(1), default=jobs,
                   help="parallel runs of a sweep")
    args = p.parse_args(argv)
    # --sim, else this checkout's build/vservo-sim, else vservo-sim on PATH
    sim = args.sim
    if not sim:
        built = os.path.join(top, "build", "vservo-sim")
        sim = built if os.access(built, os.X_OK) else shutil.which("vservo-sim")
    if not sim:
        return fail(prog, "no simulator: build it (scripts/setup.sh) or give --sim PATH", 1)
    plot(prog)  # this checkout's python/ first on sys.path
    import importlib

    report = importlib.import_module("vservo.report." + module)

    def work():
        n, count = report.make(top, sim, args.runs, args.doc, args.figures, args.quick, args.jobs)
        print(f"{prog}: {count} runs in {args.runs}, {n} figures in {args.figures}; wrote "
              f"{args.doc}")
        return 0

    return guarded(prog, work, {report.ReportError: 1}, "interrupted")
