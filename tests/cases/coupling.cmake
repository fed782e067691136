# Coupling verification (label verification).
# Unit level: a sphere settling through the whole exchange path at the Schiller-Naumann terminal
# velocity, and the fluid fraction and momentum source identical at 1, 2 and 4 ranks.
talus_add_mpi_test(NAME verification.coupling_settling
                   COMMAND $<TARGET_FILE:talus_unit_tests> --gtest_filter=CouplingExchange.*:CouplingDemKick.*
                   NP 1 LABELS verification)
talus_add_mpi_test(NAME verification.coupling_rank_invariance
                   COMMAND $<TARGET_FILE:talus_mpi_tests>
                           --gtest_filter=CouplingRankInvariance.*:CouplingParallelExchange.*
                   NP 1 2 4 LABELS verification mpi)

# Through the coupled scenes (tests/verification/coupling_check.cpp holds the references).
set(_cpl ${CMAKE_SOURCE_DIR}/cases/verification)
# One sphere settling, two-way coupled: Schiller-Naumann terminal velocity within 2 % in the
# Stokes regime (Re 0.17) and at Re 37, the second also on 2 ranks; momentum balance to
# round-off.
talus_add_case(NAME settling_stokes ARGS -options_file ${_cpl}/settling/settling_stokes.opts
               LABELS verification CHECK CouplingCheck.Settling*:CouplingCheck.MomentumBalance*)
foreach(np 1 2)
  talus_add_case(NAME settling_re36.np${np} NP ${np}
                 ARGS -options_file ${_cpl}/settling/settling_re36.opts
                 LABELS verification CHECK CouplingCheck.Settling*:CouplingCheck.MomentumBalance*)
endforeach()
# Stiff drag: a DEM step of 5 particle response times. Explicit drag integration is refused
# before it diverges (it amplifies the velocity error by |1 - h/tau| > 1 per kick); the
# exponential and implicit integrations are stable and reach the terminal velocity.
set(_stiff -options_file ${_cpl}/settling/settling_stokes.opts -dt_max 2.5e-3 -coupled_dem_dt 2.5e-3
           -dem_dt_rayleigh_fraction 1000 -dem_dt_contact_fraction 1000 -dem_dt_dashpot_contacts 1e-6)
talus_add_failure_test(NAME coupling_explicit_drag_stiff
                       ARGS ${_stiff} -coupling_drag_integration explicit
                       MESSAGE "exceeds twice the shortest particle response time .* where explicit drag integration \\(-coupling_drag_integration explicit\\) diverges")
foreach(scheme exponential implicit)
  talus_add_case(NAME settling_stiff_${scheme} ARGS ${_stiff} -coupling_drag_integration ${scheme}
                 LABELS verification CHECK CouplingCheck.Settling*:CouplingCheck.MomentumBalance*)
endforeach()
# Fixed bed: pressure gradient against Ergun within 5 % over a decade and a half of superficial
# velocity (Re_p 1 to 30).
foreach(U 1e-3 3e-3 1e-2 3e-2)
  talus_add_case(NAME packed_bed_U${U} ARGS -options_file ${_cpl}/packed-bed/packed_bed.opts
                 -bc_zmin_velocity 0,0,${U}
                 LABELS verification CHECK CouplingCheck.PackedBed*:CouplingCheck.MomentumBalance*)
endforeach()
# The same bed's grains with -coupling_interpolation kernel (each reads its own cell): the
# pressure-gradient force on the grains of the bed's end cells, and on the whole bed, is Ergun's
# gradient times their volume within 1e-3 (include/talus/coupling/interpolation.hpp; 0.750 and
# 0.958 of it with the central difference of the cell pressures).
talus_add_case(NAME packed_bed_end_cells
               ARGS -options_file ${_cpl}/packed-bed/packed_bed.opts -coupling_interpolation kernel
               LABELS verification
               CHECK CouplingCheck.GrainsInPackedBed*:CouplingCheck.PackedBed*:CouplingCheck.MomentumBalance*)
# Liquid-fluidised bed: fixed-bed runs at 0.3 and 0.6 u_mf (Wen & Yu) and a fluidised run at 1.5
# u_mf; the check (on the last run): the in-bed pressure gradient against Ergun at the bed's own
# porosity within 5 %, u_mf where it carries the bed's weight within 15 % of Wen & Yu and 5 % of
# Ergun's, from the whole-bed drop within 15 % too (measured +1.7 %; +15.4 % before the
# exchange at a porosity step was taken per unit fluid volume of the half cells,
# include/talus/flow/pressure.hpp). About 18 s CPU each.
foreach(U 2.4e-3 4.8e-3 12e-3)
  talus_add_case(NAME fluidised_bed_U${U} ARGS -options_file ${_cpl}/fluidised-bed/fluidised_bed.opts
                 -bc_zmin_velocity 0,0,${U} LABELS verification)
endforeach()
add_test(NAME check.fluidised_bed
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=CouplingCheck.FluidisedBed*)
set_tests_properties(check.fluidised_bed PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}/fluidised_bed_U12e-3"
                     LABELS verification
                     FIXTURES_REQUIRED "fluidised_bed_U2.4e-3;fluidised_bed_U4.8e-3;fluidised_bed_U12e-3")
# The bed twice as tall (tall.opts: 2200 spheres, 36 cells): the same checks, whole-bed u_mf
# within 15 % of Wen & Yu (measured -4.6 %). About 40 s CPU each.
foreach(U 2.4e-3 4.8e-3)
  talus_add_case(NAME fluidised_bed_tall_U${U}
                 ARGS -options_file ${_cpl}/fluidised-bed/fluidised_bed.opts
                      -options_file ${_cpl}/fluidised-bed/tall.opts -bc_zmin_velocity 0,0,${U}
                 LABELS verification)
endforeach()
add_test(NAME check.fluidised_bed_tall
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=CouplingCheck.TallFluidisedBed*)
set_tests_properties(check.fluidised_bed_tall PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}/fluidised_bed_tall_U4.8e-3"
                     LABELS verification
                     FIXTURES_REQUIRED "fluidised_bed_tall_U2.4e-3;fluidised_bed_tall_U4.8e-3")
# A run whose column held no sphere while it averaged says so (not a layer check on -inf).
talus_add_failure_test(NAME fluidised_bed_no_spheres_averaged
                       ARGS -options_file ${_cpl}/fluidised-bed/fluidised_bed.opts
                            -dem_insert_start 0.1 -t_final 0.02 -fluidised_bed_average_from 0.01
                       MESSAGE "No sphere was in the column while the pressure drop was averaged \\(from -fluidised_bed_average_from 0.01 s")
# In-bed probes outside the bed are refused at start-up.
talus_add_failure_test(NAME fluidised_bed_layers_reversed
                       ARGS -options_file ${_cpl}/fluidised-bed/fluidised_bed.opts
                            -fluidised_bed_bed_layers 7,3
                       MESSAGE "-fluidised_bed_bed_layers 7,3 must be two cell layers k0 < k1 between the distributor \\(layer 2\\) and the probe layer 21")
# Momentum balance to round-off on 2 and 4 ranks while the bed is poured: bodies migrate between
# ranks within fluid steps (the impulses are deposited before each migration).
foreach(np 2 4)
  talus_add_case(NAME fluidised_bed_pour.np${np} NP ${np}
                 ARGS -options_file ${_cpl}/fluidised-bed/fluidised_bed.opts -t_final 0.06
                      -fluidised_bed_average_from 0
                 LABELS verification CHECK CouplingCheck.MomentumBalance*)
endforeach()
# Clumps (cases/shapes/rounded.shape: nine overlapping spheres per body) poured into the
# fluidised bed on 1 and 2 ranks: each sphere's drag and buoyancy summed to its body
# (MomentumExchange::kick_bodies), momentum balance to round-off while clumps migrate.
foreach(np 1 2)
  talus_add_case(NAME fluidised_bed_clumps.np${np} NP ${np}
                 ARGS -options_file ${_cpl}/fluidised-bed/fluidised_bed.opts -t_final 0.06
                      -fluidised_bed_average_from 0
                      -dem_shapes ${CMAKE_SOURCE_DIR}/cases/shapes/rounded.shape
                 LABELS verification CHECK CouplingCheck.MomentumBalance*)
endforeach()
