#!/usr/bin/env bash
# Runs a vservo-sim sweep as N shards with GNU parallel, on this machine or over ssh, then
# merges them: DIR/summary.csv is byte for byte what one `vservo-sim sweep` would write.
#
# Usage:
#   scripts/sweep_parallel.sh -n N -o DIR [options] -- SCENARIO_OR_SWEEPFILE [sweep args...]
#
#   -n, --shards N     number of shards (shard K runs the runs with index % N == K - 1)
#   -o, --out DIR      output: shard K in DIR/shard_K, the merged sweep in DIR (summary.csv,
#                      manifest.json, timing.csv), logs in DIR/logs/
#   -j, --slots J      shards running at once on each host (default: this machine
#                      min(N, cores); over ssh 1 per host)
#   -t, --threads T    threads of each shard (`sweep --jobs T`; default: the host's cores
#                      divided by J, at least 1). Not added if the sweep args give --jobs/-j
#   --hosts H1,H2,...  run the shards over ssh (GNU parallel's --sshlogin; ":" is this
#                      machine, "4/host" allows 4 slots there, "user@host" works)
#   --bin PATH         the simulator (default: build/vservo-sim of this checkout)
#   --resume           continue an interrupted run: passed to every shard (runs already in a
#                      shard's summary are skipped), then merged again
#   -q, --quiet        print nothing but errors
#   -h, --help         this text
#
# Everything after `--` goes to `vservo-sim sweep` unchanged (the scenario or sweep file,
# --grid, --range, --seeds, --set, --keep-traces, ...); --out and --shard are set here and
# must not be in it. Relative paths are relative to the current directory.
#
# Over ssh (--hosts): every host must have the same checkout at the same absolute path and
# the simulator built at the same path (the command run there is `cd $PWD && BIN sweep ...`,
# with this machine's $PWD and the absolute BIN), plus perl (GNU parallel's remote wrapper).
# Use ssh keys (no password prompts). The shards write DIR/shard_K on the host that runs
# them, and the merge runs here: DIR must be on a filesystem every host shares (NFS home,
# cluster scratch). Without one, copy each host's DIR/shard_K back here (rsync) and run
# `vservo-sim merge DIR/shard_1 ... DIR/shard_N --out DIR` yourself; this script stops with
# "shard K: no summary here" in that case.
#
# Examples:
#   scripts/sweep_parallel.sh -n 3 -j 3 -o runs/gains -- scenarios/studies/traj3_gains.yaml
#   scripts/sweep_parallel.sh -n 8 --hosts nodeA,nodeB -o /nfs/runs/mc -- \
#       scenarios/fig5_6_1.yaml --seeds 1000
#   scripts/sweep_parallel.sh -n 8 --hosts nodeA,nodeB -o /nfs/runs/mc --resume -- \
#       scenarios/fig5_6_1.yaml --seeds 1000          # after an interruption
#
# Exit codes: 0 done; 2 bad usage; otherwise the failing shard's or merge's exit code (2 bad
# input, 1 cannot write, 130 interrupted: continue with --resume), with one line on stderr
# naming the shard and its first error; every shard's output is in DIR/logs/shard_K.log(.err).
set -uo pipefail

PROG=sweep_parallel.sh
. "$(dirname "${BASH_SOURCE[0]}")/sweep_shards.sh"
say() { ((quiet)) || printf '%s\n' "$*"; }

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
shards="" slots="" threads="" hosts="" bin="$repo/build/vservo-sim" out="" resume=0 quiet=0
while [ $# -gt 0 ]; do
  case $1 in
    -n|--shards) need "$@"; shards=$2; shift 2 ;;
    -j|--slots) need "$@"; slots=$2; shift 2 ;;
    -t|--threads) need "$@"; threads=$2; shift 2 ;;
    -o|--out) need "$@"; out=$2; shift 2 ;;
    --hosts) need "$@"; hosts=$2; shift 2 ;;
    --bin) need "$@"; bin=$2; shift 2 ;;
    --resume) resume=1; shift ;;
    -q|--quiet) quiet=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) die 2 "unknown option '$1' (sweep arguments go after --; see --help)" ;;
  esac
done
sweep_args=("$@")

check_common
[ -z "$slots" ] || is_count "$slots" || die 2 "-j '$slots': expected a whole number >= 1"
[ -z "$threads" ] || is_count "$threads" || die 2 "-t '$threads': expected a whole number >= 1"
command -v parallel >/dev/null || die 2 "GNU parallel is not installed (Debian: apt-get install parallel)"

# The sweep arguments: --out and --shard belong to this script; --resume is ours too;
# a --jobs there wins over -t.
filter_sweep_args "set by -n"
if ((user_jobs)) && [ -n "$threads" ]; then
  die 2 "-t and --jobs after -- both set the threads of a shard: give one"
fi

mkdir -p "$out" 2>/dev/null || die 1 "$out: cannot create the folder"
out=$(cd "$out" && pwd)
check_bin_and_reuse  # a previous run's shards are not half reused without --resume

if [ -n "$hosts" ]; then
  : "${slots:=1}"
  login=(--sshlogin "$hosts")
  where="hosts $hosts"
else
  cores=$(nproc 2>/dev/null || echo 1)
  if [ -z "$slots" ]; then slots=$((shards < cores ? shards : cores)); fi
  login=()
  where="this machine"
fi

# The command of shard {} (GNU parallel's replacement string), as shell code run on the host.
q() { printf '%q' "$1"; }
cmd="cd $(q "$PWD") && $(q "$bin") sweep"
for a in "${args[@]}"; do cmd+=" $(q "$a")"; done
cmd+=" --shard {}/$shards --out $(q "$out")/shard_{}"
((resume)) && cmd+=" --resume"
if ! ((user_jobs)); then
  if [ -n "$threads" ]; then
    cmd+=" --jobs $threads"
  else # the host's cores / slots, at least 1 (evaluated on the host)
    cmd+=" --jobs \$(( \$(nproc) / $slots > 0 ? \$(nproc) / $slots : 1 ))"
  fi
fi

logs="$out/logs"
mkdir -p "$logs" || die 1 "$logs: cannot create the folder"
rm -f "$logs"/shard_*.log "$logs"/shard_*.log.err "$logs"/shard_*.log.seq "$logs/joblog.tsv"
say "$PROG: $shards shards on $where, $slots at once per host; logs in $logs"
start=$(date +%s.%N)
parallel --will-cite --halt soon,fail=1 -j "$slots" "${login[@]}" \
  --joblog "$logs/joblog.tsv" --results "$logs/shard_{}.log" \
  "$cmd" ::: $(seq 1 "$shards") >"$logs/parallel.log" 2>&1
status=$?

if [ $status -ne 0 ]; then
  # The first failed shard in the job log: Seq Host Starttime JobRuntime Send Receive Exitval Signal
  read -r k host code sig < <(awk -F'\t' 'NR > 1 && ($7 != 0 || $8 != 0) { print $1, $2, $7, $8; exit }' \
    "$logs/joblog.tsv" 2>/dev/null)
  if [ -n "${k:-}" ]; then
    err="$logs/shard_$k.log.err"
    line=$(grep -m1 'error:' "$err" 2>/dev/null || tail -n1 "$err" 2>/dev/null)
    [ "$sig" != 0 ] && code=$((128 + sig))
    [ "$code" = 130 ] && line="${line:-interrupted}; continue with --resume"
    [ "$code" = 255 ] && line="${line:-ssh failed}"
    [ "$host" = ":" ] && host="this machine"
    printf '%s: error: shard %s/%s failed (exit %s on %s): %s [logs: %s]\n' \
      "$PROG" "$k" "$shards" "$code" "$host" "${line:-no message}" "$logs" >&2
    [ "$code" -gt 0 ] 2>/dev/null && exit "$code"
    exit 1
  fi
  [ $status -ge 128 ] && die 130 "interrupted; continue with --resume (logs: $logs)"
  die 1 "GNU parallel failed (exit $status): $(grep -v '^$' "$logs/parallel.log" | tail -n1) [logs: $logs]"
fi

dirs=()
for ((k = 1; k <= shards; k++)); do
  [ -f "$out/shard_$k/summary.csv" ] \
    || die 1 "shard $k: no summary here ($out/shard_$k/summary.csv): with --hosts, DIR must be on a filesystem every host shares (see --help)"
  dirs+=("$out/shard_$k")
done
merged=$("$bin" merge "${dirs[@]}" --out "$out" 2>&1)
status=$?
[ $status -eq 0 ] || die $status "merge failed: $(printf '%s\n' "$merged" | tail -n1)"
end=$(date +%s.%N)
say "$merged"
say "$(awk -v a="$start" -v b="$end" -v p="$PROG" -v o="$out" 'BEGIN { printf "%s: done in %.1f s wall: %s/summary.csv", p, b - a, o }')"
