// T-junctions (surface/TJunctions.h): a face whose edge holds a neighbour's corner is split there; the
// surface becomes a closed, manifold, oriented one enclosing the same volume, with no point added or moved.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Primitives.h"
#include "surface/SurfaceCheck.h"
#include "surface/TJunctions.h"

#include <gtest/gtest.h>

using namespace eiko;

namespace {

/// The two faces of `s` on edge a-b (the one holding a -> b first).
std::pair<std::size_t, std::size_t> facesOn(const Surface& s, std::int32_t a, std::int32_t b)
{
    std::size_t fwd = s.numFaces(), back = s.numFaces();
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        for (int k = 0; k < 3; ++k) {
            if (s.faces[f][k] == a && s.faces[f][(k + 1) % 3] == b) fwd = f;
            if (s.faces[f][k] == b && s.faces[f][(k + 1) % 3] == a) back = f;
        }
    return {fwd, back};
}

/// Splits face f of `s` across its edge a -> b at new points at the given fractions along it (the
/// neighbour across a-b is left whole: T-junctions).
void splitOneSide(Surface& s, std::size_t f, std::int32_t a, std::int32_t b, std::vector<double> at)
{
    int k = 0;
    while (s.faces[f][k] != a) ++k;
    const std::int32_t c = s.faces[f][(k + 2) % 3];
    std::vector<std::int32_t> chain{a};
    for (double t : at) {
        chain.push_back(std::int32_t(s.points.size()));
        s.points.push_back((1 - t) * s.points[a] + t * s.points[b]);
    }
    chain.push_back(b);
    s.faces[f] = {chain[0], chain[1], c, -1};
    for (std::size_t j = 1; j + 1 < chain.size(); ++j) {
        s.faces.push_back({chain[j], chain[j + 1], c, -1});
        s.facePatch.push_back(s.facePatch[f]);
    }
}

} // namespace

TEST(TJunctions, AFaceSplitOnOneSideOfAnEdgeIsSplitOnTheOtherToo)
{
    const Surface cube = cubeSurface(1, 1.0, false, true);
    Surface s = cube;
    const auto [f, g] = facesOn(s, s.faces[0][0], s.faces[0][1]);
    ASSERT_LT(g, s.numFaces());
    splitOneSide(s, f, s.faces[f][0], s.faces[f][1], {0.25, 0.6});
    ASSERT_FALSE(checkSurface(s).closed);
    const std::size_t points = s.numPoints();
    const TJunctionRepair r = closeTJunctions(s, 1e-9);
    EXPECT_EQ(r.points, 2u);
    EXPECT_EQ(r.faces, 1u);
    EXPECT_EQ(s.numPoints(), points);
    const SurfaceReport rep = checkSurface(s);
    EXPECT_TRUE(rep.meshable()) << rep.text();
    EXPECT_NEAR(s.signedVolume(), cube.signedVolume(), 1e-12);
    EXPECT_EQ(s.facePatch.size(), s.numFaces());
}

TEST(TJunctions, TwoEdgesOfOneFaceAndPointsOffTheEdgeByRounding)
{
    const Surface cube = cubeSurface(1, 1.0, false, true);
    Surface s = cube;
    // Face 0's neighbours across its first two edges are split, so face 0 holds T-junctions on both.
    const Surface::Face F = s.faces[0];
    const auto [f0, g0] = facesOn(s, F[0], F[1]);
    const auto [f1, g1] = facesOn(s, F[1], F[2]);
    ASSERT_EQ(f0, 0u);
    ASSERT_EQ(f1, 0u);
    splitOneSide(s, g0, F[1], F[0], {0.5});
    splitOneSide(s, g1, F[2], F[1], {0.3});
    s.points.back() += Vec3(1e-12, -1e-12, 1e-12); // as a float export leaves it
    const TJunctionRepair r = closeTJunctions(s, 1e-9);
    EXPECT_EQ(r.points, 2u);
    EXPECT_EQ(r.faces, 2u); // face 0, once per edge
    const SurfaceReport rep = checkSurface(s);
    EXPECT_TRUE(rep.meshable()) << rep.text();
    EXPECT_NEAR(s.signedVolume(), cube.signedVolume(), 1e-9);
}

TEST(TJunctions, AHoleStaysOpen)
{
    Surface s = cubeSurface(1, 1.0, false, true);
    s.faces.pop_back();
    s.facePatch.pop_back();
    const std::size_t faces = s.numFaces();
    const TJunctionRepair r = closeTJunctions(s, 1e-9);
    EXPECT_EQ(r.faces, 0u);
    EXPECT_EQ(s.numFaces(), faces);
    EXPECT_FALSE(checkSurface(s).closed);
}
