// Short-edge collapse (surface/Defeature.h): the short edges go, the surface stays a closed, manifold,
// outward surface, corners and creases stay where they were, and nothing moves by more than the
// tolerance.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Defeature.h"
#include "surface/Primitives.h"
#include "surface/Remesh.h"
#include "surface/SurfaceCheck.h"

#include "ExpectSound.h"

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

using test::expectSound;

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

namespace {

/// The unit box with its edge at y = z = 1 bevelled by w: a strip between two creases whose points are
/// staggered along x, so no edge across the strip is short (only the altitudes are).
Surface bevelledBox(double w)
{
    Surface s;
    s.source = "bevelled box";
    s.patchNames = {"wall"};
    const double yz[5][2] = {{0, 0}, {1, 0}, {1, 1 - w}, {1 - w, 1}, {0, 1}};
    std::vector<std::vector<std::int32_t>> rails(5);
    std::vector<std::vector<double>> xs(5);
    for (int r = 0; r < 5; ++r) {
        xs[r] = r == 2 ? std::vector<double>{0, 0.125, 0.375, 0.625, 0.875, 1} : std::vector<double>{0, 0.25, 0.5, 0.75, 1};
        for (double x : xs[r]) {
            rails[r].push_back(static_cast<std::int32_t>(s.points.size()));
            s.points.emplace_back(x, yz[r][0], yz[r][1]);
        }
    }
    auto add = [&](std::int32_t a, std::int32_t b, std::int32_t c) {
        s.faces.push_back({a, b, c, -1});
        s.facePatch.push_back(0);
    };
    for (int r = 0; r < 5; ++r) { // zip rail r to rail r+1
        const auto &A = rails[r], &B = rails[(r + 1) % 5];
        const auto &xa = xs[r], &xb = xs[(r + 1) % 5];
        std::size_t i = 0, j = 0;
        while (i + 1 < A.size() || j + 1 < B.size()) {
            if (j + 1 == B.size() || (i + 1 < A.size() && xa[i + 1] <= xb[j + 1])) add(A[i], A[i + 1], B[j]), ++i;
            else add(A[i], B[j + 1], B[j]), ++j;
        }
    }
    for (int end = 0; end < 2; ++end) // the two pentagonal ends, as fans
        for (int r = 1; r + 1 < 5; ++r) {
            auto at = [&](int q) { return end ? rails[q].back() : rails[q].front(); };
            add(at(0), at(r), at(r + 1));
        }
    const Vec3 centre(0.5, 0.5, 0.5); // convex: outward is away from the centre
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (s.faceAreaVector(f).dot(s.faceCentroid(f) - centre) < 0) std::swap(s.faces[f][1], s.faces[f][2]);
    return s;
}

} // namespace

TEST(Defeature, ABevelStripWithNoShortEdgeIsSplitAndCollapsedToASharpEdge)
{
    const double w = 1e-3;
    Surface s = bevelledBox(w);
    expectSound(s);
    // Across the strip, only the two end caps have a short edge: the rest is for the splits.
    double shortestInside = 1e300;
    for (const auto& F : s.faces)
        for (int k = 0; k < 3; ++k) {
            const Vec3 &a = s.points[F[k]], &b = s.points[F[(k + 1) % 3]];
            if (a.x() != b.x()) shortestInside = std::min(shortestInside, (a - b).norm());
        }
    ASSERT_GT(shortestInside, 0.1);
    const double aspectBefore = worstTriangleAspect(s), volumeBefore = s.signedVolume();
    ASSERT_GT(aspectBefore, 100.0);

    const DefeatureReport r = collapseShortEdges(s, 3 * w);
    expectSound(s);
    EXPECT_GT(r.split, 0u);
    EXPECT_GT(r.collapsed, 0u);
    EXPECT_EQ(r.undoneRounds, 0u);
    EXPECT_LT(worstTriangleAspect(s), aspectBefore / 20);
    EXPECT_LE(r.maxMove, 2 * w);       // the bevel's own points are within its width of the sharp edge
    // The merged crease sits mid-bevel, so the two faces meeting there tilt by w/2 over their unit width.
    EXPECT_NEAR(s.signedVolume(), volumeBefore, w);
}

TEST(Defeature, KeepingFeaturesABevelStripStaysAndOnlyEdgesAlongItsCreasesGo)
{
    // The remesher's pre-pass (surface/Remesh.h) must not defeature: the 1e-3 bevel strip keeps both of
    // its creases, and the corners and every point stay where they were (points move onto input points).
    const double w = 1e-3;
    Surface s = bevelledBox(w);
    const Surface input = s;
    const double volumeBefore = s.signedVolume();
    const DefeatureReport r = collapseShortEdges(s, 3 * w, 30.0, 60.0, true);
    expectSound(s);
    EXPECT_EQ(r.split, 0u);
    for (const Vec3& p : s.points) {
        bool onInput = false;
        for (const Vec3& q : input.points) onInput |= p == q;
        EXPECT_TRUE(onInput) << p.transpose();
    }
    EXPECT_NEAR(s.signedVolume(), volumeBefore, 1e-12 * volumeBefore); // planar faces, the bevel kept
    EXPECT_GT(worstTriangleAspect(s), 100.0); // the strip is still there, as thin as before
}
