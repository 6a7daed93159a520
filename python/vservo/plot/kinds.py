"""panels(run): the figure of a run's own kind, chosen from the columns the run holds (not
from its scenario's name), so a trace of any law gets panels that have data."""
from . import hager, koch
from ._common import InputError, as_runs, kind_of, run_name
from .servo import error_norm
from .thesis import thesis_panels
from .vs import vs_panels

DRAW = {"thesis": thesis_panels, "servo": vs_panels, "skill": hager.skill_panels,
        "grasp": koch.grasp_panels}


def panels(run, title=None):
    """The kind's own panels of a run (a vservo.Result, a DataFrame or a CSV path): the
    thesis SCARA (I1, J1, ... columns): thesis_panels; a visual servo (sd_* or iteration and
    gain, with v_x ...): vs_panels; a stereo skill (task_*): hager.skill_panels; a grasp
    (phase, estimate_error): koch.grasp_panels; any other run: error_norm (its joint errors,
    its image errors). Several runs (a list) only for the two that overlay them."""
    runs = as_runs(run)
    kind = kind_of(runs[0])
    draw = DRAW.get(kind, error_norm)
    if kind == "servo" and not runs[0].parameters:
        # vs_panels places the target and the goal image from the parameters
        raise InputError(f"{run_name(runs[0])}: a visual servo's panels need its parameters "
                         "(a vservo.Result, or the CSV with its sidecar): plot this trace "
                         "with vservo.plot.error_norm or image_plane")
    if len(runs) > 1:
        if draw not in (thesis_panels, error_norm):
            raise InputError(f"panels: one run of a {kind} at a time (several visual servos: "
                             "vservo.plot.vs_compare; any runs: overlay, error_norm)")
        return draw(runs, title=title)
    return draw(runs[0], title=title)
