#!/usr/bin/env bash
# Installs every Debian 12 package pianohands needs to build, test and make movies.
# Idempotent: packages already present are left alone. Run as root (or with sudo available).
#   scripts/setup.sh [--demo]
# --demo installs only what scripts/demo.sh needs (build pianohands, render, make the movie):
# not clang, Blender, Slurm, MuseScore, Node.js and the glTF validator of the test suite.
set -euo pipefail

demo=0
[ "${1:-}" = "--demo" ] && demo=1

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git clang-14 clang-format-14 libclang-rt-14-dev
  # libraries
  libeigen3-dev libpugixml-dev libzip-dev zipcmp zipmerge ziptool libcli11-dev
  libtomlplusplus-dev nlohmann-json3-dev libtinygltf-dev libspdlog-dev libfmt-dev
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libopencolorio-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # the peer of the IK benchmark (tests/solver/ik_benchmark.cpp): Orocos KDL's tree IK solver
  liborocos-kdl-dev
  # movies, sound and the independent score reader used by the tests
  ffmpeg fluidsynth fluid-soundfont-gm musescore3
  # the font of the labels of `pianohands thurstone --png` (OIIO's render_text)
  fonts-dejavu-core
  # Blender's Filmic OpenColorIO config, the PNGs' default display transform (raytrace/display.h)
  blender-data
  # render.json read by scripts/make_movie.sh; a single-node Slurm for scripts/slurm_render.sh's test
  jq slurm-wlm munge
  # the glTF export's tests: Khronos glTF validator (npm, below) and a headless Blender import
  # (its glTF importer needs numpy, which Blender only recommends)
  nodejs blender python3-numpy
)

# What scripts/demo.sh needs: the build (the tests' GoogleTest and Google Benchmark too, which
# the CMake configuration looks for), the Filmic config of the PNGs, and the movie's tools.
demo_packages=(
  build-essential cmake ninja-build pkg-config git
  libeigen3-dev libpugixml-dev libzip-dev zipcmp zipmerge ziptool libcli11-dev
  libtomlplusplus-dev nlohmann-json3-dev libtinygltf-dev libspdlog-dev libfmt-dev
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libopencolorio-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  ffmpeg fluidsynth fluid-soundfont-gm fonts-dejavu-core blender-data jq
)
if [ "$demo" = 1 ]; then packages=("${demo_packages[@]}"); fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${#missing[@]} packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

[ "$demo" = 1 ] && exit 0

# The Khronos glTF validator for tests/scene/gltf_validate.js, from the npm registry. Debian's
# nodejs needs its separate npm package; NodeSource's nodejs (on some images) brings npm itself,
# and Debian's npm would conflict with it, so npm is installed only when the command is missing.
if ! command -v npm >/dev/null; then
  "${sudo_cmd[@]}" apt-get update -q
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends npm
fi
if [ ! -d "$(npm root -g)/gltf-validator" ]; then
  "${sudo_cmd[@]}" npm install -g gltf-validator@2.0.0-dev.3.10
fi
