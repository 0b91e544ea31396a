# phase::scene: scene files (TOML, read with toml++, a private dependency) and built-in systems
# -> scenes, and running them.
phase_library(scene)
target_link_libraries(phase_scene PUBLIC phase_particles PRIVATE tomlplusplus::tomlplusplus)
