find_package(GTest REQUIRED)
find_program(MPIEXEC_EXECUTABLE NAMES mpirun mpiexec REQUIRED)

add_executable(unit_tests
  test_main.cc
  sliding_interface_test.cc
  rotor_motion_test.cc
  mesh_test.cc
  transport_test.cc
  couette_test.cc
  closures_test.cc
  agitation_test.cc
  two_fluid_test.cc
  manufactured_test.cc)
target_link_libraries(unit_tests gyre_lib GTest::gtest)
deal_ii_setup_target(unit_tests)
target_compile_definitions(unit_tests PRIVATE GYRE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prm" GYRE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

set(MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

# Geometry and closures: serial, fast.
set(FILTER_GEOMETRY "SlidingInterface*:ClipPolygon*:RotorMotion*:RotationAxis*:CompositeMesh*")
add_test(NAME unit.geometry COMMAND unit_tests --gtest_filter=${FILTER_GEOMETRY})
# Granular closures against hand-computed values.
set(FILTER_CLOSURES "Drag*:RadialDistribution*:Friction*:WallCondition*:KineticTheory*:ParticleParameters*:Closures*:DualNumber*")
add_test(NAME unit.closures COMMAND unit_tests --gtest_filter=${FILTER_CLOSURES})
# Particle agitation q2p: Haff cooling, homogeneous shear balance.
set(FILTER_AGITATION "Agitation*")
add_test(NAME unit.agitation COMMAND unit_tests --gtest_filter=${FILTER_AGITATION})
# Two-fluid: at rest, Haff through the whole step, settling.
set(FILTER_TWO_FLUID "TwoFluid*:ManufacturedSolution*")
add_test(NAME unit.two_fluid COMMAND unit_tests --gtest_filter=${FILTER_TWO_FLUID})
# The α_p equation's face values and time scheme: a blob carried by a
# rigid rotation through the spinning rotor (its own entry: it takes about
# a minute and runs beside the others).
set(FILTER_VOLUME_FRACTION "VolumeFractionTransport*")
add_test(NAME unit.volume_fraction COMMAND unit_tests --gtest_filter=${FILTER_VOLUME_FRACTION})
# Transport through the spinning rotor: conservation, GCL, exactness, order.
set(FILTER_TRANSPORT "PassiveScalar*:ScalarOperators*:FiniteVolumeSpace*:ReusedPreconditioner*:KrylovSolve*")
add_test(NAME unit.transport COMMAND unit_tests --gtest_filter=${FILTER_TRANSPORT})
# Incompressible flow: Couette by sliding wall and by rotor/stator.
set(FILTER_COUETTE "Couette*:SpinUp*")
add_test(NAME unit.couette COMMAND unit_tests --gtest_filter=${FILTER_COUETTE})
# Every GoogleTest case runs under one of the serial entries above: a case
# whose suite matches none of their filters would silently never run.
add_test(NAME unit.every_case_has_an_entry
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_every_case_runs.sh $<TARGET_FILE:unit_tests>
  "${FILTER_GEOMETRY}:${FILTER_CLOSURES}:${FILTER_AGITATION}:${FILTER_TWO_FLUID}:${FILTER_VOLUME_FRACTION}:${FILTER_TRANSPORT}:${FILTER_COUETTE}")
# The layers: every #include of a Gyre header follows the graph that
# CMakeLists.txt links the libraries from (GYRE_USES_*). A static library
# links even with a back-arrow, and the headers are templates, so only this
# check sees one.
find_program(PYTHON3_EXECUTABLE NAMES python3 HINTS /usr/bin REQUIRED)
add_test(NAME unit.layering
  COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layering.py ${CMAKE_SOURCE_DIR}
  ${GYRE_LAYER_GRAPH})
# The same invariants with the mesh split over two ranks.
add_test(NAME mpi2.unit
  COMMAND ${MPIEXEC_EXECUTABLE} -np 2 $<TARGET_FILE:unit_tests>
  --gtest_filter=CompositeMesh*:ScalarOperators*:FiniteVolumeSpace*:PassiveScalar.mass*:PassiveScalar.uniform*:PassiveScalar.short*:Agitation*:KrylovSolve*)

set_tests_properties(unit.geometry unit.transport unit.couette unit.agitation unit.two_fluid unit.volume_fraction mpi2.unit PROPERTIES ENVIRONMENT "${MPI_ENV}")

# The gyre executable: the mass series of 2 ranks equals the serial one.
add_test(NAME mpi2.rotating_scalar_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-scalar.prm)
set_tests_properties(mpi2.rotating_scalar_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV}")
add_test(NAME mpi2.couette_rotor_stator_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-couette.prm 1e-8 1e-13)
set_tests_properties(mpi2.couette_rotor_stator_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV}")
# (The settling drum's wall carries no torque: its torque_0 column is the
# shear of velocities at the solvers' tolerance, about 1e-10 N m per m, and
# 1 and 2 ranks differ there by as much; those comparisons leave it out.
# The mixer's tests compare the torques a flow makes.)
add_test(NAME mpi2.two_fluid_settling_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm 1e-8 1e-12)
set_tests_properties(mpi2.two_fluid_settling_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV};DROP_COLUMNS=^torque_")
# The same with the whole particle-pressure force (its Newton iterations
# read alpha_p of the ghost cells at every iterate).
add_test(NAME mpi2.two_fluid_whole_force_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm 1e-8 1e-12
  --set "Two-fluid/Particle pressure force=whole")
set_tests_properties(mpi2.two_fluid_whole_force_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV};DROP_COLUMNS=^torque_")
# The manufactured solution's sources, pressure mean and errors on 2 ranks.
# q2p's Newton iterations to 1e-6 of each step's change (default 1e-4): with
# its SOLU correction lagged by one iterate, where a step stops is the
# solver tolerance that separates the runs (max q2p 1.8e-8 apart at 1e-4,
# 3.5e-10 at 1e-6, as with upwind convection at 1e-4).
add_test(NAME mpi2.mms_drum_rotor_stator_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_SOURCE_DIR}/prm/mms/drum-rotor-stator.prm 1e-8 1e-12
  --set "Output/Directory=output" --set "Time/End time=0.02"
  --set "Particles/Agitation iteration tolerance=1e-6")
set_tests_properties(mpi2.mms_drum_rotor_stator_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV}")
add_test(NAME mpi2.two_fluid_packed_prediction_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm 1e-8 1e-12
  --set "Two-fluid/Particle pressure force=whole" --set "Two-fluid/Packed bed prediction=with-forces")
set_tests_properties(mpi2.two_fluid_packed_prediction_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV};DROP_COLUMNS=^torque_")
# The rotating frame: the drum turning at 2 rad/s, its gravity turning in
# the frame, the Coriolis and centrifugal forces.
add_test(NAME mpi2.two_fluid_rotating_frame_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm 1e-8 1e-12
  --set "Flow/Rotation method=rotating-frame" --set "Rotor/Angular velocity=2")
set_tests_properties(mpi2.two_fluid_rotating_frame_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV}")

# The particles' momentum preconditioned by the multigrid instead of the ILU.
add_test(NAME mpi2.two_fluid_particle_amg_matches_serial
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/compare_serial_parallel.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm 1e-8 1e-12
  --set "Two-fluid/Particle momentum preconditioner=amg")
set_tests_properties(mpi2.two_fluid_particle_amg_matches_serial PROPERTIES ENVIRONMENT "${MPI_ENV};DROP_COLUMNS=^torque_")

# Checkpoint and restart: stopped after N steps and restarted, a run gives
# the monitor of the uninterrupted one. The two-fluid drum (its rotor
# turning, preconditioners rebuilt every step) exactly, serial and on 2
# ranks; the Couette flow (rotor/stator on 2 ranks, sliding wall serial)
# with its preconditioners kept over steps, to the solvers' tolerance. A
# checkpoint of 1 rank is refused on 2.
set(RESTART_DRUM --set "Two-fluid/Preconditioner reuse=1" --set "Rotor/Angular velocity=2"
    --set "Output/Interval=0.1")
add_test(NAME restart.two_fluid_drum_is_exact
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches_uninterrupted.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} 1 ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm
  12 0 0 ${RESTART_DRUM})
# (The rotating frame: the Coriolis sweep's order follows the step number.)
add_test(NAME restart.two_fluid_rotating_frame_is_exact
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches_uninterrupted.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} 1 ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm
  12 0 0 ${RESTART_DRUM} --set "Flow/Rotation method=rotating-frame")
add_test(NAME mpi2.restart_two_fluid_drum_is_exact
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches_uninterrupted.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} 2 ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm
  12 0 0 ${RESTART_DRUM})
add_test(NAME mpi2.restart_couette_rotor_stator
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches_uninterrupted.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} 2 ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-couette.prm
  13 1e-9 1e-12 --set "Output/Interval=1")
add_test(NAME restart.couette_sliding_wall
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_matches_uninterrupted.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} 1 ${CMAKE_SOURCE_DIR}/prm/couette/sliding-wall.prm
  17 1e-9 1e-12 --set "Time/End time=3" --set "Output/Interval=1")
add_test(NAME mpi2.restart_refuses_other_ranks
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/restart_refuses_other_ranks.sh
  $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-couette.prm)
set_tests_properties(restart.two_fluid_drum_is_exact mpi2.restart_two_fluid_drum_is_exact
  restart.two_fluid_rotating_frame_is_exact
  restart.couette_sliding_wall
  mpi2.restart_couette_rotor_stator mpi2.restart_refuses_other_ranks
  PROPERTIES ENVIRONMENT "${MPI_ENV}")

# The coarse mixer (doc/validation/mixer.md), each method, 4 steps with
# the blades turning: mass, alpha_p < alpha_max, and 2 ranks against 1 to
# the solver tolerance. The rotating frame agrees to 1e-8. By rotor-stator
# the q2p Newton iterations of the blades' first steps stop at their
# tolerance, 1e-4 of the step's change (Particles/Agitation iteration
# tolerance), before they converge (asked for 1e-10, they stop at the cap
# of 50 in 3 of the 4 steps), so the ranks' different preconditioners leave
# differences at that level: 4e-7 in max q2p, 3e-5 in the wall's torque.
foreach(method_tolerance rotor-stator:1e-4 rotating-frame:1e-8)
  string(REPLACE ":" ";" pair ${method_tolerance})
  list(GET pair 0 method)
  list(GET pair 1 tolerance)
  add_test(NAME mpi2.mixer_${method}_short_run
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mixer_short_run.sh
    $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_SOURCE_DIR}/prm/mixer/${method}.prm 4
    ${tolerance})
  set_tests_properties(mpi2.mixer_${method}_short_run PROPERTIES ENVIRONMENT "${MPI_ENV}")
endforeach()

# The axis anywhere (Mesh/Axis origin, Mesh/Axis direction): the 3D
# stirred bed about z and about another axis, gravity and the bed turned
# with it, agree in every monitor column to round-off. By rotor-stator about
# a tilted, shifted axis (measured 2e-13); by the rotating frame about the x
# axis through a shifted origin (6e-10): its Coriolis sweep then takes the
# same two components in the same order. (About an axis that is no
# coordinate axis the sweep couples all three components and the rotating
# frame agrees only to the sweep's splitting, up to 9e-6 in 5 steps.) The bed is
# below the frictional range: a packed bed's stiff friction amplifies
# round-off to 1e-5 in a few steps, as the coarse mixer shows.
foreach(method_axis "rotor-stator|0.3, -0.2, 0.5|1, 2, 2|1e-10" "rotating-frame|0.3, -0.2, 0.5|1, 0, 0|1e-8")
  string(REPLACE "|" ";" fields "${method_axis}")
  list(GET fields 0 method)
  list(GET fields 1 origin)
  list(GET fields 2 direction)
  list(GET fields 3 tolerance)
  add_test(NAME axis.${method}_about_another_axis_equals_z
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tilted_axis.sh
    $<TARGET_FILE:gyre> ${MPIEXEC_EXECUTABLE} ${CMAKE_SOURCE_DIR}/prm/bench/cylinder-bed.prm 5
    ${tolerance} "${origin}" "${direction}" --set "Flow/Rotation method=${method}"
    --set "Particles/Initial volume fraction=0.4 - 2*z")
  set_tests_properties(axis.${method}_about_another_axis_equals_z PROPERTIES ENVIRONMENT "${MPI_ENV}")
endforeach()

# Bad input: one clear message, a non-zero exit, nothing written.
foreach(case unknown-key wrong-type out-of-range interface-outside zero-cells missing-mesh
        zero-rotation-limit diverging
        missing-file gap nonfinite-omega
        particles-initial-alpha particles-alpha-min particles-restitution particles-density
        particles-diameter wall-velocity-normal wall-velocity-id wall-angular-velocity-id
        restart-without-checkpoint)
  add_test(NAME input.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/expect_error.sh $<TARGET_FILE:gyre>
    ${CMAKE_CURRENT_SOURCE_DIR}/prm/bad-${case}.prm)
endforeach()

# The shipped case files must parse and run (shortened).
add_test(NAME prm.rotating_scalar
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:gyre>
  ${CMAKE_SOURCE_DIR}/prm/rotating-scalar.prm)
add_test(NAME prm.rotating_scalar_cylinder
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:gyre>
  ${CMAKE_SOURCE_DIR}/prm/rotating-scalar-cylinder.prm)

# The manufactured solution of the whole two-fluid system
# (doc/verification/v5-mms.md): on the box's three coarsest levels every
# field's L1 and L2 order between the last two (each at least 1.8; before
# the cell velocity's wall rows took the prediction at the wall, α_p had
# 1.38 / 1.10 and q2p 1.48 / 1.58); on the drum's two coarsest with its
# rotor turning the orders of the velocities, the pressure and q2p, and
# every error within 20 % of the sliding wall's on the same mesh; the same
# in 3D on the cylinder whose short rotor's interface is a cylinder and two
# discs, with α_p and q2p as well.
add_test(NAME mms.box_orders
  COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mms_orders.py
  $<TARGET_FILE:gyre> ${CMAKE_SOURCE_DIR}/prm/mms/box.prm 3
  alpha_p:1.8,U_g:1.8,U_p:1.8,p:1.8,q2p:1.8
  --set "Output/Directory=mms-box")
# The same with q2p's face conductivity the harmonic mean of α_p ρ_p times
# the mean of K (Particles/Agitation conductivity at faces = mass-harmonic).
add_test(NAME mms.box_orders_mass_harmonic_conductivity
  COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mms_orders.py
  $<TARGET_FILE:gyre> ${CMAKE_SOURCE_DIR}/prm/mms/box.prm 3
  alpha_p:1.8,U_g:1.8,U_p:1.8,p:1.8,q2p:1.8
  --set "Output/Directory=mms-box-mass-harmonic"
  --set "Particles/Agitation conductivity at faces=mass-harmonic")
# q2p's SOLU convection (Particles/Agitation reconstruction = solu): its
# order on the box's levels 2 to 3 (first-order convection gives 1.66 in L1).
add_test(NAME mms.box_q2p_second_order_convection
  COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mms_orders.py
  $<TARGET_FILE:gyre> ${CMAKE_SOURCE_DIR}/prm/mms/box.prm 4
  q2p:1.8
  --set "Output/Directory=mms-box-four-levels")
# q2p's conduction on the drum's non-orthogonal O-grid: its order between
# levels 2 and 3 (1.22 / 1.02 with the two-point part alone, 1.77 / 1.91
# with the non-orthogonal part).
add_test(NAME mms.drum_q2p_non_orthogonal_conduction
  COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mms_orders.py
  $<TARGET_FILE:gyre> ${CMAKE_SOURCE_DIR}/prm/mms/drum-sliding-wall.prm 4
  q2p:1.6
  --set "Output/Directory=mms-drum-four-levels")
add_test(NAME mms.cylinder_rotor_stator_against_sliding_wall
  COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mms_orders.py
  $<TARGET_FILE:gyre> ${CMAKE_SOURCE_DIR}/prm/mms/cylinder-rotor-stator.prm 2
  alpha_p:1.8,U_g:1.5,U_p:1.5,p:1.5,q2p:1.8
  --against ${CMAKE_SOURCE_DIR}/prm/mms/cylinder-sliding-wall.prm 0.2
  --set "Output/Directory=mms-cylinder")
add_test(NAME mms.drum_rotor_stator_against_sliding_wall
  COMMAND ${PYTHON3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mms_orders.py
  $<TARGET_FILE:gyre> ${CMAKE_SOURCE_DIR}/prm/mms/drum-rotor-stator.prm 2
  U_g:1.5,U_p:1.5,p:1.5,q2p:1.6
  --against ${CMAKE_SOURCE_DIR}/prm/mms/drum-sliding-wall.prm 0.2
  --set "Output/Directory=mms-drum")

# The parameter reference is itself a valid parameter file with every key.
# The parameter reference in doc/ is what the code declares.
add_test(NAME doc.parameters_current
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_parameter_doc.sh $<TARGET_FILE:gyre>
          ${CMAKE_SOURCE_DIR}/doc/parameters.md)
add_test(NAME prm.print_parameters
  COMMAND bash -c "$<TARGET_FILE:gyre> --print-parameters > all.prm && grep -q 'set Angular velocity = 0' all.prm && grep -q 'subsection Scalar transport' all.prm && grep -q 'pattern: \\[Selection drum|annulus|cylinder|mixer|box|gmsh' all.prm")
foreach(case couette/rotor-stator couette/sliding-wall spin-up/rotor-stator two-fluid/settling-drum)
  string(REPLACE "/" "." name ${case})
  add_test(NAME prm.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:gyre>
    ${CMAKE_SOURCE_DIR}/prm/${case}.prm)
endforeach()
# The drum runs 100 s; CI runs its first 3 s (and so checks --set too).
foreach(case drum/rotor-stator drum/sliding-wall)
  string(REPLACE "/" "." name ${case})
  add_test(NAME prm.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:gyre>
    ${CMAKE_SOURCE_DIR}/prm/${case}.prm --set "Time/End time=3")
endforeach()
# The drum with gravity runs 26 s; CI runs its first 0.5 s (its bed from
# the expression of Particles/Initial volume fraction).
foreach(case drum-gravity/rotor-stator drum-gravity/sliding-wall)
  string(REPLACE "/" "." name ${case})
  add_test(NAME prm.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:gyre>
    ${CMAKE_SOURCE_DIR}/prm/${case}.prm --set "Time/End time=0.5")
endforeach()
# Its 3D half drum with the end wall: CI runs its first 0.1 s.
add_test(NAME prm.drum-gravity.sliding-wall-3d
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:gyre>
  ${CMAKE_SOURCE_DIR}/prm/drum-gravity/sliding-wall-3d.prm --set "Time/End time=0.1")
# On 20480 cells the drum with gravity starts only with the ramp of
# Time/Initial time step: at the case's first step of 4 ms its q2p solve
# fails at 0.0076 s (doc/validation/drum-gravity.md).
add_test(NAME prm.drum-gravity.sliding-wall_refined_starts_with_a_ramp
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_short.sh $<TARGET_FILE:gyre>
  ${CMAKE_SOURCE_DIR}/prm/drum-gravity/sliding-wall.prm --set "Mesh/Refinements=1"
  --set "Time/Initial time step=0.001" --set "Time/End time=0.06")
# The passive scalar has no ramp, and says so.
add_test(NAME input.initial_time_step_refused_by_the_scalar_case
  COMMAND bash -c "! $<TARGET_FILE:gyre> --set 'Time/Initial time step=0.001' ${CMAKE_SOURCE_DIR}/prm/rotating-scalar.prm 2> err.txt && grep -q 'Initial time step.*two-fluid and gas cases' err.txt")
# A bad override is refused with a message naming it.
add_test(NAME input.bad-override
  COMMAND bash -c "! $<TARGET_FILE:gyre> --set 'Time/End time=soon' ${CMAKE_SOURCE_DIR}/prm/drum/rotor-stator.prm 2> err.txt && grep -q 'End time=soon.*does not match' err.txt")
# gyre --convergence on a flow case prints the table with observed orders.
add_test(NAME prm.couette_convergence_table
  COMMAND bash -c "$<TARGET_FILE:gyre> --convergence 2 ${CMAKE_SOURCE_DIR}/prm/couette/sliding-wall.prm > table.txt && cat table.txt | sed -n '/^Convergence/,$p' && awk '$1 == 1 && $5 + 0 > 0 { found = 1; if ($6 < 1.8) exit 1 } END { exit !found }' table.txt")

# A long run shows its progress as it goes (flow and two-fluid cases).
add_test(NAME run.progress_lines_flow
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/progress_lines.sh $<TARGET_FILE:gyre>
  ${CMAKE_SOURCE_DIR}/prm/couette/sliding-wall.prm)
add_test(NAME run.progress_lines_two_fluid
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/progress_lines.sh $<TARGET_FILE:gyre>
  ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm)

# The flow case reads what of subsection Two-fluid applies to one phase:
# with Preconditioner reuse = 1 every one of 6 steps builds its AMG (3
# builds at the default 10).
add_test(NAME run.flow_reads_preconditioner_reuse
  COMMAND bash -c "$<TARGET_FILE:gyre> --set 'Two-fluid/Preconditioner reuse=1' --set 'Time/Maximum steps=6' --set Output/Directory=reuse ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-couette.prm | grep -q ', 6 AMG builds;'")
set_tests_properties(run.flow_reads_preconditioner_reuse PROPERTIES ENVIRONMENT "${MPI_ENV}")

# The settling drum run on to 30 s stays at rest; with the residual volume
# fraction of 1e-8 it runs away at 9.1 s and stops as diverging (see the
# script).
add_test(NAME run.settling_drum_stays_at_rest
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/settling_drum_stays_at_rest.sh $<TARGET_FILE:gyre>
  ${CMAKE_SOURCE_DIR}/prm/two-fluid/settling-drum.prm 30)

# The bad-input catalogue: each case a non-zero exit, one "gyre: error:"
# line naming the problem, the earlier output byte for byte as it was.
add_test(NAME input.catalogue
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bad_input_catalogue.sh $<TARGET_FILE:gyre>
  ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(input.catalogue PROPERTIES ENVIRONMENT "${MPI_ENV}")

# --help is an answer, not an error: standard output, exit status 0.
add_test(NAME cli.help
  COMMAND bash -c "$<TARGET_FILE:gyre> --help > help.txt 2> help-err.txt && grep -q '^usage: gyre' help.txt && ! [ -s help-err.txt ]")

# A fresh run over an earlier run's checkpoint says that it replaces it.
add_test(NAME run.fresh_run_names_checkpoint
  COMMAND bash -c "rm -rf fresh && $<TARGET_FILE:gyre> --set Output/Directory=fresh --set 'Time/Maximum steps=2' ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm > first.txt && ! grep -q 'replaces the checkpoint' first.txt && $<TARGET_FILE:gyre> --set Output/Directory=fresh --set 'Time/Maximum steps=2' ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm > second.txt && grep 'replaces the checkpoint in fresh/checkpoint (step 2, t = ' second.txt")

# SIGINT/SIGTERM: the step finishes, a checkpoint, a message, exit != 0.
add_test(NAME run.interrupt_writes_checkpoint
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_writes_checkpoint.sh $<TARGET_FILE:gyre>
  ${MPIEXEC_EXECUTABLE} 1 INT ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm)
add_test(NAME mpi2.interrupt_writes_checkpoint
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_writes_checkpoint.sh $<TARGET_FILE:gyre>
  ${MPIEXEC_EXECUTABLE} 2 TERM ${CMAKE_CURRENT_SOURCE_DIR}/prm/mpi-two-fluid.prm)
set_tests_properties(run.interrupt_writes_checkpoint mpi2.interrupt_writes_checkpoint
  PROPERTIES ENVIRONMENT "${MPI_ENV}")
