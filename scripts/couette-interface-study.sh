#!/usr/bin/env bash
# The air Couette flow (prm/couette/air-*.prm) at 1792 cells, 16 radial
# cells over the gap: its u_θ L2 error with the interface at three radii
# (sliding wall and rotor/stator, rotor/stator at rotation limits 1, 0.5 and
# 0.25), and the sliding wall's at CFL 2, 1, 0.5 and 0.25. Prints two
# tables; about 5 minutes on 2 cores. Extra arguments are added to the
# Flow subsection of every case, e.g. 'set Momentum interpolation = time-step'.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh > /dev/null
gyre=$PWD/build/gyre
work=$(mktemp -d /tmp/gyre-interface-study.XXXXXX)
extra="${*:-}"

# case name, method, interface radius, rotor and stator radial cells, CFL, rotation limit
make_case() {
  sed -e "s/Interface radius    = 0.075/Interface radius    = $3/" \
      -e "s/Rotor radial cells  = 4/Rotor radial cells  = $4/" \
      -e "s/Stator radial cells = 4/Stator radial cells = $5/" \
      -e "s/Refinements         = 0/Refinements         = 1/" \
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
  for limit in 1 0.5 0.25; do
    make_case "rs-$1-$limit" rotor-stator "$1" "$2" "$3" 1 "$limit"
    cases+=("rs-$1-$limit")
  done
done
for cfl in 2 0.5 0.25; do
  make_case "sw-cfl-$cfl" sliding-wall 0.075 4 4 "$cfl" 1
  cases+=("sw-cfl-$cfl")
done
printf '%s\n' "${cases[@]}" |
  xargs -P 2 -I{} sh -c "'$gyre' '$work/{}.prm' > '$work/{}.log' 2>&1 || echo 'case {} failed: $work/{}.log'"

error() { grep -o 'u_theta error [0-9.e+-]*' "$work/$1.log" | tail -n 1 | cut -d' ' -f3; }
echo "u_theta L2 error, interface at three radii (CFL 1):"
printf '%-10s %-14s %-22s %-22s %-22s\n' radius sliding-wall "rotor/stator limit 1" "limit 0.5" "limit 0.25"
for r in 0.0625 0.075 0.0875; do
  printf '%-10s %-14s %-22s %-22s %-22s\n' "$r" "$(error sw-$r)" "$(error rs-$r-1)" \
    "$(error rs-$r-0.5)" "$(error rs-$r-0.25)"
done
echo
echo "sliding wall, interface at 0.075 m, u_theta L2 error against CFL:"
for cfl in 2 1 0.5 0.25; do
  name=sw-cfl-$cfl; [ "$cfl" = 1 ] && name=sw-0.075
  printf '  CFL %-5s %s\n' "$cfl" "$(error $name)"
done
echo "(runs in $work)"
