#!/usr/bin/env python3
"""The conformance matrix: every shipped scenario (scenarios/**.yaml) through every path a user
has, generated from the scenario list (a new scenario is covered with no edit here).

    matrix.py --sim build/vservo-sim --src . [--jobs N] [--only GLOB] [--keep DIR]

A scenario file runs through: validate, columns, config, run, --out -, --out x.h5, output.columns
(a group and a pattern; `all`), a replay from its sidecar and from `config` in another folder,
--video .mp4 and .gif, --snapshot, vservo.run, vservo.read_run (CSV and HDF5), the generic plots
and a sweep of 2 seeds with --jobs 2. A sweep file (one with a top-level `scenario:` key) runs as
a sweep, a few of its runs (--shard). Runs are cut to a short duration (CAP_S, VIDEO_S).

A scenario that is meant to fail at run time says so in a comment line `# expect: exit N`; every
other one must exit 0. Each check prints `PASS|FAIL scenario :: path [: why]`; the last line is
`N passed, M failed`.
"""
import argparse
import fnmatch
import glob
import json
import math
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import tempfile

CAP_S = 0.5     # s simulated: every run of the matrix at most this long
VIDEO_S = 0.3   # s simulated: the video and snapshot runs
SWEEP_RUNS = 4  # runs of a sweep file's shard
GOAL_RGB = (0, 200, 255)   # docs/videos.md: the desired features' light blue
CURRENT_RGB = (60, 220, 60)  # the features as delivered (green), the tracker's cross


class Check(Exception):
    pass


def run(argv, cwd=None, stdout=subprocess.PIPE):
    return subprocess.run([str(a) for a in argv], cwd=cwd, stdout=stdout, stderr=subprocess.PIPE,
                          stdin=subprocess.DEVNULL)


def one_line_error(p):
    lines = p.stderr.decode(errors="replace").strip().splitlines()
    if len(lines) != 1 or not lines[0].startswith("vservo-sim: "):
        raise Check(f"expected one 'vservo-sim: ...' line on standard error, got {lines[:3]}")
    return lines[0]


def expect_rc(p, want, what):
    if p.returncode < 0 or p.returncode > 128:
        raise Check(f"{what}: killed by a signal (exit {p.returncode})")
    if p.returncode != want:
        err = p.stderr.decode(errors="replace").strip().splitlines()
        raise Check(f"{what}: exit {p.returncode}, expected {want}: {err[-1] if err else ''}")
    if want != 0:
        one_line_error(p)


def is_sweep_file(path):
    with open(path, encoding="utf-8") as f:
        return any(re.match(r"^scenario\s*:", line) for line in f)


def expected_exit(path):
    with open(path, encoding="utf-8") as f:
        for line in f:
            m = re.match(r"^#\s*expect:\s*exit\s+(\d+)", line)
            if m:
                return int(m.group(1))
    return 0


def read_csv(path):
    import pandas as pd
    return pd.read_csv(path, dtype=float, float_precision="round_trip")


def same_bits(a, b):
    import numpy as np
    a = np.ascontiguousarray(np.asarray(a, dtype=float))
    b = np.ascontiguousarray(np.asarray(b, dtype=float))
    return a.shape == b.shape and a.view(np.uint64).tobytes() == b.view(np.uint64).tobytes()


def csv_fields(path):
    with open(path, encoding="utf-8") as f:
        lines = f.read().splitlines()
    head = lines[0].split(",")
    return head, [ln.split(",") for ln in lines[1:]]


def have_python():
    try:
        import vservo
        vservo.load_scenario  # noqa: B018
        from vservo import _vservo  # noqa: F401
        return True
    except ImportError:
        return False


def duration_of(sim, path):
    """simulation.duration as `config` resolves it (s)."""
    p = run([sim, "config", path])
    expect_rc(p, 0, "config")
    m = re.search(r"^simulation:\n(?:  .*\n)*?  duration: (\S+)$", p.stdout.decode(), re.M)
    if not m:
        raise Check("config prints no simulation.duration")
    return float(m.group(1))


def columns_listing(sim, path, sets):
    import csv
    import io
    p = run([sim, "columns", path, "--csv"] + sum((["--set", s] for s in sets), []))
    expect_rc(p, 0, "columns")
    return list(csv.DictReader(io.StringIO(p.stdout.decode())))


def data_on_every_axis(fig):
    import numpy as np
    axes = [ax for ax in fig.axes if ax.get_visible() and ax.get_label() != "<colorbar>"]
    if not axes:
        raise Check("a figure with no axes")
    for ax in axes:
        finite = False
        for line in ax.get_lines():
            y = np.asarray(line.get_ydata(), dtype=float)
            finite = finite or np.isfinite(y).any()
        for c in ax.collections:
            offs = np.asarray(c.get_offsets(), dtype=float)
            finite = finite or (offs.size and np.isfinite(offs).any()) or bool(len(c.get_paths()))
        finite = finite or bool(ax.images) or bool(ax.patches and len(ax.patches) > 1)
        if not finite:
            raise Check(f"an axes without data ('{ax.get_title() or ax.get_ylabel()}')")


def colour_near(img, x, y, radius, rgb, tol=60, need=3):
    """Pixels of colour rgb within `radius` of frame pixel (x, y)."""
    import numpy as np
    h, w = img.shape[:2]
    x0, x1 = max(0, int(x - radius)), min(w, int(x + radius) + 2)
    y0, y1 = max(0, int(y - radius)), min(h, int(y + radius) + 2)
    if x0 >= x1 or y0 >= y1:
        return 0
    patch = img[y0:y1, x0:x1, :3].astype(int)
    yy, xx = np.mgrid[y0:y1, x0:x1]
    inside = (xx - x) ** 2 + (yy - y) ** 2 <= radius ** 2
    close = (np.abs(patch - np.array(rgb)).max(axis=2) <= tol) & inside
    return int(close.sum())


def goals_in_row(side, row, cols):
    """[(view, u, v, label)] the goals a still must show at that row: every `_des` point (a
    desired image), a skill's targets, the tracker's centre."""
    params = side.get("parameters", {})
    goals = []
    views = [p["view"] for p in side["video"]["panels"]]
    for view in views:
        for c in cols:
            if c.startswith(view + "_") and c.endswith("_u_des"):
                stem = c[:-len("_u_des")]
                seen = row.get(stem + "_seen", 1.0)
                if seen == 1.0 and math.isfinite(row[c]) and math.isfinite(row[stem + "_v_des"]):
                    goals.append((view, row[c], row[stem + "_v_des"], stem + " goal", GOAL_RGB))
        ctrl = params.get("controller", {})
        if ctrl.get("type") == "stereo_skill":
            for sk in ctrl.get("skills", []):
                targets = sk.get("target")
                for t in targets if isinstance(targets, list) else [targets]:
                    stem = f"{view}_{t}"
                    if row.get(stem + "_seen") == 1.0 and stem + "_u" in row:
                        goals.append((view, row[stem + "_u"], row[stem + "_v"], stem + " target", GOAL_RGB))
    if "centre_u" in row and math.isfinite(row["centre_u"]):
        tracker_cam = params.get("tracker", {}).get("camera")
        cams = params.get("cameras", [])
        name = None
        if isinstance(tracker_cam, str):
            name = tracker_cam
        elif isinstance(tracker_cam, int) and tracker_cam < len(cams):
            name = cams[tracker_cam].get("name")
        if name in views:
            goals.append((name, row["centre_u"], row["centre_v"], "tracked centre", CURRENT_RGB))
    if "I1_des" in row:
        goals.append(("overhead", row["I1_des"], row["J1_des"], "desired O1", GOAL_RGB))
        goals.append(("overhead", row["I2_des"], row["J2_des"], "desired O2", GOAL_RGB))
    return goals


class Scenario:
    def __init__(self, args, rel):
        self.args, self.rel = args, rel
        self.path = os.path.join(args.src, "scenarios", rel)
        self.sim = os.path.abspath(args.sim)
        self.results = []

    def check(self, name, fn):
        try:
            fn()
            self.results.append(("PASS", name, ""))
        except Check as e:
            self.results.append(("FAIL", name, str(e)))
        except Exception as e:  # a path that raises is a failure of that path, not of the matrix
            self.results.append(("FAIL", name, f"{type(e).__name__}: {str(e).splitlines()[0] if str(e) else ''}"))

    def work(self, *parts):
        d = os.path.join(self.dir, *parts)
        os.makedirs(d, exist_ok=True)
        return d

    def go(self):
        self.dir = tempfile.mkdtemp(prefix="matrix-", dir=self.args.keep)
        try:
            if is_sweep_file(self.path):
                self.check("sweep file", self.sweep_file)
            else:
                self.scenario()
        finally:
            if not self.args.keep:
                shutil.rmtree(self.dir, ignore_errors=True)
        return self.rel, self.results

    # ------------------------------------------------------------------ a scenario file
    def scenario(self):
        self.want = expected_exit(self.path)
        try:
            duration = duration_of(self.sim, self.path)
        except Check as e:
            self.results.append(("FAIL", "load", str(e)))
            return
        self.duration = min(duration, CAP_S)
        self.sets = [f"simulation.duration={self.duration!r}"]
        self.setargs = sum((["--set", s] for s in self.sets), [])
        self.csv = os.path.join(self.work("a"), "a.csv")
        self.check("validate", self.validate)
        self.check("run", self.run)
        if not os.path.exists(self.csv):
            return
        for name, fn in (("columns", self.columns), ("config", self.config),
                         ("--out -", self.stdout), ("--out x.h5", self.hdf5),
                         ("output.columns group+pattern", self.select), ("output.columns all", self.all_columns),
                         ("replay sidecar elsewhere", self.replay_sidecar), ("replay config elsewhere", self.replay_config),
                         ("--video .mp4 + --snapshot", lambda: self.video(".mp4")), ("--video .gif", lambda: self.video(".gif")),
                         ("python run", self.python_run), ("python read_run", self.python_read),
                         ("plots", self.plots), ("sweep 2 seeds --jobs 2", self.sweep)):
            if name.startswith(("python", "plots")) and not self.args.python:
                self.results.append(("SKIP", name, "no Python package in this build"))
                continue
            self.check(name, fn)

    def cli(self, *argv, cwd=None):
        return run([self.sim] + list(argv), cwd=cwd)

    def validate(self):
        expect_rc(self.cli("validate", self.path, *self.setargs), 0, "validate")

    def run(self):
        p = self.cli("run", self.path, *self.setargs, "-q", "--out", self.csv)
        expect_rc(p, self.want, "run")
        side = json.load(open(self.csv[:-4] + ".json", encoding="utf-8"))
        m = side["metrics"]
        if self.want != 0 and not (m.get("failed") or m.get("diverged")):
            raise Check("exit %d but the sidecar records no failure" % self.want)
        head, rows = csv_fields(self.csv)
        if side["rows"] != len(rows) or [c["name"] for c in side["columns"]] != head:
            raise Check("the sidecar's rows or columns differ from the trace")

    def columns(self):
        listed = [r["name"] for r in columns_listing(self.sim, self.path, self.sets)]
        head, _ = csv_fields(self.csv)
        if listed != head:
            raise Check(f"`columns` lists {len(listed)} columns, the trace has {len(head)}: "
                        f"{sorted(set(listed) ^ set(head))[:6]}")

    def config(self):
        p = self.cli("config", self.path, *self.setargs)
        expect_rc(p, 0, "config")
        self.config_text = p.stdout

    def stdout(self):
        p = run([self.sim, "run", self.path, *self.setargs, "-q", "--out", "-"], cwd=self.work("stdout"))
        expect_rc(p, self.want, "run --out -")
        if p.stdout != open(self.csv, "rb").read():
            raise Check("the CSV on standard output differs from the file's")
        if os.listdir(self.work("stdout")):
            raise Check(f"--out - wrote {os.listdir(self.work('stdout'))}")

    def hdf5(self):
        h5 = os.path.join(self.work("h5"), "x.h5")
        expect_rc(self.cli("run", self.path, *self.setargs, "-q", "--out", h5), self.want, "run --out x.h5")
        import pandas as pd
        a, b = read_csv(self.csv), pd.read_hdf(h5, "trace")
        if list(a.columns) != list(b.columns) or not same_bits(a.values, b.values):
            raise Check("the HDF5 trace's doubles differ from the CSV's")

    def select(self):
        listing = columns_listing(self.sim, self.path, self.sets)
        group = listing[-1]["group"]
        other = next(r["name"] for r in listing[1:] if r["group"] != group)
        pattern = other[:2] + "*"
        names = [r["name"] for r in listing]
        want = ["t"] + [r["name"] for r in listing if r["group"] == group and r["name"] != "t"]
        want += [n for n in names if fnmatch.fnmatchcase(n, pattern) and n not in want]
        out = os.path.join(self.work("sel"), "s.csv")
        expect_rc(self.cli("run", self.path, *self.setargs, "--set", f"output.columns=[{group},'{pattern}']",
                           "-q", "--out", out), self.want, "run with output.columns")
        head, rows = csv_fields(out)
        if head != want:
            raise Check(f"output.columns=[{group}, {pattern}]: header {head[:5]}..., expected {want[:5]}...")
        full_head, full_rows = csv_fields(self.csv)
        idx = [full_head.index(n) for n in head if n in full_head]
        if len(idx) == len(head) and [[r[i] for i in idx] for r in full_rows] != rows:
            raise Check("the selected columns' values differ from the default trace's")

    def all_columns(self):
        out = os.path.join(self.work("all"), "all.csv")
        expect_rc(self.cli("run", self.path, *self.setargs, "--set", "output.columns=all", "-q", "--out", out),
                  self.want, "run with output.columns=all")
        head, rows = csv_fields(self.csv)
        all_head, all_rows = csv_fields(out)
        missing = [n for n in head if n not in all_head]
        if missing:
            raise Check(f"default columns not in `all`: {missing[:5]}")
        idx = [all_head.index(n) for n in head]
        if [[r[i] for i in idx] for r in all_rows] != rows:
            raise Check("the default trace's values differ from the same columns of `all`")

    def replay_sidecar(self):
        elsewhere = self.work("elsewhere")
        side = os.path.join(elsewhere, "r.json")
        shutil.copy(self.csv[:-4] + ".json", side)
        p = run([self.sim, "run", side, "-q", "--out", "b.csv"], cwd=self.work("other"))
        expect_rc(p, self.want, "run SIDECAR")
        if open(os.path.join(self.work("other"), "b.csv"), "rb").read() != open(self.csv, "rb").read():
            raise Check("the replay from the sidecar differs from the run")

    def replay_config(self):
        p = self.cli("config", self.path, *self.setargs)
        expect_rc(p, 0, "config")
        r = os.path.join(self.work("elsewhere2"), "R.yaml")
        open(r, "wb").write(p.stdout)
        p = run([self.sim, "run", r, "-q", "--out", "c.csv"], cwd=self.work("other2"))
        expect_rc(p, self.want, "run CONFIG")
        if open(os.path.join(self.work("other2"), "c.csv"), "rb").read() != open(self.csv, "rb").read():
            raise Check("the replay from `config` differs from the run")

    def video(self, ext):
        d = self.work("video" + ext)
        csv, vid = os.path.join(d, "v.csv"), os.path.join(d, "v" + ext)
        dur = min(self.duration, VIDEO_S)
        snap = 0.5 * dur if self.want == 0 else 0.0  # a run meant to fail: its first row
        p = self.cli("run", self.path, "--set", f"simulation.duration={dur!r}", "-q", "--out", csv,
                     "--video", vid, "--snapshot", f"t={snap!r}")
        if p.returncode == 2:
            line = one_line_error(p)
            if "has no camera image to draw" in line:
                return  # documented (docs/videos.md): nothing images this scenario
            raise Check(line)
        expect_rc(p, self.want, "run --video")
        if not os.path.isfile(vid):
            raise Check("no video written")
        side = json.load(open(csv[:-4] + ".json", encoding="utf-8"))
        vj = side["video"]
        q = run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                 "stream=nb_read_frames,width,height", "-of", "json", vid])
        if q.returncode != 0:
            raise Check(f"ffprobe cannot decode it: {q.stderr.decode()[:200]}")
        st = json.loads(q.stdout)["streams"][0]
        t = read_csv(csv)["t"].values
        fps = vj["fps"]
        want = int(math.floor(t[-1] * fps + 1e-9)) + 1  # frame k at the first row with t >= k / fps
        if int(st["nb_read_frames"]) != want or vj["frames"] != want:
            raise Check(f"{st['nb_read_frames']} frames decoded, sidecar {vj['frames']}, expected {want}")
        if (st["width"], st["height"]) != (vj["width"], vj["height"]):
            raise Check("the frame size differs from the sidecar's")
        if ext != ".mp4":
            return
        if len(vj["stills"]) != 1 or not os.path.isfile(vj["stills"][0]):
            raise Check(f"snapshot: stills {vj['stills']}")
        import matplotlib.image as mpimg
        import numpy as np
        img = (mpimg.imread(vj["stills"][0]) * 255).round().astype(int)
        if img.shape[:2] != (vj["height"], vj["width"]):
            raise Check("the still's size differs from the frames'")
        trace = read_csv(csv)
        k = int(np.argmax(trace["t"].values >= snap))
        row = {c: float(trace[c].values[k]) for c in trace.columns}
        panels = {p["view"]: p for p in vj["panels"]}
        r = vj["marker_radius"] + 3
        for view, u, v, label, rgb in goals_in_row(side, row, list(trace.columns)):
            if view not in panels:
                continue
            pn = panels[view]
            if not (0 <= u < pn["image_width"] and 0 <= v < pn["image_height"]):
                continue
            x = pn["x0"] + pn["sx"] * (u + 0.5) - 0.5
            y = pn["y0"] + pn["sy"] * (v + 0.5) - 0.5
            if colour_near(img, x, y, r + 3, rgb) < 3:
                raise Check(f"snapshot t={snap:g}: no {label} drawn at ({x:.0f}, {y:.0f}) px of view {view}")

    def python_run(self):
        import vservo
        r = vservo.run(vservo.load_scenario(self.path, set=self.sets))
        a = read_csv(self.csv)
        if list(r.trace.columns) != list(a.columns) or not same_bits(r.trace.values, a.values):
            raise Check("vservo.run's trace differs from the CLI's CSV")
        side = json.load(open(self.csv[:-4] + ".json", encoding="utf-8"))
        if json.dumps(r.metrics, sort_keys=True) != json.dumps(side["metrics"], sort_keys=True):
            diff = [k for k in side["metrics"] if r.metrics.get(k) != side["metrics"][k]]
            raise Check(f"vservo.run's metrics differ from the sidecar's: {diff[:4]}")
        self.result = r

    def python_read(self):
        import vservo
        r = vservo.read_run(self.csv)
        if not same_bits(r.trace.values, read_csv(self.csv).values) or not r.metrics:
            raise Check("read_run of the CLI's CSV differs")
        h5 = os.path.join(self.work("h5"), "x.h5")
        if os.path.exists(h5):
            r5 = vservo.read_run(h5)
            if list(r5.trace.columns) != list(r.trace.columns) or not same_bits(r5.trace.values, r.trace.values):
                raise Check("read_run of the CLI's HDF5 trace differs from its CSV")
        units = r.trace.attrs["units"]
        side = json.load(open(self.csv[:-4] + ".json", encoding="utf-8"))
        if [units[c["name"]] for c in side["columns"]] != [c["unit"] for c in side["columns"]]:
            raise Check("read_run's units differ from the sidecar's")

    def plots(self):
        import vservo
        import vservo.plot as vp
        r = vservo.read_run(self.csv)
        fns = [("error_norm", vp.error_norm), ("image_plane", vp.image_plane)]
        if hasattr(vp, "panels"):
            fns.append(("panels", vp.panels))
        for name, fn in fns:
            try:
                fig = fn(r)
            except vp.InputError as e:
                text = str(e)
                if "\n" in text or "vservo.plot." not in text:
                    raise Check(f"{name} refuses without naming the plot that fits: {text}")
                continue
            try:
                data_on_every_axis(fig)
            except Check as e:
                raise Check(f"{name}: {e}")

    def sweep(self):
        out = self.work("sweep")
        p = self.cli("sweep", self.path, "--seeds", "2", "--jobs", "2", *self.setargs, "-q", "--out", out + "/s")
        expect_rc(p, 0, "sweep")
        head, rows = csv_fields(out + "/s/summary.csv")
        if len(rows) != 2 or head[:2] != ["run", "seed"]:
            raise Check(f"summary: {len(rows)} rows, header {head[:3]}")
        side = json.load(open(self.csv[:-4] + ".json", encoding="utf-8"))
        flat = []
        for k, v in side["metrics"].items():
            if isinstance(v, list):
                flat += [f"{k}{i + 1}" for i in range(len(v))]
            elif isinstance(v, dict):
                flat += list(v)
            else:
                flat.append(k)
        extra = [c for c in head[2:] if c not in flat]
        if extra:
            raise Check(f"summary columns that are no sidecar metric: {extra[:5]}")
        # the law's own block whole, in the sidecar's order
        for block in ("servo", "skill", "grasp"):
            if block in side["metrics"]:
                # docs/scenario-schema.md: phases and phase_reached are the sidecar's only
                keys = [k for k in side["metrics"][block]
                        if not isinstance(side["metrics"][block][k], (list, dict)) and k != "phase_reached"]
                got = [c for c in head if c in keys]
                if sorted(got) != sorted(keys):
                    raise Check(f"summary lacks metrics.{block}: {sorted(set(keys) - set(got))[:5]}")
        listing = {r["name"] for r in columns_listing(self.sim, self.path, self.sets)}
        per_joint = {re.sub(r"\d+$", "", c) for c in head[2:] if re.search(r"\d$", c)}
        fit = {"max_abs_e": "e1", "rms_e": "e1", "max_abs_e_true": "e_true1", "peak_abs_tau": "tau1",
               "saturated_time": "sat1"}
        for metric, column in fit.items():
            if metric in per_joint and column not in listing:
                raise Check(f"summary has {metric} but the trace has no {column}: a metric the run does not produce")

    # ------------------------------------------------------------------ a sweep file
    def sweep_file(self):
        base = ["sweep", self.path, "--seeds", "2", "--jobs", "2", "--set", f"simulation.duration={CAP_S!r}"]
        p = self.cli(*base, "--dry-run")
        expect_rc(p, 0, "sweep --dry-run")
        m = re.search(r": (\d+) runs in all", p.stdout.decode())
        if not m:
            raise Check("--dry-run printed no run count")
        total = int(m.group(1))
        shards = max(1, math.ceil(total / SWEEP_RUNS))
        out = os.path.join(self.work("sw"), "s")
        p = self.cli(*base, "--shard", f"1/{shards}", "-q", "--out", out)
        expect_rc(p, 0, "sweep")
        head, rows = csv_fields(out + "/summary.csv")
        want = len(range(0, total, shards))
        if len(rows) != want or head[0] != "run" or "seed" not in head:
            raise Check(f"summary: {len(rows)} rows (expected {want}), header {head[:3]}")
        man = json.load(open(out + "/manifest.json", encoding="utf-8"))
        axes = [a["key"] for a in man.get("axes", [])]
        if head[1:1 + len(axes)] != axes:
            raise Check(f"summary's axis columns {head[1:1 + len(axes)]} differ from the manifest's {axes}")


def one(args_rel):
    args, rel = args_rel
    return Scenario(args, rel).go()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sim", required=True)
    ap.add_argument("--src", required=True)
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--only", default="*", help="scenarios matching this glob (relative to scenarios/)")
    ap.add_argument("--keep", default=None, help="keep the work folders under this folder")
    args = ap.parse_args()
    args.src = os.path.abspath(args.src)
    top = os.path.join(args.src, "scenarios")
    rels = sorted(os.path.relpath(p, top) for p in glob.glob(os.path.join(top, "**", "*.yaml"), recursive=True))
    rels = [r for r in rels if fnmatch.fnmatch(r, args.only)]
    if not rels:
        print("no scenario matches", args.only)
        return 2
    if shutil.which("ffprobe") is None:
        print("the matrix needs ffmpeg (ffprobe): scripts/setup.sh --all")
        return 2
    args.python = have_python()
    if not args.python:
        print("note: no vservo Python package (PYTHONPATH): its paths are skipped")
    passes = fails = skips = 0
    # heavy scenarios first: the pool ends together
    with multiprocessing.get_context("fork").Pool(max(1, args.jobs)) as pool:
        for rel, results in pool.imap_unordered(one, [(args, r) for r in rels]):
            for status, path, why in results:
                print(f"{status} {rel} :: {path}" + (f": {why}" if why else ""), flush=True)
                passes += status == "PASS"
                fails += status == "FAIL"
                skips += status == "SKIP"
    print(f"conformance: {len(rels)} scenario files")
    print(f"{passes} passed, {fails} failed" + (f", {skips} skipped" if skips else ""))
    return 0 if fails == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
