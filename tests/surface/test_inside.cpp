// Point-in-closed-surface (surface/Inside.h) against the analytic answer: a sphere, a spherical
// shell (two nested surfaces: parity, not orientation), and a cube whose faces, edges and vertices
// lie on lattice planes that the query points share (the exact grazing cases).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Inside.h"
#include "surface/Primitives.h"

#include <gtest/gtest.h>

#include <random>

using namespace eiko;

namespace {

std::vector<std::array<std::int32_t, 3>> triangles(const Surface& s)
{
    std::vector<std::array<std::int32_t, 3>> t;
    for (const auto& f : s.faces) {
        t.push_back({f[0], f[1], f[2]});
        if (Surface::isQuad(f)) t.push_back({f[0], f[2], f[3]});
    }
    return t;
}

} // namespace

TEST(Inside, SphereMatchesRadiusAwayFromTheFacets)
{
    const Surface s = icosphere(3); // facets within 0.5 % of the unit sphere
    const InsideTest inside(s.points, triangles(s));
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    int tested = 0;
    for (int i = 0; i < 4000; ++i) {
        const Vec3 x(u(rng), u(rng), u(rng));
        const double r = x.norm();
        if (std::abs(r - 1) < 0.02) continue;
        EXPECT_EQ(inside(x), r < 1) << x.transpose();
        ++tested;
    }
    EXPECT_GT(tested, 3500);
}

TEST(Inside, ShellIsParityNotOrientation)
{
    Surface outer = icosphere(2, 1.0), inner = icosphere(2, 0.5);
    std::vector<Vec3> pts = outer.points;
    auto tris = triangles(outer);
    const auto n = static_cast<std::int32_t>(pts.size());
    pts.insert(pts.end(), inner.points.begin(), inner.points.end());
    for (auto t : triangles(inner)) tris.push_back({t[0] + n, t[1] + n, t[2] + n}); // same orientation as outer
    const InsideTest inside(pts, tris);
    EXPECT_FALSE(inside(Vec3(0, 0, 0)));
    EXPECT_FALSE(inside(Vec3(0.1, 0.2, -0.1)));
    EXPECT_TRUE(inside(Vec3(0.75, 0, 0)));
    EXPECT_TRUE(inside(Vec3(0, -0.7, 0.2)));
    EXPECT_FALSE(inside(Vec3(1.2, 0, 0)));
}

TEST(Inside, CubeLatticePointsIncludingGrazingRays)
{
    // 4×4 quads per side, split into triangles: query points on the lattice of its vertices' planes
    // (x, y, z in multiples of 1/8, so many lie in a face's or an edge's plane) and on the surface.
    const Surface s = cubeSurface(4);
    const InsideTest inside(s.points, triangles(s));
    for (int i = -2; i <= 10; ++i)
        for (int j = -2; j <= 10; ++j)
            for (int k = -2; k <= 10; ++k) {
                const Vec3 x(i / 8.0, j / 8.0, k / 8.0);
                const bool interior = i > 0 && i < 8 && j > 0 && j < 8 && k > 0 && k < 8;
                const bool onSurface = i >= 0 && i <= 8 && j >= 0 && j <= 8 && k >= 0 && k <= 8 && !interior;
                if (onSurface) EXPECT_TRUE(inside(x)) << "on the surface: " << x.transpose();
                else EXPECT_EQ(inside(x), interior) << x.transpose();
            }
}
