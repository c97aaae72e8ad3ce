# shaders: GLSL compiled to SPIR-V at build time (build/spirv/); `update-spirv` refreshes the
# committed copies in spirv/ and records the glslang version that made them.
set(HALFWAY_SHADERS forward.vert forward.frag uber.vert uber.frag decode_table.comp gamma.comp bench_copy.comp
  learner.vert)
halfway_add_shaders(halfway_shaders ${HALFWAY_SHADERS})

get_property(spirv_outputs GLOBAL PROPERTY HALFWAY_SPIRV_OUTPUTS)
add_custom_target(update-spirv
  COMMAND ${CMAKE_COMMAND} -E copy ${spirv_outputs} ${CMAKE_SOURCE_DIR}/spirv/
  COMMAND ${CMAKE_COMMAND} -DGLSLANG=${GLSLANG_VALIDATOR} -DOUT=${CMAKE_SOURCE_DIR}/spirv/GLSLANG_VERSION
          -P ${CMAKE_SOURCE_DIR}/cmake/RecordGlslangVersion.cmake
  DEPENDS halfway_shaders
  COMMENT "Refreshing spirv/ from the build"
  VERBATIM)
# The same modules built into the binary (the halfway_builtin_spirv library, linked by vk/).
halfway_embed_spirv(halfway_builtin_spirv)
