cmake_minimum_required(VERSION 3.20)
project(Talus VERSION 0.1 LANGUAGES C CXX)

# Talus: CFD-DEM for water moving sediment. See README.md and ../shared/DESIGN.md for the map.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -fno-math-errno: nothing in Talus reads errno after a math call, and without it GCC guards
# every sqrt with a compare and a branch to the library call that sets errno (three
# instructions per square root, five square roots per DEM contact); results are unchanged.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -g -DNDEBUG -fno-math-errno")
# Opt-in: code for the CPU of the building machine (AVX2, ...). Off by default because such a
# binary may not run on another machine (CI builds on a fresh one). -ffp-contract=off keeps GCC
# from fusing a * b + c into FMA instructions, which round once instead of twice: so the native
# binary gives the same numbers, bit for bit, as the portable one (measured on the DEM pour).
option(TALUS_NATIVE "Compile for this machine's CPU (-march=native); the binary may not run elsewhere" OFF)
if(TALUS_NATIVE)
  string(APPEND CMAKE_CXX_FLAGS_RELEASE " -march=native -ffp-contract=off")
endif()

# Executables land at the top of the build tree: build/talus, build/talus_unit_tests, ...
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
# Debian installs PETSc's pkg-config file under its own prefix.
set(ENV{PKG_CONFIG_PATH} "/usr/lib/petsc/lib/pkgconfig:$ENV{PKG_CONFIG_PATH}")
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc>=3.18)
# PETSc's HDF5 viewer headers include hdf5.h: the parallel (Open MPI) HDF5 PETSc was built with.
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "Talus needs the parallel HDF5 that PETSc uses (apt-get install libhdf5-openmpi-dev)")
endif()

# The plotting scripts need numpy and matplotlib: pick the first interpreter that has both,
# because the python3 first on PATH may be a private one without them.
set(TALUS_PYTHON "" CACHE FILEPATH "Python interpreter with numpy and matplotlib")
if(NOT TALUS_PYTHON)
  foreach(candidate /usr/bin/python3 python3)
    find_program(_py NAMES ${candidate} NO_CACHE)
    if(_py)
      execute_process(COMMAND ${_py} -c "import numpy, matplotlib" RESULT_VARIABLE _rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_rc EQUAL 0)
        set(TALUS_PYTHON ${_py} CACHE FILEPATH "Python interpreter with numpy and matplotlib" FORCE)
        break()
      endif()
    endif()
    unset(_py)
  endforeach()
endif()
if(NOT TALUS_PYTHON)
  message(WARNING "No Python interpreter with numpy and matplotlib found: plot scripts will not run "
                  "(apt-get install python3-matplotlib)")
endif()

set(TALUS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

# Every source file of every part except the application goes into one library that the
# executable, the tests and the benchmarks link.
file(GLOB_RECURSE TALUS_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
list(FILTER TALUS_SOURCES EXCLUDE REGEX "/src/app/")
add_library(talus_core STATIC ${TALUS_SOURCES})
target_include_directories(talus_core PUBLIC ${CMAKE_SOURCE_DIR}/include)
# The model lists (src/<part>/*.def) are included by their registries by path from src/.
target_include_directories(talus_core PRIVATE ${CMAKE_SOURCE_DIR}/src)
target_include_directories(talus_core SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(talus_core PUBLIC PkgConfig::PETSC MPI::MPI_CXX Eigen3::Eigen ${HDF5_C_LIBRARIES})
target_compile_options(talus_core PRIVATE ${TALUS_WARNINGS})
target_compile_definitions(talus_core PUBLIC TALUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(talus src/app/talus.cpp)
target_link_libraries(talus PRIVATE talus_core)
target_compile_options(talus PRIVATE ${TALUS_WARNINGS})

enable_testing()
include(cmake/TalusTesting.cmake)
add_subdirectory(tests)
