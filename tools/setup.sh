#!/usr/bin/env bash
# eikomesh set-up: installs the Debian 12 packages eikomesh needs (only those missing), then configures and
# builds into build/ (Release). Idempotent: a second run only rebuilds what changed.
#   tools/setup.sh            build dependencies only
#   tools/setup.sh --test     also the test tools (OpenFOAM, meshio, VTK, gmsh, clang for fuzzing)
# SPDX-License-Identifier: AGPL-3.0-or-later
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${EIKO_BUILD_DIR:-$here/build}"

pkgs=(build-essential cmake ninja-build pkg-config
      libopenvdb-dev libboost-iostreams-dev libtbb-dev libtet1.5-dev libeigen3-dev
      libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev nlohmann-json3-dev libcgns-dev libcgal-dev)
if [[ "${1:-}" == "--test" ]]; then
  pkgs+=(openfoam python3 python3-numpy python3-scipy python3-meshio python3-vtk9 python3-matplotlib gmsh clang
         libclang-rt-14-dev libopenvdb-tools cgns-convert)
fi

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "eikomesh setup: installing ${missing[*]}" >&2
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q >&2
  $sudo apt-get install -y -q "${missing[@]}" >&2
fi

cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" -j"$(nproc)" >&2
