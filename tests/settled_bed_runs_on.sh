#!/usr/bin/env bash
# A bed settled in the closed drum runs on for as long as asked: 30 s of
# physical time (it settles in about 2 s). As the bed comes to rest, a
# solve's target relative to its right-hand side alone falls below
# round-off (q2p decays, b -> 0, at 9.1 s; the conduction between packed
# cells outweighs b at 20 s) and a preconditioner kept over ten steps stops
# fitting the particle momentum (9.1 s): each stopped this run before.
#   settled_bed_runs_on.sh gyre case.prm [end time]
set -eu
gyre=$1
prm=$2
end=${3:-30}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
"$gyre" --set "Time/End time=$end" --set Output/Directory=out --set 'Output/Write VTU=false' \
  --set 'Output/Interval=1' "$prm" > log.txt 2>&1 || {
  grep -v '^[|+]' log.txt | tail -n 5
  echo "FAIL: the settled bed stopped before t = $end s"
  exit 1
}
last=$(tail -n 1 out/monitor.csv)
awk -F, -v end="$end" -v row="$last" 'NR == 1 {
    for (i = 1; i <= NF; ++i) col[$i] = i
    split(row, v, ",")
    printf "t = %s s after %s steps: alpha_p in [%.3g, %.4f], max |U_p| %.3g m/s (packed %.3g)\n",
      v[col["time"]], v[col["step"]], v[col["min_alpha_p"]], v[col["max_alpha_p"]],
      v[col["max_u_p"]], v[col["max_u_p_packed"]]
    if (v[col["time"]] < end - 1e-9) { print "FAIL: the run ended early"; exit 1 }
  }' out/monitor.csv
