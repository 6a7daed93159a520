#!/usr/bin/env bash
# Plants each mutant of test/mutants/mutants.txt, one at a time, in a scratch copy of the
# repository, rebuilds, runs the suite and prints the kill table (docs in test/mutants/README.md).
#
#   test/mutants/run.sh [--only ID,ID...] [--scratch DIR] [--jobs N] [--with-checksums]
#
# The copy is of the working tree as git sees it (tracked and untracked, not ignored files), so
# uncommitted tests count. The byte-checksum test of the shipped scenarios is left out unless
# --with-checksums: it catches nearly every engine change and says nothing about which
# behaviour broke, and the mutants are there to measure the tests that do.
# Exit: 0 every mutant killed, 1 a mutant survived or could not be planted or built,
# 2 bad arguments, 3 the unmutated suite fails.
set -u
root=$(cd "$(dirname "$0")/../.." && pwd)
list=$root/test/mutants/mutants.txt
only="" scratch="" jobs=$(nproc) checksums=0
while (($#)); do
  case $1 in
    --only) only=${2:-}; shift ;;
    --scratch) scratch=${2:-}; shift ;;
    --jobs) jobs=${2:-}; shift ;;
    --with-checksums) checksums=1 ;;
    -h|--help) sed -n 2,12p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "run.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "run.sh: --jobs: expected a whole number >= 1, got '$jobs'" >&2; exit 2; }
command -v python3 >/dev/null || { echo "run.sh: needs python3 (scripts/setup.sh --all)" >&2; exit 2; }

# The list as tab-separated records: id, file, from, to, area, catch (escapes decoded).
records=$(python3 - "$list" "$only" <<'EOF'
import sys
path, only = sys.argv[1], [s for s in sys.argv[2].split(",") if s]
def fail(line, msg):
    sys.exit(f"{path}:{line}: {msg}")
mutants, cur = [], None
for n, raw in enumerate(open(path, encoding="utf-8"), 1):
    line = raw.rstrip("\n")
    if not line.strip() or line.lstrip().startswith("#"):
        continue
    if line.startswith("[") and line.endswith("]"):
        cur = {"id": line[1:-1], "line": n}
        mutants.append(cur)
        continue
    key, sep, value = line.partition("=")
    key = key.strip()
    if not sep or cur is None or key not in ("file", "from", "to", "area", "catch"):
        fail(n, f"expected '[id]' or one of file, from, to, area, catch = value, got '{line}'")
    if key in cur:
        fail(n, f"{cur['id']}: '{key}' given twice")
    value = value.strip()
    if key in ("from", "to"):  # \n and \t written as escapes, \\ for a backslash
        value = value.encode().decode("unicode_escape")
    cur[key] = value
ids = set()
for m in mutants:
    for k in ("file", "from", "to", "area", "catch"):
        if k not in m:
            fail(m["line"], f"{m['id']}: '{k}' missing")
    if m["id"] in ids:
        fail(m["line"], f"{m['id']}: id used twice")
    ids.add(m["id"])
unknown = [i for i in only if i not in ids]
if unknown:
    sys.exit(f"{path}: --only: no mutant named {', '.join(unknown)}")
for m in mutants:
    if only and m["id"] not in only:
        continue
    enc = lambda s: s.encode("unicode_escape").decode().replace("\t", "\\t")
    print("\t".join([m["id"], m["file"], enc(m["from"]), enc(m["to"]), m["area"], m["catch"]]))
EOF
) || exit 2

if [ -z "$scratch" ]; then scratch=$(mktemp -d /tmp/vservo-mutants.XXXXXX); fi
mkdir -p "$scratch/src" || exit 2
src=$scratch/src build=$scratch/build
echo "run.sh: scratch copy in $scratch" >&2
# Into a reused scratch folder only the files that differ are copied, with a new time stamp:
# the scratch build then recompiles exactly what changed.
incoming=$scratch/incoming
rm -rf "$incoming" && mkdir -p "$incoming" || exit 2
(cd "$root" && git ls-files -z -co --exclude-standard | while IFS= read -r -d '' f; do
   [ -f "$f" ] && printf '%s\0' "$f"; done | tar --null -T - -cf -) | tar -C "$incoming" -xf - || exit 2
(cd "$incoming" && find . -type f -print0) | while IFS= read -r -d '' f; do
  cmp -s "$incoming/$f" "$src/$f" && continue
  mkdir -p "$(dirname "$src/$f")" && cp "$incoming/$f" "$src/$f" || exit 2
done || exit 2
rm -rf "$incoming"

# The suite, as ctest runs it, without the checksum test unless asked for.
exclude=(-E '^thesis_checksums$'); ((checksums)) && exclude=()
suite() {  # log => rc
  ctest --test-dir "$build" -j"$jobs" --timeout 300 --stop-on-failure "${exclude[@]}" \
    </dev/null >"$1" 2>&1
}
build_all() { cmake --build "$build" -j"$jobs" </dev/null >"$1" 2>&1; }

cmake -S "$src" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=ON >"$scratch/configure.log" 2>&1 ||
  { echo "run.sh: configure failed, see $scratch/configure.log" >&2; exit 3; }
build_all "$scratch/baseline-build.log" || { echo "run.sh: the unmutated tree does not build, see $scratch/baseline-build.log" >&2; exit 3; }
suite "$scratch/baseline-tests.log" || { echo "run.sh: the unmutated suite fails, see $scratch/baseline-tests.log" >&2; exit 3; }

# plant FILE FROM TO: exactly one occurrence, else the mutant is stale.
plant() {
  python3 - "$src/$1" "$2" "$3" <<'EOF'
import sys
path, old, new = sys.argv[1], *(a.encode().decode("unicode_escape") for a in sys.argv[2:4])
text = open(path, encoding="utf-8").read()
n = text.count(old)
if n != 1:
    sys.exit(f"'from' found {n} times")
open(path, "w", encoding="utf-8").write(text.replace(old, new))
EOF
}

table=() survived=0 total=0
while IFS=$'\t' read -r -u 3 id file from to area catch; do
  [ -n "$id" ] || continue
  total=$((total + 1))
  log=$scratch/$id
  cp -p "$src/$file" "$log.orig" 2>/dev/null || { table+=("$id	$area	STALE	no file $file"); survived=$((survived + 1)); continue; }
  start=$SECONDS
  if ! why=$(plant "$file" "$from" "$to" 2>&1); then
    result="STALE" by="$why"
  elif ! build_all "$log.build.log"; then
    result="NOT BUILT" by="see $log.build.log"
  elif suite "$log.tests.log"; then
    result="SURVIVED" by="(expected: $catch)"
  else
    result="killed"
    by=$(sed -n '/tests FAILED:/,$p' "$log.tests.log" | grep -E '^\s+[0-9]+ - ' |
         sed -E 's/^\s+[0-9]+ - (.*) \((Failed|Timeout|SEGFAULT|Subprocess aborted|[A-Za-z ]+)\)$/\1 [\2]/' |
         paste -sd ';' -)
    [ -n "$by" ] || by="(see $log.tests.log)"
  fi
  # The original back, with a new time stamp so the next build recompiles it.
  cp "$log.orig" "$src/$file" && touch "$src/$file"
  [ "$result" = killed ] || survived=$((survived + 1))
  table+=("$id	$area	$result	$by	$((SECONDS - start)) s")
  printf '%-34s %-9s %s\n' "$id" "$result" "$by" >&2
done 3<<<"$records"

echo
printf '%-34s %-8s %-9s %s\n' "mutant" "area" "result" "caught by"
for row in "${table[@]}"; do
  IFS=$'\t' read -r id area result by secs <<<"$row"
  printf '%-34s %-8s %-9s %s (%s)\n' "$id" "$area" "$result" "$by" "${secs:-0 s}"
done
echo
echo "$((total - survived)) of $total mutants killed"
((survived == 0))
