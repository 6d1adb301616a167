#!/bin/sh
# eikomesh — regenerate the ball-valve surface: data/make_ball_valve.sh [MESH_SIZE_IN] [OUT.stl]
# SPDX-License-Identifier: AGPL-3.0-or-later
# Default size 0.22 in gives data/ball_valve.stl (the paper's scale); 0.05 gives ~28k triangles.
# Needs gmsh (Debian package gmsh, 4.x with OpenCASCADE) and python3.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
h=${1:-0.22}
out=${2:-$here/ball_valve.stl}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
gmsh -2 -format msh22 -setnumber h "$h" "$here/ball_valve.geo" -o "$tmp/ball_valve.msh" > "$tmp/gmsh.log" 2>&1 \
  || { cat "$tmp/gmsh.log" >&2; exit 1; }
python3 "$here/msh2stl.py" "$tmp/ball_valve.msh" "$out"
# self-intersection check (needs numpy + scipy; Debian's /usr/bin/python3 has them)
for py in python3 /usr/bin/python3; do
  if "$py" -c "import numpy, scipy" 2>/dev/null; then
    "$py" "$here/check_selfint.py" "$out" || { echo "make_ball_valve.sh: $out self-intersects" >&2; exit 1; }
    exit 0
  fi
done
echo "make_ball_valve.sh: numpy/scipy not found, self-intersection check skipped" >&2
