# Writes the first line of `glslangValidator --version` to OUT (spirv/GLSLANG_VERSION), so the
# staleness test can tell a changed compiler from a stale module.
execute_process(COMMAND ${GLSLANG} --version OUTPUT_VARIABLE version OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REGEX MATCH "^[^\n]*" first "${version}")
file(WRITE ${OUT} "${first}\n")
