#!/usr/bin/env bash
# The air Couette flow (prm/couette/air-*.prm) with the interface at three
# radii: its u_θ L2 error for the sliding wall and for rotor/stator at
# several rotation limits, and the sliding wall's at several CFL numbers.
#
#   scripts/couette-interface-study.sh [--refinements N] [--limits "1 0.5 0.25"]
#                                      [--cfls "2 0.5 0.25"] [setting ...]
#
# --refinements N  global refinements of the 448-cell mesh (default 1:
#                  1792 cells, 16 radial cells over the gap at every radius;
#                  2 gives 7168 cells and 32 radial cells)
# --limits L       rotor/stator rotation limits to run (default "1 0.5 0.25")
# --cfls C         CFL numbers of the sliding-wall sweep besides 1 (default
#                  "2 0.5 0.25"; "" skips the sweep)
# Further arguments are added to the Flow subsection of every case, e.g.
# 'set Momentum interpolation = steady'. Prints two tables. At the default
# level about 5 minutes on 2 cores; every refinement costs about 8 times more.
set -euo pipefail
cd "$(dirname "$0")/.."
refinements=1
limits="1 0.5 0.25"
cfls="2 0.5 0.25"
while [ $# -gt 0 ]; do
  case "$1" in
    --refinements) refinements=$2; shift 2 ;;
    --limits) limits=$2; shift 2 ;;
    --cfls) cfls=$2; shift 2 ;;
    --help|-h) sed -n '2,17p' "$0"; exit 0 ;;
    --*) echo "unknown option $1 (see --help)" >&2; exit 2 ;;
    *) break ;;
  esac
done
case "$refinements" in
  ''|*[!0-9]*) echo "--refinements needs a whole number, not '$refinements'" >&2; exit 2 ;;
esac
bash scripts/build.sh > /dev/null
gyre=$PWD/build/gyre
work=$(mktemp -d /tmp/gyre-interface-study.XXXXXX)
extra="${*:-}"

# case name, method, interface radius, rotor and stator radial cells, CFL, rotation limit
make_case() {
  sed -e "s/Interface radius    = 0.075/Interface radius    = $3/" \
      -e "s/Rotor radial cells  = 4/Rotor radial cells  = $4/" \
      -e "s/Stator radial cells = 4/Stator radial cells = $5/" \
      -e "s/Refinements         = 0/Refinements         = $refinements/" \
      -e "s/set CFL      = 1/set CFL      = $6\n  set Rotation limit = $7/" \
      -e "s|Directory = .*|Directory = $work/out-$1|" \
      -e "s/  set Exact solution      = couette/  set Exact solution      = couette\n  $extra/" \
      -e "s/Interval  = 50/Interval  = 1000/" \
      "prm/couette/air-$2.prm" > "$work/$1.prm"
}
cases=()
for pos in "0.0625 2 6" "0.075 4 4" "0.0875 6 2"; do
  set -- $pos
  make_case "sw-$1" sliding-wall "$1" "$2" "$3" 1 1
  cases+=("sw-$1")
  for limit in $limits; do
    make_case "rs-$1-$limit" rotor-stator "$1" "$2" "$3" 1 "$limit"
    cases+=("rs-$1-$limit")
  done
done
for cfl in $cfls; do
  make_case "sw-cfl-$cfl" sliding-wall 0.075 4 4 "$cfl" 1
  cases+=("sw-cfl-$cfl")
done
printf '%s\n' "${cases[@]}" |
  xargs -P 2 -I{} sh -c "'$gyre' '$work/{}.prm' > '$work/{}.log' 2>&1 || echo 'case {} failed: $work/{}.log'"

# the last u_theta_error of the case's monitor, to four digits
error() { tail -n 1 "$work/out-$1/monitor.csv" | awk -F, '{ printf "%.4e", $NF }'; }
cells() { grep -o '[0-9]* stator + [0-9]* rotor cells' "$work/$1.log" | head -n 1; }
echo "u_theta L2 error, interface at three radii (CFL 1, $refinements refinement(s)):"
printf '%-10s %-30s %-14s' radius cells sliding-wall
for limit in $limits; do printf ' %-18s' "rotor/stator $limit"; done
echo
for r in 0.0625 0.075 0.0875; do
  printf '%-10s %-30s %-14s' "$r" "$(cells sw-$r)" "$(error sw-$r)"
  for limit in $limits; do printf ' %-18s' "$(error rs-$r-$limit)"; done
  echo
done
echo "(rotor/stator columns are headed by their rotation limit)"
if [ -n "$cfls" ]; then
  echo
  echo "sliding wall, interface at 0.075 m, u_theta L2 error against CFL:"
  for cfl in $cfls 1; do
    name=sw-cfl-$cfl; [ "$cfl" = 1 ] && name=sw-0.075
    printf '  CFL %-5s %s\n' "$cfl" "$(error $name)"
  done
fi
echo "(runs in $work)"
