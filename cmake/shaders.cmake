# locshade_add_shaders(TARGET FILES...): compiles GLSL to SPIR-V at build time
# with glslangValidator and turns each into a C header holding a uint32_t array
# named locshade_spv_<file>_<stage>; a shader error fails the build. Nothing is
# looked up at run time and no .spv goes into git.
function(locshade_add_shaders target)
  set(outdir ${CMAKE_CURRENT_BINARY_DIR}/include/shaders)
  file(MAKE_DIRECTORY ${outdir})
  set(outputs)
  foreach(src ${ARGN})
    get_filename_component(stem ${src} NAME_WE)
    get_filename_component(ext ${src} LAST_EXT)
    string(SUBSTRING ${ext} 1 -1 stage)
    set(var locshade_spv_${stem}_${stage})
    set(out ${outdir}/${stem}_${stage}.h)
    add_custom_command(
      OUTPUT ${out}
      COMMAND ${Vulkan_GLSLANG_VALIDATOR_EXECUTABLE} -V --target-env vulkan1.2
              --quiet -I${CMAKE_CURRENT_SOURCE_DIR}
              --depfile ${out}.d --vn ${var} -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${src}
      DEPFILE ${out}.d
      COMMENT "glslang ${src}"
      VERBATIM)
    list(APPEND outputs ${out})
  endforeach()
  add_custom_target(${target}_build DEPENDS ${outputs})
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_build)
  target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/..)
endfunction()
