// Red-green refinement at edge midpoints (surface/Refine.h): the split surface is the same surface —
// closed, manifold, oriented, the same area, volume and patches — with exactly the asked edges split
// and the faces around them closed conformingly, whatever one, two or three edges of a triangle are split.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Primitives.h"
#include "surface/Refine.h"
#include "surface/SurfaceCheck.h"

#include "common/Keys.h"

#include <gtest/gtest.h>

#include <cmath>
#include <unordered_set>

using namespace eiko;

namespace {

double area(const Surface& s)
{
    double a = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) a += s.faceArea(f);
    return a;
}

std::unordered_set<std::uint64_t> edgeSet(const Surface& s)
{
    std::unordered_set<std::uint64_t> e;
    for (const auto& F : s.faces)
        for (int k = 0; k < Surface::arity(F); ++k) e.insert(edgeKey(F[k], F[(k + 1) % Surface::arity(F)]));
    return e;
}

void expectSameSurface(const Surface& before, const Surface& after)
{
    const SurfaceReport r = checkSurface(after);
    EXPECT_TRUE(r.closed && r.manifold && r.oriented && r.outward) << r.text();
    EXPECT_NEAR(after.signedVolume(), before.signedVolume(), 1e-12);
    EXPECT_NEAR(area(after), area(before), 1e-12);
    ASSERT_EQ(after.facePatch.size(), after.numFaces());
    double patchArea[6] = {0, 0, 0, 0, 0, 0}, patchAreaBefore[6] = {0, 0, 0, 0, 0, 0};
    for (std::size_t f = 0; f < after.numFaces(); ++f) patchArea[after.facePatch[f]] += after.faceArea(f);
    for (std::size_t f = 0; f < before.numFaces(); ++f) patchAreaBefore[before.facePatch[f]] += before.faceArea(f);
    for (int p = 0; p < 6; ++p) EXPECT_NEAR(patchArea[p], patchAreaBefore[p], 1e-12) << "patch " << p;
}

} // namespace

TEST(Refine, OneTwoOrThreeSplitEdgesOfATriangleCloseConformingly)
{
    const Surface cube = cubeSurface(1, 1.0, true, true); // 12 triangles, 6 patches
    ASSERT_EQ(cube.numFaces(), 12u);
    const auto& F = cube.faces[0];
    for (int count = 1; count <= 3; ++count) {
        Surface s = cube;
        std::vector<std::pair<std::int32_t, std::int32_t>> edges;
        for (int k = 0; k < count; ++k) edges.emplace_back(F[k], F[(k + 1) % 3]);
        edges.emplace_back(F[1], F[0]);      // the same edge again, reversed: split once
        edges.emplace_back(F[0], F[0]);      // no edge
        EXPECT_EQ(splitEdgesAtMidpoints(s, edges), static_cast<std::size_t>(count));
        EXPECT_EQ(s.numPoints(), cube.numPoints() + count);
        expectSameSurface(cube, s);
        // The split edges are gone, their halves are there; every old point is where it was.
        const auto e = edgeSet(s);
        for (int k = 0; k < count; ++k) {
            const std::int32_t a = F[k], b = F[(k + 1) % 3];
            EXPECT_FALSE(e.count(edgeKey(a, b)));
            std::int32_t m = -1;
            for (std::size_t p = cube.numPoints(); p < s.numPoints(); ++p)
                if ((s.points[p] - 0.5 * (cube.points[a] + cube.points[b])).norm() < 1e-15) m = static_cast<std::int32_t>(p);
            ASSERT_GE(m, 0);
            EXPECT_TRUE(e.count(edgeKey(a, m)) && e.count(edgeKey(m, b)));
        }
        for (std::size_t p = 0; p < cube.numPoints(); ++p) EXPECT_EQ(s.points[p], cube.points[p]);
    }
}

TEST(Refine, EveryEdgeSplitIsFourSimilarTrianglesEach)
{
    Surface s = icosphere(1);
    const Surface before = s;
    std::vector<std::pair<std::int32_t, std::int32_t>> all;
    for (const auto& F : s.faces)
        for (int k = 0; k < 3; ++k) all.emplace_back(F[k], F[(k + 1) % 3]);
    EXPECT_EQ(splitEdgesAtMidpoints(s, all), before.numFaces() * 3 / 2);
    EXPECT_EQ(s.numFaces(), 4 * before.numFaces());
    expectSameSurface(before, s);
}

TEST(Refine, EdgesOnQuadsAreLeftAlone)
{
    Surface s = cubeSurface(2); // quads
    const Surface before = s;
    const auto& F = s.faces[0];
    EXPECT_EQ(splitEdgesAtMidpoints(s, {{F[0], F[1]}}), 0u);
    EXPECT_EQ(s.faces, before.faces);
    EXPECT_EQ(s.numPoints(), before.numPoints());
}

TEST(Refine, EdgesLongerThanALengthAreSplitUntilNoneIsOnTheSelectedPatches)
{
    const Surface cube = cubeSurface(1, 1.0, true, true); // 12 triangles, patches xmin, xmax, ...
    Surface s = cube;
    std::vector<char> selected(6, 1);
    selected[0] = 0; // xmin keeps its triangles but for the edges it shares with split ones
    const LongEdgeSplit r = splitEdgesLongerThan(s, 0.3, selected, 1e6);
    EXPECT_FALSE(r.refused);
    EXPECT_NEAR(r.longest, std::sqrt(2.0), 1e-12);
    EXPECT_GT(r.split, 0u);
    expectSameSurface(cube, s);
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        if (s.facePatch[f] == 0) continue;
        for (int k = 0; k < 3; ++k)
            EXPECT_LE((s.points[s.faces[f][k]] - s.points[s.faces[f][(k + 1) % 3]]).norm(), 0.3 + 1e-12);
    }
    // Past the face budget: refused up front, nothing split.
    Surface t = cube;
    const LongEdgeSplit no = splitEdgesLongerThan(t, 0.01, {}, 1000);
    EXPECT_TRUE(no.refused);
    EXPECT_EQ(no.split, 0u);
    EXPECT_EQ(t.faces, cube.faces);
}
