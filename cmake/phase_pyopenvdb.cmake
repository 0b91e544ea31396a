# PHASE_PYOPENVDB_PYTHON: a Python 3 that imports pyopenvdb (Debian's python3-openvdb installs
# it for /usr/bin/python3 only, so an interpreter first on PATH, e.g. pyenv's, may lack it), or
# empty when none does.
if(NOT DEFINED PHASE_PYOPENVDB_PYTHON)
  find_program(_phase_path_python python3)
  foreach(_python IN ITEMS ${_phase_path_python} /usr/bin/python3)
    if(EXISTS "${_python}")
      execute_process(COMMAND "${_python}" -c "import pyopenvdb, numpy"
                      RESULT_VARIABLE _failed OUTPUT_QUIET ERROR_QUIET)
      if(NOT _failed)
        set(PHASE_PYOPENVDB_PYTHON "${_python}" CACHE FILEPATH
            "Python 3 with pyopenvdb, for the vdb read-back test")
        break()
      endif()
    endif()
  endforeach()
  if(NOT PHASE_PYOPENVDB_PYTHON)
    message(STATUS "phase: no python3 imports pyopenvdb: vdb_readback_python is not registered")
  endif()
endif()
