find_package(GTest REQUIRED)
include(GoogleTest)

# One test program per side of the design, mirroring src/, each linking only the library it
# tests (and what that library links).
function(phase_test_program name library)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ${library} GTest::gtest_main phase_options)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    PHASE_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    $<$<BOOL:${PHASE_SANITIZE}>:PHASE_SANITIZED>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB ODE_TESTS CONFIGURE_DEPENDS ode/*_test.cpp)
phase_test_program(phase_ode_tests phase::ode ${ODE_TESTS})

file(GLOB PARTICLE_TESTS CONFIGURE_DEPENDS particles/*_test.cpp)
phase_test_program(phase_particle_tests phase::particles ${PARTICLE_TESTS})

file(GLOB SCENE_TESTS CONFIGURE_DEPENDS scene/*_test.cpp)
phase_test_program(phase_scene_tests phase::scene ${SCENE_TESTS})
target_compile_definitions(phase_scene_tests PRIVATE
  PHASE_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
  PHASE_SCENE_ERRORS_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scene/errors")

# The umbrella header <phase/phase.hpp>, against phase::phase.
file(GLOB API_TESTS CONFIGURE_DEPENDS api/*_test.cpp)
phase_test_program(phase_api_tests phase::phase ${API_TESTS})

# Replaces the global operator new to count allocations, so it is a program of its own.
phase_test_program(phase_allocation_tests phase::phase allocation/no_allocation_test.cpp)

if(PHASE_BUILD_APPS)
  file(GLOB APP_TESTS CONFIGURE_DEPENDS apps/*_test.cpp)
  phase_test_program(phase_app_tests phase::phase ${APP_TESTS})
  target_link_libraries(phase_app_tests PRIVATE phase_cli_lib phase_render phase_viewer)
  add_dependencies(phase_app_tests phase_cli)
  target_compile_definitions(phase_app_tests PRIVATE PHASE_CLI="$<TARGET_FILE:phase_cli>"
                                                     PHASE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                     PHASE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/apps/data"
                                                     $<$<BOOL:${PHASE_SANITIZE}>:PHASE_SANITIZED>)
  # --format vdb: read back with OpenVDB when phase has it (else the test checks the refusal),
  # and with Debian's python3-openvdb where an interpreter imports it.
  if(PHASE_HAVE_OPENVDB)
    target_link_libraries(phase_app_tests PRIVATE phase_openvdb)
    target_compile_definitions(phase_app_tests PRIVATE PHASE_HAVE_OPENVDB)
    include(${PROJECT_SOURCE_DIR}/cmake/phase_pyopenvdb.cmake)
    if(PHASE_PYOPENVDB_PYTHON)
      add_test(NAME vdb_readback_python
               COMMAND ${PHASE_PYOPENVDB_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/apps/readback_vdb.py
                       --phase $<TARGET_FILE:phase_cli> --scene ${PROJECT_SOURCE_DIR}/scenes/smoke.toml
                       --work ${CMAKE_CURRENT_BINARY_DIR}/vdb-readback)
      set_tests_properties(vdb_readback_python PROPERTIES TIMEOUT 300)
    endif()
  endif()
endif()

# The layering is a property of the build: a solver-side source that includes a particle header
# must not compile. The probe is built only by this test, which passes on the compiler's
# "no such file" for that header.
add_library(phase_layering_probe OBJECT EXCLUDE_FROM_ALL layering/ode_includes_particles.cpp)
target_link_libraries(phase_layering_probe PRIVATE phase::ode)
add_test(NAME ode_cannot_include_particles
         COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target phase_layering_probe)
set_tests_properties(ode_cannot_include_particles PROPERTIES
  PASS_REGULAR_EXPRESSION "phase/particles/particle_system.hpp: No such file")

# The install consumer (below, after the MPI settings): a sanitized library needs the
# sanitizer runtime in the consumer too.
set(CONSUMER_FLAGS "")
if(PHASE_SANITIZE)
  set(CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()


# `phase run --format obj --format vtk` read back with the tools a user has: VTK's own reader
# and meshio (Debian: python3-vtk9, python3-meshio, python3-numpy), by readback/check_export.py.
# Where they are missing the tests are skipped (exit 77), or fail with
# PHASE_REQUIRE_EXPORT_READERS=ON, which is the default where the environment sets CI.
if(PHASE_BUILD_APPS)
  set(require_default OFF)
  if(DEFINED ENV{CI})
    set(require_default ON)
  endif()
  option(PHASE_REQUIRE_EXPORT_READERS "fail, not skip, the export read-back tests without vtk/meshio"
         ${require_default})
  find_package(Python3 COMPONENTS Interpreter)
  # The first interpreter that has the readers: the one found, else Debian's (a pyenv or venv
  # python3 on PATH usually lacks the Debian modules).
  set(readback_python "")
  foreach(candidate ${Python3_EXECUTABLE} /usr/bin/python3)
    if(NOT readback_python AND EXISTS "${candidate}")
      execute_process(COMMAND ${candidate} -c "import vtk, meshio, numpy"
                      RESULT_VARIABLE missing OUTPUT_QUIET ERROR_QUIET)
      if(missing EQUAL 0)
        set(readback_python ${candidate})
      endif()
    endif()
  endforeach()
  if(NOT readback_python AND Python3_EXECUTABLE)
    set(readback_python ${Python3_EXECUTABLE})  # the script says what is missing
  endif()
  if(NOT readback_python)
    if(PHASE_REQUIRE_EXPORT_READERS)
      message(FATAL_ERROR "the export read-back tests need python3 (PHASE_REQUIRE_EXPORT_READERS)")
    endif()
    message(STATUS "No python3: the export read-back tests are not registered")
  else()
    set(readback ${CMAKE_CURRENT_SOURCE_DIR}/apps/readback/check_export.py)
    set(require_readers 0)
    if(PHASE_REQUIRE_EXPORT_READERS)
      set(require_readers 1)
    endif()
    set(scenes ${PROJECT_SOURCE_DIR}/scenes)
    function(phase_readback_test name scene)
      add_test(NAME export_readback_${name}
               COMMAND ${readback_python} ${readback} $<TARGET_FILE:phase_cli> ${scene}
                       ${CMAKE_CURRENT_BINARY_DIR}/readback-${name} ${ARGN})
      set_tests_properties(export_readback_${name} PROPERTIES
        SKIP_RETURN_CODE 77 TIMEOUT 300
        ENVIRONMENT PHASE_REQUIRE_EXPORT_READERS=${require_readers})
    endfunction()
    # 20 x 20 cloth: 2 * 19 * 19 triangles, lying flat (normal +y), no free points or lines.
    phase_readback_test(cloth_on_sphere ${scenes}/cloth-on-sphere.toml --run "--duration 0.5"
                        --triangles 722 --free 0 --grid 20 20 --flat-normal 0 1 0)
    # 24 x 16 hanging cloth (normal +z): 2 * 23 * 15 triangles.
    phase_readback_test(flag ${scenes}/flag.toml --run "--duration 0.5" --triangles 690
                        --free 0 --grid 24 16 --flat-normal 0 0 1)
    # A curtain hanging in the path of a swinging ball (a moving collider).
    phase_readback_test(swinging_ball ${scenes}/swinging-ball.toml --run "--duration 0.3"
                        --triangles 722 --free 0 --grid 20 20 --flat-normal 0 0 1)
    # Emitted particles with an age (lifetime 3 s), born and expiring: the count changes.
    phase_readback_test(smoke ${scenes}/smoke.toml --run "--duration 3.5 --fps 10" --lifetime 3)
    # Points and springs only: 5 particles, 4 springs.
    phase_readback_test(pendulum_chain ${scenes}/pendulum-chain.toml --run "--duration 0.5"
                        --lines 4)
    phase_readback_test(string string --run "--set particles=5 --duration 0.5" --lines 4)
    phase_readback_test(pendulum pendulum --run "--duration 0.5")
    # Not a particle system: a point per three coordinates, its velocity f(X).
    phase_readback_test(circle circle --run "--duration 1" --circle)
  endif()
endif()

# phase::mpi (only where CMake found MPI): programs run under mpirun on 2 ranks. The MCA
# settings keep Open MPI on this host (plm isolated: no ssh; messages over TCP on loopback
# rather than shared memory), which also works in a chroot whose /dev/shm or network differ
# (scripts/fresh-check.sh); root (CI) needs --allow-run-as-root.
if(PHASE_HAVE_MPI)
  set(PHASE_MPIRUN ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root
                   ${MPIEXEC_NUMPROC_FLAG} 2)
  set(PHASE_MPI_ENV OMPI_MCA_plm=isolated OMPI_MCA_btl=self,tcp OMPI_MCA_rmaps_base_oversubscribe=1
                    OMPI_MCA_btl_tcp_if_include=lo OMPI_MCA_oob_tcp_if_include=lo)
  # Sanitized: Open MPI keeps what MPI_Init allocates, partly in plugins that MPI_Finalize
  # unloads (frames LeakSanitizer cannot name or suppress; none is phase's), so leak checking
  # is off for these programs; ASan's other checks and UBSan stay on.
  if(PHASE_SANITIZE)
    list(APPEND PHASE_MPI_ENV ASAN_OPTIONS=detect_leaks=0)
  endif()
  add_executable(phase_mpi_tests mpi/split_ode_test.cpp mpi/distributed_scene_test.cpp)
  target_link_libraries(phase_mpi_tests PRIVATE phase::mpi GTest::gtest phase_options)
  target_compile_definitions(phase_mpi_tests PRIVATE PHASE_SCENES_DIR="${PROJECT_SOURCE_DIR}/scenes"
                                                     $<$<BOOL:${PHASE_SANITIZE}>:PHASE_SANITIZED>)
  add_test(NAME mpi_library COMMAND ${PHASE_MPIRUN} $<TARGET_FILE:phase_mpi_tests>)
  set_tests_properties(mpi_library PROPERTIES TIMEOUT 120 ENVIRONMENT "${PHASE_MPI_ENV}")
  # Three ranks: the middle one has two neighbours, and a small scene leaves slabs nearly empty.
  # The split cloth and baraff_witkin cases only, and alone: three ranks on a 2-core machine
  # wait for each other at every exchange, and beside another test took 100 s instead of 4.
  add_test(NAME mpi_library_3_ranks
           COMMAND ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root
                   ${MPIEXEC_NUMPROC_FLAG} 3 $<TARGET_FILE:phase_mpi_tests>
                   --gtest_filter=DistributedScene.*BaraffWitkin*:DistributedScene.Cloth*)
  set_tests_properties(mpi_library_3_ranks PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                                                      ENVIRONMENT "${PHASE_MPI_ENV}")
endif()
# Installs the library into a scratch prefix and builds an outside project against it with
# find_package(phase CONFIG REQUIRED); where MPI was found, phase::mpi's consumer runs under
# mpirun.
set(consumer_mpirun "")
set(consumer_env "")
if(PHASE_HAVE_MPI)
  set(consumer_mpirun ${PHASE_MPIRUN})
  set(consumer_env "${PHASE_MPI_ENV}")
endif()
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                 "${CONSUMER_FLAGS}" ${consumer_mpirun})
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300 ENVIRONMENT "${consumer_env}")
if(PHASE_HAVE_MPI AND PHASE_BUILD_APPS AND readback_python)
  add_test(NAME mpi_phase_run
           COMMAND ${readback_python} ${CMAKE_CURRENT_SOURCE_DIR}/mpi/check_distributed_run.py
                   $<TARGET_FILE:phase_cli> ${CMAKE_CURRENT_BINARY_DIR}/mpi-run ${PHASE_MPIRUN})
  set_tests_properties(mpi_phase_run PROPERTIES TIMEOUT 300 ENVIRONMENT
    "${PHASE_MPI_ENV};PHASE_REQUIRE_EXPORT_READERS=${require_readers}")
endif()
