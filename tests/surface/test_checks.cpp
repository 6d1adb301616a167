// SPDX-License-Identifier: AGPL-3.0-or-later
// Each input check on a small hand-made bad surface, the fixes, and patch splitting.
#include "surface/SelfIntersection.h"
#include "surface/SurfaceCheck.h"
#include "surface/Weld.h"

#include "common/Error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>
#include <random>

using namespace eiko;

namespace {

/// Axis-aligned box [lo, hi] as 12 outward triangles, appended to s (points not shared with others).
void addBox(Surface& s, const Vec3& lo, const Vec3& hi, bool quads = false)
{
    const std::int32_t o = static_cast<std::int32_t>(s.points.size());
    for (int i = 0; i < 8; ++i)
        s.points.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
    const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    if (s.patchNames.empty()) s.patchNames = {"wall"};
    for (const auto& f : q) {
        if (quads) {
            s.faces.push_back({o + f[0], o + f[1], o + f[2], o + f[3]});
            s.facePatch.push_back(0);
        } else {
            s.faces.push_back({o + f[0], o + f[1], o + f[2], -1});
            s.faces.push_back({o + f[0], o + f[2], o + f[3], -1});
            s.facePatch.insert(s.facePatch.end(), 2, 0);
        }
    }
}

Surface box(bool quads = false)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1), quads);
    return s;
}

const SurfaceProblem* find(const SurfaceReport& r, const std::string& kind)
{
    for (const auto& p : r.problems)
        if (p.kind == kind) return &p;
    return nullptr;
}

} // namespace

TEST(SurfaceCheck, ClosedBoxIsMeshable)
{
    for (bool quads : {false, true}) {
        const SurfaceReport r = checkSurface(box(quads));
        EXPECT_TRUE(r.meshable()) << r.text();
        EXPECT_TRUE(r.closed && r.manifold && r.oriented && r.outward);
        EXPECT_EQ(r.shells, 1u);
        EXPECT_EQ(r.selfIntersections, 0u);
        EXPECT_NEAR(r.volume, 1.0, 1e-14);
        EXPECT_NEAR(r.area, 6.0, 1e-14);
        EXPECT_EQ(r.featureEdges, 12u); // the 12 box edges; triangle diagonals are flat
        const double diag = std::sqrt(3.0);
        EXPECT_GE(r.suggestedVoxel, diag / 400 * (1 - 1e-12));
        EXPECT_LE(r.suggestedVoxel, diag / 200 * (1 + 1e-12));
        EXPECT_EQ(r.triangles + r.quads, quads ? 6u : 12u);
    }
}

TEST(SurfaceCheck, OpenBoxReportsOpenEdgesWithLocations)
{
    Surface s = box(true);
    s.faces.pop_back();
    s.facePatch.pop_back();
    const SurfaceReport r = checkSurface(s);
    EXPECT_FALSE(r.meshable());
    EXPECT_FALSE(r.closed);
    const SurfaceProblem* p = find(r, "open-edges");
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->count, 4u);
    EXPECT_TRUE(p->fatal);
    ASSERT_FALSE(p->where.empty());
    EXPECT_NE(p->where[0].find("edge"), std::string::npos);
    EXPECT_NE(p->message().find("not watertight"), std::string::npos);
    EXPECT_NE(r.text().find("open (boundary) edges"), std::string::npos);
}

TEST(SurfaceCheck, BoxesSharingAnEdgeAreNonManifold)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1));
    addBox(s, Vec3(1, 1, 0), Vec3(2, 2, 1));
    weldPoints(s, 0.0);
    const SurfaceReport r = checkSurface(s);
    EXPECT_FALSE(r.meshable());
    EXPECT_FALSE(r.manifold);
    const SurfaceProblem* e = find(r, "non-manifold-edges");
    ASSERT_NE(e, nullptr);
    EXPECT_EQ(e->count, 1u); // the shared vertical edge x = y = 1
    const SurfaceProblem* v = find(r, "non-manifold-vertices");
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->count, 2u); // its two end points
    EXPECT_THROW(fixOrientation(s), InputError);
}

TEST(SurfaceCheck, BoxesSharingAVertexAreNonManifoldAtThatVertex)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1));
    addBox(s, Vec3(1, 1, 1), Vec3(2, 2, 2));
    weldPoints(s, 0.0);
    const SurfaceReport r = checkSurface(s);
    EXPECT_FALSE(r.meshable());
    EXPECT_EQ(find(r, "non-manifold-edges"), nullptr);
    const SurfaceProblem* v = find(r, "non-manifold-vertices");
    ASSERT_NE(v, nullptr);
    EXPECT_EQ(v->count, 1u);
    EXPECT_NE(v->where[0].find("(1, 1, 1)"), std::string::npos);
}

TEST(SurfaceCheck, OneFlippedFaceIsInconsistentAndFixable)
{
    Surface s = box(true);
    std::swap(s.faces[2][1], s.faces[2][3]);
    const SurfaceReport r = checkSurface(s);
    EXPECT_FALSE(r.oriented);
    const SurfaceProblem* p = find(r, "inconsistent-orientation");
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->count, 4u);
    EXPECT_NE(p->hint.find("--fix-orientation"), std::string::npos);
    EXPECT_EQ(fixOrientation(s), 1u);
    const SurfaceReport fixed = checkSurface(s);
    EXPECT_TRUE(fixed.meshable()) << fixed.text();
    EXPECT_NEAR(fixed.volume, 1.0, 1e-14);
}

TEST(SurfaceCheck, InsideOutIsFatalAndFixable)
{
    Surface s = box();
    for (auto& f : s.faces) std::swap(f[1], f[2]);
    const SurfaceReport r = checkSurface(s);
    EXPECT_TRUE(r.oriented);
    EXPECT_FALSE(r.outward);
    const SurfaceProblem* p = find(r, "inside-out");
    ASSERT_NE(p, nullptr);
    EXPECT_TRUE(p->fatal);
    EXPECT_EQ(fixOrientation(s), 12u);
    EXPECT_TRUE(checkSurface(s).meshable());
    EXPECT_GT(s.signedVolume(), 0);
}

TEST(SurfaceCheck, CavityPointingIntoTheVoidIsOutward)
{
    // Hollow body: outer box outward, inner box reversed (its normals point into the cavity).
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(4, 4, 4));
    const std::size_t first = s.faces.size();
    addBox(s, Vec3(1, 1, 1), Vec3(2, 2, 2));
    for (std::size_t f = first; f < s.faces.size(); ++f) std::swap(s.faces[f][1], s.faces[f][2]);
    SurfaceReport r = checkSurface(s);
    EXPECT_TRUE(r.meshable()) << r.text();
    EXPECT_TRUE(r.outward);
    EXPECT_NEAR(r.volume, 63.0, 1e-12);
    // The cavity oriented like a body is wrong (but not every shell: a warning), and fixable.
    for (std::size_t f = first; f < s.faces.size(); ++f) std::swap(s.faces[f][1], s.faces[f][2]);
    r = checkSurface(s);
    EXPECT_FALSE(r.outward);
    const SurfaceProblem* p = find(r, "inward-shells");
    ASSERT_NE(p, nullptr);
    EXPECT_FALSE(p->fatal);
    EXPECT_EQ(fixOrientation(s), 12u);
    EXPECT_NEAR(checkSurface(s).volume, 63.0, 1e-12);
}

TEST(SurfaceCheck, SeveralShellsIsOnlyAWarning)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1));
    addBox(s, Vec3(3, 0, 0), Vec3(4, 1, 1));
    const SurfaceReport r = checkSurface(s);
    EXPECT_TRUE(r.meshable());
    EXPECT_EQ(r.shells, 2u);
    const SurfaceProblem* p = find(r, "several-shells");
    ASSERT_NE(p, nullptr);
    EXPECT_FALSE(p->fatal);
}

TEST(SurfaceCheck, OverlappingBoxesSelfIntersect)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1));
    addBox(s, Vec3(0.5, 0.25, 0.25), Vec3(1.5, 0.75, 0.75));
    const SurfaceReport r = checkSurface(s);
    EXPECT_FALSE(r.meshable());
    EXPECT_GT(r.selfIntersections, 0u);
    const SurfaceProblem* p = find(r, "self-intersections");
    ASSERT_NE(p, nullptr);
    EXPECT_NE(p->where[0].find("faces"), std::string::npos);
    // Every reported pair really is a pair of faces from different boxes.
    for (auto [f, g] : findSelfIntersections(s).pairs) EXPECT_TRUE(f < 12 && g >= 12) << f << " " << g;
    // The check can be switched off.
    EXPECT_EQ(checkSurface(s, CheckOptions{false, 30}).selfIntersections, 0u);
}

// With `moved`, only pairs with a moved face are tested: exactly the full answer's pairs that have one.
TEST(SurfaceCheck, MovedFacesLimitThePairsToThoseTouchingThem)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1));                 // faces 0-11
    addBox(s, Vec3(0.5, 0.25, 0.25), Vec3(1.5, 0.75, 0.75)); // 12-23, cuts the first
    addBox(s, Vec3(1.2, 0.1, 0.1), Vec3(2, 0.9, 0.9));       // 24-35, cuts the second only
    const auto all = findSelfIntersections(s).pairs;
    std::vector<char> moved(s.numFaces(), 0);
    for (std::size_t f = 24; f < 36; ++f) moved[f] = 1;
    std::vector<std::pair<std::int32_t, std::int32_t>> expected;
    for (const auto& p : all)
        if (moved[std::size_t(p.first)] || moved[std::size_t(p.second)]) expected.push_back(p);
    ASSERT_FALSE(expected.empty());
    ASSERT_LT(expected.size(), all.size());
    EXPECT_EQ(findSelfIntersections(s, {}, {}, moved).pairs, expected);
    EXPECT_TRUE(findSelfIntersections(s, {}, {}, std::vector<char>(s.numFaces(), 0)).pairs.empty());
    EXPECT_EQ(findSelfIntersections(s, {}, {}, std::vector<char>(s.numFaces(), 1)).pairs, all);
}

// Near contacts (the layers' core clearance): a slab g thick has its top and bottom facing each other g
// apart; they are "near" under a clearance above g, not below it; faces sharing a point never are.
TEST(SurfaceCheck, NearContactsAreFacingPairsCloserThanTheClearance)
{
    const double g = 0.01;
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, g));
    auto facing = [&](const std::pair<std::int32_t, std::int32_t>& p) {
        const Vec3 a = s.faceAreaVector(std::size_t(p.first)).normalized(), b = s.faceAreaVector(std::size_t(p.second)).normalized();
        return a.dot(b) < -0.99 && std::fabs(a.z()) > 0.99;
    };
    const SelfIntersections wide = findSelfIntersections(s, {}, std::vector<double>(s.numFaces(), 2 * g));
    EXPECT_TRUE(wide.pairs.empty());
    EXPECT_FALSE(wide.near.empty());
    for (const auto& p : wide.near) EXPECT_TRUE(facing(p)) << p.first << " " << p.second;
    EXPECT_TRUE(findSelfIntersections(s, {}, std::vector<double>(s.numFaces(), 0.5 * g)).near.empty());
    EXPECT_TRUE(findSelfIntersections(s).near.empty()); // no clearance, no near pairs
}

// Nesting depth per face: a body (0), a cavity in it (1), a body in the cavity (2), a body beside (0).
TEST(SurfaceCheck, FaceNestingDepth)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(4, 4, 4));
    const std::size_t cavity = s.numFaces();
    addBox(s, Vec3(1, 1, 1), Vec3(3, 3, 3));
    for (std::size_t f = cavity; f < s.numFaces(); ++f) std::swap(s.faces[f][1], s.faces[f][2]);
    const std::size_t inner = s.numFaces();
    addBox(s, Vec3(1.5, 1.5, 1.5), Vec3(2.5, 2.5, 2.5));
    const std::size_t beside = s.numFaces();
    addBox(s, Vec3(5, 0, 0), Vec3(6, 1, 1));
    const std::vector<int> d = faceNestingDepth(s);
    ASSERT_EQ(d.size(), s.numFaces());
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        EXPECT_EQ(d[f], f < cavity ? 0 : f < inner ? 1 : f < beside ? 2 : 0) << f;
}

TEST(SurfaceCheck, CornerPushedThroughTheOppositeFaceSelfIntersects)
{
    Surface s = box();
    EXPECT_EQ(checkSurface(s).selfIntersections, 0u);
    s.points[7] = Vec3(0.5, 0.5, -0.5); // corner (1,1,1) pushed down through the bottom face z = 0
    const SurfaceReport r = checkSurface(s);
    EXPECT_TRUE(r.closed && r.manifold);
    EXPECT_GT(r.selfIntersections, 0u);
    EXPECT_FALSE(r.meshable());
}

TEST(SurfaceCheck, DegenerateAndDuplicateFaces)
{
    Surface s = box();
    s.points.push_back(Vec3(0.5, 0, 0)); // on the edge (0,0,0)-(1,0,0)
    s.faces.push_back({0, 1, 8, -1});    // collinear: zero area
    s.facePatch.push_back(0);
    s.faces.push_back(s.faces[0]); // duplicate
    s.facePatch.push_back(0);
    const SurfaceReport r = checkSurface(s);
    EXPECT_FALSE(r.meshable());
    EXPECT_EQ(r.degenerateFaces, 1u);
    EXPECT_EQ(r.duplicateFaces, 1u);
    ASSERT_NE(find(r, "degenerate-faces"), nullptr);
    EXPECT_NE(find(r, "degenerate-faces")->where[0].find("face 12"), std::string::npos);
    ASSERT_NE(find(r, "duplicate-faces"), nullptr);
    EXPECT_NE(find(r, "duplicate-faces")->where[0].find("repeats face 0"), std::string::npos);
}

TEST(SurfaceCheck, NonFiniteCoordinatesAndBadIndicesAreReportedNotCrashed)
{
    Surface s = box();
    s.points[3].y() = std::numeric_limits<double>::quiet_NaN();
    SurfaceReport r = checkSurface(s);
    ASSERT_NE(find(r, "non-finite-coordinates"), nullptr);
    EXPECT_FALSE(r.meshable());
    Surface t = box();
    t.faces[0][1] = 99;
    r = checkSurface(t);
    ASSERT_NE(find(r, "invalid-indices"), nullptr);
    EXPECT_FALSE(r.meshable());
    EXPECT_FALSE(checkSurface(Surface{}).meshable());
}

TEST(SurfaceCheck, JsonHasTheDocumentedKeys)
{
    const nlohmann::json j = checkSurface(box()).toJson();
    for (const char* k : {"triangles", "vertices", "patches", "closed", "manifold", "oriented", "outward",
                          "self_intersections", "volume", "problems", "suggested_voxel", "feature_edges", "bbox"})
        EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_EQ(j["patches"][0]["name"], "wall");
    EXPECT_EQ(j["patches"][0]["faces"], 12);
}

TEST(SurfacePatches, SplitByFeatureAngle)
{
    Surface s = box();
    EXPECT_EQ(splitPatchesByFeatureAngle(s, 30.0), 6u);
    for (std::size_t p = 0; p < 6; ++p) {
        EXPECT_EQ(std::count(s.facePatch.begin(), s.facePatch.end(), static_cast<std::int32_t>(p)), 2);
        EXPECT_EQ(s.patchNames[p], "patch_" + std::to_string(p + 1));
    }
    // Above 90 degrees no box edge is a feature: one patch, name kept.
    Surface t = box();
    t.patchNames = {"body"};
    EXPECT_EQ(splitPatchesByFeatureAngle(t, 95.0), 1u);
    EXPECT_EQ(t.patchNames[0], "body");
    // Named patches split into <name>_<k>; faces never change patch across the original borders.
    Surface u = box();
    u.patchNames = {"a", "b"};
    for (std::size_t f = 6; f < 12; ++f) u.facePatch[f] = 1;
    EXPECT_EQ(splitPatchesByFeatureAngle(u, 30.0), 6u);
    EXPECT_EQ(u.patchNames[0], "a_1");
    EXPECT_EQ(u.patchNames[5], "b_3");
}

TEST(SurfaceWeld, MergesWithinToleranceOnly)
{
    Surface s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-9, 0, 0}, {1, 1e-9, 0}, {0, 0, 1}};
    s.faces = {{0, 1, 2, -1}, {3, 4, 5, -1}};
    s.facePatch = {0, 0};
    s.patchNames = {"wall"};
    Surface exact = s;
    EXPECT_EQ(weldPoints(exact, 0.0), 0u);
    EXPECT_EQ(exact.points.size(), 6u);
    EXPECT_EQ(weldPoints(s, 1e-8), 2u);
    EXPECT_EQ(s.points.size(), 4u);
    EXPECT_EQ(s.faces[1][0], s.faces[0][0]); // (1e-9,0,0) merged into (0,0,0)
    EXPECT_EQ(s.faces[1][1], s.faces[0][1]);
}

TEST(SurfaceWeld, AgreesWithBruteForceAcrossCellSides)
{
    // Clusters of jittered copies around random centres: copies straddle the weld grid's cell sides
    // in every direction. Brute force (all pairs within tol, transitively) must agree.
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> centre(0, 1), jitter(-0.4e-3, 0.4e-3);
    const double tol = 1e-3;
    Surface s;
    std::vector<Vec3> centres;
    for (int c = 0; c < 5000; ++c) {
        const Vec3 x(centre(rng), centre(rng), centre(rng));
        centres.push_back(x);
        for (int k = 0; k < 6; ++k) s.points.push_back(x + Vec3(jitter(rng), jitter(rng), jitter(rng)));
    }
    const std::size_t n = s.points.size();
    // faces across clusters far apart (copy k of clusters c, c+1, c+2): welding collapses none of them
    for (std::size_t c = 0; c + 2 < 5000; c += 3)
        for (std::size_t k = 0; k < 6; ++k)
            if ((centres[c] - centres[c + 1]).norm() > 10 * tol && (centres[c + 1] - centres[c + 2]).norm() > 10 * tol &&
                (centres[c] - centres[c + 2]).norm() > 10 * tol)
            s.faces.push_back({static_cast<std::int32_t>(6 * c + k), static_cast<std::int32_t>(6 * (c + 1) + k),
                               static_cast<std::int32_t>(6 * (c + 2) + k), -1});
    s.facePatch.assign(s.faces.size(), 0);
    std::vector<int> parent(n);
    std::iota(parent.begin(), parent.end(), 0);
    std::function<int(int)> root = [&](int x) { return parent[x] == x ? x : parent[x] = root(parent[x]); };
    std::vector<int> byX(n);
    std::iota(byX.begin(), byX.end(), 0);
    std::sort(byX.begin(), byX.end(), [&](int a, int b) { return s.points[a].x() < s.points[b].x(); });
    for (std::size_t i = 0; i < n; ++i) // all pairs within tol (a sweep along x skips the far ones)
        for (std::size_t j = i + 1; j < n && s.points[byX[j]].x() - s.points[byX[i]].x() <= tol; ++j)
            if ((s.points[byX[i]] - s.points[byX[j]]).norm() <= tol) parent[root(byX[i])] = root(byX[j]);
    std::vector<char> referenced(n, 0); // the weld keeps only points some face uses
    for (const auto& f : s.faces)
        for (int k = 0; k < 3; ++k) referenced[static_cast<std::size_t>(root(f[k]))] = 1;
    std::size_t clusters = 0;
    for (std::size_t i = 0; i < n; ++i) clusters += root(static_cast<int>(i)) == static_cast<int>(i) && referenced[i];
    weldPoints(s, tol);
    EXPECT_EQ(s.points.size(), clusters);
}

// Where two corners of one triangle lie within the tolerance but the merge would leave no fan of faces
// around the point (a wing's trailing edge, 3e-6 thick, welded at 1e-7 of a large tunnel's diagonal),
// only identical points merge.
TEST(SurfaceWeld, CollapsesNoFaceWhereTheSurfaceWouldTear)
{
    Surface s;
    s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1e-6, 0), // a sliver: corners 1 and 2 within tol
                Vec3(1, 1e-6, 0), Vec3(1, 0, 0), Vec3(1, 0, 1),  // its neighbour, sharing 1 and 2 by position
                Vec3(5, 5, 5), Vec3(5, 5, 5 + 1e-7), Vec3(6, 5, 5)}; // a face elsewhere, within tol of nothing
    s.faces = {{0, 1, 2, -1}, {3, 4, 5, -1}, {6, 8, 7, -1}};
    s.facePatch = {0, 0, 0};
    weldPoints(s, 1e-5);
    for (const auto& f : s.faces) EXPECT_TRUE(f[0] != f[1] && f[1] != f[2] && f[0] != f[2]);
    EXPECT_EQ(s.faces[0][1], s.faces[1][1]); // identical points still merge
    EXPECT_EQ(s.faces[0][2], s.faces[1][0]);
    EXPECT_EQ(s.points.size(), 7u);
}

namespace {
// A UV sphere as graphics libraries make it: every row of nu + 1 points, the poles too (one copy per
// column, `poleJitter` apart, as sin(pi) leaves them), each quad split in two, so the pole rows' halves
// have two corners at one point.
Surface uvSphere(int nu, int nv, double poleJitter)
{
    Surface s;
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            const double pi = std::acos(-1.0), th = pi * j / nv, ph = 2 * pi * i / nu;
            Vec3 p(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            if (j == 0 || j == nv) p = Vec3(poleJitter * i, j == 0 ? 1 : -1, 0);
            s.points.push_back(p);
        }
    auto at = [&](int i, int j) { return j * (nu + 1) + i; };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            s.faces.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1), -1});
            s.faces.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1), -1});
        }
    s.facePatch.assign(s.faces.size(), 0);
    s.patchNames = {"wall"};
    return s;
}
} // namespace

// Faces the weld collapses to a segment have no area to lose: dropped, the sphere is a closed manifold,
// with its pole copies identical or 1e-16 apart (within the tolerance, a cluster that collapses faces).
TEST(SurfaceWeld, DropsTheFacesItCollapses)
{
    for (const double jitter : {0.0, 1e-16}) {
        Surface s = uvSphere(24, 12, jitter);
        std::size_t dropped = 0;
        weldPoints(s, 1e-7 * s.diagonal(), &dropped);
        EXPECT_EQ(dropped, 48u) << jitter;          // one half of each pole quad
        EXPECT_EQ(s.faces.size(), 2u * 24 * 12 - 48);
        EXPECT_EQ(s.facePatch.size(), s.faces.size());
        EXPECT_EQ(s.points.size(), 24u * 11 + 2);   // the seam and the poles welded
        const SurfaceReport r = checkSurface(s);
        EXPECT_TRUE(r.meshable()) << r.text();
        EXPECT_TRUE(r.closed && r.manifold && r.oriented && r.outward);
        EXPECT_NEAR(s.signedVolume(), 4.18879, 0.3); // the 24 x 12 polyhedron inside the unit sphere
    }
}

// A quad with two corners at one point is the triangle of the other three.
TEST(SurfaceWeld, AQuadThatLosesACornerBecomesATriangle)
{
    Surface s;
    s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
    s.faces = {{0, 1, 2, 3}};
    s.facePatch = {0};
    std::size_t dropped = 7;
    weldPoints(s, 0.0, &dropped);
    EXPECT_EQ(dropped, 0u);
    ASSERT_EQ(s.faces.size(), 1u);
    EXPECT_FALSE(Surface::isQuad(s.faces[0]));
    EXPECT_NEAR(s.faceArea(0), 0.5, 1e-15);
}

// A slab thinner than the tolerance would have its top and bottom welded into one sheet (every side face
// collapsed, each top face doubled by a bottom one): it keeps its two sides.
TEST(SurfaceWeld, ASlabThinnerThanTheToleranceKeepsItsTwoSides)
{
    Surface s;
    addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1e-7));
    const std::size_t points = s.points.size();
    std::size_t dropped = 0;
    weldPoints(s, 1e-5, &dropped);
    EXPECT_EQ(dropped, 0u);
    EXPECT_EQ(s.points.size(), points);
    EXPECT_TRUE(checkSurface(s).meshable());
}

TEST(SurfaceCheck, ASliverTriangleIsReportedButMeshable)
{
    // A tetrahedron whose base is 1 long and 1e-4 high (10^4 : 1): meshable, reported with where it is.
    Surface s;
    s.source = "sliver.stl";
    s.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, 1e-4, 0), Vec3(0.5, 0.5, 1)};
    s.faces = {{0, 2, 1, -1}, {0, 1, 3, -1}, {1, 2, 3, -1}, {2, 0, 3, -1}};
    s.facePatch = {0, 0, 0, 0};
    s.patchNames = {"wall"};
    const SurfaceReport r = checkSurface(s, CheckOptions{true, 30.0});
    EXPECT_TRUE(r.meshable());
    const auto it = std::find_if(r.problems.begin(), r.problems.end(),
                                 [](const SurfaceProblem& p) { return p.kind == "sliver-triangles"; });
    ASSERT_NE(it, r.problems.end()) << r.text();
    EXPECT_EQ(it->count, 1u);
    EXPECT_FALSE(it->fatal);
    ASSERT_FALSE(it->where.empty());
    EXPECT_NE(it->where[0].find("face 0"), std::string::npos) << it->where[0];
    EXPECT_NE(it->hint.find("--remesh"), std::string::npos);
    // the same tetrahedron with a fat base: nothing to report
    s.points[2] = Vec3(0.5, 0.8, 0);
    const SurfaceReport fat = checkSurface(s, CheckOptions{true, 30.0});
    EXPECT_TRUE(std::none_of(fat.problems.begin(), fat.problems.end(),
                             [](const SurfaceProblem& p) { return p.kind == "sliver-triangles"; }));
}
