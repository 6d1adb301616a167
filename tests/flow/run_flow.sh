#!/usr/bin/env bash
# eikomesh — steady laminar water flow through the ball valve on a given mesh, with assertions
# (issue #6): the solve converges (initial residuals p < 1e-4, U < 1e-5, fvSolution's
# residualControl), inlet and outlet volume flux agree within 1%, and the axial velocity is negative
# somewhere downstream of the ball (recirculation, as the paper found).
#
#   tests/flow/run_flow.sh MESH
#     MESH: an OpenFOAM case directory (with constant/polyMesh), a polyMesh directory, a Gmsh .msh
#           (converted by gmshToFoam; a stand-in for debugging the case only), or a surface .stl, which
#           is meshed by `eikomesh mesh` (binary: $EIKOMESH, else eikomesh on PATH; extra arguments in
#           $EIKO_MESH_ARGS, default "--layers 3 --no-layers inlet,outlet").
#   Environment: EIKO_FLOW_WORK (keep the case there; default a temporary directory, removed on
#           success), EIKO_FLOW_SCALE (mesh unit in metres, default 0.0254: the mesh is in inches),
#           EIKO_FLOW_MAXITER (iteration cap, default 3000).
# Fluid: water, nu = 1e-6 m^2/s; inlet 0.5 in/s = 0.0127 m/s uniform along +z; outlet p = 0; walls
# no-slip. Re = U D / nu = 0.0127 * 0.0254 / 1e-6 = 323 (laminar). Exit 0 when every assertion holds.
# SPDX-License-Identifier: AGPL-3.0-or-later
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
[[ $# -eq 1 ]] || { sed -n '2,17p' "${BASH_SOURCE[0]}" >&2; exit 2; }
mesh="$(realpath "$1")"
[[ -e "$mesh" ]] || { echo "run_flow.sh: $1: no such file or directory" >&2; exit 2; }
scale="${EIKO_FLOW_SCALE:-0.0254}"
maxiter="${EIKO_FLOW_MAXITER:-3000}"
PY=python3
/usr/bin/python3 -c '' 2>/dev/null && PY=/usr/bin/python3

# OpenFOAM environment: Debian's openfoam puts the tools in /usr/bin; otherwise source a bashrc
# (inside a function, so it does not see this script's arguments; it is not set -u clean).
foam_env() { local rc="$1"; shift; set +eu; . "$rc" > /dev/null 2>&1; set -eu; }
if ! command -v simpleFoam >/dev/null || [[ -z "${WM_PROJECT_DIR:-}" ]]; then
  for rc in /usr/lib/openfoam/openfoam*/etc/bashrc /opt/openfoam*/etc/bashrc /usr/share/openfoam/etc/bashrc; do
    if [[ -f "$rc" ]]; then foam_env "$rc"; break; fi
  done
fi
if ! command -v simpleFoam >/dev/null; then
  echo "run_flow.sh: OpenFOAM not found (apt-get install openfoam)" >&2
  [[ "${CI:-}" == true ]] && exit 1
  exit 77
fi

if [[ -n "${EIKO_FLOW_WORK:-}" ]]; then
  work="$EIKO_FLOW_WORK"; rm -rf "$work"; mkdir -p "$work"
else
  work="$(mktemp -d /tmp/eiko_flow.XXXXXX)"
fi
fail() { echo "run_flow.sh: FAIL: $*  (case kept in $work)" >&2; exit 1; }
case_="$work/case"
cp -r "$here/case" "$case_"
mkdir -p "$case_/constant"

# --- 1. the mesh -----------------------------------------------------------------------------------
if [[ -d "$mesh/constant/polyMesh" ]]; then
  cp -r "$mesh/constant/polyMesh" "$case_/constant/"
elif [[ -d "$mesh" && "$(basename "$mesh")" == polyMesh ]]; then
  cp -r "$mesh" "$case_/constant/"
elif [[ "$mesh" == *.msh ]]; then
  echo "run_flow.sh: gmsh mesh $mesh (stand-in for debugging the case, not the eikomesh test)" >&2
  gmsh -0 -format msh22 "$mesh" -o "$work/mesh22.msh" > "$work/gmsh.log" 2>&1 || fail "gmsh could not read $mesh"
  gmshToFoam -case "$case_" "$work/mesh22.msh" > "$work/gmshToFoam.log" 2>&1 || fail "gmshToFoam (see $work/gmshToFoam.log)"
elif [[ "$mesh" == *.stl ]]; then
  eiko="${EIKOMESH:-$(command -v eikomesh || true)}"
  [[ -x "$eiko" ]] || fail "a surface needs the eikomesh binary: set EIKOMESH"
  # shellcheck disable=SC2086
  "$eiko" mesh "$mesh" -o "$work/eikomesh" --format foam ${EIKO_MESH_ARGS:---layers 3 --no-layers inlet,outlet} \
     --report "$work/report.html" > "$work/eikomesh.log" 2>&1 || { cat "$work/eikomesh.log" >&2; fail "eikomesh mesh failed"; }
  cp -r "$work/eikomesh/constant/polyMesh" "$case_/constant/"
else
  fail "$mesh: expected a case directory, a polyMesh directory, a .msh or an .stl"
fi
cd "$case_"
for p in inlet outlet wall; do
  grep -q "^[[:space:]]*$p\$" constant/polyMesh/boundary || fail "the mesh has no patch '$p' (patches named by the STL solids)"
done
# the wall patch must be of type wall (gmshToFoam writes every patch as type patch)
$PY - constant/polyMesh/boundary <<'PYEOF'
import re, sys
p = sys.argv[1]; s = open(p).read()
m = re.search(r'(\n\s*wall\s*\n\s*\{)(.*?)(\})', s, re.S)
body = re.sub(r'\btype\s+\w+;', 'type            wall;', m.group(2))
body = re.sub(r'\s*physicalType\s+\w+;', '', body)
open(p, 'w').write(s[:m.start(2)] + body + s[m.end(2):])
PYEOF
transformPoints -scale "($scale $scale $scale)" > "$work/transformPoints.log" 2>&1 || fail "transformPoints"
checkMesh > "$work/checkMesh.log" 2>&1 || true
cells=$(awk '/^ *cells:/{print $2; exit}' "$work/checkMesh.log")
echo "run_flow.sh: mesh: $cells cells; checkMesh: $(grep -E 'Mesh OK|Failed [0-9]+ mesh checks' "$work/checkMesh.log" | head -1 | xargs)"

# --- 2. solve ---------------------------------------------------------------------------------------
sed -i "s/^endTime .*/endTime         $maxiter;/; s/^writeInterval .*/writeInterval   $maxiter;/" system/controlDict
t0=$(date +%s)
simpleFoam > "$work/simpleFoam.log" 2>&1 || fail "simpleFoam failed (see $work/simpleFoam.log)"
secs=$(( $(date +%s) - t0 ))
iters=$(grep -c '^Time = ' "$work/simpleFoam.log" || true)
converged=$(grep -c 'SIMPLE solution converged' "$work/simpleFoam.log" || true)
last=$(ls -d [0-9]* | sort -g | tail -1)
[[ "$last" != 0 ]] || fail "no time step written"
postProcess -func writeCellCentres -time "$last" > "$work/postProcess.log" 2>&1 || fail "postProcess writeCellCentres"

# --- 3. assertions --------------------------------------------------------------------------------
$PY - "$work/simpleFoam.log" "$last" "$scale" "$iters" "$converged" "$secs" <<'PYEOF' || fail "assertions"
import re, sys
log, last, scale, iters, converged, secs = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
ok = True
def check(cond, msg):
    global ok
    print(('  ok    ' if cond else '  FAIL  ') + msg)
    ok &= bool(cond)

# residuals: the first (initial) residual of each equation in the last iteration
text = open(log).read()
lastit = text[text.rfind('\nTime = '):]
res = {}
for f, r in re.findall(r'Solving for (\w+), Initial residual = ([0-9.eE+-]+)', lastit):
    res.setdefault(f, float(r))
tol = {'p': 1e-4, 'Ux': 1e-5, 'Uy': 1e-5, 'Uz': 1e-5}
print('run_flow.sh: %d iterations in %d s; SIMPLE converged: %s' % (iters, secs, 'yes' if converged else 'no'))
check(converged and all(res.get(k, 1) < v for k, v in tol.items()),
      'residuals: ' + ', '.join('%s %.2e (< %.0e)' % (k, res.get(k, float('nan')), v) for k, v in tol.items()))

def last_value(path):
    rows = [l.split() for l in open(path) if l.strip() and not l.startswith('#')]
    return float(rows[-1][1])
import glob
qin = last_value(glob.glob('postProcessing/inletFlux/*/surfaceFieldValue.dat')[0])
qout = last_value(glob.glob('postProcessing/outletFlux/*/surfaceFieldValue.dat')[0])
imb = abs(qin + qout) / abs(qin)
in3 = 1 / 0.0254 ** 3
check(imb < 0.01, 'flux balance: inlet %.6e m^3/s (%.5f in^3/s), outlet %.6e m^3/s, imbalance %.3e (< 1%%)'
      % (qin, qin * in3, qout, imb))
# inlet flux / inlet velocity = the (polygonal) inlet area; a round 1 in pipe has pi/4 = 0.785 in^2
print('        inlet area from the flux: %.4f in^2 (pi/4 = 0.7854 in^2 for the round pipe)' % (abs(qin) / 0.0127 / 0.0254 ** 2))

def read_vectors(path):
    s = open(path).read()
    m = re.search(r'internalField\s+nonuniform\s+List<vector>\s*(\d+)\s*\(', s)
    n = int(m.group(1))
    body = s[m.end():]
    v = re.findall(r'\(([^()]*)\)', body[:body.find('\n)')])
    assert len(v) == n, (path, len(v), n)
    return [tuple(map(float, t.split())) for t in v]
U = read_vectors(last + '/U')
C = read_vectors(last + '/C')
# downstream of the ball: beyond the ball/pipe junction z = sqrt(0.8^2 - 0.5^2) in (ball D 1.6 in,
# pipe D 1 in; data/ball_valve.geo). Recirculation length: furthest reversed cell beyond it.
zj = (0.8 ** 2 - 0.5 ** 2) ** 0.5 * 0.0254  # metres
down = [(c, u) for c, u in zip(C, U) if c[2] > zj]
rev = [(c, u) for c, u in down if u[2] < 0]
umin = min(u[2] for c, u in down) if down else float('nan')
umax = max((u[0] ** 2 + u[1] ** 2 + u[2] ** 2) ** 0.5 for u in U)
if rev:
    zmax = max(c[2] for c, u in rev)
    L = zmax - zj
    rl = 'reversed flow from z = %.3f in to z = %.3f in: recirculation length %.3f in = %.2f D' % (zj / 0.0254, zmax / 0.0254, L / 0.0254, L / 0.0254)
else:
    rl = 'no reversed flow'
check(len(rev) > 0, 'recirculation behind the ball: %d of %d downstream cells with Uz < 0 (min Uz %.3e m/s = %.3f x inlet); %s'
      % (len(rev), len(down), umin, umin / 0.0127, rl))
print('        max |U| %.4e m/s = %.2f x inlet velocity' % (umax, umax / 0.0127))
sys.exit(0 if ok else 1)
PYEOF
echo "run_flow.sh: PASS" >&2
[[ -n "${EIKO_FLOW_WORK:-}" ]] || rm -rf "$work"
