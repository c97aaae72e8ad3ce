#!/usr/bin/env bash
# The installed halfway works on its own: `cmake --install` into a temporary prefix, the prefix
# moved elsewhere, and the binary run from there with the source and build trees hidden (an
# empty tmpfs over each, in a private mount namespace, when root can unshare; otherwise with
# no environment pointing at them and a working folder elsewhere).
#   install_test.sh setup  WORK CMAKE BUILD_DIR   installs into WORK/prefix, moves it to WORK/halfway
#   install_test.sh run    WORK SOURCE_DIR BUILD_DIR   render, compare, validate, window
#   install_test.sh bench  WORK SOURCE_DIR BUILD_DIR   bench_smoke.sh: bench --quick, plot included
#   install_test.sh clean  WORK
set -u
mode=$1 work=$2
fail() { echo "FAIL: $*"; exit 1; }

case $mode in
setup)
  cmake=$3 build=$4
  rm -rf "$work" && mkdir -p "$work" || fail "cannot create $work"
  "$cmake" --install "$build" --prefix "$work/prefix" >"$work/install.log" ||
    { cat "$work/install.log"; fail "cmake --install exited $?"; }
  mv "$work/prefix" "$work/halfway" || fail "cannot move the prefix"
  for file in bin/halfway share/halfway/plot_bench.py share/halfway/scenes/gamma_correction.json \
              share/halfway/scenes/advanced_lighting.json; do
    [ -e "$work/halfway/$file" ] || fail "$file was not installed"
  done
  [ -z "$(find "$work/halfway" -name '*.spv')" ] || fail "SPIR-V files were installed (they are built in)"
  echo "installed into $work/prefix, moved to $work/halfway: $(cd "$work/halfway" && find . -type f | wc -l) files"
  exit 0 ;;
clean)
  rm -rf "$work"
  exit 0 ;;
run | bench) ;;
*) fail "unknown mode $mode" ;;
esac

source_dir=$3 build_dir=$4
[ -x "$work/halfway/bin/halfway" ] || fail "no installed binary in $work/halfway (the setup test failed?)"
cwd=$(mktemp -d "$work/cwd.XXXXXX")
# What runs in the hidden trees: this script's second half, read now (the script itself is in
# the source tree, which the child no longer sees).
body=$(sed -n '/^# --- checks ---$/,$p' "$0")
env=(env -u HALFWAY_SPIRV_DIR -u HALFWAY_SOURCE_DIR -u HALFWAY_BUILD_DIR MODE="$mode"
     PREFIX="$work/halfway" SOURCE_DIR="$source_dir" BUILD_DIR="$build_dir")
cp "$(dirname "$0")/bench_smoke.sh" "$cwd/" || fail "cannot copy bench_smoke.sh"
cd "$cwd" || fail "cannot enter $cwd"
if [ "$(id -u)" -eq 0 ] && unshare -m true 2>/dev/null; then
  # The build tree first: when it lies inside the source tree, the second mount covers both.
  exec unshare -m --propagation private "${env[@]}" HIDDEN=1 bash -c \
    'mount -t tmpfs none "$BUILD_DIR" && mount -t tmpfs none "$SOURCE_DIR" && eval "$0"' "$body"
fi
echo "note: cannot hide the trees (needs root and unshare); running from $cwd"
exec "${env[@]}" HIDDEN=0 bash -c 'eval "$0"' "$body"

# --- checks ---
set -u
fail() { echo "FAIL: $*"; exit 1; }
if [ "$HIDDEN" = 1 ]; then
  [ ! -e "$SOURCE_DIR/CMakeLists.txt" ] && [ ! -e "$BUILD_DIR/CMakeCache.txt" ] ||
    fail "the trees are still visible"
  echo "source and build trees hidden ($SOURCE_DIR, $BUILD_DIR)"
fi
halfway=$PREFIX/bin/halfway scenes=$PREFIX/share/halfway/scenes
case $MODE in
run)
  "$halfway" render "$scenes/gamma_correction.json" --width 320 --height 180 --png g.png --exr g.exr ||
    fail "render exited $?"
  [ -s g.png ] && [ -s g.exr ] || fail "render wrote no image"
  "$halfway" compare "$scenes/advanced_lighting.json" --width 160 --height 90 >compare.txt ||
    { cat compare.txt; fail "compare exited $?"; }
  "$halfway" validate >validate.txt 2>&1 || { cat validate.txt; fail "validate exited $?"; }
  grep -q "^built-in forward.frag.spv: OK" validate.txt || { cat validate.txt; fail "validate: no built-in modules"; }
  "$halfway" validate --json >validate.json || fail "validate --json exited $?"
  grep -q '"ok":true' validate.json || fail "validate --json: not ok"
  # An exercise from the installed starters, scenes and halfway.glsl's folder: the starter fails
  # and is named as itself.
  "$halfway" exercise start encode . >start.txt || fail "exercise start exited $?"
  HALFWAY_CACHE_DIR=$PWD/cache "$halfway" exercise check encode encode.fs >check.txt
  [ $? = 4 ] || { cat check.txt; fail "exercise check of the starter did not exit 4"; }
  grep -q 'matches "not encoded"' check.txt || { cat check.txt; fail "exercise check: no mistake named"; }
  if command -v xvfb-run >/dev/null; then
    # The window on its default scene (share/halfway/scenes/gamma_correction.json).
    xvfb-run -a "$halfway" window --frames 3 --screenshot window.png >window.txt 2>&1 ||
      { cat window.txt; fail "window exited $?"; }
    [ -s window.png ] || fail "window saved no screenshot"
  else
    echo "note: no xvfb-run, the window was not opened"
  fi
  echo "the installed halfway renders, compares, validates, checks an exercise and opens the window" ;;
bench)
  # speed_vs_error.png is drawn only when the installed plot script was found.
  exec bash ./bench_smoke.sh "$halfway" ;;
esac
