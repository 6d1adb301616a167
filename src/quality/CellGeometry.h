// eikomesh — header-only cell geometry shared by the quality report and the layers' validity check:
// corner Jacobians, face lists, volume. Header-only so that eiko_layers needs no link to eiko_quality.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Node orders and orientation are those of HybridMesh.h (VTK/Gmsh order, base face's right-hand
// normal pointing into the cell).
#pragma once

#include "mesh/HybridMesh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace eiko {

/// One corner of a cell: the Jacobian there is det(p[e1]-p[c], p[e2]-p[c], p[e3]-p[c]) — for the
/// trilinear (or linear) map of the cell the determinant at that corner, positive when valid.
struct CellCorner { std::int8_t c, e1, e2, e3; };

/// The corners checked for a cell kind: every node of tets, wedges and hexes; for a pyramid the four
/// base corners and the apex once per base edge. Returns the count (at most 8), fills `out`.
inline int cellCorners(CellType t, CellCorner* out)
{
    int n = 0;
    auto ring = [&](int base, int m, int up, bool top) {
        // corner i of a ring of m nodes: (next - i, prev - i, above - i); for the top ring the third
        // edge is (i - below), i.e. the same right-handed frame as at the base.
        for (int i = 0; i < m; ++i) {
            const int ci = base + i, nx = base + (i + 1) % m, pv = base + (i + m - 1) % m;
            if (!top) out[n++] = {std::int8_t(ci), std::int8_t(nx), std::int8_t(pv), std::int8_t(up + i)};
            else out[n++] = {std::int8_t(ci), std::int8_t(nx), std::int8_t(pv), std::int8_t(-1 - (up + i))};
        }
    };
    switch (t) {
    case CellType::Tet:
        for (int i = 0; i < 3; ++i)
            out[n++] = {std::int8_t(i), std::int8_t((i + 1) % 3), std::int8_t((i + 2) % 3), 3};
        out[n++] = {3, 1, 0, 2};
        break;
    case CellType::Pyramid:
        for (int i = 0; i < 4; ++i)
            out[n++] = {std::int8_t(i), std::int8_t((i + 1) % 4), std::int8_t((i + 3) % 4), 4};
        for (int i = 0; i < 4; ++i)
            out[n++] = {4, std::int8_t((i + 1) % 4), std::int8_t(i), std::int8_t((i + 2) % 4)};
        break;
    case CellType::Wedge:
        ring(0, 3, 3, false);
        ring(3, 3, 0, true);
        break;
    case CellType::Hex:
        ring(0, 4, 4, false);
        ring(4, 4, 0, true);
        break;
    }
    return n;
}

/// Corner Jacobian determinants of one cell. `pt(i)` returns the position of the cell's i-th node.
/// det[k] is the raw determinant at corner k, scaled[k] the same divided by the three edge lengths
/// (1 for a right-angled corner, in [-1, 1]). Returns the corner count.
template <class PointOf>
int cornerJacobians(CellType t, const PointOf& pt, double* det, double* scaled)
{
    CellCorner cs[8];
    const int n = cellCorners(t, cs);
    for (int k = 0; k < n; ++k) {
        const Vec3 p = pt(cs[k].c);
        const Vec3 a = pt(cs[k].e1) - p, b = pt(cs[k].e2) - p;
        // e3 < 0 encodes "from the node below to this node" (top ring of wedges and hexes).
        const Vec3 c = cs[k].e3 >= 0 ? Vec3(pt(cs[k].e3) - p) : Vec3(p - pt(-1 - cs[k].e3));
        const double d = a.dot(b.cross(c));
        const double l = a.norm() * b.norm() * c.norm();
        det[k] = d;
        scaled[k] = l > 0 ? d / l : (d > 0 ? 1.0 : (d < 0 ? -1.0 : 0.0));
    }
    return n;
}

/// The faces of a cell kind, each oriented with its right-hand normal pointing OUT of the cell;
/// a triangle has f[3] == -1. Returns the face count.
inline int cellFaces(CellType t, std::array<std::int8_t, 4>* out)
{
    using F = std::array<std::int8_t, 4>;
    static const F tet[] = {{0, 2, 1, -1}, {0, 1, 3, -1}, {1, 2, 3, -1}, {2, 0, 3, -1}};
    static const F pyr[] = {{0, 3, 2, 1}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}};
    static const F wed[] = {{0, 2, 1, -1}, {3, 4, 5, -1}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}};
    static const F hex[] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                            {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
    const F* src = nullptr;
    int n = 0;
    switch (t) {
    case CellType::Tet: src = tet; n = 4; break;
    case CellType::Pyramid: src = pyr; n = 5; break;
    case CellType::Wedge: src = wed; n = 5; break;
    case CellType::Hex: src = hex; n = 6; break;
    }
    std::copy(src, src + n, out);
    return n;
}

/// Volume of a cell: the sum of the tetrahedra (cell centroid, face triangle), quads split into four
/// triangles around their centroid, so it is exact for planar faces and well defined for warped ones.
template <class PointOf>
double cellVolume(CellType t, const PointOf& pt)
{
    const int nn = cellNodeCount(t);
    Vec3 g = Vec3::Zero();
    for (int i = 0; i < nn; ++i) g += pt(i);
    g /= nn;
    std::array<std::int8_t, 4> fs[6];
    const int nf = cellFaces(t, fs);
    double v6 = 0;
    for (int f = 0; f < nf; ++f) {
        const int m = fs[f][3] >= 0 ? 4 : 3;
        if (m == 3) {
            v6 += (pt(fs[f][0]) - g).dot((pt(fs[f][1]) - g).cross(pt(fs[f][2]) - g));
        } else {
            Vec3 fc = Vec3::Zero();
            for (int i = 0; i < 4; ++i) fc += pt(fs[f][i]);
            fc /= 4;
            for (int i = 0; i < 4; ++i)
                v6 += (pt(fs[f][i]) - g).dot((pt(fs[f][(i + 1) % 4]) - g).cross(fc - g));
        }
    }
    return v6 / 6.0;
}

} // namespace eiko
