#!/usr/bin/python3
"""Random ducts for internal flow, as a CFD user hands them over: a straight pipe or square duct (sometimes
with a reducer) or an elbow (a torus segment between two legs), 0-2 branches at 35-90 degrees (T and Y
junctions), ends cut square or obliquely (up to 40 degrees), and 0-2 obstacles inside (a rod across the
flow, a baffle leaving a gap, a ball, a block), built by gmsh's OpenCASCADE kernel and meshed by gmsh. The
STL has one solid per patch: `inlet`, `outlet1`, `outlet2`... (the flat end caps, told by lying on their
cutting planes) and `wall`; mesh it with `--no-layers` on the end caps (printed).

usage: benchmarks/duct_shapes.py SEED OUT.stl [--gmsh gmsh]
       prints the duct's description on one line, the end patches (comma-separated) on the next
"""
import math, os, random, subprocess, sys, tempfile


def unit(v):
    n = math.sqrt(sum(x * x for x in v))
    return [x / n for x in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def duct(seed):
    """-> (.geo text, description, end planes [(name, point, unit normal)], characteristic length)"""
    rng = random.Random(seed)
    L = ['SetFactory("OpenCASCADE");']
    desc, ends, tags = [], [], []
    tag = [0]

    def new():
        """A fresh volume variable: booleans renumber volumes, so tags come from gmsh's newv."""
        tag[0] += 1
        L.append("v%d = newv;" % tag[0])
        return "v%d" % tag[0]

    r = rng.uniform(0.15, 0.3)
    square = rng.random() < 0.3
    elbow = not square and rng.random() < 0.35

    def leg(p, d, length, radius):
        """A straight piece from p along unit d: a cylinder, or a square duct of side 2 radius."""
        t = new()
        if square:
            # A box along d: along x, then rotated onto d about the axis x cross d.
            L.append("Box(%s) = {0,%.17g,%.17g, %.17g,%.17g,%.17g};" % (t, -radius, -radius, length, 2 * radius, 2 * radius))
            ax = cross([1, 0, 0], d)
            s = math.sqrt(dot(ax, ax))
            if s > 1e-9:
                ang = math.atan2(s, d[0])
                L.append("Rotate{{%.17g,%.17g,%.17g},{0,0,0},%.17g}{Volume{%s};}" % (ax[0], ax[1], ax[2], ang, t))
            elif d[0] < 0:
                L.append("Rotate{{0,0,1},{0,0,0},Pi}{Volume{%s};}" % t)
            L.append("Translate{%.17g,%.17g,%.17g}{Volume{%s};}" % (p[0], p[1], p[2], t))
        else:
            L.append("Cylinder(%s) = {%.17g,%.17g,%.17g, %.17g,%.17g,%.17g, %.17g};" % (t, p[0], p[1], p[2], d[0] * length, d[1] * length,
                                                                   d[2] * length, radius))
        return t

    if elbow:
        R = rng.uniform(1.8, 3.0) * r
        A = math.radians(rng.choice([45, 60, 90, 120, 150, 180]))
        l1, l2 = rng.uniform(0.6, 1.2), rng.uniform(0.6, 1.2)
        t = new()
        L.append("Torus(%s) = {0,0,0, %.17g,%.17g, %.17g};" % (t, R, r, A))
        tags.append(t)
        tags.append(leg([R, -l1, 0], [0, 1, 0], l1, r))
        e1, d1 = [R, -l1, 0], [0, -1, 0]
        d2 = [-math.sin(A), math.cos(A), 0]
        p2 = [R * math.cos(A), R * math.sin(A), 0]
        tags.append(leg(p2, d2, l2, r))
        e2 = [p2[i] + l2 * d2[i] for i in range(3)]
        desc.append("elbow %d deg, R/r %.1f" % (round(math.degrees(A)), R / r))
        openings = [(e1, d1, r), (e2, d2, r)]
        axis_pts = [([R, -l1, 0], [R, 0, 0]), (p2, e2)]
    else:
        length = rng.uniform(2.0, 2.6)
        a = [-length / 2, 0, 0]
        tags.append(leg(a, [1, 0, 0], length, r))
        desc.append("%s duct r %.2f" % ("square" if square else "round", r))
        r_out = r
        b = [length / 2, 0, 0]
        if not square and rng.random() < 0.35:  # a reducer: a cone then a narrower (or wider) pipe
            r_out = r * rng.uniform(0.5, 1.6)
            lc, lt = rng.uniform(0.2, 0.5), rng.uniform(0.3, 0.6)
            t = new()
            L.append("Cone(%s) = {%.17g,0,0, %.17g,0,0, %.17g,%.17g};" % (t, b[0], lc, r, r_out))
            tags.append(t)
            tags.append(leg([b[0] + lc, 0, 0], [1, 0, 0], lt, r_out))
            desc.append("reducer to r %.2f" % r_out)
            b = [b[0] + lc + lt, 0, 0]
        openings = [(a, [-1, 0, 0], r), (b, [1, 0, 0], r_out)]
        axis_pts = [(a, [length / 2, 0, 0])]
        used = []
        for k in range(rng.choice([0, 1, 1, 2])):  # branches off the main pipe, apart along it
            for _ in range(20):
                x = rng.uniform(-0.3, 0.3) * length
                if all(abs(x - u) > 4 * r for u in used):
                    break
            else:
                break
            used.append(x)
            th = math.radians(rng.uniform(35, 90)) * rng.choice([1, -1])
            ph = rng.uniform(0, 2 * math.pi)
            d = [math.cos(th), math.sin(th) * math.cos(ph), math.sin(th) * math.sin(ph)]
            if d[0] < 0:
                d = [-d[0], -d[1], -d[2]] if rng.random() < 0.5 else d
            rb = r * rng.uniform(0.4, 0.9)
            lb = rng.uniform(0.9, 1.2)
            tags.append(leg([x, 0, 0], d, lb, rb))
            e = [x + lb * d[0], lb * d[1], lb * d[2]]
            openings.append((e, d, rb))
            desc.append("branch %d deg r %.2f" % (round(math.degrees(math.acos(max(-1, min(1, d[0]))))), rb))
    L.append("cur() = BooleanUnion{ Volume{%s}; Delete; }{ Volume{%s}; Delete; };" %
             (tags[0], ",".join(tags[1:])) if len(tags) > 1 else "cur() = {%s};" % tags[0])

    # Ends: square, or cut obliquely by a large box whose face is the cutting plane, a little inside the end.
    for k, (e, d, re) in enumerate(openings):
        name = "inlet" if k == 0 else "outlet%d" % k
        n = d
        p0 = e
        if rng.random() < 0.4:
            ang = math.radians(rng.uniform(15, 40 if k < 2 or elbow else 30))
            # A normal tilted from d by ang, towards a random direction perpendicular to d.
            q = unit(cross(d, [0.3, 0.7, 0.2] if abs(d[2]) > 0.9 else [0.2, 0.3, 1.0]))
            q2 = cross(d, q)
            w = rng.uniform(0, 2 * math.pi)
            perp = [math.cos(w) * q[i] + math.sin(w) * q2[i] for i in range(3)]
            n = unit([math.cos(ang) * d[i] + math.sin(ang) * perp[i] for i in range(3)])
            reach = re * (math.sqrt(2) if square else 1)  # a square duct's corners lie further out
            back = reach * math.tan(ang) * 1.05  # the whole cut inside the pipe's end
            p0 = [e[i] - back * d[i] for i in range(3)]
            # The box: just over the pipe's end beyond the plane (so that it cuts nothing else), rotated so
            # that its -x face is the plane.
            t = new()
            w = 1.3 * reach / math.cos(ang)
            L.append("Box(%s) = {0,%.17g,%.17g, %.17g,%.17g,%.17g};" % (t, -w, -w, 2.2 * reach * math.sin(ang) + 0.3 * re, 2 * w, 2 * w))
            ax = cross([1, 0, 0], n)
            sa = math.sqrt(dot(ax, ax))
            if sa > 1e-9:
                L.append("Rotate{{%.17g,%.17g,%.17g},{0,0,0},%.17g}{Volume{%s};}" % (ax[0], ax[1], ax[2], math.atan2(sa, n[0]), t))
            elif n[0] < 0:
                L.append("Rotate{{0,0,1},{0,0,0},Pi}{Volume{%s};}" % t)
            L.append("Translate{%.17g,%.17g,%.17g}{Volume{%s};}" % (p0[0], p0[1], p0[2], t))
            L.append("cur() = BooleanDifference{ Volume{cur()}; Delete; }{ Volume{%s}; Delete; };" % t)
            desc.append("%s cut %d deg" % (name, round(math.degrees(ang))))
        ends.append((name, p0, n))

    # Obstacles, in the middle of a straight piece (never touching an end plane).
    for k in range(rng.choice([0, 1, 1, 2])):
        (pa, pb) = axis_pts[rng.randrange(len(axis_pts))]
        f = rng.uniform(0.3, 0.5 if elbow else 0.7)
        c = [pa[i] + f * (pb[i] - pa[i]) for i in range(3)]
        ax = unit([pb[i] - pa[i] for i in range(3)])
        side = unit(cross(ax, [0, 0, 1] if abs(ax[2]) < 0.9 else [1, 0, 0]))
        kind = rng.choice(["rod", "baffle", "ball", "block"])
        t = new()
        if kind == "rod":  # across the whole pipe: two concave rims where it meets the wall
            rr = r * rng.uniform(0.08, 0.25)
            span = 3 * r
            off = rng.uniform(-0.4, 0.4) * r
            up = cross(ax, side)
            q = [c[i] - span / 2 * side[i] + off * up[i] for i in range(3)]
            L.append("Cylinder(%s) = {%.17g,%.17g,%.17g, %.17g,%.17g,%.17g, %.17g};" % (t, q[0], q[1], q[2], span * side[0], span * side[1],
                                                                   span * side[2], rr))
            desc.append("rod r %.3f" % rr)
        elif kind == "baffle":  # a thin plate from the wall, leaving a gap of 5-40 % of the section
            th = r * rng.uniform(0.05, 0.2)
            gap = rng.uniform(0.05, 0.4) * 2 * r
            depth = 2 * r - gap
            # A box along ax (thickness), across side (wide), from the wall inwards along up.
            up = cross(ax, side)
            base = [c[i] - th / 2 * ax[i] - 1.5 * r * side[i] - 1.5 * r * up[i] for i in range(3)]
            # Built as a box in the (ax, side, up) frame: extrude a rectangle.
            L.append("Box(%s) = {0,0,0, %.17g,%.17g,%.17g};" % (t, th, 3 * r, 0.5 * r + depth))
            # Map the box's x, y, z onto ax, side, up: a rotation by Affine of the frame.
            L.append("Affine{%.17g,%.17g,%.17g,%.17g, %.17g,%.17g,%.17g,%.17g, %.17g,%.17g,%.17g,%.17g}{Volume{%s};}" % (
                ax[0], side[0], up[0], base[0], ax[1], side[1], up[1], base[1], ax[2], side[2], up[2], base[2], t))
            desc.append("baffle gap %.0f %%" % (100 * gap / (2 * r)))
        elif kind == "ball":
            rb = r * rng.uniform(0.3, 0.7)
            off = rng.uniform(0, 0.9) * (r - rb)
            up = cross(ax, side)
            q = [c[i] + off * up[i] for i in range(3)]
            L.append("Sphere(%s) = {%.17g,%.17g,%.17g, %.17g};" % (t, q[0], q[1], q[2], rb))
            desc.append("ball r %.2f" % rb)
        else:
            s = r * rng.uniform(0.3, 0.8)
            L.append("Box(%s) = {%.17g,%.17g,%.17g, %.17g,%.17g,%.17g};" % (t, c[0] - s / 2, c[1] - s / 2, c[2] - s / 2, s, s, s))
            L.append("Rotate{{%.17g,%.17g,%.17g},{%.17g,%.17g,%.17g},%.17g}{Volume{%s};}" % (
                rng.random(), rng.random(), rng.random() + 0.1, c[0], c[1], c[2], rng.uniform(0, 1.5), t))
            desc.append("block %.2f" % s)
        L.append("cur() = BooleanDifference{ Volume{cur()}; Delete; }{ Volume{%s}; Delete; };" % t)
    h = r * rng.choice([0.25, 0.35, 0.5])
    L.append("Mesh.MeshSizeMax = %.17g;" % h)
    L.append("Mesh.MeshSizeFromCurvature = 12;")
    L.append("Mesh.Algorithm = 6;")
    return "\n".join(L) + "\n", ", ".join(desc), ends, r


def read_msh22_triangles(path):
    """The triangles of a MSH 2.2 file (gmsh writes its nodes to 16 digits, an STL to 6)."""
    nodes, tris = {}, []
    with open(path) as f:
        lines = iter(f.read().splitlines())
    for ln in lines:
        if ln == "$Nodes":
            for _ in range(int(next(lines))):
                i, x, y, z = next(lines).split()
                nodes[i] = (float(x), float(y), float(z))
        elif ln == "$Elements":
            for _ in range(int(next(lines))):
                e = next(lines).split()
                if e[1] == "2":
                    tris.append([nodes[v] for v in e[3 + int(e[2]):]])
    return tris


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    seed, out = int(sys.argv[1]), sys.argv[2]
    gmsh = sys.argv[sys.argv.index("--gmsh") + 1] if "--gmsh" in sys.argv else "gmsh"
    geo, desc, ends, r = duct(seed)
    with tempfile.TemporaryDirectory() as tmp:
        g, msh = os.path.join(tmp, "duct.geo"), os.path.join(tmp, "duct.msh")
        with open(g, "w") as o:
            o.write(geo + "Mesh.SaveAll = 1;\n")
        p = subprocess.run([gmsh, "-2", g, "-format", "msh22", "-o", msh], capture_output=True, text=True)
        if p.returncode or not os.path.exists(msh) or "Error" in p.stdout + p.stderr:
            err = [l for l in (p.stdout + p.stderr).splitlines() if "Error" in l] or ["no output"]
            sys.exit("duct_shapes.py: gmsh failed on seed %d: %s" % (seed, err[0][:200]))
        tris = read_msh22_triangles(msh)
    eps = 1e-7 * r
    patches = {name: [] for name, _, _ in ends}
    patches["wall"] = []
    for t in tris:
        for name, p0, n in ends:
            if all(abs(dot([v[i] - p0[i] for i in range(3)], n)) < eps for v in t):
                patches[name].append(t)
                break
        else:
            patches["wall"].append(t)
    missing = [name for name, _, _ in ends if not patches[name]]
    if missing:
        sys.exit("duct_shapes.py: seed %d: no triangles on %s" % (seed, ", ".join(missing)))
    with open(out, "w") as o:
        for name, ts in patches.items():
            o.write("solid %s\n" % name)
            for t in ts:
                o.write("  facet normal 0 0 0\n    outer loop\n")
                for v in t:
                    o.write("      vertex %.17g %.17g %.17g\n" % v)
                o.write("    endloop\n  endfacet\n")
            o.write("endsolid %s\n" % name)
    print(desc)
    print(",".join(name for name, _, _ in ends))


if __name__ == "__main__":
    main()
