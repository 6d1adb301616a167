// eikomesh tests — a TetGen output walked face by face: how often each face is used, the volume, and
// that every neighbour slot names a tet sharing that face (the subdomain tests' conformity check).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "core/TetgenRun.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

struct TetWalk {
    std::map<std::array<std::int32_t, 3>, int> uses; ///< sorted face -> tets using it
    double volume = 0;                               ///< sum of |tet volume|
};

/// Fills `in` with the PLC of points `pts` and triangles `tris` (points not on a triangle are isolated
/// vertices, as the core's seeds).
inline void fillPlc(tetgenio& in, const std::vector<eiko::Vec3>& pts, const std::vector<eiko::Tri>& tris)
{
    in.firstnumber = 0;
    in.numberofpoints = static_cast<int>(pts.size());
    in.pointlist = new REAL[3 * pts.size()];
    for (std::size_t i = 0; i < pts.size(); ++i)
        for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = pts[i][k];
    eiko::setTriangleFacets(in, tris);
}

/// TetGen run on the PLC of fillPlc.
inline eiko::TetOutput tetrahedralizePlc(const std::vector<eiko::Vec3>& pts, const std::vector<eiko::Tri>& tris,
                                         const std::string& switches)
{
    tetgenio in;
    fillPlc(in, pts, tris);
    return eiko::runTetgen(switches, in);
}

/// Walks `all`: no tet is flat, and the tet across slot j shares exactly the face opposite corner j.
inline TetWalk walkTets(const eiko::TetOutput& all)
{
    TetWalk w;
    for (int t = 0; t < all.numberoftetrahedra; ++t) {
        const int* v = all.tetrahedronlist + 4 * t;
        auto P = [&](int i) {
            return eiko::Vec3(all.pointlist[3 * v[i]], all.pointlist[3 * v[i] + 1], all.pointlist[3 * v[i] + 2]);
        };
        const double vt = (P(1) - P(0)).dot((P(2) - P(0)).cross(P(3) - P(0))) / 6;
        EXPECT_NE(vt, 0) << "tet " << t;
        w.volume += std::abs(vt);
        for (int j = 0; j < 4; ++j) {
            std::array<std::int32_t, 3> f;
            int k = 0;
            for (int i = 0; i < 4; ++i)
                if (i != j) f[k++] = v[i];
            std::sort(f.begin(), f.end());
            ++w.uses[f];
            const int u = all.neighborlist[4 * t + j];
            if (u < 0) continue;
            const int* n = all.tetrahedronlist + 4 * u;
            int shared = 0;
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b) shared += n[a] == v[b];
            EXPECT_EQ(shared, 3) << "tet " << t << " slot " << j;
        }
    }
    return w;
}

/// The faces used by one tet only (the boundary); every face is used at most twice.
inline void onceUsedFaces(const TetWalk& w, std::set<std::array<std::int32_t, 3>>& boundary)
{
    for (const auto& [f, n] : w.uses) {
        ASSERT_LE(n, 2);
        if (n == 1) boundary.insert(f);
    }
}

/// The triangles as sorted node triples.
inline std::set<std::array<std::int32_t, 3>> sortedTriangles(const std::vector<eiko::Tri>& tris)
{
    std::set<std::array<std::int32_t, 3>> s;
    for (std::array<std::int32_t, 3> f : tris) {
        std::sort(f.begin(), f.end());
        s.insert(f);
    }
    return s;
}
