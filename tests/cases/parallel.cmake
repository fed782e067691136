# The pour scene run distributed (issue 4; src/scene/pour.cpp, src/parallel): small pours at
# 1, 2, 3 and 4 ranks (oversubscribed) compared with the one-rank run, restarts, refusals.
# Checks: tests/verification/parallel_pour_check.cpp. Each run takes a few seconds.
set(TALUS_DIR ${CMAKE_SOURCE_DIR})
set(_pour_base -options_file ${TALUS_DIR}/cases/pour/pour.opts -progress_interval 100000)
# 60 spheres poured, then a batch of 25 thrown in at (2, 0, -1.5) m/s at t = 5 ms (insertion
# during the run on the owning ranks, migration, periodic crossings, sphere and wall contacts
# from the first steps on).
set(_pour_small ${_pour_base} -pour_count 60 -pour_width 0.06 -pour_height 0.12
    -dem_insert_box -0.03,-0.03,0.09,0.03,0.03,0.118 -dem_insert_count 25
    -dem_insert_start 0.005 -dem_insert_velocity 2,0,-1.5 -t_final 0.04)
# 32 + 15 blocky and elongated clumps, periodic in x (40 would be near the most that fit at
# random: 2 seeds in 16 place them all).
set(_pour_clumps ${_pour_base} -pour_count 32 -pour_width 0.08 -pour_height 0.12
    -dem_size_diameters 0.012
    -dem_shapes ${TALUS_DIR}/cases/shapes/blocky.shape,${TALUS_DIR}/cases/shapes/elongated.shape
    -dem_insert_box -0.04,-0.04,0.085,0.04,0.04,0.118 -dem_insert_count 15
    -dem_insert_start 0.005 -dem_insert_velocity 2,0,-1.5 -t_final 0.06 -pour_periodic_x)

# talus_parallel_run(NAME n NP p OUT dir [REQUIRES fixtures...] ARGS talus-args...)
function(talus_parallel_run)
  cmake_parse_arguments(T "" "NAME;NP;OUT" "REQUIRES;ARGS" ${ARGN})
  add_test(NAME case.${T_NAME}
           COMMAND ${TALUS_MPIEXEC} ${TALUS_MPI_FLAGS} -n ${T_NP} $<TARGET_FILE:talus> ${T_ARGS}
                   -output_dir ${T_OUT})
  set_tests_properties(case.${T_NAME} PROPERTIES ENVIRONMENT "${TALUS_TEST_ENV}" LABELS mpi
                       TIMEOUT 300 PROCESSORS ${T_NP} FIXTURES_SETUP ${T_NAME}
                       FIXTURES_REQUIRED "${T_REQUIRES}")
endfunction()
# talus_parallel_check(NAME n FILTER gtest-filter OUT dir REFERENCE dir REQUIRES fixtures...
#                      [ENV more-env...])
function(talus_parallel_check)
  cmake_parse_arguments(T "" "NAME;FILTER;OUT;REFERENCE" "REQUIRES;ENV" ${ARGN})
  add_test(NAME check.${T_NAME} COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=${T_FILTER})
  set_tests_properties(check.${T_NAME} PROPERTIES
                       ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${T_OUT};TALUS_REFERENCE=${T_REFERENCE};${T_ENV}"
                       LABELS mpi FIXTURES_REQUIRED "${T_REQUIRES}")
endfunction()

# Closed box, periodic in x, clumps: N ranks against one rank, step by step.
foreach(variant closed periodic clumps)
  if(variant STREQUAL "closed")
    set(args ${_pour_small})
    set(steps 800)
  elseif(variant STREQUAL "periodic")
    set(args ${_pour_small} -pour_periodic_x)
    set(steps 800)
  else()
    set(args ${_pour_clumps})
    set(steps 1200)
  endif()
  foreach(np 1 2 3 4)
    talus_parallel_run(NAME parallel_pour_${variant}.np${np} NP ${np}
                       OUT ${TALUS_TEST_OUTPUT}/parallel_pour_${variant}.np${np} ARGS ${args})
    if(np GREATER 1)
      talus_parallel_check(NAME parallel_pour_${variant}.np${np} FILTER ParallelPourCheck.MatchesOneRank
                           OUT ${TALUS_TEST_OUTPUT}/parallel_pour_${variant}.np${np}
                           REFERENCE ${TALUS_TEST_OUTPUT}/parallel_pour_${variant}.np1
                           REQUIRES parallel_pour_${variant}.np1 parallel_pour_${variant}.np${np}
                           ENV TALUS_COMPARE_STEPS=${steps})
    endif()
  endforeach()
endforeach()

# Restart: run to T = 40 ms writing checkpoints every 20 ms, against a run stopped after the
# 400 steps to 20 ms (-max_steps: -t_final 0.02 would shorten the last step to land on 20 ms
# exactly, another trajectory) continued with -restart to 40 ms (same rank count:
# bit-identical), and continued on other rank counts.
set(_restart ${_pour_small} -pour_periodic_x -checkpoint_interval 0.02)
foreach(np 1 2 3)
  set(out ${TALUS_TEST_OUTPUT}/parallel_restart.np${np})
  talus_parallel_run(NAME parallel_restart_full.np${np} NP ${np} OUT ${out}/full ARGS ${_restart})
  talus_parallel_run(NAME parallel_restart_half.np${np} NP ${np} OUT ${out}/split
                     ARGS ${_restart} -max_steps 400 -checkpoint_file ${out}/half.h5)
  talus_parallel_run(NAME parallel_restart_continue.np${np} NP ${np} OUT ${out}/split
                     REQUIRES parallel_restart_half.np${np} ARGS ${_restart} -restart ${out}/half.h5)
  talus_parallel_check(NAME parallel_restart.np${np} FILTER ParallelPourCheck.RestartIsBitIdentical
                       OUT ${out}/split REFERENCE ${out}/full
                       REQUIRES parallel_restart_full.np${np} parallel_restart_continue.np${np})
endforeach()
# The 2-rank checkpoint continued on 3 ranks and on 1.
foreach(np 1 3)
  set(out ${TALUS_TEST_OUTPUT}/parallel_restart.np2)
  talus_parallel_run(NAME parallel_restart_other.np${np} NP ${np} OUT ${out}/other.np${np}
                     REQUIRES parallel_restart_half.np2 ARGS ${_restart} -restart ${out}/half.h5)
  talus_parallel_check(NAME parallel_restart_other.np${np} FILTER ParallelPourCheck.RestartOnOtherRanks
                       OUT ${out}/other.np${np} REFERENCE ${out}/full
                       REQUIRES parallel_restart_full.np2 parallel_restart_other.np${np})
endforeach()

# talus_pour_restart_2ranks(NAME n ARGS args...): on 2 ranks, a run to 40 ms against one stopped
# at step 400 and continued with -restart (check.NAME, bit-identical); the checkpoint and
# outputs in test-output/NAME/{full,split}.
function(talus_pour_restart_2ranks)
  cmake_parse_arguments(T "" "NAME" "ARGS" ${ARGN})
  set(out ${TALUS_TEST_OUTPUT}/${T_NAME})
  talus_parallel_run(NAME ${T_NAME}_full NP 2 OUT ${out}/full ARGS ${T_ARGS})
  talus_parallel_run(NAME ${T_NAME}_half NP 2 OUT ${out}/split
                     ARGS ${T_ARGS} -max_steps 400 -checkpoint_file ${out}/half.h5)
  talus_parallel_run(NAME ${T_NAME}_continue NP 2 OUT ${out}/split
                     REQUIRES ${T_NAME}_half ARGS ${T_ARGS} -restart ${out}/half.h5)
  talus_parallel_check(NAME ${T_NAME} FILTER ParallelPourCheck.RestartIsBitIdentical
                       OUT ${out}/split REFERENCE ${out}/full
                       REQUIRES ${T_NAME}_full ${T_NAME}_continue)
endfunction()

# Restart with an outlet (the x > 0 half of the box below 60 mm): the removal counters and the
# transport interval go through the checkpoint, so the continued run on 2 ranks is
# bit-identical (time series, transport.csv, particles) and continues on 1 rank.
set(_restart_outlet ${_pour_small} -checkpoint_interval 0.02 -dem_outlet_boxes 0,-0.03,0,0.03,0.03,0.06
    -dem_transport_interval 0.005)
talus_pour_restart_2ranks(NAME parallel_restart_outlet ARGS ${_restart_outlet})
set(out ${TALUS_TEST_OUTPUT}/parallel_restart_outlet)
talus_parallel_run(NAME parallel_restart_outlet_other NP 1 OUT ${out}/other.np1
                   REQUIRES parallel_restart_outlet_half ARGS ${_restart_outlet} -restart ${out}/half.h5)
talus_parallel_check(NAME parallel_restart_outlet_other FILTER ParallelPourCheck.RestartOnOtherRanks
                     OUT ${out}/other.np1 REFERENCE ${out}/full
                     REQUIRES parallel_restart_outlet_full parallel_restart_outlet_other)

# Restart with a moving wall (a piston rising from below the floor at 1 m/s through the bed:
# its position goes through the checkpoint) and re-ordering at every third neighbour-list build
# (-dem_sort_interval 3: the builds left before the next one go through it): bit-identical on
# 2 ranks.
talus_pour_restart_2ranks(NAME parallel_restart_piston
                          ARGS ${_restart} -dem_sort_interval 3 -dem_walls piston
                               -dem_wall_piston_type plane -dem_wall_piston_point 0,0,-0.005
                               -dem_wall_piston_normal 0,0,1 -dem_wall_piston_velocity 0,0,1)

# Refused checkpoints (exit status and message), from the 2-rank checkpoint at 20 ms: not an
# HDF5 file, truncated to half its size, another box width (scene signature), other shape
# templates (particle signature). The impact scene refuses more than one rank.
set(_half ${TALUS_TEST_OUTPUT}/parallel_restart.np2/half.h5)
file(WRITE ${CMAKE_BINARY_DIR}/not_a_checkpoint.h5 "this is not an HDF5 file\n")
add_test(NAME case.parallel_restart_truncate
         COMMAND ${TALUS_PYTHON} -c
                 "import sys; d = open(sys.argv[1], 'rb').read(); open(sys.argv[2], 'wb').write(d[:len(d) // 2])"
                 ${_half} ${TALUS_TEST_OUTPUT}/parallel_restart.np2/truncated.h5)
set_tests_properties(case.parallel_restart_truncate PROPERTIES LABELS mpi
                     FIXTURES_REQUIRED parallel_restart_half.np2 FIXTURES_SETUP parallel_restart_truncate)
talus_add_failure_test(NAME restart_not_hdf5 NP 2
                       ARGS ${_restart} -restart ${CMAKE_BINARY_DIR}/not_a_checkpoint.h5
                       MESSAGE "The file given by -restart .*not_a_checkpoint.h5. is missing or is not an HDF5 checkpoint")
talus_add_failure_test(NAME restart_truncated NP 2
                       ARGS ${_restart} -restart ${TALUS_TEST_OUTPUT}/parallel_restart.np2/truncated.h5
                       MESSAGE "truncated.h5.*(is missing or is not an HDF5 checkpoint|is not a complete Talus checkpoint)")
set_tests_properties(bad_input.restart_truncated PROPERTIES FIXTURES_REQUIRED parallel_restart_truncate)
talus_add_failure_test(NAME restart_other_width NP 2 ARGS ${_restart} -pour_width 0.07 -restart ${_half}
                       MESSAGE "belongs to another configuration of scene 'pour'")
talus_add_failure_test(NAME restart_other_shapes NP 2
                       ARGS ${_restart} -dem_shapes ${TALUS_DIR}/cases/shapes/blocky.shape -restart ${_half}
                       MESSAGE "The checkpoint's particles belong to another configuration")
foreach(t restart_other_width restart_other_shapes)
  set_tests_properties(bad_input.${t} PROPERTIES FIXTURES_REQUIRED parallel_restart_half.np2)
endforeach()
talus_add_failure_test(NAME impact_on_two_ranks NP 2
                       ARGS -options_file ${TALUS_DIR}/cases/verification/impact/impact.opts
                       MESSAGE "The impact scene runs its .* sphere.s. on one rank; run it with mpiexec -n 1")

# The settled packing on 2 ranks against the one-rank pour_spheres case (tests/cases/pour.cmake):
# after 14,000 steps the trajectories differ (rounding grows chaotically), the statistics do not.
talus_parallel_run(NAME parallel_pour_packing.np2 NP 2 OUT ${TALUS_TEST_OUTPUT}/parallel_pour_packing.np2
                   ARGS -options_file ${TALUS_DIR}/cases/pour/pour.opts -pour_count 2400 -pour_width 0.11)
# ~15 s on an idle machine, minutes under load (2 ranks on 2 busy cores): label slow.
set_tests_properties(case.parallel_pour_packing.np2 PROPERTIES LABELS "mpi;verification;slow")
talus_parallel_check(NAME parallel_pour_packing.np2 FILTER ParallelPourCheck.PackingWithinNoise
                     OUT ${TALUS_TEST_OUTPUT}/parallel_pour_packing.np2
                     REFERENCE ${TALUS_TEST_OUTPUT}/pour_spheres
                     REQUIRES parallel_pour_packing.np2 pour_spheres)

# Re-balancing during the run: the small pour split along z (1 x 1 x 2 ranks), its ownership
# ranges chosen again from the measured work every 100 steps (-dem_balance_threshold 1: at every
# check; the cut moves at steps 200 and 600 as the bodies settle). Bodies migrate with their whole
# state, so against the one-rank run the counts match every step, the contact counts over all 800
# steps and momentum and kinetic energy to 1e-10 (measured 6e-15). Then a restart of it on the
# same ranks is bit-identical (the checkpoint carries the ranges and the step count).
set(_rebalance ${_pour_small} -dem_decomposition_procs 1,1,2 -dem_balance_axis z
    -dem_balance_sphere_cost 100 -dem_balance_interval 100 -dem_balance_threshold 1)
set(out ${TALUS_TEST_OUTPUT}/parallel_pour_rebalance)
talus_parallel_run(NAME parallel_pour_rebalance NP 2 OUT ${out}/full ARGS ${_rebalance} -checkpoint_interval 0.02)
talus_parallel_check(NAME parallel_pour_rebalance FILTER ParallelPourCheck.MatchesOneRank
                     OUT ${out}/full REFERENCE ${TALUS_TEST_OUTPUT}/parallel_pour_closed.np1
                     REQUIRES parallel_pour_rebalance parallel_pour_closed.np1 ENV TALUS_COMPARE_STEPS=800)
talus_parallel_run(NAME parallel_pour_rebalance_half NP 2 OUT ${out}/split
                   ARGS ${_rebalance} -checkpoint_interval 0.02 -max_steps 400 -checkpoint_file ${out}/half.h5)
talus_parallel_run(NAME parallel_pour_rebalance_continue NP 2 OUT ${out}/split REQUIRES parallel_pour_rebalance_half
                   ARGS ${_rebalance} -checkpoint_interval 0.02 -restart ${out}/half.h5)
talus_parallel_check(NAME parallel_pour_rebalance_restart FILTER ParallelPourCheck.RestartIsBitIdentical
                     OUT ${out}/split REFERENCE ${out}/full
                     REQUIRES parallel_pour_rebalance parallel_pour_rebalance_continue)
# The checkpoint of 2 ranks continued on 3: its split does not apply, so the first step after
# the restart measures PETSc's split (1.051) and balances it (1.002), not step 500.
talus_parallel_run(NAME parallel_pour_rebalance_other NP 3 OUT ${out}/other REQUIRES parallel_pour_rebalance_half
                   ARGS ${_rebalance} -dem_decomposition_procs 1,1,3 -t_final 0.0205 -restart ${out}/half.h5)
set_tests_properties(case.parallel_pour_rebalance_other PROPERTIES PASS_REGULAR_EXPRESSION
  "written on 2 ranks, now 3.*Step 400: work max/mean 1.0[0-9]+ over 3 ranks .*re-balancing.*-> 1.00"
  FAIL_REGULAR_EXPRESSION "PETSC ERROR;talus: error;Segmentation")
talus_add_failure_test(NAME dem_balance_threshold_below_one
                       ARGS ${_pour_small} -dem_balance_axis x -dem_balance_interval 10 -dem_balance_threshold 0.9
                       MESSAGE "-dem_balance_threshold")

# A coupled run re-balanced during the run (src/scene/coupled_box.cpp, "Balance";
# tests/verification/coupled_balance_check.cpp): 200 spheres dropped at t = 10 ms into the upper
# half of the liquid-fluidised bed (4 x 4 x 24 cells, split along z), to t = 40 ms (21 adaptive
# steps; the bed's averages from 30 ms, after the drop, in layers 14-18 it reaches), the work
# per rank measured every 10 steps. Against the run without -dem_balance_axis:
#  - same: the split chosen from the cells alone (sphere cost 1e-6) is the even one it has, so
#    the grid, fluid, coupling and layout re-created at set-up and at steps 10 and 20 (fields
#    moved through the natural order, bodies migrated) must give the same run bit for bit
#    (RestartCheck.BitIdentical: every CSV and the final checkpoint's fluid and particle
#    datasets; it does);
#  - balanced: sphere cost 20, the split follows the spheres at steps 10 and 20 (measured work
#    max/mean on 2 ranks 1.912 on the even split -> 1.073 at step 10, 1.173 -> 1.053 at step
#    20; on 3 ranks 1.908 -> 1.095, 1.421 -> 1.109), the body count equal at every step, and
#    the fluid and particle kinetic energies and the fluid force within 1e-8 relative + 3 times
#    the scatter of the un-balanced runs on 2 and 3 ranks (RestartCheck.OtherRanks with
#    TALUS_SCATTER; the scatter term keeps the bound honest should a later change make the
#    partitions round differently). Measured (2026-12-14): the un-balanced runs on 2 and 3 ranks
#    differ by at most 5.9e-10 / 1.0e-10 / 1.3e-10 (fluid KE / particle KE / fluid force z); the
#    re-balanced run differs from its un-balanced one by at most 4.8e-10 / 5.5e-11 / 2.3e-10 on
#    2 ranks and 2.9e-11 / 4.0e-12 / 1.2e-11 on 3, and by nothing before the first re-balance.
#    (Before the coupling's per-body state moved with the bodies, 2026-12-13, these were 1e-2.)
set(_coupled_bed -options_file ${TALUS_DIR}/cases/verification/fluidised-bed/fluidised_bed.opts
    -dem_insert_count 200 -dem_insert_start 0.01 -dem_insert_box 0,0,0.026,0.008,0.008,0.047
    -t_final 0.04 -fluidised_bed_average_from 0.03 -fluidised_bed_bed_layers 14,18
    -progress_interval 100000
    -checkpoint_interval 0.04 -dem_balance_interval 10)
foreach(np 2 3)
  set(out ${TALUS_TEST_OUTPUT}/coupled_rebalance.np${np})
  talus_parallel_run(NAME coupled_rebalance_plain.np${np} NP ${np} OUT ${out}/plain
                     ARGS ${_coupled_bed} -dem_balance_sphere_cost 20)
  talus_parallel_run(NAME coupled_rebalance_plain_cells.np${np} NP ${np} OUT ${out}/plain_cells
                     ARGS ${_coupled_bed} -dem_balance_sphere_cost 1e-6)
  talus_parallel_run(NAME coupled_rebalance_same.np${np} NP ${np} OUT ${out}/same
                     ARGS ${_coupled_bed} -dem_balance_sphere_cost 1e-6 -dem_balance_axis z
                          -dem_balance_threshold 1)
  talus_parallel_check(NAME coupled_rebalance_same.np${np} FILTER RestartCheck.BitIdentical
                       OUT ${out}/same REFERENCE ${out}/plain_cells
                       REQUIRES coupled_rebalance_plain_cells.np${np} coupled_rebalance_same.np${np})
  talus_parallel_run(NAME coupled_rebalance.np${np} NP ${np} OUT ${out}/balanced
                     ARGS ${_coupled_bed} -dem_balance_sphere_cost 20 -dem_balance_axis z
                          -dem_balance_threshold 1.05)
endforeach()
foreach(pair "2;3" "3;2")
  list(GET pair 0 np)
  list(GET pair 1 other)
  set(out ${TALUS_TEST_OUTPUT}/coupled_rebalance.np${np})
  talus_parallel_check(NAME coupled_rebalance.np${np}
                       FILTER RestartCheck.OtherRanks:CoupledBalanceCheck.LowersTheImbalance
                       OUT ${out}/balanced REFERENCE ${out}/plain
                       REQUIRES coupled_rebalance_plain.np${np} coupled_rebalance.np${np}
                                coupled_rebalance_plain.np${other}
                       ENV TALUS_SCATTER=${TALUS_TEST_OUTPUT}/coupled_rebalance.np${other}/plain)
endforeach()
# A restart on another rank count cannot take the saved split (2 ranks, re-balanced to 1.053):
# its first step measures the work on PETSc's split of 3 ranks (1.579) and balances it anew
# (1.122), instead of waiting -dem_balance_interval steps.
talus_parallel_run(NAME coupled_rebalance_restart_other NP 3
                   OUT ${TALUS_TEST_OUTPUT}/coupled_rebalance.np2/restart_other
                   REQUIRES coupled_rebalance.np2
                   ARGS ${_coupled_bed} -dem_balance_sphere_cost 20 -dem_balance_axis z
                        -dem_balance_threshold 1.05 -t_final 0.05 -checkpoint_interval 0
                        -restart ${TALUS_TEST_OUTPUT}/coupled_rebalance.np2/balanced/checkpoint.h5)
set_tests_properties(case.coupled_rebalance_restart_other PROPERTIES PASS_REGULAR_EXPRESSION
  "written on 2 ranks, now 3.*Step 21: work max/mean 1.5[0-9]+ over 3 ranks .*re-balancing.*work max/mean 1.5[0-9]+ -> 1.1"
  FAIL_REGULAR_EXPRESSION "PETSC ERROR;talus: error;Segmentation")
# The spatial sort of the bodies (-dem_sort_interval, default every rebuild) must not hand a
# sphere's drag reaction to another sphere's cell: the coupling deposits its impulses before
# the sort reorders the store (DemSystem::set_exchange, before_reorder). 200 spheres dropped
# across the 2-rank boundary (24 mm); sorted and unsorted runs agree step by step within 1e-8
# relative in fluid and particle kinetic energy and fluid force (measured 6.4e-12 on 1 rank,
# 3.8e-12 on 2: the rounding of contact sums in another order; 5.3e-2 and 2.3e-2 while the
# sort came before the deposit).
set(_coupled_drop -options_file ${TALUS_DIR}/cases/verification/fluidised-bed/fluidised_bed.opts
    -dem_insert_count 200 -dem_insert_start 0.01 -dem_insert_box 0,0,0.016,0.008,0.008,0.032
    -t_final 0.04 -fluidised_bed_average_from 0.03 -fluidised_bed_bed_layers 4,8
    -progress_interval 100000)
foreach(np 1 2)
  set(out ${TALUS_TEST_OUTPUT}/coupled_sort.np${np})
  talus_parallel_run(NAME coupled_sort_unsorted.np${np} NP ${np} OUT ${out}/unsorted
                     ARGS ${_coupled_drop} -dem_sort_interval 0)
  talus_parallel_run(NAME coupled_sort.np${np} NP ${np} OUT ${out}/sorted ARGS ${_coupled_drop})
  talus_parallel_check(NAME coupled_sort.np${np} FILTER RestartCheck.OtherRanks
                       OUT ${out}/sorted REFERENCE ${out}/unsorted
                       REQUIRES coupled_sort_unsorted.np${np} coupled_sort.np${np})
endforeach()
# The same drop on 2 and 3 ranks (z cut at 24 mm; at 16 and 32 mm) against 1 rank, step by
# step within 1e-8 relative in fluid and particle kinetic energy and fluid force: grains cross
# the cuts within fluid steps, and the coupling's record of each body's motion over the fluid
# step (its partial travel and its last step's mean velocity, the implicit displacement's
# reference: dem::FluidStepMotion) must go with the body to its new rank. Measured on 2 / 3
# ranks: fluid KE 3.1e-9 / 1.4e-9 (at step 7, the Poisson tolerance, before any grain crosses),
# particle KE 9.9e-11 / 1.0e-10, fluid force 5.6e-10 / 3.1e-10. While that record stayed on the
# rank a body left (a table per rank), the new owner linearised about the present velocity and
# lost the partial travel: on 2 ranks 4.7e-6 in the particle KE at step 8 and 1.1e-3 at step 9,
# up to 2.3e-2 / 6.1e-3 / 1.1e-2 (fluid KE / particle KE / fluid force) over the run; on 3 ranks
# 2.9e-6 in the particle KE at step 13, up to 4.4e-5 / 8.7e-4 / 1.5e-3.
talus_parallel_run(NAME coupled_sort.np3 NP 3 OUT ${TALUS_TEST_OUTPUT}/coupled_sort.np3/sorted
                   ARGS ${_coupled_drop})
foreach(np 2 3)
  talus_parallel_check(NAME coupled_ranks.np${np} FILTER RestartCheck.OtherRanks
                       OUT ${TALUS_TEST_OUTPUT}/coupled_sort.np${np}/sorted
                       REFERENCE ${TALUS_TEST_OUTPUT}/coupled_sort.np1/sorted
                       REQUIRES coupled_sort.np1 coupled_sort.np${np})
endforeach()
# A bad balance option in a coupled scene stops the run at start-up naming option, value and
# the valid ones.
talus_add_failure_test(NAME coupled_balance_axis_unknown NP 2
                       ARGS ${_coupled_bed} -dem_balance_axis w
                       MESSAGE "Option -dem_balance_axis = .w. is not a valid choice; valid values: none, x, y, z")
talus_add_failure_test(NAME coupled_balance_interval_negative NP 2
                       ARGS ${_coupled_bed} -dem_balance_interval -5
                       MESSAGE "Option -dem_balance_interval = -5 is out of range: it must be in \\[0, ")
# A fixed -dt that the flow outgrows mid-run (the bed's inflow raises the CFL after a few steps;
# the step and limit depend on the coupling's details, so they are not pinned) stops all
# 3 ranks with one sentence, not PETSc's traceback, and none is left waiting (the timeout).
talus_add_failure_test(NAME fixed_dt_outgrown NP 3
                       ARGS -options_file ${TALUS_DIR}/cases/verification/fluidised-bed/fluidised_bed.opts
                            -dt 1e-2 -t_final 0.3
                       MESSAGE "talus: error: At step [0-9]+ \\(t = [0-9.]+ s\\) the fixed time step -dt 0.01 exceeds the advective CFL stability limit 0.00[0-9]+ s; lower -dt")
