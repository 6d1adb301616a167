// Flat cap triangles (surface/Caps.h): the flip removes the cap, keeps the surface closed, manifold,
// oriented and of the same volume, and leaves needles and good triangles alone.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Caps.h"
#include "surface/SelfIntersection.h"
#include "surface/SurfaceCheck.h"

#include <gtest/gtest.h>

using namespace eiko;

namespace {

/// A tetrahedron A B C D whose face (A, B, D) is split at M, a hair off AB at `along` of its length
/// (the midpoint unless told), with the gap closed by the cap (A, B, M) — a T-junction sealed by a
/// sliver, as STL exports leave them.
Surface cappedTetrahedron(double offset, double along = 0.5)
{
    Surface s;
    const Vec3 A(0, 0, 0), B(1, 0, 0), C(0.5, 1, 0), D(0.5, 0.4, 1);
    const Vec3 M = (1 - along) * A + along * B + Vec3(0, -offset, 0);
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

TEST(Caps, ACapWhoseApexSitsNearOneEndIsFlippedToo)
{
    // Remeshed creases and CSG exports leave the apex 2 % along the edge: its angle is still ~180 degrees.
    Surface s = cappedTetrahedron(1e-8, 0.02);
    ASSERT_GT(worstRatio(s), 1e6);
    const double v0 = s.signedVolume();
    EXPECT_EQ(flipFlatCaps(s), 1u);
    const SurfaceReport after = checkSurface(s);
    EXPECT_TRUE(after.closed && after.manifold && after.oriented && after.outward) << after.text();
    EXPECT_LT(worstRatio(s), 100); // the short side 0.02 stays, on a triangle of height ~1
    EXPECT_NEAR(s.signedVolume(), v0, 1e-8);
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

TEST(Caps, AFlipThatWouldCutTheFacesAroundItIsNotMade)
{
    // The faces around two caps of a Manifold CSG export (a box cut by a 96-gon cone: benchmarks/
    // manifold_shapes.mjs, seed 1008): one cap's apex sits by a sharp fold, and its flip cut that fold.
    Surface s;
    s.points = {
        {-0.085392355918884277, -0.20078098773956299, 0.065660245716571808},
        {-0.090499833226203918, -0.18553300201892853, 0.079683870077133179},
        {-0.07597004622220993, -0.17586740851402283, 0.066719882190227509},
        {-0.076098717749118805, -0.17615163326263428, 0.066684678196907043},
        {-0.075958885252475739, -0.17607593536376953, 0.066575907170772552},
        {-0.075937643647193909, -0.17657193541526794, 0.066294781863689423},
        {-0.078823849558830261, -0.13518615067005157, 0.10263402760028839},
        {-0.078493542969226837, -0.13870078325271606, 0.098562650382518768},
        {-0.078018143773078918, -0.143996462225914, 0.092685870826244354},
        {-0.080454804003238678, -0.16129374504089355, 0.08167295902967453},
        {-0.077223151922225952, -0.15480901300907135, 0.082718335092067719},
        {-0.076916918158531189, -0.15919454395771027, 0.078862987458705902},
        {-0.075219087302684784, -0.19481310248374939, 0.056679897010326385},
        {-0.074898622930049896, -0.20561550557613373, 0.05220109224319458},
        {-0.10273084044456482, 0.53072822093963623, 0.4267483651638031},
        {-0.098426148295402527, 0.54432755708694458, 0.39995807409286499},
        {-0.10513042658567429, 0.51656979322433472, 0.4534873366355896},
        {0.6616370677947998, 0.36734768748283386, 0.29676038026809692},
        {-0.058535389602184296, -0.62503188848495483, -0.16703891754150391}};
    s.faces = {{1, 3, 9, -1}, {0, 3, 1, -1}, {0, 12, 3, -1}, {3, 12, 5, -1}, {3, 4, 2, -1}, {3, 5, 4, -1}, {3, 11, 9, -1}, {3, 2, 11, -1}, {0, 13, 12, -1}, {14, 12, 18, -1}, {14, 5, 12, -1}, {14, 8, 10, -1}, {14, 10, 11, -1}, {14, 2, 4, -1}, {14, 4, 5, -1}, {14, 11, 2, -1}, {14, 6, 7, -1}, {14, 7, 8, -1}, {14, 18, 15, -1}, {16, 6, 14, -1}, {16, 14, 17, -1}, {14, 15, 17, -1}, {12, 13, 18, -1}};
    s.facePatch.assign(s.faces.size(), 0);
    s.patchNames = {"wall"};
    ASSERT_TRUE(findSelfIntersections(s).pairs.empty());
    flipFlatCaps(s);
    EXPECT_TRUE(findSelfIntersections(s).pairs.empty());
}
