"""Figures of vservo-sim runs and sweeps (matplotlib; Debian's python3-matplotlib).

Every function returns a matplotlib.figure.Figure: show it in a notebook (it displays
itself), or write it with fig.savefig("out.png") or vservo.plot.save(fig, "out.png") (under a
temporary name, renamed when complete). Importing the package chooses no backend, starts
nothing and changes no setting: the figures are made without pyplot.

A run is a vservo.Result (vservo.run, vservo.read_run), a trace DataFrame, or the path of a
CSV the CLI wrote (its JSON sidecar beside it); several runs are a list of them.

    panels(run)                  the kind's own panels, chosen from the run's columns: a SCARA
                                 run's thesis_panels, a visual servo's vs_panels, a stereo
                                 skill's hager.skill_panels, a grasp's koch.grasp_panels, else
                                 error_norm
    thesis_panels(run_or_runs, figure="trajectory" | "dynamics" | "image_errors")
                                 the thesis' Figs 5.2-1, 5.2-2, 5.8-2 of a SCARA run
    error_norm(runs)             on a log scale, the errors that hold data: |s - s*| per camera
                                 with a goal image (px), |e| per unit (joint errors not all
                                 zero), the law's e_norm, a grasp's estimate_error (m)
    image_plane(runs)            the features' paths in each camera's image: start, end, and
                                 the goal where the run has _u_des, _v_des
    overlay(runs, columns, difference=False, label_keys=None)
                                 any columns of several runs, one colour a run
    sweep_heatmap(summary, x, y, metric), sweep_lines(summary, x, metric, group=None),
    sweep_histogram(summary, metric), sweep_figure(summary, metrics, x=, y=, group=, where=)
                                 a sweep summary (vservo.sweep's DataFrame or DIR/summary.csv)
    vs_panels(run)               a visual servo (IBVS, PBVS, 2.5D): the points in the image with
                                 their goal, the feature errors, the camera twist, |e| (log), the
                                 camera's 3-D path with the target
    vs_compare(runs, x="t")      visual servos overlaid: |e| and the image error (px) on a log
                                 scale, the image paths, the camera paths in the target's frame
    vs_study(summary, x, metrics=("position_error", "converged_at"), group="controller.scheme")
                                 a sweep of visual servos: each metric against the swept key, one
                                 line per scheme (mean over the seeds, min-max band)
    hager.figure(map, region)    Hager 1997 IV-D (vservo.analysis.hager): min Re eig M over the
                                 vergence and baseline errors, the stable set of a rig; the
                                 panels alone: hager.eigen_map(ax, map), hager.stable_region(ax, ...)
    hager.skill_panels(run)      a stereo skill: |task_NAME| (m, log), e_norm (log), the screw,
                                 the tool's path in 3-D
    koch.grasp_panels(run)       a grasp: the paths and estimates in 3-D, the selection centre
                                 and the estimate error with the phases shaded, the descent;
                                 the panels alone (axes first, a run): koch.estimate_errors,
                                 trajectory_3d, centre_image, shade_phases, study, descent

A run a figure cannot draw (no column it needs holds data) raises InputError, one line naming
the plot that fits.
    save(fig, path)              write a figure, or figures with save_all([(fig, path), ...])
    options                      dpi, decimation (buckets, path_points), layout, font sizes

Long runs are drawn decimated (each of options.buckets time buckets by its minimum and
maximum, so a one-step spike stays visible); options.buckets = None draws every sample.
"""
import os

from . import hager, koch  # noqa: F401
from ._common import Figure, InputError, OutputError, Run, options, save_all  # noqa: F401
from .kinds import panels  # noqa: F401
from .servo import error_norm, image_features, image_plane, overlay  # noqa: F401
from .sweep import (Summary, sweep_figure, sweep_heatmap, sweep_histogram,  # noqa: F401
                    sweep_lines)
from .thesis import thesis_panels  # noqa: F401
from .vs import vs_compare, vs_panels, vs_study  # noqa: F401

__all__ = ["panels", "thesis_panels", "error_norm", "image_plane", "overlay", "sweep_heatmap",
           "sweep_lines", "sweep_histogram", "sweep_figure", "vs_panels", "vs_compare",
           "vs_study", "save", "save_all", "options",
           "Run", "Summary", "InputError", "OutputError"]


def save(fig, path, dpi=None):
    """Writes `fig` to `path` (the extension picks the format) under a temporary name beside
    it, renamed when complete: no half-written image under the final name."""
    ext = os.path.splitext(os.fspath(path))[1].lstrip(".").lower() or "png"
    old = options.dpi
    try:
        if dpi is not None:
            options.dpi = dpi
        save_all([(fig, os.fspath(path))], ext)
    finally:
        options.dpi = old
    return path
