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
                                                     PHASE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/apps/data")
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

# Installs the library into a scratch prefix and builds an outside project against it with
# find_package(phase CONFIG REQUIRED).
# A sanitized library needs the sanitizer runtime in the consumer too.
set(CONSUMER_FLAGS "")
if(PHASE_SANITIZE)
  set(CONSUMER_FLAGS "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check.sh ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer-work
                 "${CONSUMER_FLAGS}")
set_tests_properties(install_consumer PROPERTIES TIMEOUT 300)
