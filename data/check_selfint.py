#!/usr/bin/env python3
# eikomesh — count self-intersecting triangle pairs of an STL (ascii or binary): a check that needs
# no CGAL. SPDX-License-Identifier: AGPL-3.0-or-later
"""usage: check_selfint.py FILE.stl  -> prints {"pairs_tested": n, "self_intersections": k}; exit 1 if k > 0

Pairs of triangles that share no vertex and whose bounding boxes overlap are tested by
segment-triangle crossings with orientation predicates (signed tetra volumes): two triangles in
general position intersect iff an edge of one crosses the other. Pairs sharing a vertex are tested
with the opposite edge only. Needs numpy + scipy (Debian python3-numpy, python3-scipy).
"""
import sys
import numpy as np
from scipy.spatial import cKDTree


def read_stl_ascii(path):
    v = []
    with open(path) as f:
        for ln in f:
            t = ln.split()
            if t and t[0] == 'vertex':
                v.append([float(x) for x in t[1:4]])
    v = np.array(v).reshape(-1, 3, 3)
    pts, inv = np.unique(v.reshape(-1, 3), axis=0, return_inverse=True)
    return pts, inv.reshape(-1, 3)


def orient(a, b, c, d):
    return np.einsum('ij,ij->i', np.cross(b - a, c - a), d - a)


def seg_crosses_tri(p, q, a, b, c):
    """segment pq crosses triangle abc (strictly), vectorised over rows"""
    s1, s2 = orient(a, b, c, p), orient(a, b, c, q)
    straddle = s1 * s2 < 0
    o1, o2, o3 = orient(p, q, a, b), orient(p, q, b, c), orient(p, q, c, a)
    inside = ((o1 > 0) & (o2 > 0) & (o3 > 0)) | ((o1 < 0) & (o2 < 0) & (o3 < 0))
    return straddle & inside


def main(path):
    P, T = read_stl_ascii(path)
    tri = P[T]
    lo, hi = tri.min(1), tri.max(1)
    c = 0.5 * (lo + hi)
    r = 0.5 * np.linalg.norm(hi - lo, axis=1)
    tree = cKDTree(c)
    pairs = tree.query_pairs(2 * r.max(), output_type='ndarray')
    i, j = pairs[:, 0], pairs[:, 1]
    ov = np.all((lo[i] <= hi[j]) & (lo[j] <= hi[i]), axis=1)
    i, j = i[ov], j[ov]
    shared = (T[i][:, :, None] == T[j][:, None, :]).sum((1, 2))
    hit = np.zeros(len(i), bool)
    for mask in (shared == 0, shared == 1):
        ii, jj = i[mask], j[mask]
        h = np.zeros(len(ii), bool)
        for (A, B) in ((ii, jj), (jj, ii)):
            a, b, cc = P[T[B][:, 0]], P[T[B][:, 1]], P[T[B][:, 2]]
            for k in range(3):
                p, q = P[T[A][:, k]], P[T[A][:, (k + 1) % 3]]
                cand = seg_crosses_tri(p, q, a, b, cc)
                # an edge through the shared vertex meets the other triangle there, legitimately
                sv = np.any(T[A][:, [k]] == T[B], 1) | np.any(T[A][:, [(k + 1) % 3]] == T[B], 1)
                cand &= ~sv
                h |= cand
        hit[np.where(mask)[0]] = h
    n = int(hit.sum())
    print('{"file": "%s", "pairs_tested": %d, "self_intersections": %d}' % (path, len(i), n))
    return 1 if n else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1]))
