// Delaunay flips in the flat parts (surface/DelaunayFlips.h): the flipped surface is the same surface — sound,
// the same points, area, volume and patches, every crease an edge still — with its flat faces' triangles now
// Delaunay (no flippable edge whose opposite angles sum past 180 degrees) and a CAD fan's slivers gone.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/DelaunayFlips.h"
#include "surface/Refine.h"

#include "common/Keys.h"
#include "ExpectSound.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <vector>

using namespace eiko;

namespace {

/// A slab 4 x 1 x 0.5 as a CAD export writes it: points every 0.25 along one long edge, each big face a fan
/// from the corner across (angles down to 0.9 degrees), patches "cap" (the fans) and "side".
Surface fannedSlab()
{
    std::vector<Eigen::Vector2d> ring{{0.0, 0.0}, {4.0, 0.0}};
    for (int i = 16; i >= 0; --i) ring.emplace_back(0.25 * i, 1.0);
    Surface s;
    s.patchNames = {"cap", "side"};
    const int n = static_cast<int>(ring.size());
    for (double z : {0.0, 0.5})
        for (const auto& p : ring) s.points.emplace_back(p.x(), p.y(), z);
    auto tri = [&](int a, int b, int c, int patch) {
        s.faces.push_back({a, b, c, -1});
        s.facePatch.push_back(patch);
    };
    for (int i = 1; i + 1 < n; ++i) {
        tri(0, i + 1, i, 0);         // bottom, seen from below
        tri(n, n + i, n + i + 1, 0); // top
    }
    for (int i = 0; i < n; ++i) {
        const int j = (i + 1) % n;
        tri(i, j, n + j, 1);
        tri(i, n + j, n + i, 1);
    }
    return s;
}

double smallestAngleDeg(const Surface& s, int patch)
{
    double worst = 180;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        if (s.facePatch[f] != patch) continue;
        for (int k = 0; k < 3; ++k) {
            const Vec3 &p = s.points[s.faces[f][k]], &q = s.points[s.faces[f][(k + 1) % 3]],
                       &r = s.points[s.faces[f][(k + 2) % 3]];
            const Vec3 u = q - p, v = r - p;
            worst = std::min(worst, std::atan2(u.cross(v).norm(), u.dot(v)) * 180 / M_PI);
        }
    }
    return worst;
}

double area(const Surface& s, int patch)
{
    double a = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (patch < 0 || s.facePatch[f] == patch) a += s.faceArea(f);
    return a;
}

/// Edge -> the unit normals of its two faces.
std::unordered_map<std::uint64_t, std::vector<Vec3>> edgeNormals(const Surface& s)
{
    std::unordered_map<std::uint64_t, std::vector<Vec3>> e;
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        for (int k = 0; k < 3; ++k)
            e[edgeKey(s.faces[f][k], s.faces[f][(k + 1) % 3])].push_back(s.faceAreaVector(f).normalized());
    return e;
}

} // namespace

TEST(DelaunayFlips, ACadFanBecomesDelaunayAndTheSurfaceStaysTheSame)
{
    const Surface before = fannedSlab();
    Surface s = before;
    ASSERT_LT(smallestAngleDeg(s, 0), 1.0);
    const std::size_t flips = flipCoplanarToDelaunay(s);
    EXPECT_GT(flips, 10u);

    test::expectSound(s);
    EXPECT_EQ(s.points, before.points);
    EXPECT_EQ(s.numFaces(), before.numFaces());
    EXPECT_NEAR(s.signedVolume(), before.signedVolume(), 1e-12);
    for (int p = 0; p < 2; ++p) EXPECT_NEAR(area(s, p), area(before, p), 1e-12) << "patch " << p;
    // The big faces' Delaunay triangulation: its thinnest triangle has (0, 0), (1.75, 1) and (2, 1), the
    // angle atan 2 - atan 1.75 = 3.17 degrees at the corner, not 0.89.
    EXPECT_NEAR(smallestAngleDeg(s, 0), (std::atan(2.0) - std::atan(1.75)) * 180 / M_PI, 1e-9);

    // Every crease is an edge still, between the same two planes.
    const auto creasesBefore = edgeNormals(before), after = edgeNormals(s);
    for (const auto& [key, normals] : creasesBefore) {
        if (normals[0].dot(normals[1]) > 0.5) continue;
        const auto it = after.find(key);
        ASSERT_NE(it, after.end()) << "a crease edge was flipped";
        EXPECT_LT(it->second[0].dot(it->second[1]), 0.5);
    }
    // Delaunay in every flat part: no edge between two coplanar triangles of one patch is flippable.
    EXPECT_EQ(flipCoplanarToDelaunay(s), 0u);
}

TEST(DelaunayFlips, TrianglesOfTwoPatchesOrOffThePlaneAreNotFlipped)
{
    // The fan's big faces as two patches, triangle by triangle: no edge between them may flip.
    Surface s = fannedSlab();
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (s.facePatch[f] == 0 && f % 2) s.facePatch[f] = 1;
    Surface odd = s;
    // Only the pairs within one patch flip; the faces keep their patches' areas.
    flipCoplanarToDelaunay(odd);
    for (int p = 0; p < 2; ++p) EXPECT_NEAR(area(odd, p), area(s, p), 1e-12) << "patch " << p;

    // Lift the top fan's points off its plane by more than the tolerance: a curved face's facets stay.
    Surface bent = fannedSlab();
    const std::size_t n = bent.numPoints() / 2;
    for (std::size_t i = n; i < 2 * n; ++i) bent.points[i].z() += 0.01 * std::sin(7.0 * bent.points[i].x());
    const Surface bentBefore = bent;
    flipCoplanarToDelaunay(bent);
    for (std::size_t f = 0; f < bent.numFaces(); ++f)
        if (bent.faces[f][0] >= static_cast<std::int32_t>(n) && bent.faces[f][1] >= static_cast<std::int32_t>(n) &&
            bent.faces[f][2] >= static_cast<std::int32_t>(n))
            EXPECT_EQ(bent.faces[f], bentBefore.faces[f]) << "top face " << f;
}

TEST(DelaunayFlips, FlippedSplitAndFlippedTheFlatFacesGetWellShaped)
{
    // The pipeline's order (pipeline/MeshPipeline.cpp, refineToCoreSize). Split alone, the fan's spokes keep
    // their 0.9-degree angle at the apex; flipped first, then split at midpoints and flipped again, the
    // points spread over the faces and the thinnest angle is 8.1 degrees. The geometry is the input's.
    const Surface before = fannedSlab();
    Surface splitOnly = before;
    splitEdgesLongerThan(splitOnly, 0.3, {}, 1e5);
    EXPECT_LT(smallestAngleDeg(splitOnly, 0), 1.0);

    Surface s = before;
    flipCoplanarToDelaunay(s);
    EXPECT_GT(splitEdgesLongerThan(s, 0.3, {}, 1e5).split, 0u);
    flipCoplanarToDelaunay(s);
    test::expectSound(s);
    EXPECT_NEAR(s.signedVolume(), before.signedVolume(), 1e-12);
    EXPECT_NEAR(area(s, -1), area(before, -1), 1e-12);
    EXPECT_GT(smallestAngleDeg(s, 0), 8.0);
    EXPECT_LT(s.numFaces(), splitOnly.numFaces()); // and fewer faces: 1224 against 2036
}
