find_package(fmt REQUIRED)
add_subdirectory(render)
add_subdirectory(viewer)
add_subdirectory(phase)
