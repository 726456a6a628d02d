#!/usr/bin/env bash
# The settling drum's solves converge for 30 s of physical time (it
# settles in about 2 s). They used to stop it at 9.1 s: a q2p target
# relative to |b| alone, and a particle-momentum ILU kept over ten steps
# that no longer fitted its matrix. This checks that robustness only: the
# run still passes through two runaways of q2p in nearly empty cells of
# the freeboard, near 9.1 s and 20.2 s (q2p of 1e4 to 1e7 m2/s2, |U_p| of
# 1e2 to 1e4 m/s over a few hundred tiny steps, after which the bed
# settles again; doc/verification/v4-two-fluid.md). The worst q2p and |U_p| of the run are
# printed, not asserted, until what holds agitation down where the
# particles are nearly absent is settled.
#   settling_drum_solves_converge.sh gyre case.prm [end time]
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
  }
  NR > 1 { if ($col["max_q2p"] > q) { q = $col["max_q2p"]; tq = $col["time"] }
           if ($col["max_u_p"] > u) { u = $col["max_u_p"]; tu = $col["time"] } }
  END { printf "worst of the run: q2p %.3g m2/s2 at t = %.4g s, |U_p| %.3g m/s at t = %.4g s\n", q, tq, u, tu }' out/monitor.csv
