# The Couette segregation scene (src/scene/couette_segregation.cpp), tiny: 300 grains in a box
# of 12 ds x 6 ds x 15 ds (24 x 12 x 30 mm, 10 x 5 x 20 cells of the published size), deposited
# and sheared for 0.02 s on one rank (about 10 s): counts, the profile integral, the bed and
# its Re and Shields numbers, the tracked grains (tests/verification/segregation_check.cpp).
set(TALUS_DIR ${CMAKE_SOURCE_DIR})
talus_add_case(NAME segregation_tiny
               ARGS -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
                    -domain_length 0.024,0.012,0.03 -grid_cells 10,5,20 -segregation_count 300
                    -t_final 0.02 -segregation_sample_interval 0.005
                    -segregation_average_start 0 -segregation_profile_bins 60
                    -output_interval 0 -progress_interval 1000
               CHECK "SegregationCheck.*"
               LABELS verification TIMEOUT 300)
talus_add_failure_test(NAME segregation_monodisperse
                       ARGS -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
                            -dem_size_diameters 0.002 -dem_size_mass_fractions 1
                       MESSAGE "needs two sizes")
talus_add_failure_test(NAME segregation_not_periodic
                       ARGS -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
                            -bc_xmin wall -bc_xmax wall
                       MESSAGE "periodic in x only")
# A settled bed at rest in liquid at rest, with either buoyancy model, at the sheared runs'
# fluid step (9e-3 s) and fluid drag (reaction, as measured; the case files now take
# reaction_local): the fluid force on the grains is their buoyancy and they stay at rest
# (tests/verification/segregation_check.cpp, SegregationRest). The grains settle and stay
# with friction 0.1. The DEM step is set by the stability of the tangential dashpot of these
# e = 0.051 contacts, 0.073 of the Hertz time (src/dem/system.cpp, step_limit); at 0.15 and 0.2
# Hertz times the bed jitters and pumps liquid through itself (drag 2.4 and 5.2 % of the
# submerged weight; 0.06 % at 0.10, 0.00 % at 0.07). About 50 s each.
foreach(buoyancy archimedes pressure_gradient)
  string(REPLACE "archimedes" "Archimedes" _check ${buoyancy})
  string(REPLACE "pressure_gradient" "PressureGradient" _check ${_check})
  talus_add_case(NAME segregation_rest_${buoyancy}
                 ARGS -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
                      -domain_length 0.024,0.012,0.03 -grid_cells 10,5,20 -segregation_count 700
                      -bc_zmax_velocity 0,0,0 -dem_friction 0.1 -segregation_settle_speed 1e-4
                      -coupling_buoyancy ${buoyancy} -coupling_fluid_drag reaction -t_final 0.3
                      -dt_max 9e-3
                      -segregation_sample_interval 0.01 -segregation_average_start 0
                      -output_interval 0 -progress_interval 1000
                 CHECK "SegregationRest.${_check}"
                 LABELS verification TIMEOUT 300)
endforeach()
# The same bed sheared by the lid (0.083 m/s) for 0.6 s with -coupling_buoyancy
# pressure_gradient and -coupling_fluid_drag reaction (as measured), at the lid's CFL step
# (1.4e-2 s asked, 1.0e-2 s granted by the advective CFL 0.5): the fluid force must stay the
# buoyancy (bounded) and the liquid's stream-wise momentum must balance (tests/verification/segregation_check.cpp, SegregationSheared). Before the fix of
# the implicit displacement's reference velocity (the step's mean velocity,
# include/talus/coupling/exchange.hpp) this run burst from t = 0.2 s on: the fluid force
# alternated in sign from step to step and grew ~1.6x per step. About 25 s.
talus_add_case(NAME segregation_sheared_pressure_gradient
               ARGS -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
                    -domain_length 0.024,0.012,0.03 -grid_cells 10,5,20 -segregation_count 700
                    -dem_friction 0.1 -segregation_settle_speed 1e-4
                    -coupling_buoyancy pressure_gradient -coupling_fluid_drag reaction
                    -t_final 0.6 -dt_max 1.4e-2
                    -segregation_sample_interval 0.01 -segregation_average_start 0
                    -output_interval 0 -progress_interval 1000
               CHECK "SegregationSheared.*"
               LABELS verification TIMEOUT 300)
# Time-step convergence of the coupled sheared bed (include/talus/coupling/exchange.hpp): the
# same bed sheared for 0.3 s, profiles over 0.1-0.3 s sampled every 2 ms (every fluid step of
# the large-step runs; nearly free), at several fluid steps.
# segregation_step_*: -coupling_fluid_drag implicit at 1.4e-2 s (the lid's CFL step: 1.0e-2 s
# granted), 3.5e-3 s and 8.75e-4 s, the last the reference (SegregationTimeStep).
# segregation_local_step_3.5e-3: -coupling_fluid_drag reaction_local, as the Couette opts run
# it, against segregation_reaction_step_8.75e-4, the smoothed reaction as they ran it before
# (SegregationLocalStep). The DEM work is the same at every fluid step (0.3 s of 4.5 us
# sub-steps): 1-3 min each on a loaded machine. They compare fluid-drag treatments at one
# buoyancy, Archimedes', with which their bounds were measured; with the Couette files'
# pressure_gradient the local-step pair passes too (drag -0.18 %, grain kinetic energy -2.8 %,
# worst grain velocity bin 3.4 %, liquid kinetic energy +0.01 %).
function(talus_segregation_step name fluid_drag step)
  talus_add_case(NAME ${name}
                 ARGS -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
                      -domain_length 0.024,0.012,0.03 -grid_cells 10,5,20 -segregation_count 700
                      -dem_friction 0.1 -segregation_settle_speed 1e-4 -coupling_buoyancy archimedes
                      -coupling_fluid_drag ${fluid_drag} -t_final 0.3 -dt_max ${step}
                      -segregation_sample_interval 0.002 -segregation_average_start 0.1
                      -output_interval 0 -progress_interval 1000
                 LABELS "verification;slow" TIMEOUT 600)
endfunction()
foreach(step 1.4e-2 3.5e-3 8.75e-4)
  talus_segregation_step(segregation_step_${step} implicit ${step})
endforeach()
talus_segregation_step(segregation_local_step_3.5e-3 reaction_local 3.5e-3)
# segregation_iterated_step_*: -coupling_fluid_drag reaction_iterated (the smoothed implicit
# drag G [K (u^n - u^{n+1})], include/talus/coupling/smoothed_implicit_drag.hpp) at 7e-3 s and
# at 1.4e-2 s (1.03e-2 s granted by the lid's CFL), against the same reaction run
# (SegregationIteratedStep).
foreach(step 7e-3 1.4e-2)
  talus_segregation_step(segregation_iterated_step_${step} reaction_iterated ${step})
endforeach()
talus_segregation_step(segregation_reaction_step_8.75e-4 reaction 8.75e-4)
add_test(NAME check.segregation_time_step
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=SegregationTimeStep.*)
set_tests_properties(check.segregation_time_step PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}/segregation_step_8.75e-4;TALUS_STEPS=${TALUS_TEST_OUTPUT}/segregation_step_1.4e-2,${TALUS_TEST_OUTPUT}/segregation_step_3.5e-3"
                     LABELS "verification;slow"
                     FIXTURES_REQUIRED "segregation_step_1.4e-2;segregation_step_3.5e-3;segregation_step_8.75e-4")
add_test(NAME check.segregation_local_step
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=SegregationLocalStep.*)
set_tests_properties(check.segregation_local_step PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}/segregation_reaction_step_8.75e-4;TALUS_LOCAL=${TALUS_TEST_OUTPUT}/segregation_local_step_3.5e-3"
                     LABELS "verification;slow"
                     FIXTURES_REQUIRED "segregation_local_step_3.5e-3;segregation_reaction_step_8.75e-4")
add_test(NAME check.segregation_iterated_step
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=SegregationIteratedStep.*)
set_tests_properties(check.segregation_iterated_step PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}/segregation_reaction_step_8.75e-4;TALUS_ITERATED=${TALUS_TEST_OUTPUT}/segregation_iterated_step_7e-3,${TALUS_TEST_OUTPUT}/segregation_iterated_step_1.4e-2"
                     LABELS "verification;slow"
                     FIXTURES_REQUIRED "segregation_iterated_step_7e-3;segregation_iterated_step_1.4e-2;segregation_reaction_step_8.75e-4")
