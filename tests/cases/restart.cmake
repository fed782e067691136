# Checkpoint and restart of the flow and coupled scenes (issue 4; src/flow/fluid_checkpoint.cpp,
# src/parallel/dem_checkpoint.cpp, src/scene/coupled_box.cpp). For each scene: a run to T that
# writes a checkpoint at step N, a run stopped at step N (-max_steps leaves a checkpoint there)
# continued with -restart on the same rank count (bit-identical: RestartCheck.BitIdentical) and
# on another (RestartCheck.OtherRanks), and refusals. Checks: tests/verification/restart_check.cpp.
# Uses talus_parallel_run / talus_parallel_check of parallel.cmake (the case lists are included
# in sorted order). Each run takes a few seconds.
set(TALUS_DIR ${CMAKE_SOURCE_DIR})
set(_cpl ${TALUS_DIR}/cases/verification)
# Flow only, adaptive steps (the AB2 weights change every step): the Taylor-Green vortex on
# 24 x 24 cells, 16 steps, checkpoint after step 8 (t = 0.53 s).
set(_restart_flow -options_file ${TALUS_DIR}/cases/taylor-green/taylor-green.opts -grid_cells 24,24,1
    -progress_interval 100000 -checkpoint_interval 0.5)
# Flow with implicit viscosity (the viscous solves start from the checkpointed u): the cavity,
# 24 x 24 cells, 60 steps of 0.01 s, checkpoint at step 30.
set(_restart_cavity -options_file ${TALUS_DIR}/cases/cavity/cavity.opts -grid_cells 24,24,1
    -domain_length 1,1,0.0416666666667 -flow_viscous implicit -t_final 0.6 -checkpoint_interval 0.3
    -progress_interval 100000)
# Coupled: 200 spheres poured into the liquid-fluidised bed (insertion, migration, drag,
# smoothing, the running averages of the scene), 20 fluid steps of 2 ms, checkpoint at step 10.
set(_restart_bed -options_file ${_cpl}/fluidised-bed/fluidised_bed.opts -dem_insert_count 200
    -t_final 0.04 -dt 2e-3 -checkpoint_interval 0.02 -fluidised_bed_average_from 0
    -progress_interval 100000)

# Coupled, smooth: liquid through the fixed bed of frozen spheres (constant fluid fraction from the
# checkpoint, drag exchange), 20 fluid steps of 5 ms, checkpoint at step 10.
set(_restart_packed -options_file ${_cpl}/packed-bed/packed_bed.opts -t_final 0.1 -dt 5e-3
    -checkpoint_interval 0.05 -progress_interval 100000)

# talus_restart_cases(NAME n ARGS args... STEPS N NP ranks... OTHER from:to... [TOLERANCE r]
#                     [SCATTER]): SCATTER compares with the scatter between the uninterrupted runs
#                     on the two rank counts (both must be in NP).
function(talus_restart_cases)
  cmake_parse_arguments(T "SCATTER" "NAME;STEPS;TOLERANCE" "ARGS;NP;OTHER" ${ARGN})
  if(NOT T_TOLERANCE)
    set(T_TOLERANCE 1e-8)
  endif()
  foreach(np IN LISTS T_NP)
    set(out ${TALUS_TEST_OUTPUT}/restart_${T_NAME}.np${np})
    talus_parallel_run(NAME restart_${T_NAME}_full.np${np} NP ${np} OUT ${out}/full ARGS ${T_ARGS})
    talus_parallel_run(NAME restart_${T_NAME}_half.np${np} NP ${np} OUT ${out}/split
                       ARGS ${T_ARGS} -max_steps ${T_STEPS} -checkpoint_file ${out}/half.h5)
    talus_parallel_run(NAME restart_${T_NAME}_continue.np${np} NP ${np} OUT ${out}/split
                       REQUIRES restart_${T_NAME}_half.np${np} ARGS ${T_ARGS} -restart ${out}/half.h5)
    talus_parallel_check(NAME restart_${T_NAME}.np${np} FILTER RestartCheck.BitIdentical
                         OUT ${out}/split REFERENCE ${out}/full
                         REQUIRES restart_${T_NAME}_full.np${np} restart_${T_NAME}_continue.np${np})
  endforeach()
  foreach(pair IN LISTS T_OTHER)
    string(REPLACE ":" ";" pair ${pair})
    list(GET pair 0 from)
    list(GET pair 1 to)
    set(out ${TALUS_TEST_OUTPUT}/restart_${T_NAME}.np${from})
    set(scatter_fixture "")
    set(scatter_env "")
    if(T_SCATTER)
      set(scatter_fixture restart_${T_NAME}_full.np${to})
      set(scatter_env TALUS_SCATTER=${TALUS_TEST_OUTPUT}/restart_${T_NAME}.np${to}/full)
    endif()
    talus_parallel_run(NAME restart_${T_NAME}_other.np${from}to${to} NP ${to} OUT ${out}/other.np${to}
                       REQUIRES restart_${T_NAME}_half.np${from} ARGS ${T_ARGS} -restart ${out}/half.h5)
    talus_parallel_check(NAME restart_${T_NAME}_other.np${from}to${to} FILTER RestartCheck.OtherRanks
                         OUT ${out}/other.np${to} REFERENCE ${out}/full
                         REQUIRES restart_${T_NAME}_full.np${from} restart_${T_NAME}_other.np${from}to${to}
                                  ${scatter_fixture}
                         ENV TALUS_RESTART_TOLERANCE=${T_TOLERANCE} ${scatter_env})
  endforeach()
endfunction()

talus_restart_cases(NAME taylor_green ARGS ${_restart_flow} STEPS 8 NP 1 2 OTHER 2:1 1:3)
talus_restart_cases(NAME cavity_implicit ARGS ${_restart_cavity} STEPS 30 NP 2 OTHER 2:1)
# Uninterrupted runs on 1 and 2 ranks differ by up to 3.6e-6 in the fluid force (at their second
# step, then 1e-12), so the run continued on another rank count is held to 1e-5.
talus_restart_cases(NAME packed_bed ARGS ${_restart_packed} STEPS 10 NP 2 OTHER 2:1 TOLERANCE 1e-5)
# Uninterrupted runs on 1 and 2 ranks differ by up to 3.0e-10 in the fluid kinetic energy,
# 1.4e-11 in the particles' and 5.5e-11 in the fluid force over steps 11-20 (the Poisson and
# smoothing tolerances and parallel sums), and the run continued on another rank count differs
# from the uninterrupted one by as much (3.0e-10, 1.4e-11, 5.4e-11, both directions; measured):
# held to 1e-8 plus 3 times that scatter (SCATTER), the body count to the last body. It was
# 1.4e-4 / 5.9e-3 (fluid KE: scatter / continued) while the coupling kept the spheres' mean
# velocities over the last fluid step (the implicit displacement's reference,
# include/talus/coupling/exchange.hpp) in a table per rank, which a migrating body left behind
# and a restart on another rank count began afresh; they are now in the bodies' rows
# (dem::FluidStepMotion), migrated and checkpointed with them.
talus_restart_cases(NAME fluidised_bed ARGS ${_restart_bed} STEPS 10 NP 1 2 OTHER 2:1 1:2 SCATTER)
# The same with clumps (cases/shapes/rounded.shape; their motion records carry the mean angular
# velocity too).
talus_restart_cases(NAME fluidised_bed_clumps STEPS 10 NP 2
                    ARGS ${_restart_bed} -dem_shapes ${CMAKE_SOURCE_DIR}/cases/shapes/rounded.shape)

# DEM alone: the Chung & Ooi impacts on the wall and on a resting sphere (cases/verification/
# impact), checkpoint at step 2000 (4 us, within the contacts: the tangential springs, the
# maxima and the last overlaps go through it), to 15000 steps; impact.csv and the time series
# bit-identical. About 3 s a run.
foreach(target wall sphere)
  talus_restart_cases(NAME impact_${target} STEPS 2000 NP 1
                      ARGS -options_file ${TALUS_DIR}/cases/verification/impact/impact.opts
                           -impact_target ${target} -impact_angle 0,30,60 -checkpoint_interval 4e-6
                           -output_interval 1e-5)
endforeach()

# Refusals: a checkpoint of another scene, of another grid, of a run without particles given to
# a coupled scene.
set(_bed_half ${TALUS_TEST_OUTPUT}/restart_fluidised_bed.np2/half.h5)
set(_flow_half ${TALUS_TEST_OUTPUT}/restart_taylor_green.np2/half.h5)
talus_add_failure_test(NAME restart_flow_from_coupled NP 2 ARGS ${_restart_flow} -restart ${_bed_half}
                       MESSAGE "was written by scene 'fluidised_bed', but this run is scene 'taylor_green'")
talus_add_failure_test(NAME restart_flow_other_grid NP 2
                       ARGS ${_restart_flow} -grid_cells 16,16,1 -restart ${_flow_half}
                       MESSAGE "belongs to another configuration of scene 'taylor_green'")
talus_add_failure_test(NAME restart_bed_other_spheres NP 2
                       ARGS ${_restart_bed} -dem_size_diameters 1.2e-3 -restart ${_bed_half}
                       MESSAGE "belongs to another configuration of scene 'fluidised_bed' .*grading 0.0011999")
set_tests_properties(bad_input.restart_flow_from_coupled bad_input.restart_bed_other_spheres
                     PROPERTIES FIXTURES_REQUIRED restart_fluidised_bed_half.np2)
set_tests_properties(bad_input.restart_flow_other_grid PROPERTIES FIXTURES_REQUIRED restart_taylor_green_half.np2)

# The Couette segregation bed, tiny: 100 grains deposited for 0.15 s in 24 x 12 x 30 mm
# (10 x 5 x 20 cells), sheared for 20 fluid steps of 8.75e-4 s, checkpoint at step 10, samples
# every 2 ms (profiles from 4 ms), 3 tracked grains, snapshots every 5 steps (the XDMF
# collections of the continued run must list the earlier snapshots too; the case files' own
# step and fluid drag are 3.5e-3 s and reaction_local). About 10 s a run.
set(_restart_couette -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
    -dt_max 8.75e-4 -coupling_fluid_drag reaction -domain_length 0.024,0.012,0.03 -grid_cells 10,5,20 -segregation_count 100
    -segregation_insert_height 0.03 -segregation_deposit_time 0.15 -dem_dt_contact_fraction 0.2
    -t_final 0.0175 -segregation_sample_interval 0.002 -segregation_average_start 0.004
    -segregation_tracked 3 -output_interval 0.004375 -progress_interval 100000
    -checkpoint_interval 0.00875)
# On 1 rank the continued run differs from the 2-rank run by up to 3.8e-9 in the particle
# kinetic energy, 1.2e-9 in the fluid force and 3.9e-13 in the fluid kinetic energy (measured):
# the rounding of other partitions, which a bed of touching grains amplifies within one fluid
# step of 98 DEM sub-steps. Hence 1e-7. (It was 1.3e-3 in the fluid force and 6e-4 in the particle
# kinetic energy while the coupling's last-step mean sphere velocities started afresh on another
# rank count; they are now in the bodies' rows, dem::FluidStepMotion.)
talus_restart_cases(NAME couette ARGS ${_restart_couette} STEPS 10 NP 2 OTHER 2:1 TOLERANCE 1e-7)
talus_add_failure_test(NAME restart_couette_other_grains NP 2
                       ARGS ${_restart_couette} -segregation_count 90
                            -restart ${TALUS_TEST_OUTPUT}/restart_couette.np2/half.h5
                       MESSAGE "belongs to another configuration of scene 'couette_segregation'")
set_tests_properties(bad_input.restart_couette_other_grains PROPERTIES FIXTURES_REQUIRED restart_couette_half.np2)

# SIGTERM to every rank (what a batch system sends before the time limit) during the tiny
# Couette run on 2 ranks: a checkpoint is written at the next step and the run stops with a
# message; the run restarted from it reaches t_final, and its time series, segregation.csv and
# tracked_grains.csv hold every step or sample once, in order (tests/cases/signal_checkpoint.sh).
string(REPLACE ";" " " _mpi_flags "${TALUS_MPI_FLAGS}")
add_test(NAME case.restart_couette_sigterm
         COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/signal_checkpoint.sh
                 "${TALUS_MPIEXEC} ${_mpi_flags} -n 2 $<TARGET_FILE:talus>"
                 ${TALUS_TEST_OUTPUT}/restart_couette_sigterm ${_restart_couette}
                 -t_final 0.007 -checkpoint_interval 0)
set_tests_properties(case.restart_couette_sigterm PROPERTIES ENVIRONMENT "${TALUS_TEST_ENV}"
                     LABELS mpi TIMEOUT 300 PROCESSORS 2)
