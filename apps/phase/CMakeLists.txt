find_package(CLI11 REQUIRED)

# The command's parts as a library, so the tests can link them too.
add_library(phase_cli_lib STATIC atomic_file.cpp settings.cpp run_command.cpp run_summary.cpp
                                 compare_command.cpp systems_command.cpp cli.cpp
                                 simulation_options.cpp)
# Seeing it: headless rendering (and, below, the viewer, plots and exports) in files of their own.
target_sources(phase_cli_lib PRIVATE render_command.cpp frame_sink.cpp subprocess.cpp frame_data.cpp
                                     frame_export.cpp export_vtk.cpp export_obj.cpp compare_plots.cpp
                                     view_command.cpp)
target_include_directories(phase_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phase_cli_lib PUBLIC phase::phase CLI11::CLI11 fmt::fmt PRIVATE phase_render phase_viewer phase_options)

# --format vdb: the OpenVDB writer when CMake found OpenVDB, else one that says how to get it.
if(PHASE_HAVE_OPENVDB)
  target_sources(phase_cli_lib PRIVATE export_vdb.cpp)
  target_link_libraries(phase_cli_lib PRIVATE phase_openvdb)
else()
  target_sources(phase_cli_lib PRIVATE export_vdb_absent.cpp)
endif()

add_executable(phase_cli main.cpp)
set_target_properties(phase_cli PROPERTIES OUTPUT_NAME phase)
target_link_libraries(phase_cli PRIVATE phase_cli_lib phase_options)
install(TARGETS phase_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Progress on a terminal, and the NumPy export.
target_sources(phase_cli_lib PRIVATE progress.cpp export_npz.cpp)
# phase run under mpirun: the scene split among the ranks (phase::mpi, where CMake found MPI).
if(PHASE_HAVE_MPI)
  target_sources(phase_cli_lib PRIVATE run_distributed.cpp export_pvtp.cpp)
  target_link_libraries(phase_cli_lib PUBLIC phase::mpi)
  target_compile_definitions(phase_cli_lib PRIVATE PHASE_HAVE_MPI)
endif()
