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
# fluid step (9e-3 s): the fluid force on the grains is their buoyancy and they stay at rest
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
                      -coupling_buoyancy ${buoyancy} -t_final 0.3 -dt_max 9e-3
                      -segregation_sample_interval 0.01 -segregation_average_start 0
                      -output_interval 0 -progress_interval 1000
                 CHECK "SegregationRest.${_check}"
                 LABELS verification TIMEOUT 300)
endforeach()
# The same bed sheared by the lid (0.083 m/s) for 0.6 s (42 fluid steps of 1.4e-2 s, the step
# at which it burst; the case opts now take 8.75e-4 s for the bedload speed), with
# either buoyancy model: with -V grad p the fluid force must stay the buoyancy (bounded) and the
# run must agree with Archimedes' (tests/verification/segregation_check.cpp, SegregationSheared).
# Before the fix of the implicit displacement's reference velocity (the step's mean velocity,
# include/talus/coupling/exchange.hpp) the pressure_gradient run burst from t = 0.2 s on: the
# fluid force alternated in sign from step to step and grew ~1.6x per step. About 25 s each.
foreach(buoyancy archimedes pressure_gradient)
  talus_add_case(NAME segregation_sheared_${buoyancy}
                 ARGS -options_file ${TALUS_DIR}/cases/couette-segregation/di_felice.opts
                      -domain_length 0.024,0.012,0.03 -grid_cells 10,5,20 -segregation_count 700
                      -dem_friction 0.1 -segregation_settle_speed 1e-4
                      -coupling_buoyancy ${buoyancy} -t_final 0.6 -dt_max 1.4e-2
                      -segregation_sample_interval 0.01 -segregation_average_start 0
                      -output_interval 0 -progress_interval 1000
                 LABELS verification TIMEOUT 300)
endforeach()
add_test(NAME check.segregation_sheared
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=SegregationSheared.*)
set_tests_properties(check.segregation_sheared PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}/segregation_sheared_pressure_gradient;TALUS_REFERENCE=${TALUS_TEST_OUTPUT}/segregation_sheared_archimedes"
                     LABELS verification
                     FIXTURES_REQUIRED "segregation_sheared_archimedes;segregation_sheared_pressure_gradient")
