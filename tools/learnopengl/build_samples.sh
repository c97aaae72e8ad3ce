#!/usr/bin/env bash
# Builds LearnOpenGL's samples 5.1 advanced_lighting and 5.2 gamma_correction, unchanged, from
# a checkout of https://github.com/JoeyDeVries/LearnOpenGL into OUTDIR (not LearnOpenGL's own
# CMake project: that builds every chapter and wants assimp, freetype, irrKlang...).
#
# usage: tools/learnopengl/build_samples.sh LEARNOPENGL_CHECKOUT OUTDIR
# needs: g++ gcc libglfw3-dev libglm-dev (Debian: apt-get install g++ libglfw3-dev libglm-dev)
#
# OUTDIR gets
#   5.1.advanced_lighting/advanced_lighting   + its .vs/.fs
#   5.2.gamma_correction/gamma_correction     + its .vs/.fs
#   resources/textures/wood.png
# and the binaries find the texture through a generated root_directory.h naming OUTDIR, so OUTDIR
# stands alone (LearnOpenGL's FileSystem::getPath; LOGL_ROOT_PATH still overrides it).
set -euo pipefail

if [ $# -ne 2 ]; then
  echo "usage: $0 LEARNOPENGL_CHECKOUT OUTDIR" >&2
  exit 2
fi
checkout=$(cd "$1" && pwd)
mkdir -p "$2"
out=$(cd "$2" && pwd)

sample_51=src/5.advanced_lighting/1.advanced_lighting
sample_52=src/5.advanced_lighting/2.gamma_correction
for f in includes/glad/glad.h includes/KHR/khrplatform.h includes/learnopengl/filesystem.h \
         includes/learnopengl/shader.h includes/learnopengl/shader_m.h includes/learnopengl/camera.h \
         includes/learnopengl/model.h includes/assimp/Importer.hpp includes/stb_image.h \
         src/glad.c src/stb_image.cpp resources/textures/wood.png \
         $sample_51/advanced_lighting.cpp $sample_51/1.advanced_lighting.vs $sample_51/1.advanced_lighting.fs \
         $sample_52/gamma_correction.cpp $sample_52/2.gamma_correction.vs $sample_52/2.gamma_correction.fs; do
  [ -f "$checkout/$f" ] || { echo "$0: $checkout/$f is missing (not a LearnOpenGL checkout?)" >&2; exit 1; }
done
pkg-config --exists glfw3 || { echo "$0: glfw3 not found by pkg-config (apt-get install libglfw3-dev)" >&2; exit 1; }

obj="$out/obj"
mkdir -p "$obj" "$out/resources/textures" "$out/5.1.advanced_lighting" "$out/5.2.gamma_correction"
cp "$checkout/resources/textures/wood.png" "$out/resources/textures/"
# FileSystem::getPath prefixes logl_root, which LearnOpenGL's CMake writes from root_directory.h.in.
printf 'const char * logl_root = "%s";\n' "$out" > "$obj/root_directory.h"

# -idirafter: the system's GLFW and glm headers (matching the libraries we link) win over the
# copies in the checkout's includes/; glad, stb_image, learnopengl/ and the assimp headers that
# learnopengl/model.h includes (5.1 includes it; nothing of assimp is called or linked) come from it.
flags=(-O2 -idirafter "$checkout/includes" -I"$obj")
read -r -a glfw_libs <<< "$(pkg-config --libs glfw3)"

echo "building glad, stb_image" >&2
gcc -O2 -I"$checkout/includes" -c "$checkout/src/glad.c" -o "$obj/glad.o"
g++ "${flags[@]}" -c "$checkout/src/stb_image.cpp" -o "$obj/stb_image.o"

build() { # SOURCE_DIR CPP NAME OUT_SUBDIR SHADER...
  local dir=$1 cpp=$2 name=$3 sub=$4
  shift 4
  echo "building $sub/$name" >&2
  g++ "${flags[@]}" -c "$checkout/$dir/$cpp" -o "$obj/$name.o"
  g++ "$obj/$name.o" "$obj/glad.o" "$obj/stb_image.o" "${glfw_libs[@]}" -ldl -o "$out/$sub/$name"
  # the samples open their shaders by bare file name, relative to the working directory
  for shader in "$@"; do cp "$checkout/$dir/$shader" "$out/$sub/"; done
}
build $sample_51 advanced_lighting.cpp advanced_lighting 5.1.advanced_lighting 1.advanced_lighting.vs 1.advanced_lighting.fs
build $sample_52 gamma_correction.cpp gamma_correction 5.2.gamma_correction 2.gamma_correction.vs 2.gamma_correction.fs

echo "$out/5.1.advanced_lighting/advanced_lighting"
echo "$out/5.2.gamma_correction/gamma_correction"
