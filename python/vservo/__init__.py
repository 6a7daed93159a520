"""vservo-sim from Python: load a scenario, run it, read runs the CLI wrote.

    import vservo
    r = vservo.run(vservo.load_scenario("scenarios/traj3.yaml", set={"controller.kp": [4000, 3000, 20000]}))
    r.trace          # pandas DataFrame, the CLI's CSV columns; units in r.trace.attrs["units"]
    r.metrics        # dict, the sidecar's "metrics" block

Runs write nothing and release the GIL, so runs in threads overlap. Needs Debian's
python3-numpy and python3-pandas.
"""
import json
import re

from . import _vservo

__version__ = _vservo.__version__
Scenario = _vservo.Scenario


class ScenarioError(ValueError):
    """A scenario the loader refuses: the CLI's one-line message, and its parts."""

    def __init__(self, text, file="", line=0, key="", message=""):
        super().__init__(text)
        self.file, self.line, self.key, self.message = file, line, key, message or text


# "FILE:LINE: KEY: message", or "--set KEY=VALUE: KEY: message" for an override
_WHERE = re.compile(r"^(?P<file>.*?):(?P<line>\d+): (?P<key>[^ :]+): (?P<msg>.*)$", re.S)
_SET = re.compile(r"^(?P<file>--set [^:]*): (?P<key>[^ :]+): (?P<msg>.*)$", re.S)


def _scenario_error(text):
    m = _WHERE.match(text)
    if m:
        return ScenarioError(text, m["file"], int(m["line"]), m["key"], m["msg"])
    m = _SET.match(text)
    if m:
        return ScenarioError(text, m["file"], 0, m["key"], m["msg"])
    return ScenarioError(text)


def _set_text(value):
    # a Python value as the --set syntax writes it (YAML flow): lists, bools, numbers, text
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_set_text(v) for v in value) + "]"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def load_scenario(path, set=None):
    """The scenario at `path` with overrides {"key.path": value} (or ["key.path=value", ...]),
    validated as `vservo-sim run` does; a bad input raises ScenarioError (file, line, key)."""
    sets = []
    if isinstance(set, dict):
        sets = [f"{k}={_set_text(v)}" for k, v in set.items()]
    elif set:
        sets = list(set)
    try:
        return _vservo.load_scenario(str(path), sets)
    except _vservo.ConfigError as e:
        raise _scenario_error(str(e)) from None


class Result:
    """One run: `trace` (DataFrame, units in trace.attrs["units"]), `metrics` (the sidecar's
    block: steps, diverged, failed, max_abs_e, ... per joint), `message` (why it stopped)."""

    def __init__(self, raw):
        import pandas as pd

        self.trace = pd.DataFrame(raw["data"], columns=raw["columns"])
        self.trace.attrs["units"] = dict(zip(raw["columns"], raw["units"]))
        self.trace.attrs["descriptions"] = dict(zip(raw["columns"], raw["descriptions"]))
        self.metrics = json.loads(raw["metrics_json"])
        self.message = raw["message"]

    def __repr__(self):
        m = self.metrics
        state = "diverged" if m["diverged"] else "failed" if m["failed"] else "ran"
        return f"<vservo.Result: {state} {m['steps']} steps, {len(self.trace)} rows>"


def run(scenario):
    """Runs a loaded scenario (or a path) to its duration; nothing is written."""
    if not isinstance(scenario, Scenario):
        scenario = load_scenario(scenario)
    return Result(_vservo.run(scenario))
