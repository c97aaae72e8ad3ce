#!/usr/bin/env bash
# Times one unmodified LearnOpenGL sample on Mesa's llvmpipe under a private Xvfb and prints
# frame_timer.c's JSON line (see README.md).
#
# usage: tools/learnopengl/time_sample.sh SAMPLE_BINARY WIDTH HEIGHT [PRESS]
#   PRESS: key pressed once on frame 0, e.g. "b" (5.1: Blinn on) or "space" (5.2: gamma on)
# env:   LGL_FRAMES (60) LGL_WARMUP (5)  frames timed / skipped first
#        LGL_WINDOW=1                   time swap to swap (the window's frame, swap included)
#        LGL_DUMP=FILE.ppm              also save the last timed frame
#        LGL_GLXINFO=1                  print `glxinfo -B` of the Xvfb to stderr first
#        LGL_SHIM=PATH.so               a prebuilt frame_timer.so (else built into a cache dir)
#        LGL_VERBOSE=1                  pass the sample's own stdout/stderr through to stderr
# needs: gcc libglfw3-dev xvfb xauth mesa-utils (glxinfo, only for LGL_GLXINFO)
set -euo pipefail

if [ $# -lt 3 ] || [ $# -gt 4 ]; then
  echo "usage: $0 SAMPLE_BINARY WIDTH HEIGHT [PRESS]" >&2
  exit 2
fi
binary=$(readlink -f "$1")
width=$2 height=$3 press=${4:-}
[ -x "$binary" ] || { echo "$0: $1 is not an executable" >&2; exit 1; }
here=$(cd "$(dirname "$0")" && pwd)

# The shim, rebuilt when its source is newer; kept out of the source tree.
shim=${LGL_SHIM:-}
if [ -z "$shim" ]; then
  cache="${XDG_CACHE_HOME:-$HOME/.cache}/halfway-learnopengl"
  shim="$cache/frame_timer.so"
  if [ ! -f "$shim" ] || [ "$here/frame_timer.c" -nt "$shim" ]; then
    mkdir -p "$cache"
    gcc -O2 -Wall -Wextra -shared -fPIC "$here/frame_timer.c" -o "$shim.tmp.$$" -ldl
    mv "$shim.tmp.$$" "$shim"
  fi
fi

work=$(mktemp -d)
xvfb_pid=
cleanup() {
  if [ -n "$xvfb_pid" ]; then kill "$xvfb_pid" 2>/dev/null || true; wait "$xvfb_pid" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# -displayfd: Xvfb picks a free display number itself and writes it to fd 3, so parallel runs
# (other users of a shared machine) cannot race for one. The screen is larger than 1920x1080.
Xvfb -displayfd 3 -screen 0 2048x1200x24 -nolisten tcp 3>"$work/display" 2>"$work/xvfb.log" &
xvfb_pid=$!
for _ in $(seq 100); do
  [ -s "$work/display" ] && break
  kill -0 "$xvfb_pid" 2>/dev/null || { cat "$work/xvfb.log" >&2; echo "$0: Xvfb failed" >&2; exit 1; }
  sleep 0.1
done
[ -s "$work/display" ] || { echo "$0: Xvfb gave no display" >&2; exit 1; }
display=":$(tr -d '\n' < "$work/display")"

# Software GL only, vsync off (Mesa's vblank_mode; Xvfb has no vblank anyway).
export DISPLAY="$display" LIBGL_ALWAYS_SOFTWARE=1 GALLIUM_DRIVER=llvmpipe vblank_mode=0
if [ "${LGL_GLXINFO:-0}" = 1 ]; then glxinfo -B >&2; fi

# In the sample's own folder: it opens its .vs/.fs by bare file name.
status=0
(cd "$(dirname "$binary")" &&
  LD_PRELOAD="$shim" LGL_WIDTH="$width" LGL_HEIGHT="$height" LGL_PRESS="$press" \
  LGL_SAMPLE="$(basename "$binary")" \
  timeout 600 "$binary") >"$work/stdout" 2>"$work/stderr" || status=$?

if [ "${LGL_VERBOSE:-0}" = 1 ] || [ "$status" != 0 ]; then
  grep -v '^{"sample"' "$work/stdout" | uniq -c >&2 || true
  cat "$work/stderr" >&2
fi
[ "$status" = 0 ] || { echo "$0: the sample exited with $status" >&2; exit 1; }
# The samples print their toggle state every frame ("Blinn-Phong", "Gamma enabled"); the last
# one before the JSON line says what was timed.
state=$(grep -v '^{"sample"' "$work/stdout" | tail -n 1 || true)
echo "$(basename "$binary") ${width}x${height}: the sample's last frame said: $state" >&2
grep '^{"sample"' "$work/stdout" || { echo "$0: no result line from frame_timer" >&2; exit 1; }
