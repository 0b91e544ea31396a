# The interactive viewer: GLFW + OpenGL 3.3 core + Dear ImGui (Debian's libimgui-dev ships
# the GLFW and OpenGL 3 backends compiled into libimgui.a), on top of the renderer.
find_package(glfw3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_path(IMGUI_BACKENDS_DIR imgui_impl_glfw.h PATHS ${IMGUI_INCLUDE_DIRS} PATH_SUFFIXES backends
          REQUIRED)

add_library(phase_viewer STATIC session.cpp view_script.cpp viewer.cpp view_layout.cpp
                                state_recorder.cpp)
target_include_directories(phase_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${IMGUI_BACKENDS_DIR})
target_link_libraries(phase_viewer PUBLIC phase_render PRIVATE glfw PkgConfig::IMGUI fmt::fmt
                      ${CMAKE_DL_LIBS} phase_options)
