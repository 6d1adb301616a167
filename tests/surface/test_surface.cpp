// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Surface.h"

#include <gtest/gtest.h>

using namespace eiko;

namespace {
Surface unitCube()
{
    Surface s;
    for (int i = 0; i < 8; ++i) s.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    // outward quads
    s.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    s.facePatch.assign(6, 0);
    s.patchNames = {"wall"};
    return s;
}
} // namespace

TEST(Surface, CubeVolumeAndAreaAreExact)
{
    Surface s = unitCube();
    EXPECT_NEAR(s.signedVolume(), 1.0, 1e-14);
    for (std::size_t f = 0; f < s.numFaces(); ++f) EXPECT_NEAR(s.faceArea(f), 1.0, 1e-14);
    EXPECT_EQ(s.numQuads(), 6u);
    EXPECT_NEAR(s.diagonal(), std::sqrt(3.0), 1e-14);
}

TEST(Surface, ReversedOrientationNegatesVolume)
{
    Surface s = unitCube();
    for (auto& f : s.faces) std::swap(f[1], f[3]);
    EXPECT_NEAR(s.signedVolume(), -1.0, 1e-14);
}
