# OpenVDB, for `phase run --format vdb` only, and optional: PHASE_WITH_OPENVDB is AUTO (use it
# when found), ON (fail without it) or OFF. Debian's libopenvdb-dev has no CMake config, and
# its FindOpenVDB.cmake asks for Boost.Iostreams, Blosc, zlib and log4cplus besides, so the
# library is found directly with the two it needs at link time: oneTBB and Imath (half).
# Defines PHASE_HAVE_OPENVDB and, when ON, the interface target phase_openvdb.
set(PHASE_WITH_OPENVDB AUTO CACHE STRING "Build --format vdb with OpenVDB: AUTO, ON or OFF")
set_property(CACHE PHASE_WITH_OPENVDB PROPERTY STRINGS AUTO ON OFF)

set(PHASE_HAVE_OPENVDB OFF)
if(PHASE_WITH_OPENVDB STREQUAL "AUTO" OR PHASE_WITH_OPENVDB)
  find_path(PHASE_OPENVDB_INCLUDE_DIR openvdb/openvdb.h)
  find_library(PHASE_OPENVDB_LIBRARY openvdb)
  find_package(TBB CONFIG QUIET COMPONENTS tbb)
  find_package(Imath CONFIG QUIET)
  if(PHASE_OPENVDB_INCLUDE_DIR AND PHASE_OPENVDB_LIBRARY AND TARGET TBB::tbb
     AND TARGET Imath::Imath)
    add_library(phase_openvdb INTERFACE)
    # SYSTEM: OpenVDB's headers are not held to the project's -Werror.
    target_include_directories(phase_openvdb SYSTEM INTERFACE ${PHASE_OPENVDB_INCLUDE_DIR})
    target_link_libraries(phase_openvdb INTERFACE ${PHASE_OPENVDB_LIBRARY} TBB::tbb Imath::Imath)
    set(PHASE_HAVE_OPENVDB ON)
  elseif(NOT PHASE_WITH_OPENVDB STREQUAL "AUTO")
    set(_missing)
    if(NOT PHASE_OPENVDB_INCLUDE_DIR)
      list(APPEND _missing "openvdb/openvdb.h")
    endif()
    if(NOT PHASE_OPENVDB_LIBRARY)
      list(APPEND _missing "libopenvdb")
    endif()
    if(NOT TARGET TBB::tbb)
      list(APPEND _missing "TBB (CMake config)")
    endif()
    if(NOT TARGET Imath::Imath)
      list(APPEND _missing "Imath (CMake config)")
    endif()
    list(JOIN _missing ", " _missing)
    message(FATAL_ERROR "PHASE_WITH_OPENVDB=ON, but ${_missing} not found: install "
                        "libopenvdb-dev, or configure with -DPHASE_WITH_OPENVDB=AUTO or OFF")
  endif()
endif()
message(STATUS "phase: --format vdb (OpenVDB): ${PHASE_HAVE_OPENVDB}")
