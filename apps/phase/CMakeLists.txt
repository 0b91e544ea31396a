find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)

# The command's parts as a library, so the tests can link them too.
add_library(phase_cli_lib STATIC atomic_file.cpp settings.cpp run_command.cpp compare_command.cpp
                                 systems_command.cpp cli.cpp)
target_include_directories(phase_cli_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phase_cli_lib PUBLIC phase::phase CLI11::CLI11 fmt::fmt PRIVATE phase_options)

add_executable(phase_cli main.cpp)
set_target_properties(phase_cli PROPERTIES OUTPUT_NAME phase)
target_link_libraries(phase_cli PRIVATE phase_cli_lib phase_options)
install(TARGETS phase_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
