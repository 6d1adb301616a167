// Isotropic remeshing (surface/Remesh.h): slivers become well-shaped triangles while the surface stays
// a closed, manifold, outward surface on the input, with its corners, creases and patches.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Remesh.h"
#include "surface/Primitives.h"
#include "surface/SurfaceCheck.h"

#include "ExpectSound.h"

#include "common/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace eiko;

namespace {

/// The box [-1,1]^3 whose four faces parallel to x are each cut into n strips spanning the face
/// (triangles 2 long and 2/n wide, aspect ~n); the two x faces are two triangles each. One patch per face.
Surface sliveredBox(int n)
{
    Surface s;
    s.source = "slivered box";
    // The four long edges parallel to x, in order around x: (y,z) = (-1,-1), (1,-1), (1,1), (-1,1).
    const double yz[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int e = 0; e < 4; ++e)
        for (int i = 0; i <= n; ++i) s.points.emplace_back(-1.0 + 2.0 * i / n, yz[e][0], yz[e][1]);
    auto at = [&](int e, int i) { return static_cast<std::int32_t>((e % 4) * (n + 1) + i); };
    const char* names[6] = {"zmin", "ymax", "zmax", "ymin", "xmin", "xmax"};
    for (const char* nm : names) s.patchNames.push_back(nm);
    auto add = [&](std::int32_t a, std::int32_t b, std::int32_t c, int patch) {
        s.faces.push_back({a, b, c, -1});
        s.facePatch.push_back(patch);
    };
    for (int e = 0; e < 4; ++e) // the face between long edges e and e+1
        for (int i = 0; i < n; ++i) add(at(e, i), at(e, i + 1), at(e + 1, i), e), add(at(e, i + 1), at(e + 1, i + 1), at(e + 1, i), e);
    for (int side = 0; side < 2; ++side) {
        const int i = side ? n : 0;
        add(at(0, i), at(1, i), at(2, i), 4 + side), add(at(0, i), at(2, i), at(3, i), 4 + side);
    }
    // Orient every face outward (its normal along its centroid, the box being centred at 0).
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (s.faceAreaVector(f).dot(s.faceCentroid(f)) < 0) std::swap(s.faces[f][1], s.faces[f][2]);
    return s;
}

using test::expectSound;

} // namespace

TEST(Remesh, SliversOfABoxBecomeWellShapedAndTheBoxStaysExact)
{
    Surface s = sliveredBox(40);
    ASSERT_GT(triangleAspect(s, 0), 20.0); // the input really is slivers
    expectSound(s);
    const double volumeBefore = s.signedVolume();

    const RemeshReport r = remeshIsotropic(s, RemeshOptions{0.25});
    expectSound(s);
    EXPECT_EQ(r.facesAfter, s.numFaces());
    EXPECT_GT(r.worstAspectBefore, 20.0);
    EXPECT_LT(r.worstAspectAfter, 4.0);
    EXPECT_EQ(r.corners, 8u);
    EXPECT_LT(r.maxDistance, 1e-12);
    EXPECT_NEAR(s.signedVolume(), volumeBefore, 1e-9 * volumeBefore); // planar faces, straight creases

    // Every point on the box, each of the 8 corners still a point, and each patch on its own plane.
    int corners = 0;
    for (const Vec3& p : s.points) {
        EXPECT_NEAR(p.cwiseAbs().maxCoeff(), 1.0, 1e-12);
        corners += (p.cwiseAbs() - Vec3::Ones()).norm() < 1e-12;
    }
    EXPECT_EQ(corners, 8);
    ASSERT_EQ(s.facePatch.size(), s.numFaces());
    ASSERT_EQ(s.numPatches(), 6u);
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const Vec3 n = s.faceAreaVector(f).normalized();
        const std::string& patch = s.patchNames[s.facePatch[f]];
        const int axis = patch[0] == 'x' ? 0 : patch[0] == 'y' ? 1 : 2;
        EXPECT_NEAR(std::abs(n[axis]), 1.0, 1e-9) << patch;
    }
    // Edges near the target: none beyond 4/3 L (with slack for the creases' own division).
    double longest = 0;
    for (const auto& F : s.faces)
        for (int k = 0; k < 3; ++k) longest = std::max(longest, (s.points[F[k]] - s.points[F[(k + 1) % 3]]).norm());
    EXPECT_LT(longest, 4.0 / 3.0 * 0.25 * 1.01);
}

TEST(Remesh, ASphereKeepsItsShapeAndGetsTheTargetEdge)
{
    Surface s = icosphere(3, 1.0);
    const double L = 0.08;
    const RemeshReport r = remeshIsotropic(s, RemeshOptions{L});
    expectSound(s);
    EXPECT_EQ(r.featureEdges, 0u);
    double sum = 0;
    std::size_t n = 0;
    for (const auto& F : s.faces)
        for (int k = 0; k < 3; ++k, ++n) sum += (s.points[F[k]] - s.points[F[(k + 1) % 3]]).norm();
    EXPECT_GT(sum / n, 0.7 * L);
    EXPECT_LT(sum / n, 1.3 * L);
    // On the input polyhedron, so inside the unit sphere by at most the input's own chord sagitta.
    for (const Vec3& p : s.points) {
        EXPECT_LE(p.norm(), 1.0 + 1e-9);
        EXPECT_GT(p.norm(), 0.98);
    }
    EXPECT_LT(r.worstAspectAfter, 4.0);
}

TEST(Remesh, AutoLengthKeepsTheFaceCountOfTheSameOrder)
{
    Surface s = sliveredBox(40);
    const std::size_t before = s.numFaces();
    const RemeshReport r = remeshIsotropic(s);
    EXPECT_NEAR(r.targetLength, autoRemeshLength(sliveredBox(40)), 1e-15);
    EXPECT_GT(s.numFaces(), before / 4);
    EXPECT_LT(s.numFaces(), before * 4);
    expectSound(s);
}

TEST(Remesh, ANonManifoldInputIsRefusedNamingTheFile)
{
    Surface s = cubeSurface(2, 1.0, false, true);
    s.faces.push_back(s.faces[0]); // a face twice: edges with three faces
    s.facePatch.push_back(s.facePatch.empty() ? 0 : s.facePatch[0]);
    s.source = "twice.stl";
    try {
        remeshIsotropic(s, RemeshOptions{0.3});
        FAIL() << "expected InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("twice.stl"), std::string::npos) << e.what();
    }
}

TEST(Remesh, AThinSlabNeverComesBackCuttingItself)
{
    // A 1 x 1 x 0.01 slab, its faces one patch, remeshed far coarser than it is thick: whatever CGAL
    // does on the thin walls, the result is clean (or the slab is left as it was).
    for (double L : {0.05, 0.3, 1.0}) {
        Surface s = cubeSurface(6, 1.0, false, true);
        for (Vec3& p : s.points) p.z() *= 0.01;
        const std::size_t before = s.numFaces();
        const RemeshReport r = remeshIsotropic(s, RemeshOptions{L});
        expectSound(s);
        if (r.kept) EXPECT_EQ(s.numFaces(), before);
        EXPECT_GE(r.attempts, 1);
    }
}

TEST(Remesh, ACadCylinderOfSliversIsCollapsedFirstAndStaysOnItsFacets)
{
    // CGAL splits every 1-long facet edge into ~1/L points before collapsing them back across the facets;
    // the short rim edges are collapsed first instead (249 s and 3.6 GB at n = 4000 before, 7 s now).
    const int n = 400;
    const double r = 0.1, h = 1.0;
    Surface s = facetedCylinder(n, r, h);
    expectSound(s);
    ASSERT_GT(worstTriangleAspect(s), 50.0);
    const RemeshReport rep = remeshIsotropic(s);
    expectSound(s);
    EXPECT_GT(rep.preCollapsed, 0u); // the premise: the splits would have outnumbered the points
    EXPECT_LT(rep.worstAspectAfter, 10.0);
    const double L = rep.targetLength;
    // Every point inside the cylinder, and none farther from it (nor any input point farther from the
    // result) than the sagitta of a rim edge of 4/3 L (CGAL alone: 0.00223 here, as with the collapses first).
    const double sagitta = std::pow(4.0 / 3.0 * L * 1.01, 2) / (8 * r); // the slack of the box test above
    for (const Vec3& p : s.points) {
        const double rad = std::hypot(p.x(), p.y());
        const bool cap = std::abs(p.z()) < 1e-12 || std::abs(p.z() - h) < 1e-12;
        EXPECT_LE(rad, r * (1 + 1e-12));
        EXPECT_GE(p.z(), -1e-12);
        EXPECT_LE(p.z(), h + 1e-12);
        if (!cap) EXPECT_GE(rad, r - sagitta) << p.transpose();
    }
    EXPECT_LT(rep.maxDistance, sagitta);
    EXPECT_NEAR(s.signedVolume(), M_PI * r * r * h, 0.05 * M_PI * r * r * h);
}

// The automatic length is uniform: on a thin cylinder of 60 facets (its caps fans of slivers) it is coarser
// than the curvature, and the tube's cross-section loses its corners. Finer lengths are tried while the
// enclosed volume moves by more than 1 %.
TEST(Remesh, TheAutomaticLengthKeepsTheVolumeWithinOnePercent)
{
    const Surface input = facetedCylinder(60, 0.1, 1.0);
    const double v0 = input.signedVolume();
    Surface coarse = input;
    RemeshOptions fixed;
    fixed.targetLength = autoRemeshLength(input);
    remeshIsotropic(coarse, fixed);
    ASSERT_GT(std::abs(coarse.signedVolume() - v0), 0.01 * v0); // the premise: the automatic length alone loses more
    Surface s = input;
    const RemeshReport r = remeshIsotropic(s);
    expectSound(s);
    EXPECT_LE(std::abs(s.signedVolume() - v0), 0.01 * v0);
    EXPECT_NEAR(r.volumeChange, (s.signedVolume() - v0) / v0, 1e-12);
    EXPECT_LT(r.targetLength, fixed.targetLength);
}

namespace {

/// Splits the edge a-b of face f (a, b, c) 1e-4 of its length from a, in f and in the face across it: two
/// needles of aspect ~1e4 in place of two faces.
void addNeedle(Surface& s, std::size_t f)
{
    const auto F = s.faces[f];
    const std::int32_t a = F[0], b = F[1], c = F[2];
    std::size_t g = 0;
    auto across = [&](std::size_t h) {
        for (int k = 0; k < 3; ++k)
            if (s.faces[h][k] == b && s.faces[h][(k + 1) % 3] == a) return true;
        return false;
    };
    while (g < s.numFaces() && !across(g)) ++g;
    ASSERT_LT(g, s.numFaces());
    std::int32_t d = -1;
    for (int k = 0; k < 3; ++k)
        if (s.faces[g][k] != a && s.faces[g][k] != b) d = s.faces[g][k];
    const auto p = static_cast<std::int32_t>(s.points.size());
    s.points.push_back(s.points[a] + 1e-4 * (s.points[b] - s.points[a]));
    s.faces[f] = {a, p, c, -1};
    s.faces[g] = {p, a, d, -1};
    s.faces.push_back({p, b, c, -1});
    s.faces.push_back({b, p, d, -1});
    if (s.facePatch.size() + 2 == s.faces.size()) s.facePatch.push_back(s.facePatch[f]), s.facePatch.push_back(s.facePatch[g]);
}

} // namespace

TEST(Remesh, AroundTheSliversOnlyTheRestKeepsItsPoints)
{
    // An icosphere with one edge split near an end: two needles in a surface of well-shaped triangles.
    Surface s = icosphere(4);
    addNeedle(s, 0);
    expectSound(s);
    ASSERT_GT(worstTriangleAspect(s), 1000.0);
    const Surface input = s;

    RemeshOptions o;
    o.region = sliverRegion(s, 1000);
    const RemeshReport r = remeshIsotropic(s, o);
    expectSound(s);
    EXPECT_FALSE(r.kept);
    EXPECT_EQ(r.regions, 1u);
    EXPECT_LT(r.regionFaces, input.numFaces() / 10);
    EXPECT_LT(worstTriangleAspect(s), 100.0);
    // Away from the needles every point is where it was (remeshed all, nearly none would be).
    std::size_t kept = 0;
    for (const Vec3& q : input.points)
        kept += std::any_of(s.points.begin(), s.points.end(), [&](const Vec3& x) { return x == q; });
    EXPECT_GT(kept, input.numPoints() * 9 / 10);
    EXPECT_NEAR(static_cast<double>(s.numFaces()), static_cast<double>(input.numFaces()), 0.05 * input.numFaces());
    EXPECT_LT(std::abs(r.volumeChange), 1e-3);
}

TEST(Remesh, ATessellationOfLongFacesIsRemeshedAll)
{
    // The strips of sliveredBox (aspect ~40, as CAD fans are) with a needle: remeshed around it, a part
    // would take in strips at the short length of their ends and split the strips outside it into slivers.
    Surface s = sliveredBox(40);
    addNeedle(s, 5);
    expectSound(s);
    RemeshOptions o;
    o.region = sliverRegion(s, 100);
    ASSERT_LT(4 * std::count(o.region.begin(), o.region.end(), 1), static_cast<long>(s.numFaces())); // small
    const RemeshReport r = remeshIsotropic(s, o);
    expectSound(s);
    EXPECT_EQ(r.regions, 0u); // all of it
    EXPECT_LT(worstTriangleAspect(s), 20.0);
}

TEST(Remesh, TheRegionAroundPointsIsTheFacesWithinTheirRadiiAndTwoRings)
{
    // The unit icosphere (5120 faces): a point 0.05 outside the north pole with radius 0.1 takes the faces
    // within 0.05 of the pole and their two rings; a point whose radius reaches no face takes none.
    const Surface s = icosphere(4);
    const Vec3 pole(0, 0, 1);
    const std::vector<std::uint8_t> none = regionAround(s, {Vec3(0, 0, 3)}, {0.5});
    ASSERT_EQ(none.size(), s.numFaces());
    EXPECT_EQ(std::count(none.begin(), none.end(), 1), 0);

    const std::vector<std::uint8_t> near = regionAround(s, {1.05 * pole}, {0.1}, 0);
    const std::vector<std::uint8_t> ringed = regionAround(s, {1.05 * pole}, {0.1});
    std::size_t inNear = 0, inRinged = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const auto& F = s.faces[f];
        const Vec3 c = (s.points[F[0]] + s.points[F[1]] + s.points[F[2]]) / 3;
        // Every face whose points are all within 0.05 of the pole is in; none is with all beyond 0.16 (the
        // edges are ~0.06 long: the closest point of a face is within one edge of its corners).
        const double far = std::min({(s.points[F[0]] - pole).norm(), (s.points[F[1]] - pole).norm(), (s.points[F[2]] - pole).norm()});
        if ((c - pole).norm() < 0.04) EXPECT_TRUE(near[f]) << "face " << f;
        if (far > 0.16) EXPECT_FALSE(near[f]) << "face " << f;
        if (near[f]) EXPECT_TRUE(ringed[f]) << "face " << f;
        inNear += near[f], inRinged += ringed[f];
    }
    EXPECT_GT(inNear, 0u);
    EXPECT_GT(inRinged, inNear);
    EXPECT_LT(inRinged, s.numFaces() / 20);

    // Two points: the union of their regions.
    const std::vector<std::uint8_t> both = regionAround(s, {1.05 * pole, -1.05 * pole}, {0.1, 0.1});
    EXPECT_EQ(std::count(both.begin(), both.end(), 1), 2 * std::count(ringed.begin(), ringed.end(), 1));
}
