#!/usr/bin/env bash
# A run prints a progress line every 'Output/Progress interval' seconds of
# wall time, not only the last one: with an interval of 1 s, a run that is
# still going after some seconds has printed more than one. The run is
# stopped once two lines are seen, or failed after 60 s.
#   progress_lines.sh gyre case.prm [gyre options]
set -u
gyre=$1 prm=$2
shift 2
work=$(mktemp -d)
pid=
trap '[ -n "$pid" ] && kill -KILL "$pid" 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"
"$gyre" "$@" --set "Output/Directory=$work/run" --set "Output/Progress interval=1" \
  --set "Output/Write VTU=false" --set "Output/Checkpoint=false" --set "Time/End time=1e6" \
  "$prm" > stdout.txt 2> stderr.txt &
pid=$!
for _ in $(seq 1 600); do
  [ "$(grep -c '^step' stdout.txt)" -ge 2 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
kill -KILL "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
pid=
cat stdout.txt stderr.txt | tail -n 5
lines=$(grep -c '^step' stdout.txt)
if [ "$lines" -lt 2 ]; then echo "FAIL: $lines progress line(s)"; exit 1; fi
echo "OK: $lines progress lines"
