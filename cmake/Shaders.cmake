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

# A static library TARGET whose generated source holds every module halfway_add_shaders made,
# as word arrays (src/shader/builtin.h): the binary needs no SPIR-V files at run time.
function(halfway_embed_spirv target)
  get_property(outputs GLOBAL PROPERTY HALFWAY_SPIRV_OUTPUTS)
  string(REPLACE ";" "|" inputs "${outputs}") # one argument through the shell
  set(source ${CMAKE_CURRENT_BINARY_DIR}/${target}.cpp)
  set(script ${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake)
  add_custom_command(
    OUTPUT ${source}
    COMMAND ${CMAKE_COMMAND} "-DINPUTS=${inputs}" -DOUT=${source} -P ${script}
    DEPENDS ${outputs} ${script}
    COMMENT "Embedding the SPIR-V modules in ${target}"
    VERBATIM)
  add_library(${target} STATIC ${source})
  target_link_libraries(${target} PUBLIC halfway_base)
endfunction()
