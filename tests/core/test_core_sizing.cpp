// The core's graded size field (src/core/SizeField.h) and what TetGen makes of it: the size grows
// from the wall's edge length towards maxSize at the growth rate, the surface stays exactly the
// tets' faces, volumes balance.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Core.h"
#include "core/Seeds.h"
#include "core/SizeField.h"
#include "mesh/MeshCheck.h"
#include "mesh/MeshFixtures.h"

#include "SortedFaces.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <iostream>
#include <random>
#include <set>

using namespace eiko;

namespace {

double bruteForce(const std::vector<Vec3>& p, const std::vector<double>& h, double g, double maxSize, const Vec3& x)
{
    double best = maxSize;
    for (std::size_t i = 0; i < p.size(); ++i) best = std::min(best, h[i] + (g - 1) * (x - p[i]).norm());
    return best;
}

struct EdgeStats {
    double longest = 0, longestMiddle = 0, meanMiddle = 0;
    std::size_t middleTets = 0;
};

/// Longest tet edge overall, and longest / mean edge of the tets whose centroid is within `rMiddle`
/// of the origin.
EdgeStats edgeStats(const HybridMesh& m, double rMiddle)
{
    EdgeStats s;
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        if (m.cellType[c] != CellType::Tet) continue;
        const auto* v = m.cell(c);
        Vec3 g = Vec3::Zero();
        double longest = 0;
        for (int a = 0; a < 4; ++a) {
            g += 0.25 * m.points[v[a]];
            for (int b = a + 1; b < 4; ++b) longest = std::max(longest, (m.points[v[a]] - m.points[v[b]]).norm());
        }
        s.longest = std::max(s.longest, longest);
        if (g.norm() < rMiddle) {
            s.longestMiddle = std::max(s.longestMiddle, longest);
            for (int a = 0; a < 4; ++a)
                for (int b = a + 1; b < 4; ++b) sum += (m.points[v[a]] - m.points[v[b]]).norm(), ++n;
            ++s.middleTets;
        }
    }
    s.meanMiddle = n ? sum / n : 0;
    return s;
}

double meanEdge(const Surface& s)
{
    double sum = 0;
    std::size_t n = 0;
    for (const auto& F : s.faces)
        for (int k = 0; k < 3; ++k) sum += (s.points[F[k]] - s.points[F[(k + 1) % 3]]).norm(), ++n;
    return sum / n;
}

} // namespace

TEST(CoreSizing, FieldIsTheExactGradedMinimum)
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1), hs(0.01, 0.1);
    std::vector<Vec3> p(3000);
    std::vector<double> h(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = Vec3(u(rng), u(rng), 0.2 * u(rng)).normalized(), h[i] = hs(rng);
    const double g = 1.3, maxSize = 0.4;
    const GradedSizeField f(p, h, g, maxSize);
    for (int t = 0; t < 500; ++t) {
        const Vec3 x(2 * u(rng), 2 * u(rng), 2 * u(rng));
        const double e = f(x);
        ASSERT_NEAR(e, bruteForce(p, h, g, maxSize, x), 1e-12) << "at " << x.transpose();
        ASSERT_LE(e, maxSize);
    }
    EXPECT_DOUBLE_EQ(f(p[5]), std::min(h[5], bruteForce(p, h, g, maxSize, p[5])));
}

TEST(CoreSizing, BackgroundPointsCarryTheFieldAndNeverExceedMaxSize)
{
    const Surface s = test::icosphere(3);
    std::vector<double> h(s.numPoints(), meanEdge(s));
    const double maxSize = 0.5;
    const GradedSizeField f(s.points, h, 1.3, maxSize);
    Vec3 lo, hi;
    s.bounds(lo, hi);
    const BackgroundPoints bg = backgroundPoints(f, lo, hi);
    ASSERT_EQ(bg.numSources, s.numPoints());
    ASSERT_EQ(bg.points.size(), bg.size.size());
    EXPECT_GT(bg.points.size(), s.numPoints());
    for (std::size_t i = 0; i < s.numPoints(); ++i) EXPECT_EQ(bg.points[i], s.points[i]);
    for (std::size_t i = 0; i < bg.points.size(); ++i) {
        EXPECT_GT(bg.size[i], 0);
        EXPECT_LE(bg.size[i], maxSize);
        if (i < bg.numSources) EXPECT_EQ(bg.size[i], h[i]); // the sources keep their own size
        else if (i < bg.points.size() - 8) EXPECT_NEAR(bg.size[i], f(bg.points[i]), 1e-12); // (far hull: maxSize)
    }
}

// The property the graded field exists for: a large sphere with walls ~6x finer than maxSize.
TEST(CoreSizing, LargeSphereCoreGrowsTowardsMaxSize)
{
    const Surface s = test::icosphere(5); // R = 1, mean edge ~0.033
    const double h = meanEdge(s);
    CoreOptions o;
    o.maxSize = 6 * h;  // reached (1.3 growth) ~17 h = 0.55 R from the wall
    o.growthRate = 1.3;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), o);
    const std::size_t tets = m.count(CellType::Tet);
    const EdgeStats e = edgeStats(m, 0.3);
    // Ungraded reference: regular tets of the wall's edge length filling the volume (659 k here; the
    // metric interpolated over the PLC points alone, as before the graded field, gave 393,573 tets =
    // 0.60 x, with no middle edge longer than 0.35 maxSize; graded: ~118 k = 0.18 x).
    const double vReg = h * h * h / (6 * std::sqrt(2.0));
    const double ungraded = s.signedVolume() / vReg;
    std::cout << "sphere R=1, wall edge " << h << ", maxSize " << o.maxSize << ": " << tets << " tets ("
              << tets / ungraded << " x the ungraded estimate " << ungraded << "); middle (r < 0.3): "
              << e.middleTets << " tets, longest edge " << e.longestMiddle / o.maxSize << " maxSize, mean edge "
              << e.meanMiddle / o.maxSize << " maxSize; longest edge anywhere " << e.longest / o.maxSize << " maxSize\n";
    EXPECT_GE(e.longestMiddle, 0.8 * o.maxSize);
    EXPECT_GE(e.meanMiddle, 0.5 * o.maxSize);
    EXPECT_LE(e.longest, 1.5 * o.maxSize);
    EXPECT_LT(static_cast<double>(tets), 0.3 * ungraded);
    // -Y held: the boundary is exactly the input triangles, each one tet face (checkMesh: conformity).
    EXPECT_EQ(sortedFaces(m.boundaryFaces), sortedFaces(s.faces));
    MeshCheckOptions co;
    co.surface = &s;
    const MeshCheckReport r = checkMesh(m, co);
    EXPECT_TRUE(r.ok()) << r.text();
    double vol = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) vol += cellVolume(m, c);
    EXPECT_NEAR(vol, s.signedVolume(), 1e-9 * s.signedVolume());
}

TEST(CoreSizing, ExternalFlowGradesToMaxSizeInTheFarField)
{
    const Surface s = test::icosphere(3); // mean edge ~0.13
    CoreOptions o;
    o.maxSize = 1.0;
    o.farfield.kind = FarfieldOptions::Kind::Box;
    o.farfield.padding = 2.0;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, true), o);
    // Tets on the far-field box's edges keep an edge across the box edge of √3 × its grid spacing
    // (= maxSize): TetGen cannot split them under -Y, their circumcentres lie outside (1.72 maxSize,
    // the same before the graded field). Every other tet has edges within ~1.5 maxSize (a few next
    // to the far field, whose circumcentres encroach it, reach 1.53), and those more than 4 from the
    // body (h = maxSize there) reach maxSize.
    const std::int32_t ff = static_cast<std::int32_t>(
        std::find(m.patchNames.begin(), m.patchNames.end(), "farfield") - m.patchNames.begin());
    std::vector<char> onFarfield(m.points.size(), 0);
    for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f)
        if (m.boundaryPatch[f] == ff)
            for (int k = 0; k < 3; ++k) onFarfield[m.boundaryFaces[f][k]] = 1;
    double longest = 0, longestFar = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        const auto* v = m.cell(c);
        if (onFarfield[v[0]] || onFarfield[v[1]] || onFarfield[v[2]] || onFarfield[v[3]]) continue;
        Vec3 g = Vec3::Zero();
        double l = 0;
        for (int a = 0; a < 4; ++a) {
            g += 0.25 * m.points[v[a]];
            for (int b = a + 1; b < 4; ++b) l = std::max(l, (m.points[v[a]] - m.points[v[b]]).norm());
        }
        longest = std::max(longest, l);
        if (g.norm() > 4) longestFar = std::max(longestFar, l);
    }
    EXPECT_LE(longest, 1.6 * o.maxSize);
    EXPECT_GE(longestFar, 0.8 * o.maxSize);
    MeshCheckOptions co;
    co.surface = &s;
    co.volumeTolerance = 1e-9;
    const MeshCheckReport r = checkMesh(m, co);
    EXPECT_TRUE(r.ok()) << r.text();
}

TEST(CoreSizing, NoMetricIgnoresTheField)
{
    const Surface s = test::icosphere(3);
    CoreOptions a, b;
    a.sizeMetric = b.sizeMetric = false;
    a.maxSize = b.maxSize = 0.4;
    b.growthRate = 2.5;
    const HybridMesh ma = buildHybridMesh(s, noLayers(s, false), a), mb = buildHybridMesh(s, noLayers(s, false), b);
    EXPECT_EQ(ma.count(CellType::Tet), mb.count(CellType::Tet));
}

TEST(CoreSizing, SeedsAloneCarryTheGradingWithoutTetgensMetric)
{
    // tetgenMetric = false (TetGen refines for quality and volume only) still grades from the wall to
    // maxSize, because the seeds are placed at the graded size; the boundary stays the input's.
    const Surface s = test::icosphere(4);
    const double h = meanEdge(s);
    CoreOptions o;
    o.maxSize = 6 * h;
    o.tetgenMetric = false;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), o);
    const EdgeStats e = edgeStats(m, 0.3);
    EXPECT_GE(e.meanMiddle, 0.5 * o.maxSize);
    EXPECT_LE(e.longest, 1.6 * o.maxSize);
    EXPECT_EQ(sortedFaces(m.boundaryFaces), sortedFaces(s.faces));
    MeshCheckOptions co;
    co.surface = &s;
    const MeshCheckReport r = checkMesh(m, co);
    EXPECT_TRUE(r.ok()) << r.text();
}

// Seeds (seedPoints): inside the domain only, clear of the wall, covering it at the field's density.
TEST(CoreSizing, SeedPointsCoverTheDomainAtTheFieldsDensity)
{
    const Surface s = test::icosphere(3); // R = 1
    const double h = meanEdge(s), maxSize = 0.25, spacing = 1.6, clearance = 0.7;
    const GradedSizeField f(s.points, std::vector<double>(s.numPoints(), h), 1.3, maxSize);
    Vec3 lo, hi;
    s.bounds(lo, hi);
    const std::vector<Vec3> seeds =
        seedPoints(f, lo, hi, [](const Vec3& x) { return x.norm() < 1; }, spacing, clearance);
    ASSERT_GT(seeds.size(), 100u);
    double nearestPair = 1e300;
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        const Vec3& x = seeds[i];
        EXPECT_LT(x.norm(), 1.0);
        double wall = 1e300;
        for (const Vec3& p : s.points) wall = std::min(wall, (x - p).norm());
        EXPECT_GE(wall, clearance * f(x) * (1 - 1e-9)) << x.transpose();
        for (std::size_t j = 0; j < i; ++j) nearestPair = std::min(nearestPair, (x - seeds[j]).norm() / f(x));
    }
    // no two seeds closer than half the finest leaf (its centre to its faces), jitter aside
    EXPECT_GT(nearestPair, 0.24 * spacing);
    // covering: a body-centred cubic lattice of edge c leaves no point farther than 0.56 c from it
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-0.6, 0.6);
    for (int k = 0; k < 300; ++k) {
        const Vec3 x(u(rng), u(rng), u(rng));
        if (x.norm() > 0.6) continue; // near the wall the clearance leaves room for TetGen
        double best = 1e300;
        for (const Vec3& p : seeds) best = std::min(best, (x - p).norm());
        EXPECT_LE(best, 0.6 * spacing * f(x) + 0.02 * f(x)) << x.transpose();
    }
}

// coreSeeds: inside the PLC only (a shell: between its two surfaces), and no seed in the ball through
// any PLC triangle's corners that bulges out of the fluid, so that every PLC triangle stays Delaunay.
TEST(CoreSizing, CoreSeedsStayInTheFluidAndKeepEveryTriangleDelaunay)
{
    const Surface outer = test::icosphere(2, 2.0), inner = test::icosphere(1, 0.7);
    std::vector<Vec3> pts = outer.points;
    std::vector<std::array<std::int32_t, 3>> tris;
    for (const auto& f : outer.faces) tris.push_back({f[0], f[1], f[2]});            // outward: out of the fluid
    const auto n = static_cast<std::int32_t>(pts.size());
    pts.insert(pts.end(), inner.points.begin(), inner.points.end());
    for (const auto& f : inner.faces) tris.push_back({f[0] + n, f[2] + n, f[1] + n}); // inward: out of the fluid
    const GradedSizeField field(pts, std::vector<double>(pts.size(), 0.3), 1.3, 0.6);
    Vec3 lo = pts[0], hi = pts[0];
    for (const Vec3& p : pts) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const CoreSeeds s = coreSeeds(pts, tris, field, lo, hi);
    ASSERT_GT(s.points.size(), 50u);
    ASSERT_EQ(s.points.size(), s.size.size());
    for (const Vec3& x : s.points) {
        EXPECT_GT(x.norm(), 0.7 * 0.98) << x.transpose();
        EXPECT_LT(x.norm(), 2.0) << x.transpose();
        for (const auto& t : tris) {
            const Vec3 &a = pts[t[0]], &b = pts[t[1]], &c = pts[t[2]];
            const Vec3 nrm = (b - a).cross(c - a);
            // the bulging ball: centre behind the circumcentre by the circumradius, radius √2 that
            const Vec3 u = b - a, v = c - a;
            const Vec3 cc = a + (u.squaredNorm() * v - v.squaredNorm() * u).cross(nrm) / (2 * nrm.squaredNorm());
            const double r = (a - cc).norm();
            const Vec3 centre = cc + r * nrm.normalized();
            EXPECT_GT((x - centre).norm(), std::sqrt(2.0) * r * (1 - 1e-9));
        }
    }
}

// The core by subdomains (CoreOptions::subdomainFaces, core/Partition.h): the pieces, refined one by
// one with their interfaces kept, conform to each other and to the surface, inside and outside.
TEST(CoreSubdomains, PiecesConformAndKeepTheSurface)
{
    const Surface s = test::icosphere(4); // 5120 triangles
    const double h = meanEdge(s);
    for (const bool cuts : {true, false}) { // pieces cut by planes, or from one unrefined run
    SCOPED_TRACE(cuts ? "plane cuts" : "one unrefined run");
    CoreOptions o;
    o.maxSize = 6 * h;
    o.subdomainFaces = 1000; // over 4 x 1000 triangles: 6 pieces
    o.planeCuts = cuts;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), o);
    EXPECT_EQ(sortedFaces(m.boundaryFaces), sortedFaces(s.faces));
    MeshCheckOptions co;
    co.surface = &s;
    const MeshCheckReport r = checkMesh(m, co);
    EXPECT_TRUE(r.ok()) << r.text(); // conformity across the interfaces: no face shared by 1 or 3 cells
    const EdgeStats e = edgeStats(m, 0.3);
    EXPECT_GE(e.meanMiddle, 0.5 * o.maxSize); // the seeds still carry the grading
    EXPECT_LE(e.longest, 1.6 * o.maxSize);
    double vol = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) vol += cellVolume(m, c);
    EXPECT_NEAR(vol, s.signedVolume(), 1e-9 * s.signedVolume());
    }
}

TEST(CoreSubdomains, ExternalFlowByPieces)
{
    const Surface s = test::icosphere(3);
    CoreOptions o;
    o.maxSize = 1.0;
    o.farfield.kind = FarfieldOptions::Kind::Box;
    o.farfield.padding = 2.0;
    o.subdomainFaces = 300; // the body and the far field, over 4 x 300 triangles: pieces
    const HybridMesh m = buildHybridMesh(s, noLayers(s, true), o);
    MeshCheckOptions co;
    co.surface = &s;
    co.volumeTolerance = 1e-9;
    const MeshCheckReport r = checkMesh(m, co);
    EXPECT_TRUE(r.ok()) << r.text(); // the body's inside stays out although its faces are in one piece
}
