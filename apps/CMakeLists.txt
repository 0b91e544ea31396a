add_subdirectory(phase)
