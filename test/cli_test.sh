#!/usr/bin/env bash
# End-to-end checks of the vservo-sim binary: exit codes, one-line errors, files written
# (or not), byte-identical reruns. Usage: cli_test.sh VSERVO_SIM SOURCE_DIR
set -u
# Absolute: some checks run from other folders (given relative, e.g. build/vservo-sim ., they
# would name nothing there).
sim=$(cd "$(dirname "$1")" && pwd)/$(basename "$1"); src=$(cd "$2" && pwd) ||
  { echo "FAIL: $2: no such folder"; echo "0 passed, 1 failed"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fails=0; passes=0
ok()  { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

# --version matches the project version (its first line; the second is the commit, version_test.sh)
v=$("$sim" --version | head -1) && [[ $v =~ ^vservo-sim\ [0-9]+\.[0-9]+\.[0-9]+$ ]] && ok || bad "--version: '$v'"
"$sim" --help >/dev/null && ok || bad "--help exit code"

# A run writes CSV + sidecar under the final names, nothing temporary left behind.
out=$work/run/t3.csv
"$sim" run "$src/scenarios/traj3.yaml" --out "$out" --set simulation.duration=0.5 -q && ok || bad "run exit code"
[ -f "$out" ] && [ -f "${out%.csv}.json" ] && ok || bad "run outputs missing"
[ "$(head -c 2 "$out")" = "t," ] && ok || bad "CSV header"
rows=$(($(wc -l < "$out") - 1)); [ "$rows" -eq 625 ] && ok || bad "rows: $rows, want 5000/8"
ls "$work/run" | grep -q tmp && bad "temporary file left" || ok
# The run's numbers (traj3.yaml: heavy set, default gains, no noise). The last row is step
# 4992 = 624 x 8. TRAJ3's q3 is the triangle wave v t up to its turn at 2 s; through the IK's
# round trip (z = d1 - q3, q3 = d1 - z) it costs at most 2 ulp of d1 = 0.877 m, 2.2e-16 m
# (measured 4e-17). Joint 3 is decoupled (M33 = m3, N3 = -g m3): moving at constant qd3 = v > 0
# it settles where kp3 e = -(m3 g - b3), e_ss = -1.10125 mm. The image error the PD sees differs
# from e_true by at most p2 (two half-pixel roundings); the loop m3 s^2 + kd3 s + kp3 passes it
# with an impulse response of L1 norm (1 + r) / (1 - r) = 1.525, r = exp(-pi z / sqrt(1 - z^2))
# the overshoot ratio of z = kd3 / (2 sqrt(kp3 m3)) = 0.447: |e_true3 - e_ss| <= 1.525 p2
# (the transient is down by exp(-40 / s x 0.5 s) = 2e-9). Measured: 3.6 um. The pixel columns
# are the camera model of the joint columns: K = K0 + round(z / p2), I1 = I0 + round(a1 cos q1 /
# p), ... (no noise; exact integers). The sidecar: 625 rows, 5000 steps, seed 1; e3 = (K - K_des)
# p2 up to two roundings of d1 - K p2, so max |e3| is whole side pixels within 2 ulp(d1) / p2
# = 4.4e-13 px (measured 1.1e-13).
python3 - "$out" "${out%.csv}.json" <<'PY' && ok || bad "run: the trace's and the sidecar's numbers"
import csv, json, math, sys
rows = list(csv.DictReader(open(sys.argv[1], newline="")))
side = json.load(open(sys.argv[2]))
last = rows[-1]
f = lambda k: float(last[k])
dt, v, d1, a1, a2, p, p2, I0 = 1e-4, 0.1, 0.877, 0.425, 0.375, 0.001, 0.0005, 1024.0
m3, g, b3, kp3, kd3 = 2.5, 9.81, 2.5, 20000.0, 200.0
assert f("t") == 4992 * dt, f("t")
assert abs(f("q_des3") - v * f("t")) <= 2.2e-16, f("q_des3")
e_ss = -(m3 * g - b3) / kp3
z = kd3 / (2 * math.sqrt(kp3 * m3))
r = math.exp(-math.pi * z / math.sqrt(1 - z * z))
assert abs(f("e_true3") - e_ss) <= (1 + r) / (1 - r) * p2, f("e_true3")
assert f("e_true3") == f("q_des3") - f("q3")
assert f("K") == round((d1 - f("q3")) / p2) and f("K_des") == round((d1 - f("q_des3")) / p2)
assert f("I1") == I0 + round(a1 * math.cos(f("q1")) / p) and f("J1") == I0 + round(a1 * math.sin(f("q1")) / p)
assert f("I2") == I0 + round((a1 * math.cos(f("q1")) + a2 * math.cos(f("q1") - f("q2"))) / p)
assert f("J2") == I0 + round((a1 * math.sin(f("q1")) + a2 * math.sin(f("q1") - f("q2"))) / p)
m = side["metrics"]
assert side["rows"] == len(rows) == 625 and m["steps"] == 5000 and side["seed"] == 1, side["rows"]
px = m["max_abs_e"][2] / p2
assert px >= 1 and abs(px - round(px)) <= 4.4e-13, px
PY
# The printed summary: each metric row is the sidecar's value through %12.6g (the same printf
# format in Python: the same text, nothing to tolerate); with torque limits, so that every
# row shows (time saturated), over 1 s, so that the rows after the 0.5 s transient are not 0.
# Every step logged: the sidecar's metrics are recomputed from the trace by their definitions
# (docs/scenario-schema.md#sidecar), in the engine's order of operations: exactly equal.
"$sim" run "$src/scenarios/traj3.yaml" --out "$work/run/sum.csv" --set simulation.duration=1 \
  --set output.log_every=1 --set limits.torque.enabled=true --set 'limits.torque.max=[60, 100, 30]' \
  > "$work/run/sum.txt" && ok || bad "run with a summary"
python3 - "$work/run/sum.csv" "$work/run/sum.json" "$work/run/sum.txt" <<'PY' && ok || bad "run: the sidecar's metrics are not the trace's or the printed ones"
import csv, json, math, sys
rows = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(sys.argv[1], newline=""))]
m = json.load(open(sys.argv[2]))["metrics"]
dt, transient, band, limit = 1e-4, 0.5, 0.003, [60, 100, 30]
assert len(rows) == m["steps"] == 10000
for i in range(3):
    j = str(i + 1)
    e = [r["e" + j] for r in rows]
    et = [abs(r["e_true" + j]) for r in rows]
    tau = [abs(r["tau" + j]) for r in rows]
    after = [r["t"] >= transient for r in rows]
    ss = 0.0
    for x in e:
        ss += x * x
    outside = [r["t"] for r in rows if abs(r["e_true" + j]) > band]
    settle = 0.0 if not outside else (None if outside[-1] >= rows[-1]["t"] else outside[-1] + dt)
    want = {"max_abs_e": max(abs(x) for x in e), "rms_e": math.sqrt(ss / len(rows)),
            "max_abs_e_true": max(et), "max_abs_e_true_after": max(x for x, a in zip(et, after) if a),
            "peak_abs_tau": max(tau), "peak_abs_tau_after": max(x for x, a in zip(tau, after) if a),
            "settling_time": settle, "saturated_time": sum(r["sat" + j] for r in rows) * dt,
            "fault_detected_at": None}
    for key, value in want.items():
        assert m[key][i] == value, (key, i, m[key][i], value)
    assert all((r["sat" + j] == 1) == (abs(r["tau" + j]) == limit[i]) for r in rows)
lines = open(sys.argv[3]).read().splitlines()
labels = {"max |e| (image)": "max_abs_e", "RMS e (image)": "rms_e", "max |e_true|": "max_abs_e_true",
          "max |e_true|, t >= 0.5 s": "max_abs_e_true_after", "settling time (band)": "settling_time",
          "peak |tau|": "peak_abs_tau", "peak |tau|, t >= 0.5 s": "peak_abs_tau_after",
          "time saturated": "saturated_time"}
seen = set()
for line in lines:
    label = line[2:28].strip()
    if label not in labels:
        continue
    key = labels[label]
    want = ["%.6g" % (float("nan") if x is None else x) for x in m[key]]
    assert line[28:].split()[:3] == want, (line, want)
    assert key not in seen
    seen.add(key)
assert seen == set(labels.values()), seen
assert m["saturated_time"][0] > 0 and m["max_abs_e_true_after"][1] > 0, m
assert lines[1].startswith("  %d steps of 0.0001 s" % m["steps"]) and m["steps"] == 10000, lines[1]
PY

# Same scenario, same bytes: CSV and sidecar (run from two folders with the same relative path).
mkdir -p "$work/a" "$work/b"
for d in a b; do (cd "$work/$d" && "$sim" run "$src/scenarios/traj3.yaml" --out t3.csv \
                    --set simulation.duration=0.5 -q); done
cmp -s "$work/a/t3.csv" "$work/b/t3.csv" && ok || bad "CSV differs between identical runs"
cmp -s "$work/a/t3.json" "$work/b/t3.json" && ok || bad "sidecar differs between identical runs"

# Bad input: exit 2, one line on stderr naming file and line (or the --set), nothing written.
printf 'controller:\n  kpp: [1, 2, 3]\n' > "$work/unknown.yaml"
printf 'robot:\n  masses: [1, -2, 3]\n' > "$work/negative.yaml"
printf 'simulation:\n  step: [1\n' > "$work/malformed.yaml"
printf 'simulation:\n  step: fast\n' > "$work/type.yaml"
check_bad() {  # expected-substring args...
  local want=$1; shift
  local dir=$work/bad$RANDOM; mkdir -p "$dir"
  local err; err=$("$sim" run "$@" --out "$dir/x.csv" 2>&1 >/dev/null); local rc=$?
  [ $rc -eq 2 ] || { bad "$*: exit $rc, want 2"; return; }
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] || { bad "$*: error is not one line: $err"; return; }
  [[ $err == *"$want"* ]] || { bad "$*: '$err' lacks '$want'"; return; }
  [ -z "$(ls -A "$dir")" ] || { bad "$*: wrote $(ls "$dir")"; return; }
  ok
}
check_bad "$work/nope.yaml: cannot open file" "$work/nope.yaml"
check_bad "unknown.yaml:2: controller.kpp: unknown key (did you mean 'controller.kp'?)" "$work/unknown.yaml"
check_bad "negative.yaml:2: robot.masses[1]: expected a number > 0" "$work/negative.yaml"
check_bad "malformed.yaml:" "$work/malformed.yaml"
check_bad "type.yaml:2: simulation.step: expected a number" "$work/type.yaml"
check_bad "--set simulation.step=0: simulation.step" "$src/scenarios/traj1.yaml" --set simulation.step=0
check_bad "cameras.overhead.pixel_size" "$src/scenarios/traj1.yaml" --set cameras.overhead.pixel_size=-0.001

# Divergence: exit 3, a clear message, the rows before it kept.
err=$("$sim" run "$src/scenarios/traj1.yaml" --out "$work/div.csv" -q \
      --set 'controller.kd=[1e6, 1e6, 1e6]' 2>&1); rc=$?
[ $rc -eq 3 ] && [[ $err == *diverged* ]] && [ "$(wc -l < "$work/div.csv")" -ge 2 ] && ok || bad "divergence: rc $rc '$err'"
# The rows kept are those of the steps integrated: steps 0, 8, 16, ... below the sidecar's steps.
python3 - "$work/div.csv" "$work/div.json" "$err" <<'PY' && ok || bad "divergence: rows, steps and message"
import json, sys
rows = open(sys.argv[1]).read().splitlines()[1:]
side = json.load(open(sys.argv[2]))
m = side["metrics"]
assert m["diverged"] is True and m["failed"] is False and m["steps"] >= 1, m
assert len(rows) == side["rows"] == (m["steps"] + 7) // 8, (len(rows), m["steps"])
assert m["divergence"].startswith("simulation diverged at t = ") and m["divergence"] in sys.argv[3], m["divergence"]
PY
# It diverged before metrics.transient (0.5 s): the maxima after it are n/a in the summary and
# null in the sidecar, not 0; the whole-run maxima are numbers.
summary=$("$sim" run "$src/scenarios/traj1.yaml" --out "$work/div.csv" \
          --set 'controller.kd=[1e6, 1e6, 1e6]' 2>/dev/null)
python3 - "$work/div.json" "$summary" <<'PY' && ok || bad "divergence before the transient: n/a and null"
import json, sys
m = json.load(open(sys.argv[1]))["metrics"]
assert m["max_abs_e_true_after"] == [None] * 3 and m["peak_abs_tau_after"] == [None] * 3, m
assert all(isinstance(x, float) for x in m["max_abs_e_true"] + m["peak_abs_tau"]), m
rows = {l[2:28].strip(): l[28:].split() for l in sys.argv[2].splitlines() if l.startswith("  ")}
for label in ("max |e_true|, t >= 0.5 s", "peak |tau|, t >= 0.5 s"):
    assert rows[label][:3] == ["n/a"] * 3 and "before t = 0.5 s" in " ".join(rows[label]), (label, rows[label])
assert all(float(x) > 0 for x in rows["peak |tau|"][:3]), rows["peak |tau|"]
PY

# Interrupted: no file under the final name, no temporary left.
mkdir -p "$work/int"
"$sim" run "$src/scenarios/traj3.yaml" --out "$work/int/x.csv" -q --set simulation.duration=1000 2>/dev/null &
# Once its temporary trace exists the run has its handler (a slow start under sanitizers and
# load took longer than a fixed sleep, and a background job ignores SIGINT until then).
pid=$!; for _ in $(seq 200); do [ -n "$(ls -A "$work/int")" ] && break; sleep 0.05; done
kill -INT $pid; wait $pid; rc=$?
[ $rc -eq 130 ] && [ -z "$(ls -A "$work/int")" ] && ok || bad "interrupt: rc $rc, left $(ls "$work/int")"

# An interrupted sweep on a terminal (script(1) gives it one): the progress line, rewritten in
# place with \r, is ended before the summary, which starts its own line.
if command -v script >/dev/null; then
  inner="echo \$\$ >$(printf %q "$work/swint.pid"); exec $(printf '%q ' "$sim" sweep \
    "$src/scenarios/traj3.yaml" --set simulation.duration=20 --seeds 40 --jobs 1 --out "$work/swint")"
  script -qfec "bash -c $(printf %q "$inner")" "$work/swint.tty" >/dev/null &
  spid=$!
  for _ in $(seq 400); do grep -q "runs/s" "$work/swint.tty" 2>/dev/null && break; sleep 0.05; done
  kill -INT "$(cat "$work/swint.pid")"; wait $spid
  python3 - "$work/swint.tty" <<'PY' && ok || bad "interrupted sweep: the progress line is not ended before the summary"
import sys
lines = open(sys.argv[1], errors="replace").read().replace("\r\n", "\n").split("\n")
summary = [l for l in lines if "skipped as done" in l]
assert summary and all(l.startswith("sweep ") for l in summary), lines
assert any("runs/s, ETA" in l for l in lines) and any("sweep interrupted" in l for l in lines), lines
PY
fi

# Sweep: jobs do not change the summary; shards through GNU parallel merge to the same bytes;
# a killed sweep resumes to the same bytes; bad axes stop before any run.
sweep=("$src/scenarios/traj3.yaml" --grid controller.kp.0=2000,4000 --grid controller.kd.1=50,150
       --seeds 2 --set simulation.duration=0.05 --set errors.image_noise.enabled=true -q)
"$sim" sweep "${sweep[@]}" --out "$work/sw1" --jobs 2 && "$sim" sweep "${sweep[@]}" --out "$work/sw2" --jobs 1
cmp -s "$work/sw1/summary.csv" "$work/sw2/summary.csv" && ok || bad "sweep summary depends on --jobs"
[ "$(wc -l < "$work/sw1/summary.csv")" -eq 9 ] && ok || bad "sweep rows"
if command -v parallel >/dev/null; then
  parallel -j 3 "$sim" sweep "${sweep[@]}" --shard {}/3 --out "$work/shard{}" ::: 1 2 3
  "$sim" merge "$work/shard1" "$work/shard2" "$work/shard3" --out "$work/merged" >/dev/null
  cmp -s "$work/merged/summary.csv" "$work/sw1/summary.csv" && ok || bad "merged shards differ"
else
  bad "GNU parallel missing (scripts/setup.sh installs it)"
fi
# The summary's numbers are the single runs': run 4 is grid point 4 / 2 = 2 (kp.0 = 4000,
# kd.1 = 50: the last axis fastest) with seed index 0, the scenario's seed 1. Its row, in the
# summary and in the merged shards (run 4 is shard 2's), holds the sidecar's metrics of
# `vservo-sim run` with those --set, exactly (both print shortest round-trip numbers), and no
# other row does. (Rows of seed index 1 cannot be rerun so: their seeds are past the loader's
# 2^53, see test_readback.cpp.)
"$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.05 --set errors.image_noise.enabled=true \
  --set controller.kp.0=4000 --set controller.kd.1=50 --out "$work/sw_run4.csv" -q && ok || bad "single run of sweep run 4"
python3 - "$work/sw_run4.json" "$work/sw1/summary.csv" "$work/merged/summary.csv" <<'PY' && ok || bad "sweep, merge: run 4 is not the single run's numbers"
import csv, json, sys
side = json.load(open(sys.argv[1]))
m = side["metrics"]
def matches(row):
    for key, value in m.items():
        if isinstance(value, list):
            for i, x in enumerate(value):
                got = row[key + str(i + 1)]
                if got != "nan" if x is None else float(got) != x:
                    return False
    return all(row[k] == str(m[k]) for k in ("false_alarms", "steps")) and row["diverged"] == "0"
assert m["steps"] == 500 and m["max_abs_e"][0] > 0
for summary in sys.argv[2:]:
    rows = list(csv.DictReader(open(summary, newline="")))
    assert len(rows) == 8, summary
    run4 = [r for r in rows if r["run"] == "4"][0]
    assert run4["controller.kp.0"] == "4000" and run4["controller.kd.1"] == "50", run4
    assert run4["seed"] == str(side["seed"]) == "1", run4["seed"]
    assert [r["run"] for r in rows if matches(r)] == ["4"], (summary, [r["run"] for r in rows if matches(r)])
PY
long=("$src/scenarios/traj3.yaml" --grid controller.kp.0=2000,3000,4000,5000 --seeds 24 -q
      --set errors.image_noise.enabled=true --set simulation.duration=4)
"$sim" sweep "${long[@]}" --out "$work/full" --jobs 2
"$sim" sweep "${long[@]}" --out "$work/killed" --jobs 2 & pid=$!; sleep 0.4; kill -9 $pid; wait $pid 2>/dev/null
[ ! -f "$work/killed/summary.csv" ] && ok || bad "killed sweep left a complete-looking summary"
"$sim" sweep "${long[@]}" --out "$work/killed" --jobs 2 --resume
cmp -s "$work/full/summary.csv" "$work/killed/summary.csv" && ok || bad "resumed sweep differs"
err=$("$sim" sweep "${sweep[@]}" --grid controller.kp.1=1,abc --out "$work/badsweep" 2>&1); rc=$?
[ $rc -eq 2 ] && [[ $err == *"expected a number"* ]] && [ ! -e "$work/badsweep" ] && ok || bad "bad sweep: rc $rc '$err'"

# A video is an observer: the CSV is the same bytes with and without it; ffprobe reads it.
mkdir -p "$work/vid"
"$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.5 --out "$work/vid/plain.csv" -q
"$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.5 --out "$work/vid/with.csv" -q \
  --video "$work/vid/traj3.mp4" --snapshot t=0.25
cmp -s <(tail -n +2 "$work/vid/plain.csv") <(tail -n +2 "$work/vid/with.csv") && ok || bad "video changed the run"
[ -f "$work/vid/with_t0.25.png" ] && ok || bad "snapshot missing"
if command -v ffprobe >/dev/null; then
  n=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$work/vid/traj3.mp4")
  [ "$n" = "13" ] && ok || bad "ffprobe reads $n frames, want 13 (0.5 s at 25 fps)"
fi
err=$("$sim" run "$src/scenarios/traj3.yaml" --snapshot t=soon --out "$work/vid/bad.csv" 2>&1); rc=$?
[ $rc -eq 2 ] && [ ! -e "$work/vid/bad.csv" ] && ok || bad "bad snapshot: rc $rc '$err'"
# H.264 by default, GIF by its extension, at the size asked; a listed camera's scenario too.
if command -v ffprobe >/dev/null; then
  "$sim" run "$src/scenarios/free_camera.yaml" --set simulation.duration=0.5 --out "$work/vid/free.csv" -q \
    --video "$work/vid/free.gif" --video-size 320x240 --video-curves --video-trail 0.2
  p=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,width,height,nb_read_frames \
        -of csv=p=0 "$work/vid/free.gif")
  [ "$p" = "gif,320,240,5" ] && ok || bad "free_camera GIF: '$p', want gif,320,240,5 (rows to 0.49 s: frames at 0 .. 0.4 s, 10 fps)"
  p=$(ffprobe -v error -select_streams v:0 -show_entries stream=codec_name,width,height,pix_fmt -of csv=p=0 "$work/vid/traj3.mp4")
  [ "$p" = "h264,640,588,yuv420p" ] && ok || bad "traj3 video: '$p', want h264,640,588,yuv420p (both views 540 px tall, two 24 px bands)"
fi
for bad_opt in "--video-size 12" "--video-size 641x480" "--video-views overhead,front" "--video-trail -2" "--video-fps 0"; do
  # shellcheck disable=SC2086
  err=$("$sim" run "$src/scenarios/traj3.yaml" --out "$work/vid/bad.csv" --video "$work/vid/bad.mp4" $bad_opt 2>&1); rc=$?
  [ $rc -eq 2 ] && [[ $err == "vservo-sim: error: ${bad_opt%% *}"* ]] && [ "$(wc -l <<< "$err")" -eq 1 ] &&
    [ ! -e "$work/vid/bad.csv" ] && [ ! -e "$work/vid/bad.mp4" ] && ok || bad "$bad_opt: rc $rc '$err'"
done

"$sim" validate "$src/scenarios/traj2.yaml" >/dev/null && ok || bad "validate"
# validate counts round(duration / step) steps: round(0.37 s / 1e-4 s) = 3700.
v=$("$sim" validate "$src/scenarios/traj2.yaml" --set simulation.duration=0.37) &&
  [ "$v" = "$src/scenarios/traj2.yaml: ok (traj2, 3700 steps)" ] && ok || bad "validate: '$v'"
# --version is the project's version (CMakeLists.txt).
want=$(sed -n 's/^project(vservo-sim VERSION \([0-9.]*\).*/\1/p' "$src/CMakeLists.txt")
[ -n "$want" ] && [ "$("$sim" --version | head -1)" = "vservo-sim $want" ] && ok || bad "--version is not $want"
# config prints the scenario as run: a --set value resolved in place (one element of a list),
# and a default computed from another key: image_noise.sigma = max / 3 (the same division in
# Python's doubles); the numbers read back exactly (shortest round-trip text). columns lists
# the CSV's columns in file order with the units the sidecar and the schema page give them.
"$sim" config "$src/scenarios/traj3.yaml" --set controller.kp.1=3210 --set errors.image_noise.max=0.6 \
  > "$work/config.yaml" && ok || bad "config exit code"
"$sim" columns > "$work/columns.txt" && ok || bad "columns exit code"
python3 - "$work/config.yaml" "$work/columns.txt" "$out" "${out%.csv}.json" "$src/docs/scenario-schema.md" <<'PY' && ok || bad "config's values or columns' names and units"
import json, sys

def block_yaml(path):  # the subset `config` writes: nested maps, scalars, flow lists, ~
    def scalar(s):
        if s == "~": return None
        if s.startswith("["): return [scalar(x.strip()) for x in s[1:-1].split(",") if x.strip()]
        try: return float(s) if any(ch in s for ch in ".eE") or s in ("nan", "inf") else int(s)
        except ValueError: return s.strip('"')
    root = {}
    stack = [(-1, root)]
    for line in open(path):
        if not line.strip() or line.startswith(("#", "---", "...")): continue
        indent = len(line) - len(line.lstrip())
        key, _, value = line.strip().partition(":")
        while stack[-1][0] >= indent: stack.pop()
        parent = stack[-1][1]
        if value.strip(): parent[key] = scalar(value.strip())
        else:
            parent[key] = {}
            stack.append((indent, parent[key]))
    return root

c = block_yaml(sys.argv[1])
assert c["controller"]["kp"] == [4000.0, 3210.0, 20000.0], c["controller"]
assert c["errors"]["image_noise"]["max"] == 0.6
assert c["errors"]["image_noise"]["sigma"] == 0.6 / 3, c["errors"]["image_noise"]
assert c["robot"]["masses"] == [10.0, 5.0, 2.5] and c["trajectory"]["angular_velocity"] == 1.5707963267948966
assert c["simulation"]["step"] == 1e-4 and c["output"]["log_every"] == 8 and c["seed"] == 1

width = max(len(line.split()[0]) for line in open(sys.argv[2]))
def name_unit(line):  # "%-Ws %-24s %s", W the longest name: the units line up in one column
    name = line.split()[0]
    assert line[width] == " " and line[width + 1] != " ", line
    return name, line[width + 1:][:24].strip()
listed = [name_unit(line) for line in open(sys.argv[2])]
header = open(sys.argv[3]).readline().strip().split(",")
side = json.load(open(sys.argv[4]))
assert [n for n, _ in listed] == header, [n for n, _ in listed]
assert listed == [(c["name"], c["unit"]) for c in side["columns"]]
# The units are the schema page's: "| `qd1..3` | rad/s, rad/s, m/s |" is qd1 rad/s, ..., qd3 m/s.
doc = open(sys.argv[5]).read()
table = doc[doc.index("\n## CSV columns"):]
table = table[:table.index("\n## ", 1)]
documented = {}
for line in table.splitlines():
    if not line.startswith("| `"):
        continue
    cells = [c.strip() for c in line.split("|")]
    units = [x.strip() for x in cells[2].split(",")]
    for name in cells[1].replace("`", "").split(", "):
        if name.startswith("CAM_FEAT_"):  # a listed camera's: not the thesis SCARA's
            continue
        if name.endswith("1..3"):
            for i in range(3):
                documented[name[:-4] + str(i + 1)] = units[i] if len(units) == 3 else units[0]
        else:
            documented[name] = units[0]
assert dict(listed) == documented, set(dict(listed).items()) ^ set(documented.items())
# t, 17 per-joint triples (q_des ... residual), 2 frame indices, 10 image coordinates,
# 2 true lengths, 6 end point coordinates
assert len(header) == 1 + 17 * 3 + 2 + 10 + 2 + 6, len(header)
PY
# columns SCENARIO lists that run's own columns: six joints, a camera's image of four points.
"$sim" columns "$src/scenarios/free_camera.yaml" > "$work/columns_fc.txt" && ok || bad "columns SCENARIO exit code"
"$sim" run "$src/scenarios/free_camera.yaml" -q --out "$work/fc.csv" && ok || bad "free_camera run"
python3 - "$work/columns_fc.txt" "$work/fc.csv" <<'PY' && ok || bad "columns SCENARIO lists the run's columns"
import sys
listed = [line.split()[:2] for line in open(sys.argv[1])]
header = open(sys.argv[2]).readline().strip().split(",")
assert [n for n, _ in listed] == header, (listed[:5], header[:5])
units = dict(listed)
assert units["q6"] == "rad" and units["q1"] == "m" and units["cam_p4_v_des"] == "px" and units["cam_p1_seen"] == "1", units
PY

# Hardening (issue 9). Command-line mistakes: exit 2, one line, the program's own form.
check_cli() {  # expected-substring args...
  local want=$1; shift
  local err; err=$("$sim" "$@" 2>&1 >/dev/null); local rc=$?
  [ $rc -eq 2 ] || { bad "$*: exit $rc, want 2 ($err)"; return; }
  [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && [[ $err == "vservo-sim: error: "* ]] ||
    { bad "$*: not one 'vservo-sim: error:' line: $err"; return; }
  [[ $err == *"$want"* ]] || { bad "$*: '$err' lacks '$want'"; return; }
  ok
}
check_cli "--seeds 0: expected a whole number in [1, 1000000000]" sweep "$src/scenarios/traj3.yaml" --seeds 0 --out "$work/s0"
check_cli "--seeds" sweep "$src/scenarios/traj3.yaml" --seeds abc
check_cli "--jobs -1: expected 0 (all cores) to 4096" sweep "$src/scenarios/traj3.yaml" --jobs -1
check_cli "--bogus" run "$src/scenarios/traj3.yaml" --bogus
check_cli "--zip controller.kp.0=1,2,controller.kd.0=3: 'controller.kd.0' has 1 value but varies together (zip) with 'controller.kp.0', which has 2" \
  sweep "$src/scenarios/traj3.yaml" --zip controller.kp.0=1,2,controller.kd.0=3 --out "$work/z0"
check_cli "--grid controller.kp=[1,2,3: unclosed bracket" sweep "$src/scenarios/traj3.yaml" --grid 'controller.kp=[1,2,3' --out "$work/z1"
[ ! -e "$work/z0" ] && [ ! -e "$work/z1" ] && ok || bad "a refused axis wrote its folder"
check_cli "subcommand" 
check_cli "scenario is required" run
check_cli "empty value" run "$src/scenarios/traj3.yaml" --set simulation.step= --out "$work/e.csv"
check_cli "would overwrite its own .json sidecar" run "$src/scenarios/traj3.yaml" --out "$work/x.json"
check_cli "use a .mp4, .mkv, .avi or .gif" run "$src/scenarios/traj3.yaml" --video "$work/v.webm" --out "$work/v.csv"
[ ! -e "$work/x.json" ] && [ ! -e "$work/v.csv" ] && ok || bad "a refused command line wrote files"
"$sim" --help | grep -q "4 the modelled system failed" && ok || bad "--help lacks the exit codes"

# No user text reaches a shell: quotes, ;, $() and spaces in every name ffmpeg is given.
inj="o'q\"; touch PWNED1; \$(touch PWNED2) s"; mkdir -p "$work/$inj"
(cd "$work" && "$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.1 -q \
  --out "$inj/a'b; \$(touch PWNED3) \`touch PWNED4\`.csv" --snapshot t=0.05 \
  --video "$inj/v'\$(touch PWNED5); x.mp4") && ok || bad "run with a hostile output name"
# Crafted for a command line that quotes with '...': closes the quote, runs, reopens.
(cd "$work" && "$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.1 -q \
  --out "$work/inj2/x.csv" --video "v'; touch PWNED6; echo '.mp4" --snapshot t=0) 2>/dev/null
[ -z "$(ls "$work" | grep -x "PWNED[0-9]")" ] && ok || bad "a name ran a command: $(ls "$work" | grep -x "PWNED[0-9]")"
[ "$(ls "$work/$inj" | wc -l)" -eq 4 ] && [ -f "$work/v'; touch PWNED6; echo '.mp4" ] && ok ||
  bad "hostile names: outputs $(ls "$work/$inj")"

# Outputs: a snapshot after the end warns; non-files are never replaced; reasons are named.
err=$("$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.1 -q --out "$work/sn/x.csv" --snapshot t=9 2>&1); rc=$?
[ $rc -eq 0 ] && [[ $err == "vservo-sim: warning: --snapshot t=9: after the run's last row"* ]] && ok ||
  bad "snapshot past the end: rc $rc '$err'"
mkfifo "$work/fifo.csv"  # a node of our own: a device would do, but a bug here would replace it
err=$("$sim" run "$src/scenarios/traj3.yaml" -q --out "$work/fifo.csv" 2>&1); rc=$?
[ $rc -eq 1 ] && [ -p "$work/fifo.csv" ] && [[ $err == *"not a regular file"* ]] && ok || bad "--out FIFO: rc $rc '$err'"
err=$("$sim" run "$src/scenarios/traj3.yaml" -q --out "$work" 2>&1); rc=$?
[ $rc -eq 1 ] && [[ $err == *"is a directory, not replaced" ]] && ok || bad "--out DIR: rc $rc '$err'"
long=$(printf 'n%.0s' $(seq 300))
err=$("$sim" run "$src/scenarios/traj3.yaml" -q --out "$work/$long.csv" 2>&1); rc=$?
[ $rc -eq 1 ] && [[ $err == *"file name too long"* ]] && ok || bad "long name: rc $rc '$err'"
if [ "$(id -u)" -eq 0 ] && mkdir -p "$work/full" && mount -t tmpfs -o size=200k tmpfs "$work/full" 2>/dev/null; then
  err=$("$sim" run "$src/scenarios/traj3.yaml" -q --set simulation.duration=2 --out "$work/full/x.csv" 2>&1); rc=$?
  [ $rc -eq 1 ] && [[ $err == *"no space left on device"* ]] && [ -z "$(ls -A "$work/full")" ] && ok ||
    bad "disk full: rc $rc '$err', left $(ls -A "$work/full")"
  umount "$work/full"
else
  echo "note: disk-full check skipped (needs root and tmpfs)"
fi

# A run reproduces from its sidecar and from `config`: the same CSV bytes.
"$sim" run "$src/scenarios/fig5_6_1.yaml" --set simulation.duration=0.5 -q --out "$work/re/a.csv" &&
  "$sim" run "$work/re/a.json" -q --out "$work/re/b.csv" &&
  "$sim" config "$src/scenarios/fig5_6_1.yaml" --set simulation.duration=0.5 > "$work/re/r.yaml" &&
  "$sim" run "$work/re/r.yaml" -q --out "$work/re/c.csv" && ok || bad "re-run from the sidecar or config"
cmp -s "$work/re/a.csv" "$work/re/b.csv" && cmp -s "$work/re/a.csv" "$work/re/c.csv" && ok || bad "re-runs differ"

# A run-time failure of the modelled system: exit 4, the reason, the sidecar kept.
err=$("$sim" run "$src/scenarios/traj3_rendered.yaml" -q --set 'initial.q=[0,0,0.9]' --out "$work/lost.csv" 2>&1); rc=$?
[ $rc -eq 4 ] && [[ $err == *"mark ring not found"* ]] && [ -f "$work/lost.json" ] &&
  grep -q '"failed": true' "$work/lost.json" && ok || bad "model failure: rc $rc '$err'"

# The sweep summary is RFC 4180: a value with a comma or a quote stays one field.
printf 'scenario: %s\nset: [simulation.duration=0.01]\naxes:\n  - key: description\n    values: ["a,b", "say \\"hi\\"", plain]\n' \
  "$src/scenarios/traj3.yaml" > "$work/quote_sweep.yaml"
"$sim" sweep "$work/quote_sweep.yaml" --out "$work/qs" -q && ok || bad "sweep with commas in values"
python3 - "$work/qs/summary.csv" <<'PY' && ok || bad "summary.csv is not RFC 4180"
import csv, sys
rows = list(csv.reader(open(sys.argv[1], newline="")))
assert all(len(r) == len(rows[0]) for r in rows), [len(r) for r in rows]
assert [r[1] for r in rows[1:]] == ["a,b", 'say "hi"', "plain"], rows
PY

# Threads the process may not have: a sweep goes on with those it got (here 400 MB of address
# space hold a few 8 MB thread stacks, not 64). How much of it the libraries leave depends on
# the machine: the sweep either ends with every row, or, when even a run's memory is refused,
# with exit 1, one line naming it and the rows so far journalled; never a signal.
# Sanitizers reserve terabytes: not under them.
if [ -z "${VSERVO_SANITIZED:-}" ]; then
  err=$( (ulimit -v 400000; "$sim" sweep "$src/scenarios/traj3.yaml" --set simulation.duration=0.01 --seeds 40 \
     --jobs 64 --out "$work/nothreads" -q) 2>&1); rc=$?
  if [ $rc -eq 0 ]; then
    [ "$(wc -l < "$work/nothreads/summary.csv")" -eq 41 ] && ok || bad "sweep without its threads: rows"
  else
    [ $rc -eq 1 ] && [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && [[ $err == *"out of memory after"* ]] &&
      [ -f "$work/nothreads/summary.csv.partial" ] && ok || bad "sweep without its threads: rc $rc '$err'"
  fi
fi

# Stale temporary files of a killed run go the next time the program writes there.
mkdir -p "$work/stale"
"$sim" run "$src/scenarios/traj3.yaml" --out "$work/stale/x.csv" -q --set simulation.duration=1000 &
pid=$!; for _ in $(seq 200); do [ -n "$(ls -A "$work/stale")" ] && break; sleep 0.05; done
kill -9 $pid; wait $pid 2>/dev/null
[ -n "$(ls -A "$work/stale")" ] && ok || bad "kill -9 left no temporary file (test setup)"
"$sim" run "$src/scenarios/traj3.yaml" --out "$work/stale/y.csv" -q --set simulation.duration=0.1
[ "$(ls -A "$work/stale")" = "$(printf 'y.csv\ny.json')" ] && ok || bad "stale files kept: $(ls -A "$work/stale")"

# Outputs (issue 12). --out -: the CSV on standard output, the same bytes as a file; the
# summary on standard error; no sidecar anywhere.
mkdir -p "$work/stdout" && cd "$work/stdout"
"$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.2 --out "$work/stdout/file.csv" -q
"$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.2 --out - > "$work/stdout/piped" 2> "$work/stdout/err" &&
  cmp -s "$work/stdout/piped" "$work/stdout/file.csv" && ok || bad "--out - differs from the file"
grep -q "max |e| (image)" "$work/stdout/err" && ok || bad "--out -: no summary on standard error"
[ "$(ls -A "$work/stdout")" = "$(printf 'err\nfile.csv\nfile.json\npiped')" ] && ok || bad "--out - wrote $(ls -A "$work/stdout")"
cd - > /dev/null
# output.columns from the command line: the header holds t and the columns asked for.
"$sim" run "$src/scenarios/traj3.yaml" --set simulation.duration=0.1 --set output.columns=q,e --out - 2>/dev/null |
  head -1 | grep -qx "t,q1,q2,q3,e1,e2,e3" && ok || bad "output.columns header"
"$sim" run "$src/scenarios/traj3.yaml" --set output.columns=q,nope --out "$work/nope.csv" 2> "$work/nope.err"
[ $? -eq 2 ] && grep -q "output.columns\[1\]: 'nope' is no column" "$work/nope.err" && [ ! -e "$work/nope.csv" ] &&
  ok || bad "a bad output.columns name: $(cat "$work/nope.err")"

echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
