#!/usr/bin/env bash
# Runs a vservo-sim sweep on a Slurm cluster: a job array with one shard per array task
# (#SBATCH --array=1-N), then a merge job that starts when every task has succeeded
# (--dependency=afterok:ARRAY_JOB_ID). DIR/summary.csv is then byte for byte what one
# `vservo-sim sweep` would write.
#
# Usage:
#   scripts/sweep_slurm.sh -n N -o DIR [options] -- SCENARIO_OR_SWEEPFILE [sweep args...]
#
#   -n, --shards N         number of shards = array tasks (task K runs the runs with
#                          index % N == K - 1)
#   -o, --out DIR          output: shard K in DIR/shard_K, the merged sweep in DIR, Slurm logs
#                          in DIR/logs/ (shard_K.out, merge.out), the job scripts in DIR/slurm/
#   -c, --cpus-per-task C  CPUs of each task (default 1); the shard runs `sweep --jobs C`
#                          (not added if the sweep args give --jobs/-j)
#   --time T               time limit of each task (sbatch --time, e.g. 00:30:00)
#   --partition P          sbatch --partition
#   --account A            sbatch --account
#   --mem M                memory of each task (sbatch --mem, e.g. 1G)
#   --max-running M        at most M tasks at once (--array=1-N%M)
#   --sbatch-opt OPT       any other sbatch option for both jobs, e.g. --sbatch-opt --qos=short
#                          (repeatable)
#   --bin PATH             the simulator (default: build/vservo-sim of this checkout)
#   --resume               pass --resume to every shard (continue an interrupted sweep in
#                          DIR); a task that Slurm requeues resumes by itself either way
#   --dry-run              print the two job scripts and the sbatch commands; submit nothing,
#                          write nothing (works without Slurm)
#   -h, --help             this text
#
# Everything after `--` goes to `vservo-sim sweep` unchanged (the scenario or sweep file,
# --grid, --range, --seeds, --set, ...); --out and --shard are set here and must not be in it.
# The jobs run `cd $PWD` (this directory at submission) and the absolute BIN: the checkout,
# the build and DIR must be on a filesystem the compute nodes see (home, cluster scratch).
#
# If a shard fails, the merge job is cancelled (--kill-on-invalid-dep=yes): read
# DIR/logs/shard_K.out, fix, and submit again with --resume (finished runs are kept).
#
# Examples:
#   scripts/sweep_slurm.sh -n 20 -c 4 --time 00:20:00 -o runs/mc --dry-run -- \
#       scenarios/fig5_6_1.yaml --seeds 2000
#   scripts/sweep_slurm.sh -n 20 -c 4 --time 00:20:00 -o runs/mc -- scenarios/fig5_6_1.yaml --seeds 2000
#   squeue -u "$USER"; cat runs/mc/logs/merge.out
#
# Exit codes: 0 submitted (or printed); 2 bad usage; 1 sbatch failed or a file could not be
# written; one line on stderr.
set -uo pipefail

PROG=sweep_slurm.sh
. "$(dirname "${BASH_SOURCE[0]}")/sweep_shards.sh"

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
shards="" out="" cpus=1 time_limit="" partition="" account="" mem="" max_running=""
bin="$repo/build/vservo-sim" resume=0 dry=0 extra=()
while [ $# -gt 0 ]; do
  case $1 in
    -n|--shards) need "$@"; shards=$2; shift 2 ;;
    -o|--out) need "$@"; out=$2; shift 2 ;;
    -c|--cpus-per-task) need "$@"; cpus=$2; shift 2 ;;
    --time) need "$@"; time_limit=$2; shift 2 ;;
    --partition) need "$@"; partition=$2; shift 2 ;;
    --account) need "$@"; account=$2; shift 2 ;;
    --mem) need "$@"; mem=$2; shift 2 ;;
    --max-running) need "$@"; max_running=$2; shift 2 ;;
    --sbatch-opt) need "$@"; extra+=("$2"); shift 2 ;;
    --bin) need "$@"; bin=$2; shift 2 ;;
    --resume) resume=1; shift ;;
    --dry-run) dry=1; shift ;;
    -h|--help) usage; exit 0 ;;
    --) shift; break ;;
    *) die 2 "unknown option '$1' (sweep arguments go after --; see --help)" ;;
  esac
done
sweep_args=("$@")

check_common
is_count "$cpus" || die 2 "-c '$cpus': expected a whole number >= 1"
[ -z "$max_running" ] || is_count "$max_running" || die 2 "--max-running '$max_running': expected a whole number >= 1"
for o in "${extra[@]}"; do
  [[ $o == -* ]] || die 2 "--sbatch-opt '$o': expected an sbatch option such as --qos=short"
  [[ $o == *$'\n'* ]] && die 2 "--sbatch-opt: no newlines"
done

filter_sweep_args "the array tasks (-n)"

case $out in /*) ;; *) out="$PWD/$out" ;; esac
out=${out%/}
check_bin_and_reuse

q() { printf '%q' "$1"; }
name="vsweep-$(basename "$out")"
common=""
[ -n "$partition" ] && common+="#SBATCH --partition=$partition"$'\n'
[ -n "$account" ] && common+="#SBATCH --account=$account"$'\n'
for o in "${extra[@]}"; do common+="#SBATCH $o"$'\n'; done

sweep_cmd="$(q "$bin") sweep"
for a in "${args[@]}"; do sweep_cmd+=" $(q "$a")"; done
sweep_cmd+=" --shard \"\$SLURM_ARRAY_TASK_ID/$shards\" --out $(q "$out")/shard_\"\$SLURM_ARRAY_TASK_ID\""
((user_jobs)) || sweep_cmd+=" --jobs \"\${SLURM_CPUS_PER_TASK:-$cpus}\""
sweep_cmd+=" \$resume"

shard_script="#!/bin/bash
# vservo-sim sweep, shards 1..$shards of $out (written by scripts/$PROG)
#SBATCH --job-name=$name
#SBATCH --array=1-$shards${max_running:+%$max_running}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=$cpus
${time_limit:+#SBATCH --time=$time_limit
}${mem:+#SBATCH --mem=$mem
}#SBATCH --output=$out/logs/shard_%a.out
${common}set -euo pipefail
cd $(q "$PWD")
resume=$( ((resume)) && echo --resume)
# a task that Slurm requeued (preemption, node failure) continues its own journal
if [ \"\${SLURM_RESTART_COUNT:-0}\" -gt 0 ]; then resume=--resume; fi
exec $sweep_cmd
"

merge_script="#!/bin/bash
# vservo-sim merge of the $shards shards of $out (written by scripts/$PROG)
#SBATCH --job-name=$name-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --kill-on-invalid-dep=yes
#SBATCH --output=$out/logs/merge.out
${common}set -euo pipefail
cd $(q "$PWD")
dirs=()
for k in \$(seq 1 $shards); do dirs+=($(q "$out")/shard_\"\$k\"); done
exec $(q "$bin") merge \"\${dirs[@]}\" --out $(q "$out")
"

shard_file="$out/slurm/shards.sbatch"
merge_file="$out/slurm/merge.sbatch"
if ((dry)); then
  printf '# ---- %s\n%s\n# ---- %s\n%s\n' "$shard_file" "$shard_script" "$merge_file" "$merge_script"
  printf '# ---- would run (nothing was written or submitted):\n'
  printf 'mkdir -p %s %s\n' "$(q "$out/logs")" "$(q "$out/slurm")"
  printf 'sbatch --parsable %s            # -> ARRAY_JOB_ID\n' "$(q "$shard_file")"
  printf 'sbatch --parsable --dependency=afterok:ARRAY_JOB_ID %s\n' "$(q "$merge_file")"
  exit 0
fi

command -v sbatch >/dev/null || die 2 "sbatch not found: not on a Slurm login node? (--dry-run prints the job scripts)"
mkdir -p "$out/logs" "$out/slurm" || die 1 "$out: cannot create the folders"
if ! printf '%s' "$shard_script" >"$shard_file" || ! printf '%s' "$merge_script" >"$merge_file"; then
  die 1 "$out/slurm: cannot write the job scripts"
fi

if ! jid=$(sbatch --parsable "$shard_file" 2>&1); then
  die 1 "sbatch $shard_file failed: $(printf '%s\n' "$jid" | tail -n1)"
fi
jid=${jid%%;*} # "jobid;cluster" on multi-cluster sites
[[ $jid =~ ^[0-9]+$ ]] || die 1 "sbatch $shard_file: unexpected answer '$jid'"
if ! mid=$(sbatch --parsable --dependency="afterok:$jid" "$merge_file" 2>&1); then
  die 1 "sbatch $merge_file failed: $(printf '%s\n' "$mid" | tail -n1) (the array job $jid is queued: scancel $jid, or merge by hand)"
fi
mid=${mid%%;*}
echo "$PROG: submitted array job $jid (shards 1-$shards) and merge job $mid (after all succeed)"
echo "  logs: $out/logs/shard_K.out, $out/logs/merge.out; result: $out/summary.csv"
