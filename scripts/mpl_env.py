"""The plotting scripts' check for numpy and matplotlib, made before they import them.

Importing this module does nothing. Each script's main() calls require(PROG) first, so
that without numpy or matplotlib it says so in one line and exits 2 (no traceback).
"""

import sys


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
