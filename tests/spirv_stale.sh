#!/usr/bin/env bash
# Fails when the committed spirv/ differs from what the build compiles from shaders/ (run the
# `update-spirv` target); skipped when the installed glslang is not the one that made spirv/.
set -u
source_dir=$1 build_spirv=$2 glslang=$3
recorded=$(head -n 1 "$source_dir/spirv/GLSLANG_VERSION" 2>/dev/null)
installed=$("$glslang" --version | head -n 1)
if [ "$recorded" != "$installed" ]; then
  echo "SKIP: spirv/ was made by '$recorded', this machine has '$installed'"
  exit 77
fi
status=0
for built in "$build_spirv"/*.spv; do
  name=$(basename "$built")
  if ! cmp -s "$built" "$source_dir/spirv/$name"; then
    echo "stale: spirv/$name differs from the build's (run: cmake --build build --target update-spirv)"
    status=1
  fi
done
for committed in "$source_dir"/spirv/*.spv; do
  [ -e "$build_spirv/$(basename "$committed")" ] || { echo "orphan: $committed has no shader"; status=1; }
done
[ $status -eq 0 ] && echo "spirv/ matches the build ($(ls "$build_spirv"/*.spv | wc -l) modules)"
exit $status
