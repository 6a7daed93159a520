#!/usr/bin/env bash
# The shipped scenarios' outputs stay the same bytes: the SHA-256 of each CSV trace and of its
# sidecar's metrics block against test/thesis_checksums.txt. An intended change of results
# rewrites the file: test/thesis_checksums.sh VSERVO_SIM SOURCE_DIR --write
set -u
sim=$1; src=$2; mode=${3:-}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
list=$src/test/thesis_checksums.txt
: > "$work/now.txt"
for f in "$src"/scenarios/*.yaml; do
  n=$(basename "$f" .yaml)
  "$sim" run "$f" -q --out "$work/$n.csv" 2>/dev/null
  rc=$?; [ $rc -eq 0 ] || [ $rc -eq 3 ] || { echo "FAIL: $n: exit $rc"; }
  csv=$(sha256sum < "$work/$n.csv" | cut -c1-64)
  metrics=$(python3 -c 'import json,sys; print(json.dumps(json.load(open(sys.argv[1]))["metrics"], sort_keys=True))' \
            "$work/$n.json" | sha256sum | cut -c1-64)
  echo "$n $csv $metrics" >> "$work/now.txt"
done
if [ "$mode" = "--write" ]; then cp "$work/now.txt" "$list"; echo "wrote $list"; exit 0; fi
fails=0 passes=0
while read -r n csv metrics; do
  want=$(grep "^$n " "$list" 2>/dev/null)
  if [ "$want" = "$n $csv $metrics" ]; then passes=$((passes + 1))
  else echo "FAIL: $n: now $csv $metrics, recorded ${want#$n }"; fails=$((fails + 1)); fi
done < "$work/now.txt"
[ "$(wc -l < "$list")" -eq "$(wc -l < "$work/now.txt")" ] || { echo "FAIL: scenario count differs from the list"; fails=$((fails + 1)); }
echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
