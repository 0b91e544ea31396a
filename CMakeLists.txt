cmake_minimum_required(VERSION 3.25)
project(phase VERSION 0.1.0 DESCRIPTION "Particle systems on black-box ODE solvers" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

option(PHASE_BUILD_APPS "Build the phase command line" ON)
option(PHASE_BUILD_TESTS "Build the tests" ON)
option(PHASE_BUILD_BENCH "Build the benchmarks (needs Google Benchmark, Boost, SUNDIALS)" OFF)
option(PHASE_WERROR "Treat warnings as errors" ON)
option(PHASE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PHASE_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
set(PHASE_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python module (AUTO: when pybind11 and NumPy are found; ON; OFF)")

# Warnings and sanitizers apply to the project's own targets only (phase_options), never to
# consumers of the installed library.
add_library(phase_options INTERFACE)
target_compile_options(phase_options INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${PHASE_WERROR}>:-Werror>)
if(PHASE_SANITIZE)
  target_compile_options(phase_options INTERFACE -fsanitize=address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(phase_options INTERFACE -fsanitize=address,undefined)
endif()
if(PHASE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "PHASE_BUILD_FUZZERS needs clang (libFuzzer); use the 'fuzz' preset")
  endif()
  # Coverage instrumentation for everything the fuzzers reach.
  target_compile_options(phase_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus 3 REQUIRED)

# The library, as the lecture's two entities and what joins them to files, one target each:
#   phase::ode        the solver side: knows only X, t and f (Eigen only)
#   phase::particles  the particle side: particle systems, forces, colliders (links phase::ode)
#   phase::scene      scene files and built-in systems -> scenes, and running them (toml++)
#   phase::phase      all three, and <phase/phase.hpp>
# Each target's include path holds its own headers only (cmake/phase_headers.cmake), so the
# build itself refuses a solver-side file that includes a particle or scene header.
include(cmake/phase_headers.cmake)
add_subdirectory(src/ode)
add_subdirectory(src/particles)
add_subdirectory(src/scene)
# phase::mpi: a particle system split among MPI ranks (docs/architecture.md, "Across
# machines"). Optional: the rest of the build never needs MPI.
set(PHASE_WITH_MPI AUTO CACHE STRING "Build phase::mpi (AUTO: when CMake finds MPI; ON; OFF)")
set(PHASE_HAVE_MPI OFF)
if(NOT PHASE_WITH_MPI STREQUAL "OFF")
  set(MPI_CXX_SKIP_MPICXX ON)  # the C API only (the C++ bindings are deprecated)
  if(PHASE_WITH_MPI STREQUAL "ON")
    find_package(MPI REQUIRED COMPONENTS CXX)
  else()
    find_package(MPI QUIET COMPONENTS CXX)
  endif()
  if(MPI_CXX_FOUND)
    set(PHASE_HAVE_MPI ON)
    add_subdirectory(src/mpi)
  endif()
endif()
add_library(phase INTERFACE)
add_library(phase::phase ALIAS phase)
target_link_libraries(phase INTERFACE phase_ode phase_particles phase_scene)
phase_public_headers(phase umbrella phase.hpp)

include(CMakePackageConfigHelpers)
install(TARGETS phase_ode phase_particles phase_scene phase EXPORT phaseTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(PHASE_HAVE_MPI)  # phase::mpi too, and phaseConfig.cmake then finds MPI for it
  install(TARGETS phase_mpi EXPORT phaseTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(DIRECTORY include/phase DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT phaseTargets NAMESPACE phase:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phase)
configure_package_config_file(cmake/phaseConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/phaseConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phase)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/phaseConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/phaseConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/phaseConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/phase)

if(PHASE_BUILD_APPS)
  include(cmake/phase_openvdb.cmake)  # optional: phase run --format vdb
  add_subdirectory(apps)
endif()
if(PHASE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NOT PHASE_BUILD_PYTHON STREQUAL "OFF")
  add_subdirectory(python)
endif()
if(PHASE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PHASE_BUILD_FUZZERS)
  add_executable(phase_scene_fuzzer tests/fuzz/scene_fuzzer.cpp)
  target_link_libraries(phase_scene_fuzzer PRIVATE phase::phase phase_options)
  target_link_options(phase_scene_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
