#!/usr/bin/env bash
# The README's first command: set up, build, and mesh the bundled ball-valve pipe (the paper's case):
# 5 prism layers on the walls (none on inlet/outlet), TetGen core, OpenFOAM + VTU output, HTML report.
# Output goes to ./ball_valve/ (override with EIKO_DEMO_OUT).
# SPDX-License-Identifier: AGPL-3.0-or-later
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$here/tools/setup.sh"
out="${EIKO_DEMO_OUT:-$PWD/ball_valve}"
mkdir -p "$out"
eiko="${EIKO_BUILD_DIR:-$here/build}/eikomesh"
"$eiko" info "$here/data/ball_valve.stl"
"$eiko" mesh "$here/data/ball_valve.stl" -o "$out/ball_valve.vtu" --layers 5 --growth 1.2 \
  --first-height 0.005 --no-layers inlet,outlet --report "$out/report.html" "$@"
"$eiko" mesh "$here/data/ball_valve.stl" -o "$out/case" -q --layers 5 --growth 1.2 \
  --first-height 0.005 --no-layers inlet,outlet "$@" > /dev/null
"$eiko" check "$out/ball_valve.vtu" --surface "$here/data/ball_valve.stl"
echo "eikomesh demo: wrote $out/ball_valve.vtu (ParaView), $out/case/constant/polyMesh (OpenFOAM), $out/report.html" >&2
