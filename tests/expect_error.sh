#!/usr/bin/env bash
# Run gyre on a bad parameter file and check that it fails cleanly: non-zero
# exit, a single "gyre: error:" message matching the file's "# expect:" line,
# and the output folder left as it was.
set -u
gyre=$1
prm=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
if [ -f "$prm" ]; then
  expect=$(sed -n 's/^# expect: //p' "$prm")
else
  expect="cannot open the parameter file"
fi
cp "$(dirname "$prm")"/*.msh "$work"/ 2>/dev/null || true
mkdir -p "$work/out"
echo sentinel > "$work/out/monitor.csv"
cd "$work"
"$gyre" "$prm" > stdout.txt 2> stderr.txt
status=$?
cat stderr.txt
if [ $status -eq 0 ]; then echo "FAIL: exit status 0"; exit 1; fi
if [ "$(grep -c '^gyre: error:' stderr.txt)" -ne 1 ]; then echo "FAIL: not one error message"; exit 1; fi
if ! grep -Eq -- "$expect" stderr.txt; then echo "FAIL: message does not match '$expect'"; exit 1; fi
if [ "$(cat out/monitor.csv)" != sentinel ]; then echo "FAIL: existing output overwritten"; exit 1; fi
echo "OK: exit status $status, message matches '$expect'"
