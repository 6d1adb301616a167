// Proximity refinement across thin gaps (surface/ThinGaps.h): after it, no two triangles facing each other
// through the fluid are larger than the ratio times the gap between them; the surface is the same surface
// (closed, manifold, oriented, the same volume); a gap through the solid (a thin plate's two sides) is left.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/ClosestPoints.h"
#include "surface/Primitives.h"
#include "surface/SurfaceCheck.h"
#include "surface/ThinGaps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace eiko;

namespace {

/// Two unit cubes of 12 triangles each, the second `gap` further along x.
Surface twoCubes(double gap) { return withShiftedCopy(cubeSurface(1, 1.0, false, true), Vec3(1 + gap, 0, 0)); }

double longestEdge(const Surface& s, std::size_t f)
{
    const auto& F = s.faces[f];
    return std::max({(s.points[F[1]] - s.points[F[0]]).norm(), (s.points[F[2]] - s.points[F[1]]).norm(),
                     (s.points[F[0]] - s.points[F[2]]).norm()});
}

void expectSound(const Surface& before, const Surface& after)
{
    const SurfaceReport r = checkSurface(after);
    EXPECT_TRUE(r.closed && r.manifold && r.oriented && r.outward) << r.text();
    EXPECT_NEAR(after.signedVolume(), before.signedVolume(), 1e-12);
}

} // namespace

TEST(ThinGaps, TrianglesFacingAcrossAGapOfTheFluidEndNoLargerThanTheRatioTimesIt)
{
    const double gap = 0.01, ratio = 8;
    const Surface before = twoCubes(gap);
    Surface s = before;
    const ThinGapRefinement r = refineAcrossThinGaps(s, /*fluidOutside=*/true, ratio, 1e6);
    EXPECT_GT(r.edgesSplit, 0u);
    EXPECT_FALSE(r.budgetHit);
    EXPECT_NEAR(r.narrowest, gap, 1e-12);
    expectSound(before, s);
    // The facing sides x = 1 and x = 1 + gap: every triangle there within ratio x gap (no triangle of one
    // can be farther than the gap from the other, as they are parallel and overlap entirely).
    std::size_t facing = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const Vec3 c = s.faceCentroid(f);
        if (std::abs(c.x() - 1) > 1e-12 && std::abs(c.x() - 1 - gap) > 1e-12) continue;
        ++facing;
        EXPECT_LE(longestEdge(s, f), ratio * gap * (1 + 1e-9)) << "face at " << c.transpose();
    }
    EXPECT_GE(facing, 2 * 2 * 64u * 64u / 16); // the two sides, at edges of 1/16 or less
    // Far from the gap the cubes keep triangles as large as the closure lets them (the sides at x = 0 and
    // x = 2 + gap stay unsplit but for the edges they share with the refined ring).
    double largest = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) largest = std::max(largest, longestEdge(s, f));
    EXPECT_NEAR(largest, std::sqrt(2.0), 1e-12);
}

TEST(ThinGaps, AGapThroughTheSolidIsNotRefinedAndOneOfTheFluidInsideIs)
{
    // A plate 1 x 1 x 0.01: outside, its two large sides face each other through the solid; inside (a thin
    // channel) through the fluid.
    Surface plate = cubeSurface(1, 1.0, false, true);
    for (Vec3& p : plate.points) p.z() *= 0.01;
    Surface out = plate;
    const ThinGapRefinement ro = refineAcrossThinGaps(out, /*fluidOutside=*/true, 8, 1e6);
    EXPECT_EQ(ro.edgesSplit, 0u);
    EXPECT_EQ(out.numFaces(), plate.numFaces());
    Surface in = plate;
    const ThinGapRefinement ri = refineAcrossThinGaps(in, /*fluidOutside=*/false, 8, 1e6);
    EXPECT_GT(ri.edgesSplit, 0u);
    expectSound(plate, in);
    for (std::size_t f = 0; f < in.numFaces(); ++f)
        if (std::abs(in.faceAreaVector(f).normalized().z()) > 0.999) EXPECT_LE(longestEdge(in, f), 8 * 0.01 * (1 + 1e-9));
}

TEST(ThinGaps, StopsBeforeTheFaceBudget)
{
    Surface s = twoCubes(0.005); // 8 x 0.005 takes 6 rounds and ~3000 faces
    const ThinGapRefinement r = refineAcrossThinGaps(s, true, 8, 1000);
    EXPECT_TRUE(r.budgetHit);
    EXPECT_LE(s.numFaces(), 1000u);
    expectSound(twoCubes(0.005), s);
}

TEST(ThinGaps, AContactNoRoundsCanOpenIsLeftAlone)
{
    // 1e-6 apart: 8 x 1e-6 is 2^17 times below the triangles, past the 6 rounds.
    Surface s = twoCubes(1e-6);
    const ThinGapRefinement r = refineAcrossThinGaps(s, true, 8, 1e6);
    EXPECT_EQ(r.edgesSplit, 0u);
    EXPECT_EQ(s.numFaces(), 24u);
}

TEST(ThinGaps, AGapTheRoundsCannotOpenToTheRatioIsSplitAsFarAsTheLimitAllows)
{
    // 1e-4 apart: 50 x 1e-4 is past 6 rounds (sqrt 2 / 64 = 0.022), 400 x 1e-4 is not. Without a limit it is
    // a contact; with it every round runs and the facing triangles end within the limit (220 x the gap).
    const double gap = 1e-4;
    Surface contact = twoCubes(gap);
    EXPECT_EQ(refineAcrossThinGaps(contact, true, 50, 1e6).edgesSplit, 0u);
    const Surface before = twoCubes(gap);
    Surface s = before;
    const ThinGapRefinement r = refineAcrossThinGaps(s, true, 50, 1e6, 0, 6, 400);
    EXPECT_EQ(r.rounds, 6u);
    EXPECT_FALSE(r.budgetHit);
    expectSound(before, s);
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const Vec3 c = s.faceCentroid(f);
        if (std::abs(c.x() - 1) < 1e-12 || std::abs(c.x() - 1 - gap) < 1e-12)
            EXPECT_LE(longestEdge(s, f), 400 * gap) << "face at " << c.transpose();
    }
    // A contact past the limit too is still left alone.
    Surface touching = twoCubes(1e-6);
    EXPECT_EQ(refineAcrossThinGaps(touching, true, 50, 1e6, 0, 6, 400).edgesSplit, 0u);
}
