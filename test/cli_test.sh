#!/usr/bin/env bash
# End-to-end checks of the vservo-sim binary: exit codes, one-line errors, files written
# (or not), byte-identical reruns. Usage: cli_test.sh VSERVO_SIM SOURCE_DIR
set -u
sim=$1; src=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fails=0; passes=0
ok()  { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

# --version matches the project version
v=$("$sim" --version) && [[ $v =~ ^vservo-sim\ [0-9]+\.[0-9]+\.[0-9]+$ ]] && ok || bad "--version: '$v'"
"$sim" --help >/dev/null && ok || bad "--help exit code"

# A run writes CSV + sidecar under the final names, nothing temporary left behind.
out=$work/run/t3.csv
"$sim" run "$src/scenarios/traj3.yaml" --out "$out" --set simulation.duration=0.5 -q && ok || bad "run exit code"
[ -f "$out" ] && [ -f "${out%.csv}.json" ] && ok || bad "run outputs missing"
[ "$(head -c 2 "$out")" = "t," ] && ok || bad "CSV header"
rows=$(($(wc -l < "$out") - 1)); [ "$rows" -eq 625 ] && ok || bad "rows: $rows, want 5000/8"
ls "$work/run" | grep -q tmp && bad "temporary file left" || ok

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

# Interrupted: no file under the final name, no temporary left.
mkdir -p "$work/int"
"$sim" run "$src/scenarios/traj3.yaml" --out "$work/int/x.csv" -q --set simulation.duration=1000 2>/dev/null &
pid=$!; sleep 0.3; kill -INT $pid; wait $pid; rc=$?
[ $rc -eq 130 ] && [ -z "$(ls -A "$work/int")" ] && ok || bad "interrupt: rc $rc, left $(ls "$work/int")"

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

"$sim" validate "$src/scenarios/traj2.yaml" >/dev/null && ok || bad "validate"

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
check_cli "subcommand" 
check_cli "scenario is required" run
check_cli "empty value" run "$src/scenarios/traj3.yaml" --set simulation.step= --out "$work/e.csv"
check_cli "would overwrite its own .json sidecar" run "$src/scenarios/traj3.yaml" --out "$work/x.json"
check_cli "use a .mp4, .avi or .mkv" run "$src/scenarios/traj3.yaml" --video "$work/v.webm" --out "$work/v.csv"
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
# space hold a few 8 MB thread stacks, not 64). Sanitizers reserve terabytes: not under them.
if [ -z "${VSERVO_SANITIZED:-}" ]; then
  (ulimit -v 400000; "$sim" sweep "$src/scenarios/traj3.yaml" --set simulation.duration=0.01 --seeds 40 \
     --jobs 64 --out "$work/nothreads" -q) && [ "$(wc -l < "$work/nothreads/summary.csv")" -eq 41 ] && ok ||
    bad "sweep without its threads"
fi

# Stale temporary files of a killed run go the next time the program writes there.
mkdir -p "$work/stale"
"$sim" run "$src/scenarios/traj3.yaml" --out "$work/stale/x.csv" -q --set simulation.duration=1000 &
pid=$!; sleep 0.3; kill -9 $pid; wait $pid 2>/dev/null
[ -n "$(ls -A "$work/stale")" ] && ok || bad "kill -9 left no temporary file (test setup)"
"$sim" run "$src/scenarios/traj3.yaml" --out "$work/stale/y.csv" -q --set simulation.duration=0.1
[ "$(ls -A "$work/stale")" = "$(printf 'y.csv\ny.json')" ] && ok || bad "stale files kept: $(ls -A "$work/stale")"

echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
