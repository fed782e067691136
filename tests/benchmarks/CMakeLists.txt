# Benchmarks: throughput measurements, not timed tests (never registered with CTest). Each part
# appends its own targets below; run one with `cmake --build build --target <name>` or call
# its script directly (the script's last line is the headline figure).

# DEM: pour and settle 10,000 / 50,000 spheres against the LIGGGHTS peer, a 10:1 polydisperse
# pour and an 8-sphere clump pour (pour_benchmark.py says what it runs).
add_custom_target(benchmark_pour
                  COMMAND ${TALUS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/pour_benchmark.py
                          --talus $<TARGET_FILE:talus>
                  DEPENDS talus USES_TERMINAL
                  COMMENT "DEM pour benchmark against LIGGGHTS (about 20 minutes on one core)")

# Parallel DEM through the pour scene: strong scaling 1 -> 2 ranks of the 50,000-sphere pour,
# communication volume at 4 and 8 ranks, LIGGGHTS on 2 ranks (parallel_pour_benchmark.py
# prints the table).
add_custom_target(benchmark_parallel_dem
                  COMMAND ${TALUS_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/parallel_pour_benchmark.py
                          --talus $<TARGET_FILE:talus> --mpiexec ${TALUS_MPIEXEC}
                  DEPENDS talus USES_TERMINAL
                  COMMENT "Parallel DEM scaling, communication and LIGGGHTS benchmark (10-20 minutes)")

# Flow: cost of the pressure Poisson solve, BoomerAMG fragments against geometric multigrid, on
# 32^3-128^3 cells at constant density and across a 1000:1 jump, on 1 and 2 ranks
# (poisson_benchmark.cpp says what it measures). Built with everything else so it keeps compiling.
add_executable(talus_poisson_benchmark poisson_benchmark.cpp)
target_link_libraries(talus_poisson_benchmark PRIVATE talus_core)
target_compile_options(talus_poisson_benchmark PRIVATE ${TALUS_WARNINGS})
add_custom_target(benchmark_poisson
                  COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=1 ${TALUS_MPIEXEC}
                          ${TALUS_MPI_FLAGS} -n 1 $<TARGET_FILE:talus_poisson_benchmark>
                  COMMAND ${CMAKE_COMMAND} -E env OMP_NUM_THREADS=1 ${TALUS_MPIEXEC}
                          ${TALUS_MPI_FLAGS} -n 2 $<TARGET_FILE:talus_poisson_benchmark>
                  DEPENDS talus_poisson_benchmark USES_TERMINAL
                  COMMENT "Pressure Poisson benchmark on 1 and 2 ranks (tens of minutes)")
