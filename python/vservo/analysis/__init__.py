"""Analyses of the servo loops beside the simulator: closed-form and numerical results of the
papers the scenarios reproduce, to compare the runs with.

    hager   Hager 1997, section IV-D: the planar stereo rig's stability under vergence and
            baseline errors, and the damping of the sampled, delayed loop

Importing it computes, draws and writes nothing (numpy only, no matplotlib).
"""
from . import hager  # noqa: F401

__all__ = ["hager"]
