#!/usr/bin/env bash
# Runs spirv-val for the Vulkan 1.3 target environment on every module in the given folders.
set -u
spirv_val=$1; shift
count=0 status=0
for dir in "$@"; do
  for module in "$dir"/*.spv; do
    count=$((count + 1))
    if ! "$spirv_val" --target-env vulkan1.3 "$module"; then
      echo "invalid: $module"; status=1
    fi
  done
done
[ $count -gt 0 ] || { echo "no modules found in $*"; exit 1; }
echo "$count modules checked"
exit $status
