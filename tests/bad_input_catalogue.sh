#!/usr/bin/env bash
# The bad-input catalogue: every input a user can get wrong, and every
# damaged or mismatched file a restart can meet, is refused with a non-zero
# exit, exactly one "gyre: error:" line that names what is wrong, and the
# output folder of an earlier run left byte for byte as it was.
#   bad_input_catalogue.sh gyre mpirun tests-dir [case-name-pattern]
set -u
gyre=$1 mpirun=$2 tests=$3 only=${4:-}
prm=$tests/prm
work=$(mktemp -d)
chmod 755 "$work"
trap 'chmod -R u+rwX "$work" 2>/dev/null; rm -rf "$work"' EXIT
cd "$work"
passed=0 failed=0 n=0

# A folder with the results of an earlier run: a monitor, the parameters.
fake_run() {
  mkdir -p "$1"
  printf 'step,time\n0,0\n1,0.1\n' > "$1/monitor.csv"
  printf 'set Dimension = 2\n' > "$1/parameters.prm"
}

# A real two-fluid run of 3 steps with its checkpoint, made once per rank count.
real_run() {
  local ranks=$1 base=$work/base-$1
  if [ ! -d "$base" ]; then
    if [ "$ranks" = 1 ]; then
      "$gyre" --set "Output/Directory=$base" --set "Time/Maximum steps=3" "$prm/mpi-two-fluid.prm" > /dev/null
    else
      "$mpirun" -np "$ranks" "$gyre" --set "Output/Directory=$base" --set "Time/Maximum steps=3" \
        "$prm/mpi-two-fluid.prm" > /dev/null
    fi
    [ -f "$base/checkpoint/rank-0000.bin" ] || { echo "FAIL: no base run"; exit 1; }
  fi
  rm -rf out
  cp -a "$base" out
}

snapshot() {
  (cd out 2>/dev/null && find . -printf '%y %p\n' | sort && find . -type f -exec md5sum {} + | sort -k2)
}

# new NAME: a fresh case folder with an earlier run in out/.
new() {
  name=$1
  case_dir=$work/case-$name
  mkdir -p "$case_dir"
  cd "$case_dir"
  fake_run out
}

# expect REGEX [--ranks N] [--as-nobody] -- COMMAND ...: run and judge.
expect() {
  local regex=$1 ranks=1 nobody=
  shift
  while [ "$1" != -- ]; do
    case $1 in
      --ranks) ranks=$2; shift ;;
      --as-nobody) nobody=1 ;;
    esac
    shift
  done
  shift
  n=$((n + 1))
  if [ -n "$only" ] && ! [[ $name =~ $only ]]; then cd "$work"; return; fi
  snapshot > snapshot.before
  local run=("$@")
  [ "$ranks" != 1 ] && run=("$mpirun" -np "$ranks" "${run[@]}")
  if [ -n "$nobody" ] && [ "$(id -u)" = 0 ]; then
    # Root reads and writes whatever the permission bits say: run as a user
    # who owns the earlier output, as its author would.
    chown -R 65534:65534 out
    run=(setpriv --reuid=65534 --regid=65534 --clear-groups "${run[@]}")
  fi
  timeout 120 "${run[@]}" > stdout.txt 2> stderr.txt
  local status=$? why=
  snapshot > snapshot.after
  if [ $status -eq 0 ]; then why="exit status 0"
  elif [ $status -eq 124 ]; then why="hung (killed after 120 s)"
  elif [ "$(grep -c '^gyre: error:' stderr.txt)" -ne 1 ]; then why="$(grep -c '^gyre: error:' stderr.txt) error lines"
  elif [ "$(head -n 1 stderr.txt | cut -c1-12)" != "gyre: error:" ]; then why="the error is not the first thing printed"
  elif ! grep '^gyre: error:' stderr.txt | grep -Eq -- "$regex"; then why="message does not match '$regex'"
  elif ! cmp -s snapshot.before snapshot.after; then why="the earlier output was changed"
  fi
  if [ -z "$why" ]; then
    passed=$((passed + 1))
    echo "ok   $name: $(grep '^gyre: error:' stderr.txt | cut -c14-160)"
  else
    failed=$((failed + 1))
    echo "FAIL $name: $why"
    sed 's/^/     | /' stderr.txt | head -n 12
    diff snapshot.before snapshot.after | head -n 6 | sed 's/^/     | /'
  fi
  cd "$work"
}

# A parameter file from its lines.
prmfile() { local f=$1; shift; printf '%s\n' "$@" > "$f"; }

O=(--set "Output/Directory=out")
TF=$prm/mpi-two-fluid.prm
SCALAR=$prm/mpi-scalar.prm

# ---- the command line
new convergence-negative;  expect "--convergence takes a whole number.*'-1'" -- "$gyre" --convergence -1 "$SCALAR"
new convergence-suffix;    expect "--convergence takes a whole number.*'2abc'" -- "$gyre" --convergence 2abc "$SCALAR"
new convergence-zero;      expect "--convergence takes a whole number.*'0'" -- "$gyre" --convergence 0 "$SCALAR"
new convergence-huge;      expect "--convergence takes a whole number.*'99999999999'" -- "$gyre" --convergence 99999999999 "$SCALAR"
new convergence-no-value;  expect "--convergence needs a value" -- "$gyre" "$SCALAR" --convergence
new convergence-beyond-limit
expect "--convergence 3 from Mesh/Refinements = 5 would need 7 refinements; 6 is the most" -- \
  "$gyre" "${O[@]}" --set "Mesh/Refinements=5" --convergence 3 "$SCALAR"
new convergence-two-fluid; expect "--convergence on the two-fluid case needs Two-fluid/Manufactured solution" -- "$gyre" "${O[@]}" --convergence 2 "$TF"
new unknown-option;        expect "unknown option '--frobnicate'" -- "$gyre" --frobnicate "$SCALAR"
new no-file;               expect "no parameter file given" -- "$gyre" --set "Time/End time=1"
new two-files;             expect "one parameter file only" -- "$gyre" "$SCALAR" "$TF"
new print-parameters-extra; expect "--print-parameters takes no other argument" -- "$gyre" --print-parameters "$SCALAR"
new set-no-value;          expect "--set needs a value" -- "$gyre" "$SCALAR" --set
new set-no-equals;         expect "--set 'Time/End time': expected 'Section/Key=value'" -- "$gyre" --set "Time/End time" "$SCALAR"
new set-unknown-subsection; expect "--set 'Nope/CFL=1': there is no subsection 'Nope'" -- "$gyre" --set "Nope/CFL=1" "$SCALAR"
new set-unknown-nested;    expect "there is no subsection 'Nope' in subsection 'Time'" -- "$gyre" --set "Time/Nope/CFL=1" "$SCALAR"
new set-unknown-key;       expect "--set 'Time/Nope=1'.*Nope" -- "$gyre" --set "Time/Nope=1" "$SCALAR"
new set-bad-value;         expect "End time=soon.*does not match" -- "$gyre" --set "Time/End time=soon" "$SCALAR"
new flow-gravity;          expect "Two-fluid/Gravity does not apply to Case = incompressible-flow" -- "$gyre" "${O[@]}" --set "Two-fluid/Gravity=0,-9.81,0" "$prm/mpi-couette.prm"
new flow-particle-force;   expect "Two-fluid/Particle pressure force does not apply to Case = incompressible-flow" -- "$gyre" "${O[@]}" --set "Two-fluid/Particle pressure force=alpha-part" "$prm/mpi-couette.prm"
new flow-packed-prediction; expect "Two-fluid/Packed bed prediction does not apply to Case = incompressible-flow" -- "$gyre" "${O[@]}" --set "Two-fluid/Packed bed prediction=force-free" "$prm/mpi-couette.prm"
new flow-face-coefficient; expect "Two-fluid/Particle face coefficient does not apply to Case = incompressible-flow" -- "$gyre" "${O[@]}" --set "Two-fluid/Particle face coefficient=whole-diagonal" "$prm/mpi-couette.prm"
new flow-prediction-sweeps; expect "Two-fluid/Particle prediction sweeps does not apply to Case = incompressible-flow" -- "$gyre" "${O[@]}" --set "Two-fluid/Particle prediction sweeps=1" "$prm/mpi-couette.prm"
new flow-cell-velocity; expect "Two-fluid/Cell velocity does not apply to Case = incompressible-flow" -- "$gyre" "${O[@]}" --set "Two-fluid/Cell velocity=prediction-plus-fit" "$prm/mpi-couette.prm"
new manufactured-on-a-drum-wall-turning; expect "the manufactured solution needs every wall at rest" -- "$gyre" "${O[@]}" --set "Two-fluid/Manufactured solution=steady" --set "Rotor/Angular velocity=1" "$TF"
new frame-translating-wall; expect "a translating wall does not move steadily in the rotating frame" -- "$gyre" "${O[@]}" --set "Flow/Rotation method=rotating-frame" --set "Rotor/Angular velocity=1" --set "Flow/Wall velocities=3: 0.1 0" "$prm/bad-wall-velocity-normal.prm"
new frame-box-wall;        expect "rotating-frame: boundary id [0-9]* is a wall that does not turn with the rotor and is not a surface of revolution" -- "$gyre" "${O[@]}" --set "Flow/Rotation method=rotating-frame" --set "Rotor/Angular velocity=1" --set "Flow/Wall velocities=" "$prm/bad-wall-velocity-normal.prm"
new packed-prediction-alpha-part; expect "Packed bed prediction = with-forces needs Two-fluid/Particle pressure force = whole" -- "$gyre" "${O[@]}" --set "Two-fluid/Packed bed prediction=with-forces" --set "Two-fluid/Particle pressure force=alpha-part" "$prm/mpi-two-fluid.prm"
new restart-scalar;        expect "rotating-scalar case has no checkpoints" -- "$gyre" "${O[@]}" --restart "$SCALAR"

# ---- the parameter file itself
new file-missing;          expect "cannot open the parameter file 'nope.prm': no such file" -- "$gyre" nope.prm
new file-directory;        mkdir d.prm; expect "'d.prm' is a directory" -- "$gyre" d.prm
new file-unreadable;       cp "$SCALAR" locked.prm; chmod 000 locked.prm
expect "the parameter file 'locked.prm' exists but cannot be read \(Permission denied\)" --as-nobody -- "$gyre" locked.prm
new file-empty;            : > empty.prm; expect "'empty.prm' sets no parameter" -- "$gyre" empty.prm
new file-comments-only;    prmfile c.prm "# nothing" "   # here"; expect "'c.prm' sets no parameter" -- "$gyre" c.prm
new file-includes-itself;  prmfile self.prm "set Dimension = 2" "include self.prm"
expect "self.prm, line 2: the include of 'self.prm' is circular" -- "$gyre" self.prm
new file-includes-itself-mpi; prmfile self.prm "set Dimension = 2" "include self.prm"
expect "self.prm, line 2: the include of 'self.prm' is circular" --ranks 2 -- "$gyre" self.prm
new file-include-cycle;    prmfile a.prm "include b.prm"; prmfile b.prm "set Dimension = 2" "include a.prm"
expect "b.prm, line 2: the include of 'a.prm' is circular \(.*a.prm -> .*b.prm -> .*a.prm\)" -- "$gyre" a.prm
new file-include-missing;  prmfile a.prm "set Dimension = 2" "include gone.prm"
expect "cannot open 'gone.prm' \(included from 'a.prm', line 2\): no such file" -- "$gyre" a.prm
new file-bom-skipped;      printf '\xef\xbb\xbfset Dimension = 2\nset Nope = 1\n' > bom.prm
expect "bom.prm.*Nope" -- "$gyre" bom.prm
new file-bom-in-include;   printf '\xef\xbb\xbfset Dimension = 2\n' > inc.prm; prmfile a.prm "include inc.prm"
expect "'inc.prm' \(included from 'a.prm', line 1\) starts with a UTF-8 byte-order mark" -- "$gyre" a.prm
new file-duplicate-key;    prmfile dup.prm "set Dimension = 2" "subsection Time" "  set CFL = 0.5" "  set CFL = 0.4" "end"
expect "dup.prm: 'Time/CFL' is set twice, in line 3 and in line 4" -- "$gyre" dup.prm
new file-duplicate-top;    prmfile dup.prm "set Dimension = 2" "# a comment" "set Dimension = 3"
expect "dup.prm: 'Dimension' is set twice, in line 1 and in line 3" -- "$gyre" dup.prm
for c in unknown-key wrong-type out-of-range interface-outside zero-cells missing-mesh \
         zero-rotation-limit gap nonfinite-omega particles-initial-alpha particles-alpha-min \
         particles-restitution particles-density particles-diameter wall-velocity-normal \
         wall-velocity-id wall-angular-velocity-id restart-without-checkpoint; do
  new "prm-$c"; cp "$prm"/*.msh . 2>/dev/null
  expect "$(sed -n 's/^# expect: //p' "$prm/bad-$c.prm")" -- "$gyre" "$prm/bad-$c.prm"
done
new wall-restitution-negative; expect "Wall restitution coefficient.*does not match" -- "$gyre" "${O[@]}" --set "Particles/Wall condition=johnson-jackson" --set "Particles/Wall restitution coefficient=-0.1" "$TF"
new wall-specularity-over; expect "Specularity coefficient.*does not match" -- "$gyre" "${O[@]}" --set "Particles/Specularity coefficient=1.5" "$TF"
new end-time-zero;         expect "'End time' in subsection Time must be positive" -- "$gyre" "${O[@]}" --set "Time/End time=0" "$TF"
new omega-division-by-zero; expect "angular velocity '1/0' is inf at t = 0" -- "$gyre" "${O[@]}" --set "Rotor/Angular velocity=1/0" "$TF"
new omega-sqrt-negative;   expect "angular velocity 'sqrt\(-1\)' is -?nan" -- "$gyre" "${O[@]}" --set "Rotor/Angular velocity=sqrt(-1)" "$TF"
new omega-scalar;          expect "angular velocity '1/0' is inf" -- "$gyre" "${O[@]}" --set "Rotor/Angular velocity=1/0" "$SCALAR"
new alpha-expression-bad;  expect "Initial volume fraction = '0.5 \\* q' is neither a number nor an expression of x, y, z" -- "$gyre" "${O[@]}" --set "Particles/Initial volume fraction=0.5 * q" "$TF"
new alpha-expression-z-in-2d; expect "Initial volume fraction = '0.3 \\+ z' is neither a number nor an expression of x, y \\(in 2D\\)" -- "$gyre" "${O[@]}" --set "Particles/Initial volume fraction=0.3 + z" "$TF"
new alpha-expression-over; expect "Initial volume fraction = 'if\\(y < 0, 0.7, 0.3\\)' is 0.7 at \\(.*\\) m; it must be in \\[0, Maximum volume fraction = 0.64\\)" -- "$gyre" "${O[@]}" --set "Particles/Initial volume fraction=if(y < 0, 0.7, 0.3)" "$TF"
new alpha-expression-over-mpi; expect "Initial volume fraction = 'if\\(y < 0, 0.7, 0.3\\)' is 0.7 at \\(.*\\) m" --ranks 2 -- "$gyre" "${O[@]}" --set "Particles/Initial volume fraction=if(y < 0, 0.7, 0.3)" "$TF"
new gmsh-garbage;          echo "this is no mesh" > junk.msh
prmfile g.prm "subsection Mesh" "  set Type = gmsh" "  set Stator file = junk.msh" "  set Rotor file = junk.msh" "end"
expect "cannot read the mesh file 'junk.msh'" -- "$gyre" "${O[@]}" g.prm

# ---- the output folder
new out-read-only;         chmod 555 out
expect "cannot write into the output directory 'out' \(Permission denied\)" --as-nobody -- "$gyre" "${O[@]}" "$TF"
new out-is-file;           prmfile file.out "x"; expect "the output directory 'file.out' exists and is not a directory" -- "$gyre" --set "Output/Directory=file.out" "$TF"
new out-checkpoint-is-file; echo x > out/checkpoint
expect "'out/checkpoint' is in the way" -- "$gyre" "${O[@]}" "$TF"
new out-monitor-is-directory; rm out/monitor.csv; mkdir out/monitor.csv
expect "'out/monitor.csv' is in the way: it is a directory" -- "$gyre" "${O[@]}" "$TF"
new out-monitor-is-directory-scalar; rm out/monitor.csv; mkdir out/monitor.csv
expect "'out/monitor.csv' is in the way: it is a directory" -- "$gyre" "${O[@]}" "$SCALAR"

# ---- restarts
RB=$work/base-1/checkpoint/rank-0000.bin
new restart-monitor-mismatch; real_run 1; sed -i '1s/^step,time/step,when/' out/monitor.csv
expect "monitor.csv' has other columns than this run writes" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-alpha-too-large; real_run 1; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0000.bin set alpha_p 5 0.9
expect "rank-0000.bin' is corrupted: 'alpha_p' of its cell 5 is 0.9, not in \[0, α_max\)" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-nan-velocity;  real_run 1; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0000.bin set velocity_1_0 3 nan
expect "is corrupted: 'velocity_1_0' of its cell 3 is -?nan, not finite" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-negative-q2p;  real_run 1; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0000.bin set q2p 0 -1
expect "is corrupted: 'q2p' of its cell 0 is -1" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-flipped-byte;  real_run 1; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0000.bin flip 4000
expect "rank-0000.bin' is damaged or truncated \(its checksum does not match\)" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-truncated;     real_run 1; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0000.bin truncate 1000
expect "rank-0000.bin' is damaged or truncated" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-huge-count;    real_run 1; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0000.bin count alpha_p 4000000000000000000
expect "rank-0000.bin' is inconsistent \(a count exceeds the file\)" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-foreign-file;  real_run 1; echo "not a checkpoint" > out/checkpoint/rank-0000.bin
expect "rank-0000.bin' is not a Gyre checkpoint" -- "$gyre" "${O[@]}" --restart "$TF"
new restart-end-before-checkpoint; real_run 1
expect "the checkpoint in out/checkpoint is of step 3, t = .* s; Time/End time = 0.001 s leaves nothing to run" -- \
  "$gyre" "${O[@]}" --set "Time/End time=0.001" --restart "$TF"
new restart-mpi-rank1-missing; real_run 2; rm out/checkpoint/rank-0001.bin
expect "no checkpoint 'out/checkpoint/rank-0001.bin' to restart from" --ranks 2 -- "$gyre" "${O[@]}" --restart "$TF"
new restart-mpi-rank1-truncated; real_run 2; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0001.bin truncate 100
expect "rank-0001.bin' is damaged or truncated" --ranks 2 -- "$gyre" "${O[@]}" --restart "$TF"
new restart-mpi-rank1-alpha; real_run 2; python3 "$tests/corrupt_checkpoint.py" out/checkpoint/rank-0001.bin set alpha_p_old 2 0.7
expect "rank-0001.bin' is corrupted: 'alpha_p_old' of its cell 2 is 0.7" --ranks 2 -- "$gyre" "${O[@]}" --restart "$TF"

echo "$passed of $n cases passed${only:+ (of those matching '$only')}"
[ $failed -eq 0 ] && [ $passed -gt 0 ]
