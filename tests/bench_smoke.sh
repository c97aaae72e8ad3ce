#!/usr/bin/env bash
# Smoke test of `halfway bench --quick`: the three outputs are written, results.csv has the
# documented header and every error field is a finite number. Times are not checked.
set -u
halfway=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$halfway" bench --quick --out "$out" || fail "halfway bench --quick exited $?"
for file in results.csv report.md speed_vs_error.png; do
  [ -s "$out/$file" ] || fail "$file was not written"
done
header="scene,sweeps,encoding,gamma,transfer,gamma_value,intermediate,texture_decode,specular,shader,\
lights,width,height,frames,gpu_median_ms,gpu_min_ms,gpu_max_ms,wall_median_ms,wall_min_ms,\
wall_max_ms,scene_median_ms,scene_min_ms,scene_max_ms,gamma_median_ms,gamma_min_ms,\
gamma_max_ms,error_width,error_height,code_max,code_mean,psnr_db,share_over_1_code,pareto,\
target"
[ "$(head -n 1 "$out/results.csv")" = "$header" ] || fail "results.csv header differs"
# The error columns by name, each a finite decimal number on every row.
awk -F, -v want="code_max,code_mean,psnr_db,share_over_1_code" '
  NR == 1 { n = split(want, names, ","); for (i = 1; i <= NF; ++i) column[$i] = i; next }
  {
    rows++
    for (k = 1; k <= n; ++k) {
      v = $(column[names[k]])
      if (v !~ /^-?[0-9]+(\.[0-9]+)?([eE][-+]?[0-9]+)?$/) {
        printf "FAIL: row %d: %s is \"%s\"\n", NR, names[k], v; bad = 1
      }
    }
  }
  END { if (rows == 0) { print "FAIL: results.csv has no rows"; bad = 1 }; exit bad }
' "$out/results.csv" || exit 1
echo "bench --quick wrote $(($(wc -l < "$out/results.csv") - 1)) configurations"
