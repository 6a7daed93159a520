"""The plotting scripts' shared start: numpy and matplotlib from Debian's python3.

The python3 first on PATH may be one without matplotlib (a pyenv, say); then the script is
run again under /usr/bin/python3, once. Without matplotlib anywhere: one line, exit 2.
"""

import os
import sys

SYSTEM_PYTHON = "/usr/bin/python3"


def ensure_matplotlib(prog, script):
    """Import numpy and matplotlib, or re-execute `script` under Debian's python3."""
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
    except ImportError as exc:
        here = os.path.realpath(sys.executable or "")
        if (os.path.exists(SYSTEM_PYTHON) and here != os.path.realpath(SYSTEM_PYTHON)
                and not os.environ.get("VSERVO_PLOT_REEXEC")):
            os.environ["VSERVO_PLOT_REEXEC"] = "1"
            os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON, os.path.abspath(script)] + sys.argv[1:])
        sys.stderr.write(f"{prog}: error: {exc.name or exc}: not importable; install Debian's "
                         "python3-matplotlib and run with /usr/bin/python3\n")
        sys.exit(2)
    import matplotlib
    matplotlib.use("Agg")
