// core/Subdomains.h: pieces of one unrefined tetrahedralization refined on their own conform to the
// pieces copied as they are, and the boundary stays face for face.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Subdomains.h"
#include "mesh/MeshFixtures.h"

#include "SortedFaces.h"
#include "TetChecks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

using namespace eiko;

namespace {

/// The unrefined -pY tetrahedralization of the unit sphere's surface `s` with a cubic lattice of
/// spacing 0.25 inside r < 0.75 (as the core's seeds: interface faces then have the lattice's size;
/// across an empty sphere they would be too big for TetGen to refine next to them under -Y).
TetOutput unrefined(const Surface& s)
{
    std::vector<Vec3> pts = s.points;
    for (int i = -3; i <= 3; ++i)
        for (int j = -3; j <= 3; ++j)
            for (int k = -3; k <= 3; ++k) {
                const Vec3 x(0.25 * i + 0.01 * j, 0.25 * j + 0.01 * k, 0.25 * k + 0.01 * i); // no 5 co-spherical
                if (x.norm() < 0.75) pts.push_back(x);
            }
    std::vector<Tri> tris;
    for (const auto& f : s.faces) tris.push_back({f[0], f[1], f[2]});
    return tetrahedralizePlc(pts, tris, "pYnQ");
}

} // namespace

TEST(Subdomains, RefinedPieceConformsToTheCopiedOne)
{
    const Surface s = test::icosphere(3); // 1280 triangles
    std::vector<Tri> tris;
    for (const auto& f : s.faces) tris.push_back({f[0], f[1], f[2]});
    const TetOutput whole = unrefined(s);
    ASSERT_EQ(whole.status, 0);
    const TetSet set = toTetSet(whole, fluidSide(whole, tris, static_cast<int>(s.points.size()), "sphere"));
    ASSERT_GT(set.tets.size(), 0u);
    // Piece 0: the tets with centroid x < 0 (refined), piece 1 the others (copied).
    std::vector<std::int32_t> part(set.tets.size());
    std::size_t copied = 0;
    for (std::size_t t = 0; t < set.tets.size(); ++t) {
        Vec3 c = Vec3::Zero();
        for (int i = 0; i < 4; ++i) c += 0.25 * set.points[set.tets[t][i]];
        part[t] = c.x() < 0 ? 0 : 1;
        copied += part[t] == 1;
    }
    TetOutput all;
    ASSERT_EQ(refinePieces(set, part, 2, {1, 0}, "pYq1.5/10a0.0005nQ", 2, "sphere", false, all), 0);
    EXPECT_GT(all.numberofpoints, static_cast<int>(set.points.size())); // piece 0 got Steiner points
    EXPECT_GT(all.numberoftetrahedra, static_cast<int>(set.tets.size()));
    // Every face is shared by exactly two tets, seen by each across the other's neighbour slot, or lies
    // on the sphere (then exactly once): the refined piece conforms to the copied one.
    const TetWalk walk = walkTets(all);
    std::size_t copiedFound = 0;
    std::set<std::array<std::int32_t, 4>> copiedTets;
    for (std::size_t t = 0; t < set.tets.size(); ++t)
        if (part[t] == 1) copiedTets.insert(set.tets[t]);
    for (int t = 0; t < all.numberoftetrahedra; ++t) {
        const int* v = all.tetrahedronlist + 4 * t;
        copiedFound += copiedTets.count({v[0], v[1], v[2], v[3]});
    }
    EXPECT_EQ(copiedFound, copied); // the copied piece is unchanged
    std::set<std::array<std::int32_t, 3>> boundary;
    onceUsedFaces(walk, boundary);
    EXPECT_EQ(boundary, sortedTriangles(tris)); // no face left open at the interface
    const double volume = walk.volume;
    EXPECT_NEAR(volume, s.signedVolume(), 1e-9 * s.signedVolume());
}

TEST(Subdomains, TetSetRoundTripsThroughTetOutput)
{
    // refineAroundInterfaces frees its input once copied into a TetSet and, when the second pass
    // fails, returns the mesh rebuilt from the set: it must be the same mesh, neighbours included.
    const Surface s = test::icosphere(2);
    const TetOutput whole = unrefined(s);
    ASSERT_EQ(whole.status, 0);
    ASSERT_NE(whole.neighborlist, nullptr);
    const TetSet set = toTetSet(whole, {});
    const TetOutput back = fromTetSet(set);
    EXPECT_EQ(back.status, 0);
    ASSERT_EQ(back.numberoftetrahedra, whole.numberoftetrahedra);
    ASSERT_EQ(back.numberofpoints, whole.numberofpoints);
    EXPECT_TRUE(std::equal(whole.tets.begin(), whole.tets.end(), back.tets.begin()));
    EXPECT_TRUE(std::equal(whole.points.begin(), whole.points.end(), back.points.begin()));
    ASSERT_NE(back.neighborlist, nullptr);
    for (int i = 0; i < 4 * whole.numberoftetrahedra; ++i) {
        const int u = whole.neighborlist[i];
        EXPECT_EQ(back.neighborlist[i], u >= 0 && u < whole.numberoftetrahedra ? u : -1) << i;
    }
}

TEST(TetgenRun, DumpSavesTheInputForTheTetgenProgram)
{
    // EIKO_TETGEN_DUMP=DIR: each run's input is saved as a .node/.poly pair the tetgen program reads back
    // (how a slow piece of a large core is reproduced on its own, benchmarks/scale_NOTES.md).
    const std::string dir = ::testing::TempDir() + "eiko_tetgen_dump";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    ::setenv("EIKO_TETGEN_DUMP", dir.c_str(), 1);
    const Surface s = test::icosphere(1); // 80 triangles
    const TetOutput out = unrefined(s);
    ::unsetenv("EIKO_TETGEN_DUMP");
    ASSERT_EQ(out.status, 0);
    EXPECT_GT(out.seconds, 0.0);
    std::string poly, node;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        if (e.path().extension() == ".poly") poly = e.path().string();
        if (e.path().extension() == ".node") node = e.path().string();
    }
    ASSERT_FALSE(poly.empty());
    ASSERT_FALSE(node.empty());
    tetgenio back;
    std::string base = poly.substr(0, poly.size() - 5);
    ASSERT_TRUE(back.load_poly(&base[0]));
    EXPECT_EQ(back.numberofpoints, out.numberofpoints); // -pY adds no points: the input's
    EXPECT_EQ(back.numberoffacets, static_cast<int>(s.faces.size()));
    std::filesystem::remove_all(dir);
}
