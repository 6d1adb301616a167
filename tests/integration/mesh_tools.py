#!/usr/bin/python3
# Integration checks of eikomesh's volume meshes with the real tools: OpenFOAM checkMesh (on our
# polyMesh, and on gmshToFoam's conversion of our .msh 2.2), meshio and gmsh reading our files back
# with the same cell counts, and `eikomesh check` agreeing / failing on meshes broken on purpose
# (and reading the .cgns that `eikomesh mesh` wrote).
#
#   mesh_tools.py MODE --eikomesh BIN --core-fill BIN --data DIR --work DIR
#   MODE: foam-core | foam-layers | foam-external | foam-gmsh | foam-cad | meshio | gmsh | check-cli
#
# Exit 0 pass, 1 fail, 77 skip (a tool or the sample data is missing; a failure when CI=true).
# SPDX-License-Identifier: AGPL-3.0-or-later
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys

SKIP = 77
TEST_DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")  # small fixtures in the repo
FOAM_BASHRC = ["/usr/share/openfoam/etc/bashrc", "/usr/lib/openfoam/openfoam/etc/bashrc"]


def skip(why):
    if os.environ.get("CI") == "true":
        print("FAIL (CI must have it): " + why)
        sys.exit(1)
    print("SKIP: " + why)
    sys.exit(SKIP)


def run(cmd, ok=(0,), **kw):
    print("+ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)
    if p.returncode not in ok:
        print(p.stdout[-4000:])
        raise SystemExit("FAIL: exit %d from %s" % (p.returncode, cmd[0]))
    return p


def foam(cmd, case):
    """Runs an OpenFOAM utility with the environment from its etc/bashrc."""
    rc = next((b for b in FOAM_BASHRC if os.path.exists(b)), None)
    if rc is None and shutil.which(cmd[0]) is None:
        skip("OpenFOAM not installed (Debian package openfoam)")
    src = "source %s >/dev/null 2>&1; " % rc if rc else ""
    line = src + " ".join(cmd) + " -case '%s'" % case
    p = subprocess.run(["bash", "-c", line], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    return p.returncode, p.stdout


def check_mesh(case, label):
    rc, out = foam(["checkMesh"], case)
    cells = re.search(r"^\s+cells:\s+(\d+)", out, re.M)
    verdict = "Mesh OK" if re.search(r"^Mesh OK\.", out, re.M) else "FAILED"
    print("checkMesh %-28s cells %-8s %s" % (label, cells.group(1) if cells else "?", verdict), flush=True)
    if verdict != "Mesh OK" or rc != 0:
        print(out[-5000:])
        return False
    return True


def icosphere(path, levels=3, r=1.0):
    """An outward icosphere as OFF (pure python, no numpy)."""
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
         (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
         (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    norm = lambda p: tuple(c / math.sqrt(sum(x * x for x in p)) for c in p)
    v = [norm(p) for p in v]
    for _ in range(levels):
        mid = {}

        def m(a, b):
            k = (min(a, b), max(a, b))
            if k not in mid:
                v.append(norm(tuple((v[a][i] + v[b][i]) / 2 for i in range(3))))
                mid[k] = len(v) - 1
            return mid[k]
        g = []
        for a, b, c in f:
            ab, bc, ca = m(a, b), m(b, c), m(c, a)
            g += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = g
    with open(path, "w") as o:
        o.write("OFF\n%d %d 0\n" % (len(v), len(f)))
        for p in v:
            o.write("%.17g %.17g %.17g\n" % tuple(r * c for c in p))
        for a, b, c in f:
            o.write("3 %d %d %d\n" % (a, b, c))


def model(args, name):
    p = os.path.join(args.data, name)
    if not os.path.exists(p):
        skip("sample geometry not found: " + p)
    return p


# public_models.py --transform 181's map of cheese.off: rotation, per-axis scale, shift (x -> Q (S x) + T).
CHEESE_181 = ([[-0.12506145203550711, -0.5959511040327959, 0.7932224875889881],
               [0.5361111996971183, -0.7133207295631137, -0.4513959662368108],
               [0.8348319679876228, 0.36880322446751845, 0.4087049875500346]],
              [0.3373418759773774, 2.373300124575239, 1.120531734292835],
              [-0.14072497076893525, -0.1307234879412899, -0.03790556725338609])


def affine_off(src, dst, qst):
    """The OFF surface src mapped by x -> Q (S x) + T, written to dst at full precision."""
    q, sc, t = qst
    w = open(src).read().split()
    nv, nf = int(w[1]), int(w[2])
    with open(dst, "w") as o:
        o.write("OFF\n%d %d 0\n" % (nv, nf))
        for k in range(nv):
            x = [float(w[4 + 3 * k + i]) * sc[i] for i in range(3)]
            o.write("%r %r %r\n" % tuple(sum(q[r][c] * x[c] for c in range(3)) + t[r] for r in range(3)))
        i = 4 + 3 * nv
        for _ in range(nf):
            n = int(w[i])
            o.write(" ".join(w[i:i + n + 1]) + "\n")
            i += n + 1


def public_models_map(seed, name, src, dst):
    """The surface src mapped to dst as `public_models.py --transform SEED` maps model `name` (its own code)."""
    try:
        import meshio  # noqa: F401 (transformed() reads and writes with it)
    except ImportError:
        skip("python3-meshio not installed")
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "benchmarks"))
    import random
    from public_models import transformed
    transformed(random.Random("%d %s" % (seed, name)), src, dst)


def extruded(args, out, fmt, external=False):
    """Prisms + tets without the layers stage: core_fill --extrude on an icosphere."""
    sphere = os.path.join(args.work, "sphere_l2.off")
    if not os.path.exists(sphere):
        icosphere(sphere, levels=2)
    cmd = [args.core_fill, sphere, out, "--format", fmt, "--extrude", "0.02,0.045,0.075", "--json"]
    if external:
        cmd += ["--farfield", "box", "--padding", "1"]
    p = run(cmd)
    j = json.loads(p.stdout[p.stdout.index("{"):])
    return {"cells": {"prism": j["prisms"], "tet": j["tets"], "total": j["cells"]}, "points": j["points"]}


def mesh_json(args, surface, out, *extra):
    p = run([args.eikomesh, "mesh", surface, "-o", out, "--json", "-q"] + list(extra))
    return json.loads(p.stdout[p.stdout.index("{"):])


# Models with sharp features (see ../shared/data/README.md); small enough for the suite.
SHARP = ["fichera_netgen.stl", "cube-meshed.off", "lshape3d_netgen.stl", "joint.off"]


def foam_core(args):
    ok = True
    sphere = os.path.join(args.work, "sphere.off")
    icosphere(sphere)
    case = os.path.join(args.work, "core_sphere")
    run([args.core_fill, sphere, case])
    ok &= check_mesh(case, "sphere (tets only)")
    case = os.path.join(args.work, "core_sphere_box")
    run([args.core_fill, sphere, case, "--farfield", "box", "--padding", "2"])
    ok &= check_mesh(case, "sphere in box (tets only)")
    for name in SHARP:
        case = os.path.join(args.work, "core_" + name.split(".")[0])
        run([args.core_fill, model(args, name), case])
        ok &= check_mesh(case, name + " (tets only)")
    return ok


def foam_layers(args):
    ok = True
    sphere = os.path.join(args.work, "sphere.off")
    icosphere(sphere)
    case = os.path.join(args.work, "layers_sphere")
    j = mesh_json(args, sphere, case, "--layers", "4")
    ok &= j["cells"]["prism"] > 0 and check_mesh(case, "sphere, 4 layers")
    # A first layer of 5e-5 on its edges of ~0.15 (an explicit --first-height under 1/1000 of the triangles):
    # 192 prisms past checkMesh's aspect ratio 1000 (worst 1645) unless the wall edges are split first.
    case = os.path.join(args.work, "layers_sphere_thin_first")
    p = run([args.eikomesh, "mesh", sphere, "-o", case, "--layers", "2", "--first-height", "5e-5", "--json"])
    said = [l for l in p.stdout.splitlines() if "wall edges longer than 1000 first layers" in l]
    print("sphere, first height 5e-5: " + (re.search(r"\d+ -> \d+ faces", said[0]).group(0) if said else "NOT split"))
    ok &= bool(said) and check_mesh(case, "sphere, first height 5e-5 on edges ~0.15")
    ok &= run([args.eikomesh, "check", case, "--surface", sphere, "-q"], ok=(0, 3)).returncode == 0
    for name in SHARP[:3]:
        case = os.path.join(args.work, "layers_" + name.split(".")[0])
        j = mesh_json(args, model(args, name), case, "--layers", "3")
        ok &= j["cells"]["prism"] > 0 and check_mesh(case, name + ", 3 layers")
    # lever.stl: a 0.0025 step on a 217-long part makes needle cells checkMesh rejects (aspect ratio
    # 2265) whatever the core does; --defeature collapses it (surface/Defeature.h), with the default
    # remeshing of sliver surfaces turned off to test the collapses alone.
    case = os.path.join(args.work, "layers_lever_defeatured")
    j = mesh_json(args, model(args, "lever.stl"), case, "--remesh", "off", "--defeature", "0.05")
    ok &= j["cells"]["prism"] > 0 and check_mesh(case, "lever.stl, --remesh off --defeature 0.05")
    # Surfaces no cell can fix, repaired by default (--remesh needed): NACA0012.obj and lever.stl have
    # sliver triangles (1 long and 3e-6 wide; a 0.0025 step on a 217-long part) and are remeshed first
    # (surface/Remesh.h); cheese.off's 1.3e-4 bevels leave needle cells, so it is meshed again remeshed,
    # then with the bevels' strips collapsed (surface/Defeature.h). The mesh's boundary is the surface
    # written by --write-surface, which `eikomesh check` compares. lever.stl outside with 10 layers keeps,
    # remeshed, a cap 0.41 long and 0.001 wide on a flat face: its prism's base face has checkMesh skewness
    # 4.42, and the cap is collapsed in a third attempt.
    for name, extra in (("NACA0012.obj", []), ("lever.stl", []), ("cheese.off", []),
                        ("lever.stl", ["--layers", "10", "--side", "out", "--farfield", "box"])):
        case = os.path.join(args.work, "layers_remeshed_" + name.split(".")[0] + ("_" + extra[-1] if extra else ""))
        meshed = case + "_surface.stl"
        j = mesh_json(args, model(args, name), case, *extra, "--write-surface", meshed)
        ok &= j["cells"]["prism"] > 0 and check_mesh(case, name + ", " + (" ".join(extra) or "defaults"))
        p = run([args.eikomesh, "check", case, "--surface", meshed, "-q"], ok=(0, 3))
        print("eikomesh check %s against the remeshed surface: exit %d" % (name, p.returncode))
        ok &= p.returncode == 0
    # cheese.off rotated, stretched 0.34 x 2.37 x 1.12 and shifted (public_models.py --transform 181): CGAL's
    # remesher left three flat caps along creases (aspect 9.7e14), on which the layers stage refused to grow
    # ("degenerate wall face", exit 1); the remesher's caps are flipped now (surface/Remesh.h).
    src = model(args, "cheese.off")
    stretched = os.path.join(args.work, "cheese_stretched.off")
    affine_off(src, stretched, CHEESE_181)
    case = os.path.join(args.work, "layers_cheese_stretched")
    meshed = case + "_surface.stl"
    p = run([args.eikomesh, "mesh", stretched, "-o", case, "--layers", "3", "--json", "--write-surface", meshed])
    print("cheese stretched: " + "; ".join(l for l in p.stdout.splitlines() if "--remesh" in l and "faces" in l))
    ok &= check_mesh(case, "cheese.off stretched 0.34 x 2.37 x 1.12")
    ok &= run([args.eikomesh, "check", case, "--surface", meshed, "-q"], ok=(0, 3)).returncode == 0
    # double-torus-example.off (libcgal-demo, tests/data): quads and pentagons with reflex corners. Read as a fan,
    # a pentagon folded over itself and a quad's hexahedra had a negative Jacobian: the layers failed, the mesh
    # was made from the surface remeshed, and that mesh kept two core needles (aspect ratio 5740). Now the
    # polygons are ear-clipped and non-convex quads split (surface/Polygon.h): meshed as given.
    torus = os.path.join(TEST_DATA, "double-torus-example.off")
    case = os.path.join(args.work, "layers_double_torus")
    p = run([args.eikomesh, "mesh", torus, "-o", case, "--json"])
    remeshed = [l for l in p.stdout.splitlines() if "--remesh" in l or "--defeature" in l]
    print("double torus: " + ("; ".join(remeshed) if remeshed else "meshed as given"))
    ok &= not remeshed and check_mesh(case, "double-torus-example.off as given")
    # The folded fan as triangles in the file: the layers fail on the fold, the surface is remeshed, and the
    # mesh of the remeshed surface goes through the checkMesh repairs too (its needles: defeatured).
    w = open(torus).read().split()
    nv, nf = int(w[1]), int(w[2])
    faces, i = [], 4 + 3 * nv
    for _ in range(nf):
        n = int(w[i])
        v = w[i + 1:i + 1 + n]
        faces += [[v[0], v[k], v[k + 1]] for k in range(1, n - 1)] if n == 5 else [v]
        i += n + 1
    fan = os.path.join(args.work, "double_torus_fan.off")
    with open(fan, "w") as o:
        o.write("OFF\n%d %d 0\n" % (nv, len(faces)))
        o.write("".join(" ".join(w[4 + 3 * k:7 + 3 * k]) + "\n" for k in range(nv)))
        o.write("".join("%d %s\n" % (len(f), " ".join(f)) for f in faces))
    case = os.path.join(args.work, "layers_double_torus_fan")
    meshed = case + "_surface.stl"
    p = run([args.eikomesh, "mesh", fan, "-o", case, "--json", "--write-surface", meshed])
    repaired = any("--defeature" in l and "collapsed" in l for l in p.stdout.splitlines())
    print("double torus, folded fan: " + ("remeshed, then defeatured" if repaired else "NOT repaired after the remesh"))
    ok &= repaired and check_mesh(case, "double torus with a folded fan (remeshed, then defeatured)")
    ok &= run([args.eikomesh, "check", case, "--surface", meshed, "-q"], ok=(0, 3)).returncode == 0
    # Raw CSG (Manifold, tests/data): wall triangles ~1 across under layers 0.033 thick, held down at thin spots.
    # csg_refine_box.obj: their edges are split where the layers thin out and the layers grown again
    # (src/pipeline/MeshPipeline.cpp, refineWhereLayersThin): more of the thickness on exactly the input's geometry.
    # Since session 31 the defaults split its edges (up to 2.3) to the core's size first and the layers do not
    # thin out: --max-size 10 keeps the rung these two fixtures are for.
    csg = os.path.join(TEST_DATA, "csg_refine_box.obj")
    case = os.path.join(args.work, "layers_csg_refine_box")
    p = run([args.eikomesh, "mesh", csg, "-o", case, "--json", "--max-size", "10"])
    said = [l for l in p.stdout.splitlines() if "refined where" in l]
    m = re.search(r"thickness reached ([0-9.]+)% -> ([0-9.]+)%", said[0]) if said else None
    print("CSG refine box: " + (re.search(r"\d+ edges split.*", said[0]).group(0) if said else "NOT refined"))
    ok &= bool(m) and float(m.group(2)) > float(m.group(1)) + 5
    ok &= not any("remeshed" in l for l in p.stdout.splitlines())
    ok &= check_mesh(case, "raw CSG, the surface refined where the layers thin")
    ok &= run([args.eikomesh, "check", case, "--surface", csg, "-q"], ok=(0, 3)).returncode == 0  # the input's geometry
    # csg_step_box.obj: its triangles up to 551 : 1, the prisms on them invalid at any height, refined it reaches
    # 66 % of the thickness: meshed again from the surface remeshed at the layers' scale (4 T), over 85 %. Its
    # creases are all kept (an 8-gon), so the boundary is still the input's.
    csg = os.path.join(TEST_DATA, "csg_step_box.obj")
    case = os.path.join(args.work, "layers_csg_step_box")
    p = run([args.eikomesh, "mesh", csg, "-o", case, "--json", "--max-size", "10"])
    out = p.stdout
    j = json.loads(out[out.rindex("\n{") + 1:] if "\n{" in out else out[out.index("{"):])
    reached = j["layers"]["thickness_reached"]
    said = [l for l in out.splitlines() if "meshing again from the surface remeshed at edge length" in l]
    print("CSG step box: %s; thickness reached %.1f %%" % ("remeshed at the layers' scale" if said else "NOT remeshed", 100 * reached))
    ok &= bool(said) and reached > 0.85
    ok &= check_mesh(case, "raw CSG of sliver walls, remeshed at the layers' scale")
    ok &= run([args.eikomesh, "check", case, "--surface", csg, "-q"], ok=(0, 3)).returncode == 0
    # A step's strip the remeshing leaves as slivers (tests/data/csg_strip_box.obj): a prism on one had its
    # OpenFOAM centre outside a side face, "Error in face pyramids" in checkMesh with every corner Jacobian
    # positive. The mesh stage computes checkMesh's face pyramids and collapses the strip.
    csg = os.path.join(TEST_DATA, "csg_strip_box.obj")
    case = os.path.join(args.work, "layers_csg_strip_box")
    p = run([args.eikomesh, "mesh", csg, "-o", case, "--json", "--layers", "1", "--growth", "1.32", "--first-height",
             "0.0065", "--max-size", "0.2"])
    print("CSG strip box: " + ("; ".join(l[:120] for l in p.stdout.splitlines() if "pyramids" in l) or "no pyramid repair"))
    ok &= check_mesh(case, "raw CSG with a step's strip, 1 layer")
    def repaired(fixture, options, said, told, label):
        """Meshes tests/data/FIXTURE with OPTIONS: the repair whose log line holds SAID ran, checkMesh passes."""
        case = os.path.join(args.work, "layers_" + fixture[:-4])
        p = run([args.eikomesh, "mesh", os.path.join(TEST_DATA, fixture), "-o", case, "--fix-orientation"] + options)
        ran = any(said in l for l in p.stdout.splitlines())
        print(told + ": " + ("repaired as expected" if ran else "NOT repaired as expected (no \"%s\")" % said))
        return ran and check_mesh(case, label)

    # A strip 1.4e-5 wide that TetGen cannot mesh once remeshed and defeatured (it asserts in
    # add_steinerpt_in_segment on every try): the last tries mesh the surface as it is — since session 29's
    # layers (no march along a gradient that runs along the wall) without the short edges collapsed too
    # (before, its mesh as it was kept an inverted face pyramid) — and that is "Mesh OK" (Manifold sweep seed 51).
    # Since session 30 its layers, thinned where their quads fail checkMesh -allGeometry's face tets, let TetGen
    # mesh the remeshed surface at once: `--face-tets-cut 0` keeps the rung this fixture is for.
    ok &= repaired("csg_strip_tetgen.obj", ["--layers", "1", "--growth", "1.10", "--first-height", "0.0048",
                                            "--face-tets-cut", "0"],
                   "meshing the surface as it is",
                   "CSG strip TetGen cannot take remeshed", "raw CSG with a strip TetGen cannot take remeshed, 1 layer")
    # Raw CSG whose layers thin out on its long thin triangles, and whose surface remeshed at the layers' scale
    # gets no valid prism layer (a gap 2.6e-6 wide left there): the surface as it was, its layers thinned,
    # was written with a core face of skewness 15.4; then its own repairs followed (Manifold sweep seed 53 s10,
    # 76 s). Since session 31 its edges longer than 1.5 --max-size are split first (2158 -> 5202 faces) and its
    # layers reach 87 % of the thickness at once: "Mesh OK" in one attempt, about 6 s. (With --max-size 2, no
    # split, it still takes that rung: 205 s, too long for this suite.)
    case = os.path.join(args.work, "layers_csg_layers_remesh_fails")
    p = run([args.eikomesh, "mesh", os.path.join(TEST_DATA, "csg_layers_remesh_fails.obj"), "-o", case,
             "--fix-orientation", "--layers", "3", "--growth", "1.32", "--first-height", "0.0022", "--max-size", "0.28",
             "--face-tets-cut", "0"])
    repairs = [l for l in p.stdout.splitlines() if "meshing again" in l]  # its slivers' remeshing fails as before
    print("CSG whose layers' remeshing failed: %s" % ("; ".join(l[:120] for l in repairs) or "no repair"))
    ok &= not repairs and check_mesh(case, "raw CSG whose remeshing at the layers' scale could not be meshed, 3 layers")
    # Raw CSG with a neighbour 0.0018 away (a tenth of a voxel) and an explicit first height 0.00042: its wall
    # edges longer than 1000 first layers, split at their midpoints, carried prisms of checkMesh aspect ratio 1253
    # that no repair removed, the surface as it is had none (Manifold sweep seed 55 s00). They were sheared: the
    # field's gradient in the gap runs along the walls, and since session 29 the layers do not follow it there;
    # the first attempt is "Mesh OK", no repair needed.
    case = os.path.join(args.work, "layers_csg_neighbour_split")
    p = run([args.eikomesh, "mesh", os.path.join(TEST_DATA, "csg_neighbour_split.obj"), "-o", case, "--fix-orientation",
             "--layers", "3", "--growth", "1.26", "--first-height", "0.00042", "--max-size", "0.34"])
    repairs = [l for l in p.stdout.splitlines() if "meshing again" in l or "meshing the surface" in l]
    print("CSG whose long-edge splits made needles: %s" % ("; ".join(l[:120] for l in repairs) or "no repair"))
    ok &= not repairs and check_mesh(case, "raw CSG whose long-edge splits made needle prisms, 3 layers")
    # screw_gmsh.stl outside with 10 layers: along the 90-degree roots of its thread the edge node reaches
    # only 0.71 of its marched length from the walls, so layers of equal share dip into the root and the
    # side faces across it reached skewness 4.4 at layer 9 until the thinning levelled the distance reached.
    case = os.path.join(args.work, "layers_screw_out10")
    j = mesh_json(args, model(args, "screw_gmsh.stl"), case, "--layers", "10", "--side", "out", "--farfield", "box")
    ok &= j["cells"]["prism"] > 0 and check_mesh(case, "screw_gmsh.stl, --layers 10 --side out")
    # T-junctions: a unit cube whose top is 3 x 3 squares while its sides are one square each, as an ascii STL
    # (every corner written apart): 8 points on the sides' top edges, open edges for the check until the
    # sides are split there (surface/TJunctions.h). The mesh's boundary is checked against the file.
    tcube = os.path.join(args.work, "t_junction_cube.stl")
    with open(tcube, "w") as f:
        f.write("solid t\n")
        def quad(*q):
            for tri in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
                f.write("facet normal 0 0 0\nouter loop\n" + "".join("vertex %.9g %.9g %.9g\n" % p for p in tri) +
                        "endloop\nendfacet\n")
        for i in range(3):
            for k in range(3):
                x0, x1, y0, y1 = i / 3, (i + 1) / 3, k / 3, (k + 1) / 3
                quad((x0, y0, 1), (x1, y0, 1), (x1, y1, 1), (x0, y1, 1))
        quad((0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0))
        quad((0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1))
        quad((1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1))
        quad((1, 1, 0), (0, 1, 0), (0, 1, 1), (1, 1, 1))
        quad((0, 1, 0), (0, 0, 0), (0, 0, 1), (0, 1, 1))
        f.write("endsolid t\n")
    case = os.path.join(args.work, "layers_t_junction_cube")
    p = run([args.eikomesh, "mesh", tcube, "-o", case, "--json", "--layers", "3"])
    said = [l for l in p.stdout.splitlines() if "T-junctions" in l]
    print("T-junction cube: " + (said[0].split("eikomesh: ")[-1][:140] if said else "FAIL: no T-junction split"))
    ok &= bool(said) and check_mesh(case, "T-junction cube, 3 layers")
    run([args.eikomesh, "check", case, "--surface", tcube])
    # A well-shaped scan with three needles (an edge split 1e-4 of its length from an end: two faces of aspect
    # ~1e4 each) is remeshed around them only (surface/Remesh.h): the rest keeps its points, the mesh passes.
    pts, faces = read_off(model(args, "elephant.off"))
    for f0 in (0, len(faces) // 3, 2 * len(faces) // 3):
        a, b, c = faces[f0]
        g = next(i for i, F in enumerate(faces) if any(F[k] == b and F[(k + 1) % 3] == a for k in range(3)))
        d = next(v for v in faces[g] if v not in (a, b))
        pts.append(tuple(pa + 1e-4 * (pb - pa) for pa, pb in zip(pts[a], pts[b])))
        q = len(pts) - 1
        faces[f0], faces[g] = (a, q, c), (q, a, d)
        faces += [(q, b, c), (b, q, d)]
    needled = os.path.join(args.work, "elephant_needles.off")
    with open(needled, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(pts), len(faces)) + "".join("%.17g %.17g %.17g\n" % p for p in pts) +
                "".join("3 %d %d %d\n" % F for F in faces))
    case = os.path.join(args.work, "layers_elephant_needles")
    meshed = case + "_surface.off"
    p = run([args.eikomesh, "mesh", needled, "-o", case, "--json", "--layers", "3", "--write-surface", meshed])
    said = [l for l in p.stdout.splitlines() if "around the slivers" in l]
    kept = set(pts) & set(read_off(meshed)[0])
    print("elephant, 3 needles: %s; %d of %d points kept" % (said[0].split(": ", 2)[-1][:100] if said else
                                                           "FAIL: not remeshed around them", len(kept), len(pts)))
    ok &= bool(said) and len(kept) > 0.9 * len(pts) and check_mesh(case, "elephant with 3 needles, 3 layers")
    ok &= run([args.eikomesh, "check", case, "--surface", meshed, "-q"], ok=(0, 3)).returncode == 0
    return ok


def read_off(path):
    """Points (tuples) and triangles of an OFF file as eikomesh writes them and the samples are."""
    words = open(path).read().split()
    assert words[0] == "OFF", path
    n, m = int(words[1]), int(words[2])
    nums = words[4:]
    pts = [tuple(float(x) for x in nums[3 * i:3 * i + 3]) for i in range(n)]
    faces, i = [], 3 * n
    for _ in range(m):
        assert nums[i] == "3", path + ": triangles only"
        faces.append(tuple(int(x) for x in nums[i + 1:i + 4]))
        i += 4
    return pts, faces


def foam_external(args):
    sphere = os.path.join(args.work, "sphere.off")
    icosphere(sphere, levels=2)
    case = os.path.join(args.work, "external_sphere")
    j = mesh_json(args, sphere, case, "--layers", "3", "--side", "out", "--farfield", "box", "--farfield-padding", "2")
    ok = j["cells"]["prism"] > 0 and check_mesh(case, "sphere in a box, 3 layers")
    boundary = open(os.path.join(case, "constant/polyMesh/boundary")).read()
    if not re.search(r"farfield\s*\{\s*type\s+patch;", boundary):
        print("FAIL: no farfield patch of type patch in the boundary file")
        ok = False
    # Two unit cubes of 12 triangles each 0.001 apart, outside: the core's tets across the gap were as flat
    # as 1 / 0.001 (checkMesh: aspect ratio 1000, failed). The repair splits the facing triangles to at
    # most 50 times the gap (surface/ThinGaps.h). --max-size 2: its long edges are not split to the core's size
    # first (which alone, at 0.18, keeps those tets within checkMesh's bound: then no repair is needed).
    boxes = os.path.join(args.work, "two_boxes_gap.obj")
    with open(boxes, "w") as f:
        for dx in (0.0, 1.001):
            for z in (0, 1):
                for y in (0, 1):
                    for x in (0, 1):
                        f.write("v %g %g %g\n" % (x + dx, y, z))
        quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
        for b in (0, 8):
            for q in quads:
                a, c, d, e = (b + i + 1 for i in q)
                f.write("f %d %d %d\nf %d %d %d\n" % (a, c, d, a, d, e))
    case = os.path.join(args.work, "external_two_boxes_gap")
    p = run([args.eikomesh, "mesh", boxes, "-o", case, "--json", "--side", "out", "--farfield", "box", "--max-size", "2"])
    said = [l for l in p.stdout.splitlines() if "gaps of the fluid" in l]
    print("two boxes 0.001 apart: " + (said[0].split("eikomesh: ")[-1][:140] if said else "FAIL: no thin-gap split"))
    ok &= bool(said) and check_mesh(case, "two boxes 0.001 apart, outside")
    # flange.stl under public_models.py --transform 264, one layer, in a sphere: TetGen's -m split a cap of the
    # core (four nearly coplanar corners) at its circumcentre 1e11 away and aborted locating it in the background
    # mesh, or walked through the same 1,410 tets for good (no mesh in 15 minutes). Now 1 s.
    flange = os.path.join(args.work, "flange_264.off")
    public_models_map(264, "flange", model(args, "flange.stl"), flange)
    case = os.path.join(args.work, "external_flange_264")
    run([args.eikomesh, "mesh", flange, "-o", case, "-q", "--layers", "1", "--growth", "1.09", "--side", "out",
         "--farfield", "sphere"], timeout=300)
    ok &= check_mesh(case, "flange.stl mapped (264), outside")
    return ok


def write_system(case):
    """Minimal system/ dictionaries, so that gmshToFoam and checkMesh run on the case."""
    head = "FoamFile\n{\n    version 2.0;\n    format ascii;\n    class dictionary;\n    object %s;\n}\n"
    body = {"controlDict": "application checkMesh;\nstartFrom startTime;\nstartTime 0;\nstopAt endTime;\n"
                           "endTime 1;\ndeltaT 1;\nwriteControl timeStep;\nwriteInterval 1;\n",
            "fvSchemes": "ddtSchemes { default steadyState; }\ngradSchemes { default Gauss linear; }\n"
                         "divSchemes { default none; }\nlaplacianSchemes { default Gauss linear corrected; }\n"
                         "interpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n",
            "fvSolution": "solvers {}\n"}
    for k, v in body.items():
        with open(os.path.join(case, "system", k), "w") as o:
            o.write(head % k + v)


def foam_gmsh(args):
    ok = True
    for name in ["sphere-extruded", "sphere-in-box-extruded"]:
        case = os.path.join(args.work, "gmsh_" + name)
        os.makedirs(os.path.join(case, "system"), exist_ok=True)
        msh = os.path.join(case, "mesh.msh")
        j = extruded(args, msh, "msh2", external="box" in name)
        write_system(case)
        rc, out = foam(["gmshToFoam", "'%s'" % msh], case)
        if rc != 0:
            print(out[-4000:])
            raise SystemExit("FAIL: gmshToFoam")
        ok &= check_mesh(case, name + " via gmshToFoam")
        rc, out = foam(["checkMesh"], case)
        m = re.search(r"^\s+cells:\s+(\d+)", out, re.M)
        if not m or int(m.group(1)) != j["cells"]["total"]:
            print("FAIL: gmshToFoam cell count %s != %d" % (m and m.group(1), j["cells"]["total"]))
            ok = False
    return ok


def meshio_counts(path):
    import meshio
    m = meshio.read(path)
    counts = {}
    for block in m.cells:
        counts[block.type] = counts.get(block.type, 0) + len(block.data)
    return counts, len(m.points)


def meshio_check(args):
    try:
        import meshio  # noqa: F401
    except ImportError:
        skip("python3-meshio not installed")
    ok = True
    for name in ["sphere-internal", "sphere-external"]:
        base = os.path.join(args.work, "meshio_" + name)
        for ext, fmt in [("vtu", "vtu"), ("vtu", "vtu-ascii"), ("msh", "msh"), ("msh", "msh2"), ("su2", "su2")]:
            out = "%s_%s.%s" % (base, fmt, ext)
            j = extruded(args, out, fmt, external=name.endswith("external"))
            counts, npts = meshio_counts(out)
            want = {"wedge": j["cells"]["prism"], "tetra": j["cells"]["tet"]}
            got = {k: counts.get(k, 0) for k in want}
            good = got == want and npts == j["points"]
            if not fmt.startswith("vtu"):  # boundary faces travel as triangles (Gmsh elements, SU2 markers)
                good &= counts.get("triangle", 0) > 0
            print("meshio %-22s %-9s %s points %d -> %s" % (name, fmt, got, npts, "ok" if good else "MISMATCH"))
            ok &= good
        # CGNS: meshio cannot read unstructured CGNS; the CGNS project's own cgnscheck validates it
        cgnscheck = shutil.which("cgnscheck")
        if not cgnscheck:
            skip("cgnscheck not installed (Debian package cgns-convert)")
        out = base + ".cgns"
        extruded(args, out, "cgns", external=name.endswith("external"))
        p = run([cgnscheck, out], ok=(0, 1, 2))
        errors = [l for l in p.stdout.splitlines() if "ERROR" in l.upper()]
        print("cgnscheck %-19s exit %d, %d errors" % (name, p.returncode, len(errors)))
        ok &= p.returncode == 0 and not errors
    return ok


def vtk_check(args):
    """VTK's own XML reader (what ParaView uses) on both .vtu encodings: the cell counts by type, the
    cell and field arrays, and every cell's volume (vtkCellSizeFilter) positive."""
    try:
        import vtk
    except ImportError:
        skip("VTK's Python module not installed (Debian package python3-vtk9)")
    ok = True
    vtk_types = {13: "prism", 10: "tet"}
    for name in ["sphere-internal", "sphere-external"]:
        for fmt in ["vtu", "vtu-ascii"]:
            out = os.path.join(args.work, "vtk_%s_%s.vtu" % (name, fmt))
            j = extruded(args, out, fmt, external=name.endswith("external"))
            r = vtk.vtkXMLUnstructuredGridReader()
            r.SetFileName(out)
            r.Update()
            g = r.GetOutput()
            counts = {}
            for i in range(g.GetNumberOfCells()):
                t = vtk_types.get(g.GetCellType(i), "other")
                counts[t] = counts.get(t, 0) + 1
            want = {"prism": j["cells"]["prism"], "tet": j["cells"]["tet"]}
            cd, fd = g.GetCellData(), g.GetFieldData()
            arrays = {cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())}
            fields = {fd.GetArrayName(i) for i in range(fd.GetNumberOfArrays())}
            size = vtk.vtkCellSizeFilter()
            size.SetInputData(g)
            size.ComputeVolumeOn()
            size.Update()
            v = size.GetOutput().GetCellData().GetArray("Volume")
            nonpositive = sum(1 for i in range(v.GetNumberOfTuples()) if v.GetValue(i) <= 0)
            good = (counts == want and g.GetNumberOfPoints() == j["points"] and {"region", "patch"} <= arrays
                    and {"PatchNames", "BoundaryFaces", "BoundaryPatch"} <= fields and nonpositive == 0)
            print("vtk %-16s %-9s %s points %d, %d cells with volume <= 0 -> %s"
                  % (name, fmt, counts, g.GetNumberOfPoints(), nonpositive, "ok" if good else "MISMATCH"))
            ok &= good
        # and back: the file VTK itself writes (raw appended, UInt32 headers, its own array types) passes
        # `eikomesh check` with the same cell count
        again = os.path.join(args.work, "vtk_%s_rewritten.vtu" % name)
        w = vtk.vtkXMLUnstructuredGridWriter()
        w.SetInputData(g)
        w.SetFileName(again)
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
        w.SetCompressorTypeToNone()
        w.SetHeaderTypeToUInt32()
        w.Write()
        p = run([args.eikomesh, "check", again, "--json"], ok=(0, 1, 2, 3))
        j = json.loads(p.stdout[p.stdout.index("{"):]) if "{" in p.stdout else {}
        good = p.returncode == 0 and j.get("ok") and j.get("cells") == g.GetNumberOfCells()
        print("eikomesh check on VTK's own rewrite of %s: exit %d, %s cells -> %s"
              % (name, p.returncode, j.get("cells"), "ok" if good else "FAIL"))
        ok &= bool(good)
    return ok


def gmsh_check(args):
    gmsh = shutil.which("gmsh")
    if gmsh is None:
        skip("gmsh not installed")
    ok = True
    for fmt in ["msh", "msh2"]:
        out = os.path.join(args.work, "gmsh_read_%s.msh" % fmt)
        j = extruded(args, out, fmt)
        p = run([gmsh, "-check", out])
        nodes = re.search(r"(\d+) nodes", p.stdout)
        elems = re.search(r"(\d+) elements", p.stdout)
        # elements = cells + boundary faces
        c = run([args.eikomesh, "check", out, "--json", "-q"])
        nb = json.loads(c.stdout[c.stdout.index("{"):])["boundary_faces"]
        good = nodes and int(nodes.group(1)) == j["points"] and elems and int(elems.group(1)) == j["cells"]["total"] + nb
        print("gmsh -check %-5s nodes %s elements %s (cells %d) -> %s" %
              (fmt, nodes and nodes.group(1), elems and elems.group(1), j["cells"]["total"], "ok" if good else "MISMATCH"))
        ok &= bool(good)
    return ok


def check_cli(args):
    ok = True
    surf = os.path.join(args.work, "sphere_l2.off")
    good = os.path.join(args.work, "good.su2")
    extruded(args, good, "su2")
    p = run([args.eikomesh, "check", good, "--surface", surf, "--json"], ok=(0, 3))
    ok &= p.returncode == 0
    lines = open(good).read().split("\n")

    def broken(tag, edit):
        path = os.path.join(args.work, "broken_%s.su2" % tag)
        L = list(lines)
        edit(L)
        open(path, "w").write("\n".join(L))
        p = run([args.eikomesh, "check", path, "--json"], ok=(0, 1, 3))
        rep = json.loads(p.stdout[p.stdout.index("{"):]) if "{" in p.stdout else {}
        failed = [k for k, v in rep.get("checks", {}).items() if v["count"]]
        print("eikomesh check on %-14s exit %d, failing: %s" % (tag, p.returncode, failed))
        return p.returncode == 3 and failed

    elem0 = lines.index(next(l for l in lines if l.startswith("NELEM="))) + 1
    prism = next(i for i in range(elem0, len(lines)) if lines[i].startswith("13 "))

    def flip(L):  # swap base and top of one prism: inverted cell
        t = L[prism].split()
        t[1:4], t[4:7] = t[4:7], t[1:4]
        L[prism] = " ".join(t)

    def duplicate(L):
        L.insert(prism + 1, L[prism])
        i = L.index(next(l for l in L if l.startswith("NELEM=")))
        L[i] = "NELEM= %d" % (int(L[i].split("=")[1]) + 1)

    def hole(L):  # drop one boundary triangle
        i = L.index(next(l for l in L if l.startswith("MARKER_ELEMS=")))
        del L[i + 1]
        L[i] = "MARKER_ELEMS= %d" % (int(L[i].split("=")[1]) - 1)

    # the polyMesh a solver reads, checked by eikomesh check itself (agrees with checkMesh)
    case = os.path.join(args.work, "good_case")
    extruded(args, case, "foam")
    p = run([args.eikomesh, "check", case, "--surface", surf, "--json"], ok=(0, 3))
    print("eikomesh check on the polyMesh: exit %d" % p.returncode)
    ok &= p.returncode == 0 and check_mesh(case, "the same polyMesh")
    # a .cgns written by `eikomesh mesh`, read back by `eikomesh check` (a build without CGNS refuses both)
    cgns = os.path.join(args.work, "good.cgns")
    p = run([args.eikomesh, "mesh", surf, "-o", cgns, "-q"], ok=(0, 1))
    if p.returncode and "without CGNS" in p.stdout:
        print("eikomesh check on a .cgns: not run, this eikomesh has no CGNS")
    else:
        ok &= p.returncode == 0
        p = run([args.eikomesh, "check", cgns, "--surface", surf, "--json"], ok=(0, 1, 3))
        print("eikomesh check on the .cgns: exit %d" % p.returncode)
        ok &= p.returncode == 0
    ok &= bool(broken("flipped-prism", flip))
    ok &= bool(broken("duplicated-cell", duplicate))
    ok &= bool(broken("boundary-hole", hole))
    # a layer stack deeper than 64 voxels of the surface's own (10 layers growing 1.5 from 0.01 on a unit
    # sphere: 1.13, a third of its diagonal) is solved at a coarser voxel; before, outside, the band grew
    # with its cube (a CAD part with 4.8 of layers: killed after 9 minutes at 2 GB and growing)
    deep = os.path.join(args.work, "deep_layers")
    p = run([args.eikomesh, "mesh", surf, "-o", deep, "--side", "out", "--farfield", "box", "--layers", "10",
             "--growth", "1.5", "--first-height", "0.01", "--json"])
    said = [l for l in p.stdout.splitlines() if "the distance field is solved at voxel" in l]
    print("deep layers: " + (said[0] if said else "no coarser voxel said"))
    ok &= bool(said) and check_mesh(deep, "10 layers 1.13 deep outside a sphere")
    # options asking for more than the machine holds: a usage error before any allocation, no file
    for extra in (["--max-size", "1e-9"], ["--voxel", "1e-6"], ["--max-size", "1e-9", "--side", "out", "--farfield", "box"]):
        out = os.path.join(args.work, "too_big.vtu")
        p = run([args.eikomesh, "mesh", surf, "-o", out, "-q"] + extra, ok=(0, 1, 2, 3), timeout=120)
        refused = p.returncode == 2 and "memory" in p.stdout and extra[0] in p.stdout and not os.path.exists(out)
        print("eikomesh mesh %s: exit %d, %s" % (" ".join(extra), p.returncode, "refused" if refused else "NOT refused"))
        ok &= refused
    # --thickness with all three of --layers, --first-height, --growth contradicts one of them: a usage error
    out = os.path.join(args.work, "overdetermined.vtu")
    p = run([args.eikomesh, "mesh", surf, "-o", out, "-q", "--thickness", "0.1", "--layers", "5", "--first-height",
             "0.01", "--growth", "1.2"], ok=(0, 2))
    print("eikomesh mesh with --thickness, --layers, --first-height and --growth: exit %d" % p.returncode)
    ok &= p.returncode == 2 and "--thickness" in p.stdout and not os.path.exists(out)
    # an output that could never be written is refused before any meshing, naming the path (exit 1)
    for out, why, extra in ((os.path.join(args.work, "no_such_dir", "x.vtu"), "does not exist", []),
                            (args.work, "is a directory", ["--format", "vtu"]), (surf + "/", "is a file", [])):
        p = run([args.eikomesh, "mesh", surf, "-o", out] + extra, ok=(0, 1))  # not -q: "reading" would show
        refused = p.returncode == 1 and why in p.stdout and "eikomesh: reading" not in p.stdout
        print("eikomesh mesh -o %s: exit %d, %s" % (out, p.returncode, "refused" if refused else "NOT refused"))
        ok &= refused
    # --no-layers as a user types it: spaces after the commas, another case; a patch it does not have is refused
    flange = model(args, "flange.stl")
    out = os.path.join(args.work, "flange.vtu")
    all_layers = mesh_json(args, flange, out, "--layers", "1")["cells"]["prism"]
    some = mesh_json(args, flange, out, "--layers", "1", "--no-layers", "Patch2, patch3")["cells"]["prism"]
    p = run([args.eikomesh, "mesh", flange, "-o", out, "-q", "--no-layers", "patch9"], ok=(0, 1))
    print("--no-layers 'Patch2, patch3': %d of %d prisms; --no-layers patch9: exit %d" % (some, all_layers, p.returncode))
    ok &= 0 < some < all_layers and p.returncode == 1 and "patch1, patch2, patch3, patch4" in p.stdout
    # a case directory with a dot in its name, asked for by its trailing '/'
    case = os.path.join(args.work, "run_0.5") + "/"
    p = run([args.eikomesh, "mesh", surf, "-o", case, "-q", "--layers", "2"], ok=(0, 1))
    print("eikomesh mesh -o %s: exit %d" % (case, p.returncode))
    ok &= p.returncode == 0 and os.path.isfile(os.path.join(case, "constant", "polyMesh", "owner"))
    return ok


CAD = {  # gmsh OpenCASCADE shapes made at test time: geometry no sample file has
    "tpipe": ("Cylinder(1) = {-2,0,0, 4,0,0, 0.5};\nCylinder(2) = {0,0,0, 0,2,0, 0.3};\n"
              "BooleanUnion{ Volume{1}; Delete; }{ Volume{2}; Delete; }\n", 0.15, []),  # concave junction
    "annulus": ("Sphere(1) = {0,0,0, 1};\nSphere(2) = {0,0,0, 0.5};\n"
                "BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }\n", 0.12, []),  # a cavity
    "spheres": ("Sphere(1) = {0,0,0, 0.5};\nSphere(2) = {1.02,0,0, 0.5};\n", 0.08,
                ["--farfield", "box"]),  # two bodies across a gap of 2 % of their radius
    # a cylindrical cavity 0.0095 under the top face (under a voxel, about the layers' total thickness):
    # the layer tops across the gap must keep room for the core (benchmarks/cad_sweep.py, seed 1, s09)
    "roof": ("Box(1) = {-1,-0.6,-0.5, 2,1.2,1};\nCylinder(10) = {0.383503,0.0775777,0.128883, 0,0,0.361641, 0.0804946};\n"
             "BooleanDifference{ Volume{1}; Delete; }{ Volume{10}; Delete; }\n"
             "Cylinder(11) = {-0.731354,-0.0685957,-0.248019, 0.154545,0.10303,0.515151, 0.144295};\n"
             "BooleanUnion{ Volume{1}; Delete; }{ Volume{11}; Delete; }\nMesh.MeshSizeFromCurvature = 12;\n", 0.15, []),
    # a box poking 0.002 out of a cylinder: a strip of 50 : 1 triangles under first-layer prisms of
    # checkMesh aspect ratio 1172; the automatic repair must remesh (benchmarks/cad_sweep.py, seed 3, s02)
    "step": ("Cylinder(1) = {-1,0,0, 2,0,0, 0.6};\nBox(12) = {-0.647048,-0.355897,0.108948, 0.197377,0.347208,0.493055};\n"
             "BooleanUnion{ Volume{1}; Delete; }{ Volume{12}; Delete; }\nMesh.MeshSizeFromCurvature = 12;\n", 0.1, []),
    # coarse triangles, 10 layers: a core tet on a small wall triangle where the layers end leans on the
    # layer tops around it, checkMesh skewness 4.68; the automatic repair must remesh (cad_sweep.py
    # --seed 5 --size 0.3, s02)
    "lean": ("Cylinder(1) = {-1,0,0, 2,0,0, 0.6};\nCylinder(10) = {-0.982431,-0.0682845,-0.897338, 0,0,1.31399, 0.103849};\n"
             "BooleanDifference{ Volume{1}; Delete; }{ Volume{10}; Delete; }\n"
             "Box(11) = {0.274778,0.190112,-0.0815768, 0.276595,0.282331,0.594302};\n"
             "BooleanDifference{ Volume{1}; Delete; }{ Volume{11}; Delete; }\n"
             "c() = Curve{:};\npick() = {c(0), c(#c() / 2)};\nFillet{1}{pick()}{0.0377309}\nMesh.MeshSizeFromCurvature = 12;\n",
             0.3, ["--layers", "10", "--growth", "1.2"]),
    # 10 layers on a cylinder with a cone through it and a box cut out: ending the layers node by node
    # left 3 faces between layer-end pyramids at skewness 4.97 (its rounds used up); the step's live side
    # is thinned now (cad_sweep.py --seed 9 --extra "--layers 10", s19)
    "ends": ("Cylinder(1) = {-1,0,0, 2,0,0, 0.6};\nCone(10) = {-1.10604,-0.0079186,-0.254832, 1.62963,0,0, 0.435185,0.0157524};\n"
             "BooleanUnion{ Volume{1}; Delete; }{ Volume{10}; Delete; }\n"
             "Box(11) = {-0.103918,-0.425392,-0.702888, 0.693853,1.14742,0.82618};\n"
             "BooleanDifference{ Volume{1}; Delete; }{ Volume{11}; Delete; }\nMesh.MeshSizeFromCurvature = 12;\n",
             0.06, ["--layers", "10"]),
    # one layer at an explicit first height of 2.5e-4 outside a part of 0.3-long triangles: where the layer
    # ends, a tetrahedron that thin had checkMesh aspect ratio 1495; the repair remeshes at a length the
    # layer fits (cad_sweep.py --seed 13 --size 0.3 --random-options, s13)
    "thinlayer": ("Cylinder(1) = {-1,0,0, 2,0,0, 0.6};\nSphere(10) = {0.509842,-0.266134,0.00873195, 0.494693};\n"
                  "BooleanDifference{ Volume{1}; Delete; }{ Volume{10}; Delete; }\n"
                  "Box(11) = {-0.531144,-0.0966026,-0.441528, 0.668299,0.475493,0.469022};\n"
                  "BooleanDifference{ Volume{1}; Delete; }{ Volume{11}; Delete; }\nMesh.MeshSizeFromCurvature = 12;\n",
                  0.3, ["--side", "out", "--farfield", "box", "--layers", "1", "--growth", "1.23", "--first-height", "0.00025"]),
}


# A cylinder less a sphere, a cylinder, a cone and a wedge (shape 3 of cad_sweep.py --seed 22), as quads.
QUAD_GEO = """SetFactory("OpenCASCADE");
Cylinder(1) = {-1,0,0, 2,0,0, 0.6};
Sphere(10) = {0.255931,-0.376132,0.206254, 0.101987};
BooleanDifference{ Volume{1}; Delete; }{ Volume{10}; Delete; }
Cylinder(11) = {0.394222,-0.950669,-0.0289541, 0.952535,0.952535,0, 0.247144};
BooleanDifference{ Volume{1}; Delete; }{ Volume{11}; Delete; }
Cone(12) = {-0.238073,-0.020443,0.150864, 1.24608,0,0, 0.395156,0.14697};
BooleanDifference{ Volume{1}; Delete; }{ Volume{12}; Delete; }
Wedge(13) = {-0.671171,0.327682,-0.594178, 0.40017,0.243798,0.732374};
BooleanDifference{ Volume{1}; Delete; }{ Volume{13}; Delete; }
Mesh.RecombineAll = 1; Mesh.Algorithm = 6; Mesh.MeshSizeFromCurvature = 12; Mesh.CharacteristicLengthMax = 0.1;
"""


def msh22_to_obj(msh, obj):
    """The triangles and quads of a Gmsh 2.2 ascii mesh as an OBJ surface; returns the number of quads."""
    lines = open(msh).read().split("\n")
    i = lines.index("$Nodes")
    ids, pts = {}, []
    for k in range(int(lines[i + 1])):
        w = lines[i + 2 + k].split()
        ids[w[0]] = len(pts) + 1
        pts.append(w[1:4])
    i = lines.index("$Elements")
    faces = []
    for k in range(int(lines[i + 1])):
        w = lines[i + 2 + k].split()
        if w[1] in ("2", "3"):
            faces.append([ids[v] for v in w[3 + int(w[2]):]])
    with open(obj, "w") as o:
        o.write("".join("v %s\n" % " ".join(p) for p in pts) + "".join("f %s\n" % " ".join(map(str, f)) for f in faces))
    return sum(len(f) == 4 for f in faces)


def foam_cad(args):
    """Shapes built by gmsh (OpenCASCADE) here, meshed with the defaults: checkMesh and eikomesh check.
    gmsh's STL orients each CAD face on its own, so --fix-orientation; a shell inside another is a cavity."""
    gmsh = shutil.which("gmsh")
    if gmsh is None:
        skip("gmsh not installed")
    ok = True
    for name, (geo, size, extra) in CAD.items():
        g = os.path.join(args.work, name + ".geo")
        stl = os.path.join(args.work, name + ".stl")
        with open(g, "w") as o:
            o.write('SetFactory("OpenCASCADE");\n' + geo + "Mesh.CharacteristicLengthMax = %g;\n" % size)
        run([gmsh, "-2", g, "-format", "stl", "-o", stl])
        case = os.path.join(args.work, "cad_" + name)
        meshed = case + "_surface.stl"
        j = mesh_json(args, stl, case, "--fix-orientation", "--write-surface", meshed, *extra)
        ok &= j["cells"]["prism"] > 0 and check_mesh(case, name + " (gmsh CAD) " + " ".join(extra))
        # the summary's checkMesh bounds agree with checkMesh's "Mesh OK"
        ok &= j["checkmesh_bounds"]["faces_past_skewness_4"] == 0 and j["checkmesh_bounds"]["cells_past_aspect_1000"] == 0
        p = run([args.eikomesh, "check", case, "--surface", meshed, "-q"], ok=(0, 3))
        print("eikomesh check %s: exit %d" % (name, p.returncode))
        ok &= p.returncode == 0
    # A duct for internal flow (benchmarks/duct_shapes.py, seed 32021: a reducer, two branches, oblique end cuts,
    # a baffle 1.3 voxels thick fused with a block) with thin layers and un-layered ends: on the baffle the
    # field's gradient runs along its faces, and following it sheared prisms to checkMesh aspect ratio 1762.
    stl = os.path.join(args.work, "duct.stl")
    bench = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "benchmarks")
    p = run([sys.executable, os.path.join(bench, "duct_shapes.py"), "32021", stl, "--gmsh", gmsh])
    ends = p.stdout.strip().splitlines()[-1]
    case = os.path.join(args.work, "cad_duct")
    meshed = case + "_surface.stl"
    j = mesh_json(args, stl, case, "--fix-orientation", "--write-surface", meshed, "--no-layers", ends, "--layers", "10",
                  "--first-height", "1e-4", "--growth", "1.25")
    ok &= j["cells"]["prism"] > 0 and check_mesh(case, "duct 32021, 10 layers from 1e-4, un-layered " + ends)
    ok &= run([args.eikomesh, "check", case, "--surface", meshed, "-q"], ok=(0, 3)).returncode == 0
    # A quad-dominant surface (gmsh's recombined mesh of a cylinder with four cuts, as OBJ quads). Hexahedra
    # cannot end the layers at its sharp edges: by default the quads are split (the same surface); with
    # --keep-quads the layers or the core fail on them and the retry splits them, rather than remeshing.
    g = os.path.join(args.work, "quads.geo")
    with open(g, "w") as o:
        o.write(QUAD_GEO)
    msh = os.path.join(args.work, "quads.msh")
    run([gmsh, "-2", g, "-format", "msh22", "-o", msh])
    obj = os.path.join(args.work, "quads.obj")
    quads = msh22_to_obj(msh, obj)
    for extra in ([], ["--keep-quads"]):
        case = os.path.join(args.work, "cad_quads" + "".join(extra).replace("-", "_"))
        p = run([args.eikomesh, "mesh", obj, "-o", case, "--fix-orientation", "--json"] + extra)
        said = [l for l in p.stdout.splitlines() if "quads" in l and "split" in l or "remeshed" in l]
        print("%d quads %s: %s" % (quads, " ".join(extra), "; ".join(l[:160] for l in said) or "meshed as they are"))
        ok &= quads > 1000 and any("split" in l for l in said) and not any("remeshed" in l for l in said)
        ok &= check_mesh(case, "a quad-dominant surface " + " ".join(extra))
    # without the repairs (the surface as it is, layer faces never thinned for skewness) faces past
    # skewness 4 stay: checkMesh fails the mesh on its skewness, and so must `eikomesh check`, with
    # checkMesh's own maximum (and aspect ratio)
    stl = os.path.join(args.work, "lean.stl")
    case = os.path.join(args.work, "cad_lean_as_is")
    mesh_json(args, stl, case, "--fix-orientation", "--remesh", "off", "--collapse-skewness", "0", *CAD["lean"][2])
    rc, out = foam(["checkMesh"], case)
    skew = re.search(r"Max skewness = ([0-9.eE+-]+)", out)
    aspect = re.search(r"Max aspect ratio = ([0-9.eE+-]+)", out)
    p = run([args.eikomesh, "check", case, "--json", "-q"], ok=(0, 3))
    j = json.loads(p.stdout[p.stdout.index("{"):])["checkmesh_bounds"]
    print("lean as it is: checkMesh max skewness %s, aspect %s; eikomesh check exit %d, max skewness %g (%d faces "
          "past 4), aspect %g" % (skew and skew.group(1), aspect and aspect.group(1), p.returncode, j["max_skewness"],
                                  j["faces_past_skewness_4"], j["max_aspect"]))
    ok &= bool(skew and aspect) and "Failed" in out and p.returncode == 3 and j["faces_past_skewness_4"] >= 1
    ok &= bool(skew and aspect) and abs(float(skew.group(1)) - j["max_skewness"]) < 1e-6 * j["max_skewness"]
    ok &= bool(skew and aspect) and abs(float(aspect.group(1)) - j["max_aspect"]) < 1e-6 * j["max_aspect"]
    return ok


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode")
    ap.add_argument("--eikomesh", required=True)
    ap.add_argument("--core-fill", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    modes = {"foam-core": foam_core, "foam-layers": foam_layers, "foam-external": foam_external,
             "foam-gmsh": foam_gmsh, "foam-cad": foam_cad, "meshio": meshio_check, "vtk": vtk_check, "gmsh": gmsh_check, "check-cli": check_cli}
    ok = modes[args.mode](args)
    print("PASS" if ok else "FAIL")
    if ok:
        shutil.rmtree(args.work, ignore_errors=True)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
