# The renderer: OpenGL 3.3 core drawing of plain scene data, an adapter from the library's
# systems, and an offscreen (EGL surfaceless) context. The library itself links no graphics.
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)

add_library(phase_render STATIC camera.cpp framebuffer.cpp offscreen_context.cpp renderer.cpp
                                shader_program.cpp system_scene.cpp image_file.cpp smoke.cpp
                                contact_shadow.cpp shadow_map.cpp framing.cpp)
target_include_directories(phase_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(phase_render PUBLIC phase::phase OpenGL::OpenGL OpenGL::EGL
                      PRIVATE phase_options)
