# phase_public_headers(TARGET STAGE ENTRY): gives TARGET an include path, in the build tree, that
# holds only include/phase/ENTRY (a folder of headers, or one header), reached as
# <phase/ENTRY...>. A library sees its own headers and, through what it links, those of the
# libraries below it, never those above: a source of phase::ode that includes
# <phase/particles/...> does not compile. Installed, all headers share one include folder.
function(phase_public_headers target stage entry)
  set(root ${PROJECT_BINARY_DIR}/include-${stage})
  file(MAKE_DIRECTORY ${root}/phase)
  if(NOT EXISTS ${root}/phase/${entry})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/phase/${entry} ${root}/phase/${entry} SYMBOLIC)
  endif()
  get_target_property(type ${target} TYPE)
  set(scope PUBLIC)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  endif()
  target_include_directories(${target} ${scope} $<BUILD_INTERFACE:${root}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

# phase_library(NAME PART [LINKS...]): the static library phase_NAME, exported as phase::NAME,
# from the sources of src/PART, with the public headers of include/phase/PART.
function(phase_library name)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  add_library(phase_${name} STATIC ${sources})
  add_library(phase::${name} ALIAS phase_${name})
  set_target_properties(phase_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME phase_${name}
                                                 POSITION_INDEPENDENT_CODE ON)
  target_compile_features(phase_${name} PUBLIC cxx_std_20)
  target_link_libraries(phase_${name} PRIVATE $<BUILD_INTERFACE:phase_options>)
  phase_public_headers(phase_${name} ${name} ${name})
endfunction()
