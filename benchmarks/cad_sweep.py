#!/usr/bin/python3
"""Robustness sweep on geometry no sample file has: random CAD solids built by gmsh's OpenCASCADE kernel
(boxes, cylinders, cones, spheres, tori, wedges; unions, through-holes, pockets, fillets and chamfers), each
meshed by `eikomesh mesh` with its defaults, internal and external (--side out --farfield box), then
`eikomesh check --surface` and OpenFOAM's checkMesh. Prints a Markdown table; exit 1 if any shape fails.

usage: benchmarks/cad_sweep.py [--count 20] [--seed 1] [--eikomesh build/eikomesh] [--work DIR]
                               [--sides in,out] [--extra "--layers 10"] [--only 3,7] [--size 0.3]
                               [--random-options] [--graded] [--quads] [--manifold MODULES_DIR [--neighbours|--lattices]]
                               [--wings] [--ducts] [--openscad EXAMPLES_DIR]

--manifold takes the solids from the Manifold CSG library instead (benchmarks/manifold_shapes.mjs; raw
boolean output with its slivers, n-gon cylinders, thin slabs, near-coplanar steps), with Node.js and
`npm install --prefix MODULES_DIR manifold-3d`; --neighbours adds to each a second body a thin gap away;
--lattices makes gyroid, Schwarz P/D sheets and metaballs by marching tetrahedra instead.

--wings takes random wings instead (benchmarks/wing_shapes.py: NACA sections on structured, stretched
CFD surface grids, sharp or blunt trailing edges, taper, sweep, twist, flat tips).

--ducts takes random ducts for internal flow instead (benchmarks/duct_shapes.py: pipes, square ducts, reducers,
elbows, T and Y branches, oblique end cuts, rods, baffles, balls and blocks inside), meshed inside only with
`--no-layers` on their inlet and outlets.

--random-options draws each run's layer count (1-20), growth (1.05-1.35), first height (default or
1e-4..5e-3 of the solid's ~2.5 diagonal), core size (inside) and farfield (box or sphere) from the seed, and
prints them in the operations column.

--openscad renders every .scad file under EXAMPLES_DIR (Debian's openscad: /usr/share/openscad/examples) to
STL with `openscad -o` and meshes those that are solids (--count and --seed are then unused; --only picks by
index in the sorted list); 2-D examples and those openscad cannot render are listed and not counted as failures.
"""
import argparse, json, os, random, shutil, subprocess, sys, tempfile, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(here)
sys.path.insert(0, here)
from public_models import checkmesh  # noqa: E402
sys.path.insert(0, os.path.join(root, "tests", "integration"))
from mesh_tools import msh22_to_obj  # noqa: E402


def primitive(rng, tag, centre, scale):
    """One OCC primitive near `centre`, of about `scale`, as a .geo statement."""
    x, y, z = (c + rng.uniform(-0.3, 0.3) * scale for c in centre)
    kind = rng.choice(["box", "cylinder", "cone", "sphere", "torus", "wedge"])
    s = lambda lo, hi: rng.uniform(lo, hi) * scale  # noqa: E731
    axis = rng.choice([(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 0), (0.3, 0.2, 1)])
    if kind == "box":
        a, b, c = s(0.3, 1.2), s(0.3, 1.2), s(0.3, 1.2)
        return "Box(%d) = {%g,%g,%g, %g,%g,%g};" % (tag, x - a / 2, y - b / 2, z - c / 2, a, b, c)
    if kind in ("cylinder", "cone"):
        L = s(0.6, 2.0)
        n = sum(v * v for v in axis) ** 0.5
        d = [v / n * L for v in axis]
        base = (x - d[0] / 2, y - d[1] / 2, z - d[2] / 2)
        if kind == "cylinder":
            return "Cylinder(%d) = {%g,%g,%g, %g,%g,%g, %g};" % ((tag,) + base + tuple(d) + (s(0.1, 0.4),))
        return "Cone(%d) = {%g,%g,%g, %g,%g,%g, %g,%g};" % ((tag,) + base + tuple(d) + (s(0.2, 0.5), s(0.0, 0.2)))
    if kind == "sphere":
        return "Sphere(%d) = {%g,%g,%g, %g};" % (tag, x, y, z, s(0.2, 0.6))
    if kind == "torus":
        R = s(0.3, 0.6)
        return "Torus(%d) = {%g,%g,%g, %g,%g};" % (tag, x, y, z, R, R * rng.uniform(0.2, 0.45))
    a, b, c = s(0.3, 1.0), s(0.3, 1.0), s(0.3, 1.0)
    return "Wedge(%d) = {%g,%g,%g, %g,%g,%g};" % (tag, x - a / 2, y - b / 2, z - c / 2, a, b, c)


def shape(seed, finishing=True, size=None, graded=False):
    """A random solid: a base box or cylinder, 2-4 boolean operations, sometimes a fillet or a chamfer.
    graded: the surface mesh refined towards a random point (size h0 + k r^2, h0 down to 0.003 of a shape
    ~2.5 across), as CFD surfaces are next to a feature of interest: triangles 20-80x apart in size."""
    rng = random.Random(seed)
    finish = rng.choice(["", "", "fillet", "chamfer"])
    finish = finish if finishing else ""  # drawn either way: the same solid without its finish
    lines = ['SetFactory("OpenCASCADE");']
    if rng.random() < 0.6:
        lines.append("Box(1) = {-1,-0.6,-0.5, 2,1.2,1};")
    else:
        lines.append("Cylinder(1) = {-1,0,0, 2,0,0, 0.6};")
    lines.append("cur() = {1};")
    ops = []
    for k in range(rng.randint(2, 4)):
        tag = 10 + k
        lines.append(primitive(rng, tag, (rng.uniform(-0.8, 0.8), rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3)),
                               rng.choice([0.5, 0.8, 1.0])))
        op = rng.choice(["BooleanUnion", "BooleanDifference", "BooleanDifference"])
        ops.append(op[7:].lower())
        lines.append("cur() = %s{ Volume{cur()}; Delete; }{ Volume{%d}; Delete; };" % (op, tag))
    if finish:
        r = rng.uniform(0.03, 0.08)
        lines.append("c() = Curve{:};")
        lines.append("pick() = {c(0), c(#c() / 2)};")
        if finish == "fillet":
            lines.append("cur() = Fillet{cur(0)}{pick()}{%g};" % r)
        else:
            lines.append("s() = Abs(Boundary{ Volume{cur(0)}; }); cur() = Chamfer{cur(0)}{pick()}{s()}{%g};" % r)
    h = rng.choice([0.06, 0.1, 0.15])
    lines.append("Mesh.CharacteristicLengthMax = %g;" % (size or h))
    if graded:  # its own generator: the solid of a seed is the same graded or not
        g = random.Random("graded %d" % seed)
        c = (g.uniform(-1, 1), g.uniform(-0.6, 0.6), g.uniform(-0.5, 0.5))
        lines.append('Field[1] = MathEval; Field[1].F = "Min(%g, %g + %g*((x-(%g))^2+(y-(%g))^2+(z-(%g))^2))";'
                     % (((size or h) * 2, g.uniform(0.003, 0.02), g.uniform(0.2, 1.0)) + c))
        lines.append("Background Field = 1;")
        lines.append("Mesh.MeshSizeExtendFromBoundary = 0; Mesh.MeshSizeFromPoints = 0;")
    else:
        lines.append("Mesh.MeshSizeFromCurvature = 12;")
    return "\n".join(lines) + "\n", ops + ([finish] if finish else [])


def random_options(rng, side):
    """Mesh options a user might pass, drawn per run (--random-options)."""
    o = ["--layers", str(rng.choice([1, 2, 3, 5, 8, 12, 20])), "--growth", "%.2f" % rng.uniform(1.05, 1.35)]
    if rng.random() < 0.5:
        o += ["--first-height", "%.2g" % (2.5 * 10 ** rng.uniform(-4, -2.3))]
    if side == "in" and rng.random() < 0.4:  # outside, a farfield at that size would be 10^8 tets
        o += ["--max-size", "%.2g" % rng.uniform(0.05, 0.4)]
    if side == "out":
        o += ["--farfield", rng.choice(["box", "sphere"])]
    return o


def run_case(a, name, stl, side_args):
    case = os.path.join(a.work, name)
    shutil.rmtree(case, ignore_errors=True)
    meshed = case + "_surface.stl"
    cmd = [a.eikomesh, "mesh", stl, "-o", case, "--json", "-q", "--fix-orientation", "--write-surface", meshed]
    t0 = time.time()
    try:
        p = subprocess.run(cmd + side_args + a.extra.split(), capture_output=True, text=True, timeout=a.timeout)
    except subprocess.TimeoutExpired:
        return None, "timed out", time.time() - t0
    with open(case + ".log", "w") as log:  # what the run said (its repairs), beside the case
        log.write(p.stderr)
    if p.returncode:
        err = [l for l in p.stderr.strip().splitlines() if "error" in l] or p.stderr.strip().splitlines() or [""]
        return None, "exit %d: %s" % (p.returncode, err[-1][:150]), time.time() - t0
    j = json.loads(p.stdout)
    chk = subprocess.run([a.eikomesh, "check", case, "--surface", meshed, "-q"], capture_output=True, text=True)
    verdict = "ok" if chk.returncode == 0 else "FAIL " + " ".join(
        l.strip() for l in chk.stdout.splitlines() if "FAIL" in l)[:100]
    return j, verdict, time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--count", type=int, default=20)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--eikomesh", default=os.path.join(root, "build", "eikomesh"))
    ap.add_argument("--gmsh", default=shutil.which("gmsh") or "gmsh")
    ap.add_argument("--work", default=None)
    ap.add_argument("--timeout", type=float, default=600)
    ap.add_argument("--sides", default="in,out")
    ap.add_argument("--extra", default="")
    ap.add_argument("--only", default="")
    ap.add_argument("--size", type=float, default=None, help="gmsh element size for every shape (coarse: slivers)")
    ap.add_argument("--random-options", action="store_true", help="draw layer and core options per run")
    ap.add_argument("--graded", action="store_true", help="surface mesh refined towards a random point per shape")
    ap.add_argument("--quads", action="store_true", help="gmsh's recombined (quad-dominant) surface, as OBJ")
    ap.add_argument("--manifold", default="", help="Manifold CSG solids; the directory holding node_modules/manifold-3d")
    ap.add_argument("--neighbours", action="store_true", help="with --manifold: a second body a thin gap away")
    ap.add_argument("--lattices", action="store_true", help="with --manifold: triply periodic sheets and metaballs")
    ap.add_argument("--wings", action="store_true", help="random NACA wings (benchmarks/wing_shapes.py)")
    ap.add_argument("--ducts", action="store_true", help="random ducts, inlet and outlets un-layered (benchmarks/duct_shapes.py)")
    ap.add_argument("--openscad", default="", help="render and mesh every .scad example under this directory")
    a = ap.parse_args()
    a.work = a.work or tempfile.mkdtemp(prefix="eiko_cad_")
    os.makedirs(a.work, exist_ok=True)
    only = {int(s) for s in a.only.split(",") if s}
    print("| shape | operations | side | triangles | cells | prisms / tets / pyramids | wall at full thickness "
          "| time s | eikomesh check | checkMesh |")
    print("|---|---|---|---:|---:|---|---:|---:|---|---|")
    bad = 0
    scads = sorted(os.path.join(d, f) for d, _, fs in os.walk(a.openscad) for f in fs
                   if f.endswith(".scad")) if a.openscad else []
    for i in range(len(scads) if a.openscad else a.count):
        seed = a.seed * 1000 + i
        if only and i not in only:
            continue
        g = os.path.join(a.work, "s%02d.geo" % i)
        stl = os.path.join(a.work, "s%02d.%s" % (i, "obj" if a.quads or a.manifold or a.wings else "stl"))
        if a.openscad:
            ops = [os.path.relpath(scads[i], a.openscad)]
            if os.path.exists(stl):
                os.remove(stl)
            try:  # from the example's folder: its include<> and import() paths are relative to it
                p = subprocess.run(["openscad", "-o", stl, scads[i]], capture_output=True, text=True, timeout=300,
                                   cwd=os.path.dirname(scads[i]))
            except subprocess.TimeoutExpired:
                p = subprocess.CompletedProcess([], 1, "", "render timed out")
            if p.returncode or not os.path.exists(stl) or os.path.getsize(stl) == 0:
                why = [l for l in p.stderr.splitlines() if "ERROR" in l or "WARNING" in l] or [" ".join(p.stderr.split())[-80:]]
                print("| s%02d | %s | | not a solid: %s | | | | | | |" % (i, ops[0], why[0][:80]))
                continue
        elif a.ducts:
            p = subprocess.run([sys.executable, os.path.join(here, "duct_shapes.py"), str(seed), stl, "--gmsh", a.gmsh],
                               capture_output=True, text=True)
            if p.returncode:
                print("| s%02d | | | gmsh failed: %s | | | | | | |" % (i, p.stderr.strip()[-80:]))
                continue
            ops, ends = p.stdout.strip().splitlines()
            ops = [ops]
        elif a.wings:
            p = subprocess.run([sys.executable, os.path.join(here, "wing_shapes.py"), str(seed), stl],
                               capture_output=True, text=True, check=True)
            ops = [p.stdout.strip()]
        elif a.manifold:
            p = subprocess.run(["node", os.path.join(here, "manifold_shapes.mjs"), str(seed), stl, a.manifold] +
                               (["neighbour"] if a.neighbours else ["lattice"] if a.lattices else []),
                               capture_output=True, text=True)
            if p.returncode:
                print("| s%02d | | | manifold failed: %s | | | | | | |" % (i, p.stderr.strip()[-80:]))
                continue
            ops = [p.stdout.strip()]
        generated = a.manifold or a.wings or a.openscad or a.ducts
        for finishing in (True, False) if not generated else ():  # a fillet OCC cannot make: the solid without it
            if os.path.exists(stl):
                os.remove(stl)
            geo, ops = shape(seed, finishing, a.size, a.graded)
            with open(g, "w") as o:
                o.write(geo + ("Mesh.RecombineAll = 1; Mesh.Algorithm = 6;\n" if a.quads else ""))
            out = stl[:-3] + "msh" if a.quads else stl
            p = subprocess.run([a.gmsh, "-2", g, "-format", "msh22" if a.quads else "stl", "-o", out],
                               capture_output=True, text=True)
            if p.returncode == 0 and os.path.exists(out) and "Error" not in p.stdout + p.stderr:
                if a.quads:
                    msh22_to_obj(out, stl)
                break
        else:
            if not generated:
                print("| s%02d | %s | | gmsh failed: %s | | | | | | |" % (i, " ".join(ops), p.stderr.strip()[-80:]))
                continue
        tris = sum(1 for l in open(stl) if l.lstrip().startswith("f " if stl.endswith(".obj") else "facet"))
        for side in a.sides.split(",") if not a.ducts else ["in"]:
            side_args = ["--side", "out", "--farfield", "box"] if side == "out" else []
            no_layers = ["--no-layers", ends] if a.ducts else []
            label = " ".join(ops)
            if a.random_options:
                side_args = (["--side", "out"] if side == "out" else []) + random_options(
                    random.Random("%d %s" % (seed, side)), side)
                label += " `" + " ".join(side_args) + "`"
            name = "s%02d_%s" % (i, side)
            j, verdict, dt = run_case(a, name, stl, side_args + no_layers)
            if j is None:
                bad += 1
                print("| s%02d | %s | %s | %d | %s | | | %.1f | | |" % (i, label, side, tris, verdict, dt),
                      flush=True)
                continue
            cm = checkmesh(os.path.join(a.work, name))
            bad += verdict != "ok" or cm != "Mesh OK"
            c = j["cells"]
            print("| s%02d | %s | %s | %d | %d | %d / %d / %d | %.1f %% | %.1f | %s | %s |" % (
                i, label, side, tris, c["total"], c["prism"], c["tet"], c["pyramid"],
                100 * j["layers"]["wall_faces_full_thickness"], dt, verdict, cm), flush=True)
    print("\n(work directory: %s)" % a.work, file=sys.stderr)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
