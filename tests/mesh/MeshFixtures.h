// Small analytic fixtures for the core / mesh / mesh_io tests: an icosphere, a quad-faced cube, and
// prism/hex layers extruded by hand (so that these tests do not depend on the layers stage).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "layers/LayerStack.h"
#include "mesh/HybridMesh.h"
#include "surface/Surface.h"
#include "surface/Primitives.h"

#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace eiko::test {

/// Icosahedron subdivided `levels` times, projected on a sphere of radius r, outward triangles.
inline Surface icosphere(int levels, double r = 1.0, const Vec3& centre = Vec3::Zero())
{
    return eiko::icosphere(levels, r, centre);
}

/// Cube [0,a]^3 with n×n quads per side, outward; patch per side when `sixPatches`.
inline Surface quadCube(int n, double a = 1.0, bool sixPatches = false)
{
    Surface s = eiko::cubeSurface(n, a, sixPatches);
    s.source = "quadCube";
    return s;
}

/// Hand-made layers: node i of layer k at p_i + d_k n_i (n_i the area-weighted vertex normal, pointing
/// into the fluid: inward for an internal flow, outward for an external one). Wedges from triangles,
/// hexes from quads; the core is the last layer's top, no un-layered patches.
inline LayerStack extrude(const Surface& s, const std::vector<double>& d, bool external)
{
    LayerStack L;
    const std::size_t n = s.numPoints();
    std::vector<Vec3> normal(n, Vec3::Zero());
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        for (int k = 0; k < Surface::arity(s.faces[f]); ++k) normal[s.faces[f][k]] += s.faceAreaVector(f);
    for (auto& v : normal) v = (external ? 1.0 : -1.0) * v.normalized();
    L.points = s.points;
    for (double dk : d)
        for (std::size_t i = 0; i < n; ++i) L.points.push_back(s.points[i] + dk * normal[i]);
    L.numLayers = static_cast<int>(d.size());
    L.layerDistance = d;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const auto& F = s.faces[f];
        const int m = Surface::arity(F);
        // base face oriented into the cell: against the fluid-side normal of the face
        std::int32_t base[4];
        for (int k = 0; k < m; ++k) base[k] = F[k];
        if (!external) std::reverse(base, base + m); // internal: the outward face points away from the cell
        for (int l = 0; l < L.numLayers; ++l) {
            std::int32_t c[8];
            for (int k = 0; k < m; ++k) {
                c[k] = base[k] + static_cast<std::int32_t>(l * n);
                c[k + m] = base[k] + static_cast<std::int32_t>((l + 1) * n);
            }
            L.cells.addCell(m == 3 ? CellType::Wedge : CellType::Hex, c, static_cast<Region>(l + 1), s.facePatch[f]);
        }
        // wall face, out of the fluid: internal = the outward face; external = reversed
        Surface::Face w = F;
        if (external) std::reverse(w.begin(), w.begin() + m);
        L.boundaryFaces.push_back(w);
        L.boundaryPatch.push_back(s.facePatch[f]);
    }
    L.core.patchNames = s.patchNames;
    L.core.source = s.source;
    const std::size_t top = static_cast<std::size_t>(L.numLayers) * n;
    for (std::size_t i = 0; i < n; ++i) {
        L.core.points.push_back(L.points[top + i]);
        L.corePointId.push_back(static_cast<std::int32_t>(top + i));
    }
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        Surface::Face F = s.faces[f];
        const int m = Surface::arity(F);
        if (external) std::reverse(F.begin(), F.begin() + m); // out of the fluid = into the body
        L.core.faces.push_back(F);
        L.core.facePatch.push_back(s.facePatch[f]);
    }
    L.coreFaceIsBoundary.assign(s.numFaces(), 0);
    L.wallFacesFullThickness = 1;
    L.thicknessReached = 1;
    L.minThicknessRatio = 1;
    return L;
}

/// Appends the box [lo, hi] as n^3 cubes, each split into the 6 Kuhn tetrahedra around its diagonal
/// (conforming, positive volume, region core): point (i, j, k) at lo + (hi - lo) .* (i, j, k) / n, numbered
/// i + (n + 1) (j + (n + 1) k) after the points already there. A side of the box may run backwards.
inline void addKuhnBox(HybridMesh& m, int n, const Vec3& lo, const Vec3& hi)
{
    const int base = static_cast<int>(m.points.size());
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i)
                m.points.push_back(lo + (hi - lo).cwiseProduct(Vec3(i, j, k)) / n);
    auto id = [&](int i, int j, int k) { return static_cast<std::int32_t>(base + i + (n + 1) * (j + (n + 1) * k)); };
    const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (const auto& p : perms) {
                    int c[3] = {i, j, k};
                    std::int32_t v[4];
                    v[0] = id(c[0], c[1], c[2]);
                    for (int a = 0; a < 3; ++a) {
                        ++c[p[a]];
                        v[a + 1] = id(c[0], c[1], c[2]);
                    }
                    const Vec3& p0 = m.points[v[0]];
                    if ((m.points[v[1]] - p0).dot((m.points[v[2]] - p0).cross(m.points[v[3]] - p0)) < 0) std::swap(v[1], v[2]);
                    m.addCell(CellType::Tet, v, kCoreRegion);
                }
}

} // namespace eiko::test
