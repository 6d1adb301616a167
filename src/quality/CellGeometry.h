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

/// Face centre and area vector as OpenFOAM computes them (primitiveMesh::makeFaceCentresAndAreas):
/// a triangle's centroid; a polygon's area-weighted centroid of the triangles (p_i, p_i+1, mean).
/// `pt(i)` returns the i-th of the m face nodes.
template <class PointOf>
void foamFaceCentre(int m, const PointOf& pt, Vec3& centre, Vec3& area)
{
    if (m == 3) {
        centre = (pt(0) + pt(1) + pt(2)) / 3.0;
        area = 0.5 * (pt(1) - pt(0)).cross(pt(2) - pt(0));
        return;
    }
    Vec3 mean = Vec3::Zero();
    for (int i = 0; i < m; ++i) mean += pt(i);
    mean /= m;
    Vec3 sumN = Vec3::Zero(), sumAc = Vec3::Zero();
    double sumA = 0;
    for (int i = 0; i < m; ++i) {
        const Vec3 &a = pt(i), &b = pt((i + 1) % m);
        const Vec3 n = (b - a).cross(mean - a);
        const double l = n.norm();
        sumN += n;
        sumA += l;
        sumAc += l * (a + b + mean);
    }
    centre = sumA > 0 ? Vec3(sumAc / (3.0 * sumA)) : mean;
    area = 0.5 * sumN;
}

/// Cell centre as OpenFOAM computes it (primitiveMesh::makeCellCentresAndVols): pyramids from the
/// mean of the face centres to each face, centroid weighted by their volumes.
template <class PointOf>
Vec3 foamCellCentre(CellType t, const PointOf& pt)
{
    std::array<std::int8_t, 4> fs[6];
    const int nf = cellFaces(t, fs);
    Vec3 fc[6], fa[6], est = Vec3::Zero();
    for (int f = 0; f < nf; ++f) {
        const int m = fs[f][3] >= 0 ? 4 : 3;
        foamFaceCentre(m, [&](int i) { return Vec3(pt(fs[f][i])); }, fc[f], fa[f]);
        est += fc[f];
    }
    est /= nf;
    Vec3 acc = Vec3::Zero();
    double vol = 0;
    for (int f = 0; f < nf; ++f) {
        const double v = std::max(fa[f].dot(fc[f] - est), 1e-300);
        acc += v * (0.75 * fc[f] + 0.25 * est);
        vol += v;
    }
    return vol > 0 ? Vec3(acc / vol) : est;
}

/// OpenFOAM's cell aspect ratio (primitiveMeshTools::cellClosedness, checkMesh's bound 1000): the
/// larger of the ratio of the largest to the smallest component of Σ|S_f| (face area vectors,
/// component-wise magnitudes) and (1/6) Σ_i (Σ|S_f|)_i / V^(2/3).
template <class PointOf>
double foamCellAspectRatio(CellType t, const PointOf& pt)
{
    std::array<std::int8_t, 4> fs[6];
    const int nf = cellFaces(t, fs);
    Vec3 sum = Vec3::Zero();
    for (int f = 0; f < nf; ++f) {
        const int m = fs[f][3] >= 0 ? 4 : 3;
        Vec3 c, a;
        foamFaceCentre(m, [&](int i) { return Vec3(pt(fs[f][i])); }, c, a);
        sum += a.cwiseAbs();
    }
    const double v = std::max(std::abs(cellVolume(t, pt)), 1e-300);
    const double ratio = sum.maxCoeff() / (sum.minCoeff() + 1e-300);
    return std::max(ratio, sum.sum() / 6.0 / std::pow(v, 2.0 / 3.0));
}

/// OpenFOAM's face skewness of an internal face (primitiveMeshTools::faceSkewness, the quantity
/// checkMesh bounds by 4): distance from the face centre to where the owner–neighbour centre line
/// crosses the face plane, over the face's extent in that direction (at least 0.2 |d|).
/// With the face's centre `fc` and area vector `fa` (foamFaceCentre) already at hand.
template <class PointOf>
double foamFaceSkewness(int m, const PointOf& pt, const Vec3& fc, const Vec3& fa, const Vec3& ownCentre,
                        const Vec3& neiCentre)
{
    const Vec3 cpf = fc - ownCentre, d = neiCentre - ownCentre;
    const Vec3 sv = cpf - (fa.dot(cpf) / (fa.dot(d) + 1e-300)) * d;
    const double ls = sv.norm();
    const Vec3 svHat = sv / (ls + 1e-300);
    double fd = 0.2 * d.norm() + 1e-300;
    for (int i = 0; i < m; ++i) fd = std::max(fd, std::abs(svHat.dot(pt(i) - fc)));
    return ls / fd;
}

template <class PointOf>
double foamFaceSkewness(int m, const PointOf& pt, const Vec3& ownCentre, const Vec3& neiCentre)
{
    Vec3 fc, fa;
    foamFaceCentre(m, pt, fc, fa);
    return foamFaceSkewness(m, pt, fc, fa, ownCentre, neiCentre);
}

/// OpenFOAM's skewness of a boundary face (primitiveMeshTools::boundaryFaceSkewness): that of an
/// internal face whose neighbour's centre is the owner's mirror image in the face plane.
template <class PointOf>
double foamBoundaryFaceSkewness(int m, const PointOf& pt, const Vec3& fc, const Vec3& fa, const Vec3& ownCentre)
{
    const Vec3 n = fa.normalized();
    return foamFaceSkewness(m, pt, fc, fa, ownCentre, Vec3(ownCentre + 2.0 * n * n.dot(fc - ownCentre)));
}

template <class PointOf>
double foamBoundaryFaceSkewness(int m, const PointOf& pt, const Vec3& ownCentre)
{
    Vec3 fc, fa;
    foamFaceCentre(m, pt, fc, fa);
    return foamBoundaryFaceSkewness(m, pt, fc, fa, ownCentre);
}

/// OpenFOAM's tetrahedron quality (tetrahedron::quality): signed volume of (a, b, c, d) over that of the
/// regular tet with the same circumradius; ~0 for a flat one (circumradius capped at 1e15 like OpenFOAM's `great`).
inline double foamTetQuality(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    const Vec3 u = b - a, v = c - a, w = d - a;
    const double det = u.dot(v.cross(w));
    const Vec3 num = u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v);
    const double r = std::abs(det) < 1e-150 ? 1e15 : std::min(num.norm() / (2 * std::abs(det)), 1e15);
    return (det / 6.0) / (8.0 / (9.0 * std::sqrt(3.0)) * r * r * r + 1e-150);
}

/// OpenFOAM's face tets (polyMeshTetDecomposition::checkFaceTets, run by checkMesh -allGeometry; the tet
/// decomposition particle tracking and cellPoint interpolation use): every tet (p_i, p_i+1, face centre, cell
/// centre) has the sign of its side, and some fan from one face node makes only positive tets (quality above
/// 1e-30) with the owner's centre and with the neighbour's (`nei`, null for a boundary face). The m nodes
/// `pt(i)` are ordered with the right-hand normal out of the cell whose centre is `own`; `fc` from
/// foamFaceCentre. Triangles pass exactly when their face pyramids do; a quad fails when twisted against a
/// close cell centre (a thick prism over a narrow triangle whose lateral edges lean apart).
template <class PointOf>
bool foamFaceTetsOk(int m, const PointOf& pt, const Vec3& fc, const Vec3& own, const Vec3* nei)
{
    constexpr double tol = 1e-30; // OpenFOAM's minTetQuality, sqr(small)
    for (int i = 0; i < m; ++i) {
        const Vec3 a = pt(i), b = pt((i + 1) % m);
        if (foamTetQuality(a, b, fc, own) > -tol) return false;
        if (nei && foamTetQuality(a, b, fc, *nei) < tol) return false;
    }
    for (int base = 0; base < m; ++base) {
        double q = std::numeric_limits<double>::infinity();
        const Vec3 p0 = pt(base);
        for (int t = 1; t < m - 1; ++t) {
            const Vec3 a = pt((base + t) % m), b = pt((base + t + 1) % m);
            q = std::min(q, foamTetQuality(own, p0, a, b));
            if (nei) q = std::min(q, foamTetQuality(*nei, p0, b, a));
        }
        if (q > tol) return true;
    }
    return false;
}

} // namespace eiko
