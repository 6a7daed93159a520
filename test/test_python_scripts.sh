#!/usr/bin/env bash
# The Python scripts import without side effects and, without matplotlib, fail in one line.
# Usage: test_python_scripts.sh SOURCE_DIR. Runs under every python3 found: the first on PATH
# (it may lack matplotlib) and Debian's /usr/bin/python3.
set -u
src=$(cd "$1" && pwd) || { echo "FAIL: $1: no such folder"; echo "0 passed, 1 failed"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fails=0; passes=0
ok()  { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

pythons=()
for p in "$(command -v python3)" /usr/bin/python3; do
  [ -x "$p" ] || continue
  [ ${#pythons[@]} -gt 0 ] && [ "$(realpath "$p")" = "$(realpath "${pythons[0]}")" ] && continue
  pythons+=("$p")
done
[ ${#pythons[@]} -gt 0 ] || { echo "FAIL: no python3"; echo "0 passed, 1 failed"; exit 1; }

# A matplotlib that cannot be imported, first on PYTHONPATH (hides an installed one).
mkdir -p "$work/hide/matplotlib"
echo 'raise ImportError("matplotlib hidden by test_python_scripts.sh")' \
  > "$work/hide/matplotlib/__init__.py"
printf 't,e1\n0,0\n' > "$work/run.csv"

for py in "${pythons[@]}"; do
  # (a) Importing every script prints nothing, keeps this process (the marker after the
  # import is printed) and leaves sys.argv alone; the same with matplotlib hidden.
  for hide in "" "$work/hide"; do
    what="$py: import${hide:+ without matplotlib}"
    out=$(cd "$work" && PYTHONPATH=$hide "$py" -c "
import sys
sys.path.insert(0, sys.argv[1])
argv = list(sys.argv)
import plot_run, plot_sweep, thesis_report, hager_report, mpl_env
print('marker', sys.argv == argv)" "$src/scripts" 2>&1); rc=$?
    [ $rc -eq 0 ] && [ "$out" = "marker True" ] && ok || bad "$what: exit $rc, output '$out'"
  done

  # (b) A script run without matplotlib: one line on stderr naming it, a non-zero exit.
  for script in plot_run.py plot_sweep.py thesis_report.py hager_report.py; do
    err=$(cd "$work" && PYTHONPATH=$work/hide "$py" "$src/scripts/$script" run.csv \
            2>&1 >/dev/null); rc=$?
    [ $rc -ne 0 ] || bad "$py $script without matplotlib: exit 0"
    [ "$(printf '%s\n' "$err" | wc -l)" -eq 1 ] && [[ $err == *matplotlib* ]] && ok \
      || bad "$py $script without matplotlib: stderr '$err'"
  done
  ls "$work" | grep -qv '^\(hide\|run.csv\)$' && bad "$py: files written without matplotlib" || ok
done

echo "$passes passed, $fails failed"
[ $fails -eq 0 ]
