# Start-up plane Couette flow through the coupled solver's fluid part (scene couette_startup,
# cases/verification/couette-startup): against the series solution at nu t / h^2 = 0.05, with
# no particles (eps = 1) and with a uniform fixed fluid fraction eps = 0.5. Space: 8, 16, 32
# cells across at dt = 2e-5 (time error ~1e-10); time: 16 cells at dt = 4e-4, 2e-4, 1e-4
# (differences between successive steps). Each run takes 1-3 s.
# tests/verification/couette_startup_check.cpp asserts the observed orders.
set(_startup -options_file ${CMAKE_SOURCE_DIR}/cases/verification/couette-startup/couette_startup.opts)
set(_startup_runs)
foreach(eps 1 0.5)
  foreach(n 8 16 32)
    talus_add_case(NAME couette_startup_eps${eps}_n${n}
                   ARGS ${_startup} -grid_cells 4,${n},1 -dt_max 2e-5
                        -couette_startup_fluid_fraction ${eps}
                   LABELS verification)
    list(APPEND _startup_runs couette_startup_eps${eps}_n${n})
  endforeach()
  foreach(dt 4e-4 2e-4 1e-4)
    talus_add_case(NAME couette_startup_eps${eps}_dt${dt}
                   ARGS ${_startup} -dt_max ${dt} -couette_startup_fluid_fraction ${eps}
                   LABELS verification)
    list(APPEND _startup_runs couette_startup_eps${eps}_dt${dt})
  endforeach()
endforeach()
add_test(NAME check.couette_startup
         COMMAND $<TARGET_FILE:talus_check_tests> --gtest_filter=CouetteStartupCheck.*)
set_tests_properties(check.couette_startup PROPERTIES
                     ENVIRONMENT "${TALUS_TEST_ENV};TALUS_OUTPUT=${TALUS_TEST_OUTPUT}"
                     LABELS verification FIXTURES_REQUIRED "${_startup_runs}")
