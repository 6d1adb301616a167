#!/usr/bin/python3
"""Random wings as CFD surface meshes are made: NACA 4-digit sections (Abbott & von Doenhoff, "Theory of
Wing Sections", §6.4: thickness and mean-line equations) on structured chordwise x spanwise grids, cosine
clustering at the leading and trailing edges, taper, sweep, dihedral and twist, a sharp (closed) or blunt
trailing edge, flat tip caps triangulated station by station. The triangles are as stretched as a CFD
surface's (spanwise / chordwise edge ratios past 100 at the leading edge) and the trailing edge is a knife
edge or a strip 0.2-1 % of the chord thick: what a wing in a box hands the mesher.

usage: benchmarks/wing_shapes.py SEED OUT.obj   (prints the wing's parameters on one line)
"""
import math, random, sys


def section(x, t, m, p, blunt):
    """NACA 4-digit upper and lower points at chord stations x (0..1): a list of (x, z) pairs each."""
    a4 = -0.1015 if blunt else -0.1036  # -0.1036 closes the trailing edge
    up, lo = [], []
    for xi in x:
        yt = 5 * t * (0.2969 * math.sqrt(xi) - 0.1260 * xi - 0.3516 * xi ** 2 + 0.2843 * xi ** 3 + a4 * xi ** 4)
        if m == 0:
            yc, dy = 0.0, 0.0
        elif xi < p:
            yc, dy = m / p ** 2 * (2 * p * xi - xi ** 2), 2 * m / p ** 2 * (p - xi)
        else:
            yc, dy = m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * xi - xi ** 2), 2 * m / (1 - p) ** 2 * (p - xi)
        th = math.atan(dy)
        up.append((xi - yt * math.sin(th), yc + yt * math.cos(th)))
        lo.append((xi + yt * math.sin(th), yc - yt * math.cos(th)))
    return up, lo


def wing(seed):
    rng = random.Random(seed)
    t = rng.uniform(0.06, 0.21)
    m = rng.choice([0.0, 0.0, rng.uniform(0.01, 0.06)])
    p = rng.uniform(0.3, 0.5)
    blunt = rng.random() < 0.5
    nc = rng.choice([24, 40, 64, 96, 128])  # chordwise stations per side
    ns = rng.choice([6, 12, 24, 48])        # spanwise intervals per half
    half_span = rng.uniform(1.0, 4.0)
    taper = rng.uniform(0.3, 1.0)
    sweep = math.radians(rng.uniform(0, 40))
    dihedral = math.radians(rng.uniform(-3, 8))
    twist = math.radians(rng.uniform(-6, 2))  # at the tip, about the quarter chord
    x = [0.5 * (1 - math.cos(math.pi * i / nc)) for i in range(nc + 1)]
    # x[0] = 0 is the leading edge, one point; a sharp trailing edge x[nc] = 1 is one point too.
    stations = [half_span * (-1 + j / ns) for j in range(2 * ns + 1)]
    if rng.random() < 0.5:  # clustered at the tips, as for tip vortices
        stations = [half_span * math.copysign(math.sin(0.5 * math.pi * abs(s) / half_span), s) for s in stations]
    pts, rings = [], []
    for y in stations:
        eta = abs(y) / half_span
        c = 1 - (1 - taper) * eta
        tw = twist * eta
        x0 = abs(y) * math.tan(sweep) + 0.25 * (1 - c)
        z0 = abs(y) * math.tan(dihedral)
        up, lo = section(x, t, m, p, blunt)
        # ring: leading edge, upper surface to the trailing edge, lower surface back (no repeated points)
        loop = [up[0]] + up[1:] + ([lo[nc]] if blunt else []) + lo[nc - 1:0:-1]
        ring = []
        for (sx, sz) in loop:
            px, pz = (sx - 0.25) * c, sz * c  # twist about the quarter chord
            px, pz = px * math.cos(tw) + pz * math.sin(tw), -px * math.sin(tw) + pz * math.cos(tw)
            ring.append(len(pts))
            pts.append((x0 + 0.25 * c + px, y, z0 + pz))
        rings.append(ring)
    faces = []
    n = len(rings[0])
    for a, b in zip(rings, rings[1:]):  # y increases from a to b
        for i in range(n):
            j = (i + 1) % n
            faces += [(a[i], b[i], b[j]), (a[i], b[j], a[j])]
    # Tip caps: quads between upper and lower points of the same chord station. ring[k] for k = 1..nc is the
    # upper surface at x[k]; the lower surface at x[k] is ring[n - k] (blunt: ring[nc + 1] is the lower
    # trailing-edge point, sharp: ring[nc] is shared).
    def lower(r, k):
        return r[0] if k == 0 else r[n - k] if not blunt else (r[nc + 1] if k == nc else r[n - k])
    def cap(r, flip):
        tris = []
        for k in range(nc):
            u0, u1, l0, l1 = r[k], r[k + 1], lower(r, k), lower(r, k + 1)
            if k == 0:
                tris.append((u0, u1, l1))
            elif not blunt and k == nc - 1:
                tris.append((u0, u1, l0))
            else:
                tris += [(u0, u1, l1), (u0, l1, l0)]
        return [(f[0], f[2], f[1]) if flip else f for f in tris]
    tip = cap(rings[-1], True) + cap(rings[0], False)
    # orient outward: the signed volume of the wing must be positive
    vol = 0.0
    for f in faces + tip:
        a, b, c = (pts[i] for i in f)
        vol += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]))
    if vol < 0:
        faces = [(f[0], f[2], f[1]) for f in faces]
        tip = [(f[0], f[2], f[1]) for f in tip]
    desc = "NACA %d%d%02d%s, %d x %d, half span %.2f, taper %.2f, sweep %.0f, dihedral %.1f, twist %.1f" % (
        round(m * 100), round(p * 10) if m else 0, round(t * 100), " blunt TE" if blunt else " sharp TE", nc, 2 * ns,
        half_span, taper, math.degrees(sweep), math.degrees(dihedral), math.degrees(twist))
    return pts, faces, tip, desc


def main():
    seed, out = int(sys.argv[1]), sys.argv[2]
    pts, faces, tip, desc = wing(seed)
    with open(out, "w") as o:
        o.write("# %s\n" % desc)
        for p in pts:
            o.write("v %.12g %.12g %.12g\n" % p)
        o.write("g wing\n")
        for f in faces:
            o.write("f %d %d %d\n" % tuple(i + 1 for i in f))
        o.write("g tips\n")
        for f in tip:
            o.write("f %d %d %d\n" % tuple(i + 1 for i in f))
    print(desc)


if __name__ == "__main__":
    main()
