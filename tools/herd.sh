#!/usr/bin/env bash
# Herd's one entry point: installs what is missing (Debian 12), builds when sources changed, runs herd.
#   tools/herd.sh <subcommand> [args]   run build/release/tools/herd <subcommand> [args]
#   tools/herd.sh test [ctest args]     build and run the whole suite with ctest
#   tools/herd.sh train [args]          the main job: herd train, --task exp_a_flat (LP-ACRL on experiment A)
#                                       unless a task or config is given
# Environment: HERD_BUILD_DIR (default build/release), HERD_CMAKE_ARGS (extra configure flags).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${HERD_BUILD_DIR:-$root/build/release}"

# Debian packages the build, the tests (clang-14 and libFuzzer: tests/fuzz/), the plots and the videos
# (EGL on Mesa's llvmpipe, ffmpeg) need
packages=(build-essential cmake ninja-build pkg-config git
  libeigen3-dev libfcl-dev libccd-dev liburdfdom-dev liburdfdom-headers-dev libconsole-bridge-dev
  libsundials-dev libmujoco-dev libqhull-dev libgtest-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libfmt-dev libpng-dev libdnnl-dev libopenmpi-dev openmpi-bin python3-matplotlib
  libegl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg
  libprotobuf-dev protobuf-compiler libboost-dev libonnx-dev nodejs npm
  clang-14 libfuzzer-14-dev)

install_missing() {
  local missing=()
  for p in "${packages[@]}"; do
    # node and npm from another source count (NodeSource's nodejs provides npm and conflicts with Debian's)
    case "$p" in nodejs) command -v node >/dev/null 2>&1 && continue ;; npm) command -v npm >/dev/null 2>&1 && continue ;; esac
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "herd.sh: installing ${missing[*]}" >&2
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  # --no-install-recommends: SUNDIALS alone would otherwise pull in far more than ~140 packages
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
}

build_herd() {
  if [ ! -f "$build/build.ninja" ]; then
    # shellcheck disable=SC2086
    cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release ${HERD_CMAKE_ARGS:-} >&2
  fi
  cmake --build "$build" --parallel "$(nproc)" >&2
}

cmd="${1:-}"
if [ -z "$cmd" ]; then
  echo "usage: tools/herd.sh <subcommand> [args] | tools/herd.sh test [ctest args]" >&2
  exit 2
fi
shift

install_missing
build_herd

case "$cmd" in
  test)
    cd "$build"
    exec ctest --output-on-failure --parallel "$(nproc)" --timeout 1800 "$@"
    ;;
  train)
    # the main job: with neither --task nor --config, LP-ACRL on experiment A (flat, 8 speed tasks)
    case " $* " in
      *" --task"*|*" --config"*) exec "$build/tools/herd" train "$@" ;;
      *) exec "$build/tools/herd" train --task exp_a_flat "$@" ;;
    esac
    ;;
  *)
    exec "$build/tools/herd" "$cmd" "$@"
    ;;
esac
