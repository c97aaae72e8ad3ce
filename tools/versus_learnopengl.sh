#!/usr/bin/env bash
# halfway against LearnOpenGL's own samples on the same JIT backend, interleaved in one run:
# for each round, size and scene, LearnOpenGL's sample (llvmpipe), halfway specialized and
# halfway --shader uber (lavapipe), each the median of FRAMES frames. Prints one JSON line per
# measurement and a Markdown table of the medians over the rounds.
#
# usage: tools/versus_learnopengl.sh LEARNOPENGL_BUILD [ROUNDS] [FRAMES]
#   LEARNOPENGL_BUILD: what tools/learnopengl/build_samples.sh built (see its README.md)
# env:   HALFWAY (build/halfway), HALFWAY_BEFORE (another halfway binary to time beside it)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(dirname "$here")
lgl=${1:?usage: $0 LEARNOPENGL_BUILD [ROUNDS] [FRAMES]}
rounds=${2:-3}
frames=${3:-60}
halfway=${HALFWAY:-$top/build/halfway}
before=${HALFWAY_BEFORE:-}
export VK_ICD_FILENAMES=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json

gpu_median() { # halfway render --timing → GPU median ms
  "$@" --timing --frames "$frames" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["gpu_ms"]["median"])'
}
results=$(mktemp)
trap 'rm -f "$results"' EXIT
for round in $(seq "$rounds"); do
  for size in 1280x720 1920x1080; do
    read -r w h <<<"${size/x/ }"
    for pair in "gamma_correction 5.2.gamma_correction/gamma_correction space" \
                "advanced_lighting 5.1.advanced_lighting/advanced_lighting b"; do
      read -r scene sample press <<<"$pair"
      ms=$(LGL_FRAMES=$frames "$here/learnopengl/time_sample.sh" "$lgl/$sample" "$w" "$h" "$press" |
           /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["frame_ms"]["median"])')
      echo "$round $scene ${w}x$h learnopengl $ms" | tee -a "$results"
      for shader in specialized uber; do
        ms=$(gpu_median "$halfway" render "$top/scenes/$scene.json" --width "$w" --height "$h" --shader "$shader")
        echo "$round $scene ${w}x$h $shader $ms" | tee -a "$results"
      done
      if [ -n "$before" ]; then
        ms=$(gpu_median "$before" render "$top/scenes/$scene.json" --width "$w" --height "$h")
        echo "$round $scene ${w}x$h before $ms" | tee -a "$results"
      fi
    done
  done
done
/usr/bin/python3 - "$results" <<'PY'
import collections, statistics, sys
rows = collections.defaultdict(list)
for line in open(sys.argv[1]):
    r, scene, size, what, ms = line.split()
    rows[(scene, size, what)].append(float(ms))
kinds = sorted({k[2] for k in rows}, key=["learnopengl", "before", "uber", "specialized"].index)
print("\n| scene | size | " + " | ".join(kinds) + " | specialized / learnopengl | specialized / uber | uber / learnopengl |")
print("|---|---|" + "---|" * (len(kinds) + 3))
for scene, size in sorted({(k[0], k[1]) for k in rows}):
    m = {k: statistics.median(rows[(scene, size, k)]) for k in kinds}
    cells = ["%.2f [%s]" % (m[k], ", ".join("%.1f" % v for v in rows[(scene, size, k)])) for k in kinds]
    print("| %s | %s | %s | %.2f | %.2f | %.2f |" % (scene, size, " | ".join(cells),
          m["specialized"] / m["learnopengl"], m["specialized"] / m["uber"], m["uber"] / m["learnopengl"]))
PY
