// Short-edge collapse (surface/Defeature.h): the short edges go, the surface stays a closed, manifold,
// outward surface, corners and creases stay where they were, and nothing moves by more than the
// tolerance.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Defeature.h"
#include "surface/Primitives.h"
#include "surface/SurfaceCheck.h"

#include <gtest/gtest.h>


using namespace eiko;

namespace {

double shortestEdge(const Surface& s)
{
    double m = 1e300;
    for (const auto& f : s.faces)
        for (int k = 0; k < 3; ++k) m = std::min(m, (s.points[f[k]] - s.points[f[(k + 1) % 3]]).norm());
    return m;
}

void expectSound(const Surface& s)
{
    const SurfaceReport r = checkSurface(s, CheckOptions{true, 30.0});
    EXPECT_TRUE(r.closed);
    EXPECT_TRUE(r.manifold);
    EXPECT_TRUE(r.oriented);
    EXPECT_TRUE(r.outward);
    EXPECT_EQ(r.selfIntersections, 0u);
    EXPECT_EQ(r.degenerateFaces, 0u);
    EXPECT_EQ(r.duplicateFaces, 0u);
}

} // namespace

TEST(Defeature, ShortEdgeAtACubeCornerGoesAndTheCornerStays)
{
    Surface s = cubeSurface(4, 1.0, false, true);
    // the point next to the corner (0,0,0) along the x edge, pulled to 1e-4 from the corner: a tiny
    // step of the kind CAD exports leave
    std::int32_t corner = -1, next = -1;
    for (std::size_t i = 0; i < s.numPoints(); ++i) {
        if (s.points[i].norm() == 0) corner = static_cast<std::int32_t>(i);
        if ((s.points[i] - Vec3(0.25, 0, 0)).norm() < 1e-12) next = static_cast<std::int32_t>(i);
    }
    ASSERT_GE(corner, 0);
    ASSERT_GE(next, 0);
    s.points[next] = Vec3(1e-4, 0, 0);
    const std::size_t faces = s.numFaces();
    const DefeatureReport r = collapseShortEdges(s, 1e-3);
    EXPECT_EQ(r.collapsed, 1u);
    EXPECT_EQ(s.numFaces(), faces - 2);
    EXPECT_LE(r.maxMove, 1e-3);
    EXPECT_GE(shortestEdge(s), 1e-3);
    // the corner (three feature edges) kept its place; the cube its volume
    bool cornerKept = false;
    for (const Vec3& p : s.points) cornerKept |= p.norm() == 0;
    EXPECT_TRUE(cornerKept);
    EXPECT_NEAR(s.signedVolume(), 1.0, 1e-12);
    expectSound(s);
}

TEST(Defeature, SphereWithShortEdgesStaysClosedAndNothingMovesFarther)
{
    Surface s = icosphere(3);
    // shorten a few scattered edges to 1e-4 of the radius by pulling one end towards the other
    int made = 0;
    std::vector<char> touched(s.numPoints(), 0);
    for (std::size_t f = 0; f < s.numFaces() && made < 8; f += 40) {
        const std::int32_t a = s.faces[f][0], b = s.faces[f][1];
        if (touched[a] || touched[b]) continue;
        touched[a] = touched[b] = 1;
        s.points[b] = s.points[a] + 1e-4 * (s.points[b] - s.points[a]).normalized();
        ++made;
    }
    ASSERT_EQ(made, 8);
    const double volume = s.signedVolume();
    const DefeatureReport r = collapseShortEdges(s, 1e-3);
    EXPECT_EQ(r.collapsed, 8u);
    EXPECT_EQ(r.refused, 0u);
    EXPECT_LE(r.maxMove, 1e-3);
    EXPECT_GE(shortestEdge(s), 1e-3);
    EXPECT_NEAR(s.signedVolume(), volume, 1e-3 * volume);
    expectSound(s);
}

TEST(Defeature, NothingShortNothingChanges)
{
    Surface s = icosphere(2);
    const Surface before = s;
    const DefeatureReport r = collapseShortEdges(s, 1e-3);
    EXPECT_EQ(r.collapsed, 0u);
    EXPECT_EQ(s.points, before.points);
    EXPECT_EQ(s.faces, before.faces);
}
