# DEM verification cases (label verification): runs and checks of their outputs.
# Chung & Ooi (2011) impact benchmarks with both contact laws (tests/verification/
# impact_check.cpp: Hertz, the damped oscillator, Coulomb impulse theory, an independent RK4
# integration of the contact equations). A few seconds each.
set(_impact ${CMAKE_SOURCE_DIR}/cases/verification/impact)
set(_linear -dem_contact_model linear_spring_dashpot)
talus_add_case(NAME impact ARGS -options_file ${_impact}/impact.opts
               LABELS verification CHECK ImpactTest4HertzMindlin.*)
talus_add_case(NAME impact_linear ARGS -options_file ${_impact}/impact.opts ${_linear}
               LABELS verification CHECK ImpactTest4Linear.*)
# The papers' dashpot h = 0.11 (e = 0.705): contacts last longer than at e = 0.98.
talus_add_case(NAME impact_linear_dashpot_h
               ARGS -options_file ${_impact}/impact.opts ${_linear} -impact_angle 0,10,30,60
                    -dem_linear_spring_dashpot_damping dashpot_h -dem_linear_spring_dashpot_h 0.11
               LABELS verification CHECK ImpactLinearDashpotH.*)
foreach(test test5 wall_spin spheres spheres_spin)
  if(test STREQUAL "test5")
    set(suite ImpactTest5)
  elseif(test STREQUAL "wall_spin")
    set(suite ImpactWallSpin)
  elseif(test STREQUAL "spheres")
    set(suite ImpactSpheres)
  else()
    set(suite ImpactSpheresSpin)
  endif()
  talus_add_case(NAME impact_${test} ARGS -options_file ${_impact}/${test}.opts
                 LABELS verification CHECK ${suite}HertzMindlin.*)
  talus_add_case(NAME impact_${test}_linear ARGS -options_file ${_impact}/${test}.opts ${_linear}
                 LABELS verification CHECK ${suite}Linear.*)
endforeach()
# The rebound plot of tools/plot_impact_rebound.py from what the oblique checks write.
set(_impact_checks check.impact)
foreach(run impact_linear impact_test5 impact_test5_linear impact_wall_spin impact_wall_spin_linear
            impact_spheres impact_spheres_linear
            impact_spheres_spin impact_spheres_spin_linear)
  list(APPEND _impact_checks check.${run})
endforeach()
set_tests_properties(${_impact_checks} PROPERTIES FIXTURES_SETUP impact_references)
if(TALUS_PYTHON)
  add_test(NAME tools.plot_impact_rebound
           COMMAND ${TALUS_PYTHON} ${CMAKE_SOURCE_DIR}/tools/plot_impact_rebound.py
                   --tests ${TALUS_TEST_OUTPUT})
  set_tests_properties(tools.plot_impact_rebound PROPERTIES LABELS verification
                       FIXTURES_REQUIRED impact_references)
endif()
# Bad impact options stop the run naming them.
talus_add_failure_test(NAME impact_speed_and_normal_speed
                       ARGS -options_file ${_impact}/test5.opts -impact_speed 1
                       MESSAGE "Options -impact_speed and -impact_normal_speed are both given; give one of them")
talus_add_failure_test(NAME impact_angle_and_spin_lists
                       ARGS -options_file ${_impact}/spheres_spin.opts -impact_angle 0,10
                       MESSAGE "Options -impact_angle and -impact_spin give 2 and 15 values")
talus_add_failure_test(NAME impact_unknown_target
                       ARGS -options_file ${_impact}/impact.opts -impact_target plate
                       MESSAGE "Option -impact_target = 'plate' is not a valid choice; valid values: wall, sphere")
talus_add_failure_test(NAME impact_grazing_angle
                       ARGS -options_file ${_impact}/impact.opts -impact_angle 0,90
                       MESSAGE "Option -impact_angle = 90\\.? is out of range: it must be in \\[0, 90\\)")
# A DEM step above the contact-time limit is refused with the limit and the override option
# (the dashpots' bound made lax: for the sphere-sphere pair, e = 0.5, it binds first, below).
talus_add_failure_test(NAME dem_step_above_contact_time
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/verification/impact/impact.opts
                            -dt 2e-6 -t_final 1e-5 -dem_dt_dashpot_contacts 0.01
                       MESSAGE "exceeds the DEM contact time \\(raise -dem_dt_contact_fraction to override\\) stability limit")
# ... and one above the stability limit of the explicit tangential dashpot (0.92 us here).
talus_add_failure_test(NAME dem_step_above_dashpot_stability
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/verification/impact/impact.opts
                            -dt 2e-6 -t_final 1e-5 -dem_dt_contact_fraction 1
                       MESSAGE "exceeds the DEM tangential dashpot \\(lower -dem_dt_dashpot_contacts to override\\) stability limit 9.1")
# Material and model options out of range stop the run at start-up, naming the option.
talus_add_failure_test(NAME dem_poisson_ratio_out_of_range
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/verification/impact/impact.opts
                            -dem_material_particle_nu 0.6
                       MESSAGE "Option -dem_material_particle_nu = 0.6 is out of range")
talus_add_failure_test(NAME dem_unknown_contact_model
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/verification/impact/impact.opts
                            -dem_contact_model hooke
                       MESSAGE "Option -dem_contact_model = 'hooke' is not a valid choice; valid values: hertz_mindlin, linear_spring_dashpot")
talus_add_failure_test(NAME impact_contact_not_over
                       ARGS -options_file ${_impact}/impact.opts -t_final 4e-6
                       MESSAGE "The sphere at incidence 0.00 deg .* is still touching its target at t = .*raise -t_final")
talus_add_failure_test(NAME dem_unknown_rolling_model
                       ARGS -options_file ${_impact}/impact.opts -dem_rolling_model sticky
                       MESSAGE "Option -dem_rolling_model = 'sticky' is not a valid choice; valid values: none, constant_torque, epsd")
talus_add_failure_test(NAME dem_unknown_cohesion_model
                       ARGS -options_file ${_impact}/impact.opts -dem_cohesion_model jkr
                       MESSAGE "Option -dem_cohesion_model = 'jkr' is not a valid choice; valid values: none, linear")
talus_add_failure_test(NAME dem_unknown_linear_stiffness
                       ARGS -options_file ${_impact}/impact.opts ${_linear}
                            -dem_linear_spring_dashpot_stiffness hertz
                       MESSAGE "Option -dem_linear_spring_dashpot_stiffness = 'hertz' is not a valid choice; valid values: tsuji, given")
talus_add_failure_test(NAME dem_rigid_particles
                       ARGS -options_file ${_impact}/impact.opts -dem_material_particle_rigid
                       MESSAGE "Body 0 is made of rigid material 'particle' \\(-dem_material_particle_rigid\\): only walls may be rigid")
talus_add_failure_test(NAME dem_unknown_wall_type
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/pour/pour.opts -dem_walls lid
                            -dem_wall_lid_type sphere
                       MESSAGE "Option -dem_wall_lid_type = 'sphere' is not a valid choice; valid values: plane, rectangle, cylinder")
talus_add_failure_test(NAME dem_wall_zero_normal
                       ARGS -options_file ${CMAKE_SOURCE_DIR}/cases/pour/pour.opts -dem_walls lid
                            -dem_wall_lid_normal 0,0,0
                       MESSAGE "Option -dem_wall_lid_normal is the zero vector")
# With the Rayleigh criterion at its default fraction and the whole Hertz time allowed, it is
# the Rayleigh time (1.4 us for the Al-oxide sphere) that refuses the step, and the message
# names its option.
talus_add_failure_test(NAME dem_step_above_rayleigh_time
                       ARGS -options_file ${_impact}/impact.opts -dem_dt_rayleigh_fraction 1
                            -dem_dt_contact_fraction 1 -dem_dt_dashpot_contacts 0.01 -dt 1.5e-6
                            -t_final 1e-5
                       MESSAGE "exceeds the DEM Rayleigh time \\(raise -dem_dt_rayleigh_fraction to override\\) stability limit 1.3")
