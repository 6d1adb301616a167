// SPDX-License-Identifier: AGPL-3.0-or-later
// Exact predicates against integer arithmetic: coordinates are multiples of 2^-k with small
// numerators, so the determinant is an exact __int128 after scaling.
#include "surface/Predicates.h"
#include "surface/SelfIntersection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace eiko;

namespace {
int sgn(__int128 v) { return v > 0 ? 1 : v < 0 ? -1 : 0; }

/// orient3d by exact integer arithmetic on integer coordinates (|x| < 2^40).
int orient3dInt(const std::array<long long, 3>& a, const std::array<long long, 3>& b, const std::array<long long, 3>& c,
                const std::array<long long, 3>& d)
{
    const __int128 adx = a[0] - d[0], ady = a[1] - d[1], adz = a[2] - d[2];
    const __int128 bdx = b[0] - d[0], bdy = b[1] - d[1], bdz = b[2] - d[2];
    const __int128 cdx = c[0] - d[0], cdy = c[1] - d[1], cdz = c[2] - d[2];
    return sgn(adx * (bdy * cdz - bdz * cdy) + ady * (bdz * cdx - bdx * cdz) + adz * (bdx * cdy - bdy * cdx));
}
} // namespace

TEST(Predicates, Orient2dIsExactNearACollinearLine)
{
    // Shewchuk's classic: points one ulp apart near the line y = x, where naive evaluation fails.
    const double u = std::ldexp(1.0, -53);
    const Vec3 b(12, 12, 0), c(24, 24, 0);
    int nonzero = 0;
    for (int i = 0; i < 64; ++i)
        for (int j = 0; j < 64; ++j) {
            const Vec3 a(0.5 + i * u, 0.5 + j * u, 0);
            // Exact: scale by 2^53; coordinates become integers below 2^58.
            const __int128 ax = (static_cast<__int128>(1) << 52) + i, ay = (static_cast<__int128>(1) << 52) + j;
            const __int128 bx = static_cast<__int128>(12) << 53, cx = static_cast<__int128>(24) << 53;
            const __int128 det = (ax - cx) * (bx - cx) - (ay - cx) * (bx - cx); // b.y == b.x, c.y == c.x
            ASSERT_EQ(orient2d(a, b, c, 2), sgn(det)) << i << "," << j;
            nonzero += det != 0;
        }
    EXPECT_GT(nonzero, 0);
}

TEST(Predicates, Orient3dMatchesIntegerArithmeticOnNearCoplanarPoints)
{
    std::mt19937_64 rng(7);
    std::uniform_int_distribution<long long> coord(-(1LL << 30), 1LL << 30);
    const double scale = std::ldexp(1.0, -20); // coordinates m * 2^-20: exact doubles
    int zeros = 0, decided = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        std::array<long long, 3> a{coord(rng), coord(rng), coord(rng)}, b{coord(rng), coord(rng), coord(rng)},
            c{coord(rng), coord(rng), coord(rng)}, d;
        // d = a + s (b - a) + t (c - a) rounded to the grid, then nudged by -1..1 units: det ~ 0.
        const double s = std::uniform_real_distribution<double>(-1, 2)(rng), t = std::uniform_real_distribution<double>(-1, 2)(rng);
        for (int k = 0; k < 3; ++k)
            d[k] = static_cast<long long>(std::llround(a[k] + s * double(b[k] - a[k]) + t * double(c[k] - a[k]))) +
                   (trial % 3) - 1;
        if (trial % 5 == 0) { // exactly coplanar: d = a + (b - a) + (c - a)
            for (int k = 0; k < 3; ++k) d[k] = b[k] + c[k] - a[k];
        }
        auto v = [&](const std::array<long long, 3>& p) { return Vec3(p[0] * scale, p[1] * scale, p[2] * scale); };
        const int expected = orient3dInt(a, b, c, d);
        ASSERT_EQ(orient3d(v(a), v(b), v(c), v(d)), expected) << "trial " << trial;
        ASSERT_EQ(orient3d(v(b), v(a), v(c), v(d)), -expected);
        zeros += expected == 0;
        decided += expected != 0;
    }
    EXPECT_GT(zeros, 0);
    EXPECT_GT(decided, 0);
}

TEST(Predicates, CollinearIsExact)
{
    EXPECT_TRUE(collinear(Vec3(0, 0, 0), Vec3(1, 2, 3), Vec3(2, 4, 6)));
    EXPECT_FALSE(collinear(Vec3(0, 0, 0), Vec3(1, 2, 3), Vec3(2, 4, std::nextafter(6.0, 7.0))));
}

namespace {
std::vector<Vec3> pts(std::initializer_list<Vec3> l) { return std::vector<Vec3>(l); }
} // namespace

TEST(TriangleIntersection, CrossingTrianglesIntersect)
{
    const auto p = pts({{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0.5, 0.5, -1}, {0.5, 0.5, 1}, {3, 3, 0}});
    EXPECT_TRUE(trianglesIntersect(p, {0, 1, 2}, {3, 4, 5}));
}

TEST(TriangleIntersection, SeparatedTrianglesDoNot)
{
    const auto p = pts({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1e-12}, {1, 0, 1e-12}, {0, 1, 1e-12}});
    EXPECT_FALSE(trianglesIntersect(p, {0, 1, 2}, {3, 4, 5}));
}

TEST(TriangleIntersection, TouchingAtAPointWithoutSharingItIsContact)
{
    // Vertex 3 lies exactly on the interior of triangle (0,1,2): closed triangles touch.
    const auto p = pts({{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {1, 1, 0}, {1, 1, 3}, {2, 1, 3}});
    EXPECT_TRUE(trianglesIntersect(p, {0, 1, 2}, {3, 4, 5}));
}

TEST(TriangleIntersection, NeighboursSharingAnEdgeAtAnyAngleDoNotIntersect)
{
    for (double z : {1.0, 1e-9, -1.0, -1e-300}) {
        const auto p = pts({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, z}});
        EXPECT_FALSE(trianglesIntersect(p, {0, 1, 2}, {1, 0, 3})) << z;
    }
    // Flat (coplanar, apexes on opposite sides): still fine.
    const auto flat = pts({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}});
    EXPECT_FALSE(trianglesIntersect(flat, {0, 1, 2}, {1, 0, 3}));
}

TEST(TriangleIntersection, FoldedOverNeighboursIntersect)
{
    // Coplanar with both apexes on the same side of the shared edge: the faces overlap.
    const auto p = pts({{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.3, 0.5, 0}});
    EXPECT_TRUE(trianglesIntersect(p, {0, 1, 2}, {1, 0, 3}));
}

TEST(TriangleIntersection, SharedVertexOnlyContactIsNotAnIntersection)
{
    const auto p = pts({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0.5}, {0, -1, 0.5}});
    EXPECT_FALSE(trianglesIntersect(p, {0, 1, 2}, {0, 3, 4}));
    // Same vertex, but the second triangle pierces the first.
    const auto q = pts({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, -1}, {0.3, 0.3, 1}});
    EXPECT_TRUE(trianglesIntersect(q, {0, 1, 2}, {0, 3, 4}));
    // Coplanar fan overlap around the shared vertex.
    const auto r = pts({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0.2, 0}, {0.2, 1, 0}});
    EXPECT_TRUE(trianglesIntersect(r, {0, 1, 2}, {0, 3, 4}));
}
