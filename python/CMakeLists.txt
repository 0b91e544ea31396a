# The Python module `phase` (pybind11): phase.solve_ivp with SciPy's interface, OdeSystem
# subclasses in Python, phase.integrate. Built into ${CMAKE_CURRENT_BINARY_DIR}/phase, so that
# PYTHONPATH=<build>/python imports it from the build tree.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, the one python3-numpy is built for (a pyenv one may come first).
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
find_package(pybind11 CONFIG QUIET)

set(_phase_python_possible OFF)
if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND AND NOT PHASE_SANITIZE)
  set(_phase_python_possible ON)
endif()
if(PHASE_BUILD_PYTHON STREQUAL "AUTO")
  set(_phase_python ${_phase_python_possible})
  if(NOT _phase_python)
    message(STATUS "phase: Python module off (needs python3-dev, python3-numpy, pybind11-dev; "
                   "never with PHASE_SANITIZE)")
  endif()
elseif(PHASE_BUILD_PYTHON)
  if(NOT _phase_python_possible)
    message(FATAL_ERROR "PHASE_BUILD_PYTHON=ON needs python3-dev, python3-numpy and pybind11-dev "
                        "(and PHASE_SANITIZE off)")
  endif()
  set(_phase_python ON)
else()
  set(_phase_python OFF)
endif()
if(NOT _phase_python)
  return()
endif()

# The static libraries end up inside a shared module.
set_target_properties(phase_ode phase_particles phase_scene PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(phase_python_core MODULE
  src/module.cpp src/methods.cpp src/python_rhs.cpp src/solve_ivp.cpp src/ode_system.cpp src/scene.cpp
  src/particles.cpp)
set_target_properties(phase_python_core PROPERTIES OUTPUT_NAME _phase
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/phase)
target_link_libraries(phase_python_core PRIVATE phase::phase phase_options Python3::NumPy)

# The pure-Python layer beside the compiled one, in the build tree too.
file(GLOB _phase_py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/phase/*.py)
foreach(_file ${_phase_py})
  get_filename_component(_name ${_file} NAME)
  configure_file(${_file} ${CMAKE_CURRENT_BINARY_DIR}/phase/${_name} COPYONLY)
endforeach()

set(PHASE_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
    CACHE STRING "Where cmake --install puts the phase Python package (relative to the prefix)")
install(TARGETS phase_python_core LIBRARY DESTINATION ${PHASE_PYTHON_INSTALL_DIR}/phase)
install(FILES ${_phase_py} DESTINATION ${PHASE_PYTHON_INSTALL_DIR}/phase)

if(PHASE_BUILD_TESTS)
  add_test(NAME PythonModule
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(PythonModule PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}" TIMEOUT 120)
endif()
