#!/usr/bin/env python3
# eikomesh — turn gmsh's MSH 2.2 surface mesh of ball_valve.geo into a named, checked ascii STL.
# SPDX-License-Identifier: AGPL-3.0-or-later
"""usage: msh2stl.py IN.msh OUT.stl [--json OUT.json]

Writes one `solid` per physical surface (named by its physical name), after
  * welding nodes (gmsh already shares nodes between surfaces; welding on coordinates is a guard),
  * orienting every triangle so the right-hand normal points out of the fluid (BFS over edges,
    then a global flip if the divergence-theorem volume is negative),
  * checking: closed (every edge in exactly two triangles), consistently oriented, volume > 0.
Also lists the points where four geometric surfaces (gmsh entities) meet: the paper's Fig. 2
singularity points. Exits 1 (and writes nothing) when a check fails. Only the standard library.
"""
import json, math, sys
from collections import defaultdict, deque


def read_msh22(path):
    """-> nodes {id: (x,y,z)}, triangles [(phys, elem, [n0,n1,n2])], physical names {tag: name}"""
    nodes, tris, names = {}, [], {}
    with open(path) as f:
        lines = iter(f.read().splitlines())
    for ln in lines:
        if ln == '$MeshFormat':
            ver = next(lines).split()[0]
            if not ver.startswith('2'):
                sys.exit('%s: expected MSH 2.2 (gmsh -format msh22), got %s' % (path, ver))
        elif ln == '$PhysicalNames':
            for _ in range(int(next(lines))):
                dim, tag, name = next(lines).split(maxsplit=2)
                if dim == '2':
                    names[int(tag)] = name.strip('"')
        elif ln == '$Nodes':
            for _ in range(int(next(lines))):
                t = next(lines).split()
                nodes[int(t[0])] = tuple(float(v) for v in t[1:4])
        elif ln == '$Elements':
            for _ in range(int(next(lines))):
                t = [int(v) for v in next(lines).split()]
                if t[1] == 2:  # 3-node triangle
                    ntag = t[2]
                    tris.append((t[3], t[4], t[3 + ntag:3 + ntag + 3]))
    return nodes, tris, names


def sub(a, b): return (a[0] - b[0], a[1] - b[1], a[2] - b[2])
def cross(a, b): return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
def dot(a, b): return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    nodes, tris, names = read_msh22(argv[1])
    if not tris:
        sys.exit('%s: no triangles' % argv[1])
    # weld on coordinates (rounded to 1e-9 in)
    key2id, remap, pts = {}, {}, []
    for nid, p in nodes.items():
        k = tuple(round(c, 9) for c in p)
        if k not in key2id:
            key2id[k] = len(pts)
            pts.append(p)
        remap[nid] = key2id[k]
    T = [[remap[n] for n in t[2]] for t in tris]
    phys = [t[0] for t in tris]
    ent = [t[1] for t in tris]
    # edge -> triangles
    e2t = defaultdict(list)
    for i, t in enumerate(T):
        for k in range(3):
            a, b = t[k], t[(k + 1) % 3]
            e2t[(min(a, b), max(a, b))].append(i)
    bad = [e for e, ts in e2t.items() if len(ts) != 2]
    if bad:
        sys.exit('not closed: %d edges not shared by exactly two triangles, e.g. near %s'
                 % (len(bad), pts[bad[0][0]]))
    degenerate = [i for i, t in enumerate(T) if len(set(t)) < 3]
    if degenerate:
        sys.exit('%d degenerate triangles' % len(degenerate))

    def has_dir(t, a, b):
        return any(t[k] == a and t[(k + 1) % 3] == b for k in range(3))
    # orient consistently by BFS per connected component
    seen = [False] * len(T)
    shells = 0
    for s in range(len(T)):
        if seen[s]:
            continue
        shells += 1
        seen[s] = True
        q = deque([s])
        while q:
            i = q.popleft()
            t = T[i]
            for k in range(3):
                a, b = t[k], t[(k + 1) % 3]
                for j in e2t[(min(a, b), max(a, b))]:
                    if j == i or seen[j]:
                        continue
                    if has_dir(T[j], a, b):  # same direction -> flip j
                        T[j] = [T[j][0], T[j][2], T[j][1]]
                    seen[j] = True
                    q.append(j)
    if shells != 1:
        sys.exit('expected one shell, got %d' % shells)
    vol = sum(dot(pts[t[0]], cross(pts[t[1]], pts[t[2]])) for t in T) / 6.0
    if vol < 0:
        T = [[t[0], t[2], t[1]] for t in T]
        vol = -vol
    # consistency check: every directed edge used once
    directed = set()
    for t in T:
        for k in range(3):
            d = (t[k], t[(k + 1) % 3])
            if d in directed:
                sys.exit('inconsistent orientation (non-orientable?) at %s' % (pts[d[0]],))
            directed.add(d)
    # four-surface points: nodes touching >= 4 gmsh surface entities
    node_ents = defaultdict(set)
    for t, e in zip(T, ent):
        for n in t:
            node_ents[n].add(e)
    four = sorted((pts[n] for n, es in node_ents.items() if len(es) >= 4), key=lambda p: (p[2], p[1]))
    # write
    out = []
    area = 0.0
    for tag in sorted(set(phys)):
        name = names.get(tag, 'patch%d' % tag)
        out.append('solid %s' % name)
        for t, ph in zip(T, phys):
            if ph != tag:
                continue
            p0, p1, p2 = (pts[n] for n in t)
            nv = cross(sub(p1, p0), sub(p2, p0))
            ln = math.sqrt(dot(nv, nv))
            area += 0.5 * ln
            nv = tuple(c / ln for c in nv)
            out.append('  facet normal %.9e %.9e %.9e' % nv)
            out.append('    outer loop')
            for p in (p0, p1, p2):
                out.append('      vertex %.12e %.12e %.12e' % p)
            out.append('    endloop')
            out.append('  endfacet')
        out.append('endsolid %s' % name)
    with open(argv[2] + '.tmp', 'w') as f:
        f.write('\n'.join(out) + '\n')
    import os
    os.replace(argv[2] + '.tmp', argv[2])
    info = {'file': argv[2], 'triangles': len(T), 'vertices': len(pts), 'volume': vol, 'area': area,
            'patches': {names.get(t, str(t)): phys.count(t) for t in sorted(set(phys))},
            'four_surface_points': [list(p) for p in four]}
    if '--json' in argv:
        with open(argv[argv.index('--json') + 1], 'w') as f:
            json.dump(info, f, indent=1)
    print(json.dumps(info))


if __name__ == '__main__':
    main(sys.argv)
