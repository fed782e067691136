# Flow solver cases (issue 2): verification runs with their checks, and bad-input runs.
set(CAVITY ${CMAKE_SOURCE_DIR}/cases/cavity/cavity.opts)

# Lid-driven cavity against Ghia, Ghia & Shin (1982), within 2 % of the lid speed everywhere.
# Re = 100 on 48 x 48 cells to t = 10 (steady): largest difference 0.0076 of the lid speed
# (64 x 64 to t = 15, the case file's setting: 0.0087), about 10 s on one rank.
talus_add_case(NAME cavity_re100 ARGS -options_file ${CAVITY} -grid_cells 48,48,1
               -domain_length 1,1,0.0208333333333333333 -t_final 10 -progress_interval 1000
               NP 1 LABELS verification CHECK Cavity.Re100)
# Re = 1000 on 96 x 96 cells to t = 30: largest difference 0.0102 of the lid speed; 9542 steps,
# 4 min 44 s on one rank of the loaded 2-core machine, hence `slow`.
talus_add_case(NAME cavity_re1000 ARGS -options_file ${CAVITY} -fluid_mu 0.001
               -grid_cells 96,96,1 -domain_length 1,1,0.0104166666666666667 -t_final 30
               -progress_interval 2000 NP 1 LABELS "verification;slow" CHECK Cavity.Re1000
               TIMEOUT 1800)

# The same short cavity run on 1, 2 and 4 ranks gives the same centre lines.
foreach(np 1 2 4)
  talus_add_case(NAME cavity_np${np} ARGS -options_file ${CAVITY} -grid_cells 32,32,1
                 -t_final 0.5 -progress_interval 1000 NP ${np} LABELS "verification;mpi")
endforeach()
add_test(NAME check.cavity_rank_independent
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=Cavity.RankIndependent)
set_tests_properties(check.cavity_rank_independent PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}"
                     LABELS "verification;mpi" FIXTURES_REQUIRED "cavity_np1;cavity_np2;cavity_np4")

# Bad input: each stops the run at start-up with a sentence naming the option.
# A solve that does not converge stops all ranks with talus's sentence (the step, the reason, the
# options to change), not PETSc's traceback: "talus: error:" is printed only by that path.
talus_add_failure_test(NAME pressure_not_converged NP 2
                       ARGS -options_file ${CAVITY} -pressure_ksp_max_it 1 -pressure_ksp_rtol 1e-14
                       MESSAGE "talus: error: At step 1 the pressure Poisson solve \\(field phi\\) diverged: DIVERGED_ITS after 1 iterations.*-pressure_ksp_")
talus_add_failure_test(NAME grid_zero_length ARGS -domain_length 1,0,1
                       MESSAGE "Option -domain_length = 0\\.? is out of range: it must be > 0")
talus_add_failure_test(NAME grid_negative_length ARGS -domain_length 1,-2,1
                       MESSAGE "Option -domain_length = -2\\.? is out of range: it must be > 0")
talus_add_failure_test(NAME grid_zero_cells ARGS -grid_cells 16,0,1
                       MESSAGE "Option -grid_cells has the entry 0: every entry must be >= 1")
talus_add_failure_test(NAME grid_too_few_cells ARGS -options_file ${CAVITY} -grid_cells 2,16,1
                       MESSAGE "Option -grid_cells gives 2 cell\\(s\\) along x: the stencil needs at least 4")
talus_add_failure_test(NAME grid_flat_axis_not_periodic ARGS -grid_cells 16,16,1
                       MESSAGE "Option -grid_cells gives 1 cell\\(s\\) along z")
talus_add_failure_test(NAME grid_one_sided_periodic ARGS -bc_xmin periodic
                       MESSAGE "Option -bc_xmin = periodic but -bc_xmax = wall")
talus_add_failure_test(NAME grid_unknown_boundary ARGS -bc_ymin sticky
                       MESSAGE "Option -bc_ymin = 'sticky' is not a valid choice; valid values: wall, slip, periodic, inflow, outflow, open")
talus_add_failure_test(NAME grid_wall_moving_through_itself ARGS -options_file ${CAVITY}
                       -bc_ymax_velocity 1,1,0 MESSAGE "its y component \\(normal to the ymax side\\) must be 0")
talus_add_failure_test(NAME flow_unknown_advection ARGS -options_file ${CAVITY} -flow_advection upwindish
                       MESSAGE "Option -flow_advection = 'upwindish' is not a valid choice; valid values: central, quick, van_leer")
talus_add_failure_test(NAME flow_unknown_viscous ARGS -options_file ${CAVITY} -flow_viscous semi
                       MESSAGE "Option -flow_viscous = 'semi' is not a valid choice; valid values: explicit, implicit")
talus_add_failure_test(NAME flow_unknown_turbulence ARGS -options_file ${CAVITY} -turbulence_model kepsilon_typo
                       MESSAGE "Option -turbulence_model = 'kepsilon_typo' is not a valid choice; valid values: laminar, smagorinsky")
talus_add_failure_test(NAME flow_cfl_above_one ARGS -options_file ${CAVITY} -cfl 1.5
                       MESSAGE "Option -cfl = 1.5 is out of range: it must be in \\(0, 1\\]")
talus_add_failure_test(NAME flow_negative_viscosity ARGS -options_file ${CAVITY} -fluid_mu -1
                       MESSAGE "Option -fluid_mu = -1\\.? is out of range: it must be > 0")
talus_add_failure_test(NAME flow_fixed_dt_above_limit ARGS -options_file ${CAVITY} -dt 0.01
                       MESSAGE "The fixed time step -dt 0.01 exceeds the viscous stability limit 0.00228882 s")
talus_add_failure_test(NAME flow_nan_stops_run ARGS -options_file ${CAVITY} -grid_cells 16,16,1
                       -flow_debug_nan_step 3
                       MESSAGE "At step 3 the field u became non-finite \\(NaN or Inf\\) at index \\(1, 0, 0\\)")
talus_add_failure_test(NAME flow_poisson_diverged_stops_run ARGS -options_file ${CAVITY}
                       -grid_cells 16,16,1 -pressure_ksp_max_it 1
                       MESSAGE "At step 1 the pressure Poisson solve \\(field phi\\) diverged: DIVERGED_ITS")

# Taylor-Green vortex at three resolutions: observed order >= 1.8 (error table printed), with
# the explicit and with the implicit (Crank-Nicolson) viscous term.
set(TG ${CMAKE_SOURCE_DIR}/cases/taylor-green/taylor-green.opts)
foreach(viscous explicit implicit)
  set(tg_runs "")
  foreach(n 16 32 64)
    if(viscous STREQUAL "explicit")
      set(run taylor_green_n${n})
    else()
      set(run taylor_green_implicit_n${n})
    endif()
    talus_add_case(NAME ${run} ARGS -options_file ${TG} -grid_cells ${n},${n},1
                   -flow_viscous ${viscous} -progress_interval 1000 NP 2 LABELS verification)
    list(APPEND tg_runs ${run})
  endforeach()
  if(viscous STREQUAL "explicit")
    set(tg_check check.taylor_green_order)
    set(tg_filter TaylorGreen.SecondOrderConvergence)
  else()
    set(tg_check check.taylor_green_implicit_order)
    set(tg_filter TaylorGreen.ImplicitViscositySecondOrder)
  endif()
  add_test(NAME ${tg_check} COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=${tg_filter})
  set_tests_properties(${tg_check} PROPERTIES
                       ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}"
                       LABELS verification FIXTURES_REQUIRED "${tg_runs}")
endforeach()

# Steady channel flows from rest, exact to the solver tolerance; two fluids at rest.
talus_add_case(NAME poiseuille ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/poiseuille/poiseuille.opts
               -progress_interval 100000 NP 1 LABELS verification CHECK Channel.ExactProfile)
talus_add_case(NAME couette ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/couette/couette.opts
               -progress_interval 100000 NP 1 LABELS verification CHECK Channel.ExactProfile)
# Boundary conditions through the channel scene (src/scene/channel.cpp), exact like the above:
# an open top (hydrostatic pressure, no shear) down a -channel_slope; a uniform inflow developing
# into Poiseuille flow before an outflow; a discharge over the full and over half the depth under
# a slip lid down a -channel_slope (the outflow carries the hydrostatic column). Measured 2.1e-11,
# 4.7e-12, 3.7e-12 and 1.3e-11 of the largest speed.
talus_add_case(NAME open_channel ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/open-channel/open-channel.opts
               -progress_interval 100000 NP 2 LABELS verification
               CHECK "Channel.ExactProfile:Channel.Hydrostatic")
talus_add_case(NAME channel_inflow ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/channel-inflow/channel-inflow.opts
               -progress_interval 100000 NP 2 LABELS verification CHECK Channel.ExactProfile)
set(DISCHARGE ${CMAKE_SOURCE_DIR}/cases/channel-discharge/channel-discharge.opts)
talus_add_case(NAME channel_discharge ARGS -options_file ${DISCHARGE} -progress_interval 100000
               NP 2 LABELS verification CHECK Channel.ExactProfile)
talus_add_case(NAME channel_discharge_half_depth ARGS -options_file ${DISCHARGE} -bc_xmin_depth 0.5
               -progress_interval 100000 NP 1 LABELS verification CHECK Channel.ExactProfile)
talus_add_failure_test(NAME channel_needs_one_periodic_cross_axis
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/poiseuille/poiseuille.opts
                       -grid_cells 4,8,4 -bc_zmin wall -bc_zmax wall
                       MESSAGE "Scene channel needs exactly one of the y and z axes periodic")
talus_add_failure_test(NAME channel_inflow_without_outflow ARGS -options_file ${DISCHARGE}
                       -bc_xmax wall
                       MESSAGE "Scene channel needs -bc_xmin/-bc_xmax either both periodic or inflow and outflow; here they are inflow and wall")
talus_add_failure_test(NAME discharge_and_velocity_both_given ARGS -options_file ${DISCHARGE}
                       -bc_xmin_velocity 1,0,0 MESSAGE "discharge, not both")
talus_add_failure_test(NAME discharge_depth_above_box ARGS -options_file ${DISCHARGE}
                       -bc_xmin_depth 2 MESSAGE "Option -bc_xmin_depth = 2\\.? is out of range")
# With -flow_viscous implicit at a fixed step 10x the explicit viscous limit (0.00234375 s on
# these 8 cells across the channel): stable and still exact; the explicit term refuses that step.
foreach(channel poiseuille couette)
  talus_add_case(NAME ${channel}_implicit_dt10x
                 ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/${channel}/${channel}.opts
                 -flow_viscous implicit -dt 0.0234375 -progress_interval 100000
                 NP 1 LABELS verification CHECK Channel.ExactProfile)
endforeach()
talus_add_failure_test(NAME flow_explicit_dt10x_viscous_limit
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/poiseuille/poiseuille.opts
                       -dt 0.0234375
                       MESSAGE "The fixed time step -dt 0.0234375 exceeds the viscous stability limit 0.00234375 s")
talus_add_case(NAME two_layer ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/two-layer/two-layer.opts
               -progress_interval 100000 NP 2 LABELS verification CHECK TwoLayer.AtRestAndHydrostatic)
# The same in 3D (16 x 16 x 32 cells, walls all round) with the default -pressure_solver auto,
# which picks geometric multigrid there: the 1000:1 jump converges (17 CG iterations on the
# first step, BoomerAMG 7) and stays at rest and hydrostatic.
talus_add_case(NAME two_layer_3d_multigrid
               ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/two-layer/two-layer.opts
               -grid_cells 16,16,32 -domain_length 0.5,0.5,1 -bc_ymin wall -bc_ymax wall
               -progress_interval 100000
               NP 2 LABELS verification CHECK TwoLayer.AtRestAndHydrostatic)
talus_add_failure_test(NAME flow_multigrid_on_flat_axis ARGS -options_file ${CAVITY}
                       -pressure_solver mg
                       MESSAGE "Option -pressure_solver = mg needs a grid that coarsens at least once")
