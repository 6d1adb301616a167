// Flat cap triangles (surface/Caps.h): the flip removes the cap, keeps the surface closed, manifold,
// oriented and of the same volume, and leaves needles and good triangles alone.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Caps.h"
#include "surface/SurfaceCheck.h"

#include <gtest/gtest.h>

using namespace eiko;

namespace {

/// A tetrahedron A B C D whose face (A, B, D) is split at M, a hair off the midpoint of AB, with the
/// gap closed by the cap (A, B, M) — a T-junction sealed by a sliver, as STL exports leave them.
Surface cappedTetrahedron(double offset)
{
    Surface s;
    const Vec3 A(0, 0, 0), B(1, 0, 0), C(0.5, 1, 0), D(0.5, 0.4, 1);
    const Vec3 M = 0.5 * (A + B) + Vec3(0, -offset, 0);
    s.points = {A, B, C, D, M};
    const std::int32_t a = 0, b = 1, c = 2, d = 3, m = 4;
    // Outward: (A, C, B) below, the cap and the split face on the y ≈ 0 side.
    s.faces = {{a, c, b, -1}, {a, m, d, -1}, {m, b, d, -1}, {a, b, m, -1}, {a, d, c, -1}, {b, c, d, -1}};
    s.facePatch.assign(s.faces.size(), 0);
    s.patchNames = {"wall"};
    return s;
}

double worstRatio(const Surface& s)
{
    double w = 0;
    for (const auto& F : s.faces) {
        const Vec3 &p = s.points[F[0]], &q = s.points[F[1]], &r = s.points[F[2]];
        const double l2 = std::max({(p - q).squaredNorm(), (q - r).squaredNorm(), (r - p).squaredNorm()});
        w = std::max(w, l2 / (q - p).cross(r - p).norm());
    }
    return w;
}

} // namespace

TEST(Caps, FlatCapIsFlippedAwayKeepingTheSurfaceClosed)
{
    Surface s = cappedTetrahedron(1e-7);
    const SurfaceReport before = checkSurface(s);
    ASSERT_TRUE(before.closed && before.manifold && before.oriented) << before.text();
    ASSERT_GT(worstRatio(s), 1e4) << "the fixture must hold a flat cap";
    const double v0 = s.signedVolume();

    EXPECT_EQ(flipFlatCaps(s), 1u);
    const SurfaceReport after = checkSurface(s);
    EXPECT_TRUE(after.closed && after.manifold && after.oriented && after.outward) << after.text();
    EXPECT_EQ(s.numFaces(), 6u);
    EXPECT_EQ(s.numPoints(), 5u);
    EXPECT_LT(worstRatio(s), 10);
    // The surface moved by at most the cap's height.
    EXPECT_NEAR(s.signedVolume(), v0, 1e-7);
}

TEST(Caps, GoodTrianglesAndNeedlesAreLeftAlone)
{
    // The same T-junction with M well off the edge: a fine triangle, no flip.
    Surface s = cappedTetrahedron(0.2);
    const auto faces = s.faces;
    EXPECT_EQ(flipFlatCaps(s), 0u);
    EXPECT_EQ(s.faces, faces);
    // A needle (tiny edge): its third vertex sits at an end of the long edge; flipping cannot help.
    Surface n;
    n.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0.4, 1}, {1, 1e-7, 1e-7}};
    n.faces = {{0, 2, 1, -1}, {0, 4, 3, -1}, {4, 1, 3, -1}, {0, 1, 4, -1}, {0, 3, 2, -1}, {1, 2, 3, -1}};
    n.facePatch.assign(n.faces.size(), 0);
    n.patchNames = {"wall"};
    EXPECT_EQ(flipFlatCaps(n), 0u);
}
