# Compiles GLSL to SPIR-V with glslangValidator into the build tree, with depfiles so that every
# included header is a dependency. `spirv/` in the source tree is refreshed only by the
# `update-spirv` target.
set(HALFWAY_SPIRV_DIR ${CMAKE_BINARY_DIR}/spirv)
set(HALFWAY_GLSLANG_FLAGS --target-env vulkan1.3 -Os)

function(halfway_add_shaders target)
  set(outputs)
  foreach(source IN LISTS ARGN)
    get_filename_component(name ${source} NAME)
    set(input ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    set(output ${HALFWAY_SPIRV_DIR}/${name}.spv)
    add_custom_command(
      OUTPUT ${output}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${HALFWAY_SPIRV_DIR}
      COMMAND ${GLSLANG_VALIDATOR} ${HALFWAY_GLSLANG_FLAGS} --quiet --depfile ${output}.d
              -o ${output} ${input}
      DEPENDS ${input}
      DEPFILE ${output}.d
      COMMENT "glslang ${name}"
      VERBATIM)
    list(APPEND outputs ${output})
  endforeach()
  add_custom_target(${target} ALL DEPENDS ${outputs})
  set_property(GLOBAL PROPERTY HALFWAY_SPIRV_OUTPUTS ${outputs})
endfunction()
