// eikomesh tests — the layers stage on analytic fixtures (grid-sampled exact distances): sphere
// inward/outward against the analytic radii, box (sharp convex edges and corners), Fichera block
// (concave edges, re-entrant corner), a slot and a thin plate (the thickness limit must act), a
// no-layer patch (rim slides on it). Every test checks all prism corner Jacobians, the closed,
// non-self-intersecting core surface and the volume balance (no overlap, no gap).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "Fixtures.h"

#include "common/Error.h"
#include "layers/Layers.h"
#include "quality/CellGeometry.h"
#include "quality/Quality.h"
#include "surface/SelfIntersection.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

using namespace eiko;
using namespace eiko::test;

namespace {

struct StackFacts {
    std::size_t cells = 0, invalid = 0;
    double minScaledJacobian = 1, cellVolume = 0;
    bool coreClosed = false;
    std::size_t coreSelfIntersections = 0;
    double coreVolume = 0;
};

/// Checks what must hold for every stack: every corner Jacobian positive, core closed and
/// consistently oriented, core free of self-intersections.
StackFacts facts(const LayerStack& st)
{
    StackFacts r;
    r.cells = st.cells.numCells();
    for (std::size_t c = 0; c < st.cells.numCells(); ++c) {
        const std::int32_t* n = st.cells.cell(c);
        auto pt = [&](int i) -> const Vec3& { return st.points[n[i]]; };
        double det[8], sc[8];
        const int nc = cornerJacobians(st.cells.cellType[c], pt, det, sc);
        bool ok = true;
        for (int k = 0; k < nc; ++k) {
            ok = ok && det[k] > 0;
            r.minScaledJacobian = std::min(r.minScaledJacobian, sc[k]);
        }
        r.invalid += !ok;
        r.cellVolume += cellVolume(st.cells.cellType[c], pt);
    }
    std::map<std::pair<int, int>, int> directed;
    for (const auto& f : st.core.faces) {
        const int m = Surface::arity(f);
        for (int i = 0; i < m; ++i) ++directed[{f[i], f[(i + 1) % m]}];
    }
    r.coreClosed = true;
    for (const auto& [e, cnt] : directed) {
        auto it = directed.find({e.second, e.first});
        if (cnt != 1 || it == directed.end() || it->second != 1) r.coreClosed = false;
    }
    r.coreSelfIntersections = findSelfIntersections(st.core).pairs.size();
    r.coreVolume = st.core.signedVolume();
    return r;
}

/// Asserts the universal properties; `volume` = signed volume enclosed by the input surface.
void expectValid(const LayerStack& st, double volume, Side side)
{
    const StackFacts f = facts(st);
    EXPECT_GT(f.cells, 0u);
    EXPECT_EQ(f.invalid, 0u) << "prisms with a non-positive corner Jacobian";
    EXPECT_GT(f.minScaledJacobian, 0.0);
    EXPECT_TRUE(f.coreClosed) << "core surface not closed / not consistently oriented";
    EXPECT_EQ(f.coreSelfIntersections, 0u);
    // core volume (out of the fluid core) + layer volume = fluid volume: the layers neither
    // overlap nor leave gaps. Inside: V = cells + core; outside: the offset body = V + cells.
    if (side == Side::In) EXPECT_NEAR(f.cellVolume + f.coreVolume, volume, 1e-9 * std::abs(volume));
    else EXPECT_NEAR(-f.coreVolume, volume + f.cellVolume, 1e-9 * std::abs(volume));
    EXPECT_EQ(st.nodeThicknessRatio.size() >= 1, true);
}

LayerOptions opts(int n, double h1, double r, Side side)
{
    LayerOptions o;
    o.layers = n;
    o.firstHeight = h1;
    o.growth = r;
    o.side = side;
    return o;
}

std::function<bool(int, int, int)> all() { return [](int, int, int) { return true; }; }

} // namespace

TEST(LayerDistances, GeometricLawAndDerivedThirdParameter)
{
    LayerOptions o = opts(10, 0.001, 1.2, Side::In);
    auto d = layerDistances(o);
    ASSERT_EQ(d.size(), 10u);
    for (int k = 1; k <= 10; ++k) EXPECT_NEAR(d[k - 1], 0.001 * (std::pow(1.2, k) - 1) / 0.2, 1e-15);
    // T, N, h1 -> r: total thickness hit exactly, first height kept
    o.thickness = 0.05;
    d = layerDistances(o);
    EXPECT_DOUBLE_EQ(d.back(), 0.05);
    EXPECT_NEAR(d[0], 0.001, 1e-12);
    for (int k = 2; k < 10; ++k) // constant ratio of the gaps
        EXPECT_NEAR((d[k] - d[k - 1]) / (d[k - 1] - d[k - 2]), (d[2] - d[1]) / (d[1] - d[0]), 1e-9);
    // T, N -> h1 from r
    o.firstHeight = 0;
    d = layerDistances(o);
    EXPECT_NEAR(d.back(), 0.05, 1e-15);
    EXPECT_NEAR((d[1] - d[0]) / d[0], 1.2, 1e-12);
    // T, h1 -> N
    o.layers = 0;
    o.firstHeight = 0.001;
    d = layerDistances(o);
    EXPECT_NEAR(d.back(), 0.05, 1e-15);
    EXPECT_GT(d.size(), 5u);
    EXPECT_TRUE(layerDistances(opts(0, 0, 1.2, Side::In)).empty());
    EXPECT_THROW(layerDistances(opts(5, 0, 1.2, Side::In)), std::invalid_argument);
    EXPECT_THROW(layerDistances(opts(5, -1, 1.2, Side::In)), std::invalid_argument);
    LayerOptions bad = opts(3, 0.1, 1.2, Side::In);
    bad.thickness = 0.05; // first height above the total
    EXPECT_THROW(layerDistances(bad), std::invalid_argument);
}

// Sphere: paths are radial, layer k at R ∓ d_k. The tolerance covers the trilinear gradient's
// direction error (grid h = 0.04 R) integrated over the path: 2e-3 d_k + 1e-9.
// The default first height follows the layered walls: a unit sphere inside a 100-wide tunnel without layers
// gets 5e-4 of the sphere's diagonal (the tunnel's long edges would make it 40 times thicker).
TEST(LayerDistances, DefaultFirstHeightFromTheLayeredWallsOnly)
{
    Surface s = eiko::icosphere(3, 1.0);
    s.patchNames = {"sphere", "tunnel"};
    s.facePatch.assign(s.numFaces(), 0);
    const Surface box = eiko::cubeSurface(1, 100.0, false);
    const auto base = static_cast<std::int32_t>(s.points.size());
    for (const Vec3& p : box.points) s.points.push_back(p - Vec3::Constant(50.0));
    for (auto F : box.faces) {
        for (int k = 0; k < Surface::arity(F); ++k) F[k] += base;
        s.faces.push_back(F);
        s.facePatch.push_back(1);
    }
    const double sphereOnly = defaultFirstHeight(s, {"tunnel"});
    EXPECT_NEAR(sphereOnly, 5e-4 * 2 * std::sqrt(3.0), 1e-3 * sphereOnly); // the sphere's box diagonal
    EXPECT_NEAR(defaultFirstHeight(s, {}), 100.0 / 500, 1e-9); // the tunnel's 100-long quad edges rule
    EXPECT_NEAR(defaultFirstHeight(s, {"sphere", "tunnel"}), defaultFirstHeight(s, {}), 1e-12); // nothing layered: all
}

TEST(Layers, SphereInwardAndOutwardHitAnalyticRadii)
{
    const double R = 1.0;
    const Surface s = icosphere(R, 3);
    const GridField g([&](const Vec3& p) { return p.norm() - R; }, Vec3::Constant(-1.3), Vec3::Constant(1.3), 0.04);
    for (Side side : {Side::In, Side::Out}) {
        const LayerOptions o = opts(10, 0.002, 1.2, side);
        const LayerStack st = growLayers(s, g.sampler(), o);
        const auto d = layerDistances(o);
        ASSERT_EQ(st.numLayers, 10);
        ASSERT_EQ(st.points.size(), s.numPoints() * 11);
        double worst = 0;
        for (int k = 1; k <= 10; ++k)
            for (std::size_t i = 0; i < s.numPoints(); ++i) {
                const double r = st.points[k * s.numPoints() + i].norm();
                const double want = side == Side::In ? R - d[k - 1] : R + d[k - 1];
                worst = std::max(worst, std::abs(r - want) / d[k - 1]);
            }
        EXPECT_LT(worst, 2e-3) << sideName(side);
        EXPECT_DOUBLE_EQ(st.thicknessReached, 1.0);
        EXPECT_DOUBLE_EQ(st.wallFacesFullThickness, 1.0);
        expectValid(st, s.signedVolume(), side);
        EXPECT_EQ(st.cells.count(CellType::Wedge), s.numFaces() * 10);
    }
}

// More layer cells than memory can hold (N x wall faces at ~100 B) are refused before anything is made.
TEST(Layers, MoreCellsThanMemoryAreRefusedUpFront)
{
    const Surface s = icosphere(1.0, 2);
    const GridField g([](const Vec3& p) { return p.norm() - 1.0; }, Vec3::Constant(-1.3), Vec3::Constant(1.3), 0.05);
    LayerOptions o = opts(3, 1e-9, 1.0, Side::Out);
    o.layers = 2000000000; // 6.4e11 cells on 320 faces
    EXPECT_THROW(growLayers(s, g.sampler(), o), ResourceError);
}

// y+ ≈ 1: a first height 1000 times below the voxel must still land on R - h1.
TEST(Layers, FirstHeightFarBelowVoxel)
{
    const Surface s = icosphere(1.0, 2);
    const GridField g([](const Vec3& p) { return p.norm() - 1.0; }, Vec3::Constant(-1.3), Vec3::Constant(1.3), 0.05);
    LayerOptions o = opts(3, 5e-5, 1.5, Side::In);
    o.stepLength = 0.0125; // a quarter voxel, as for a DistanceField
    const LayerStack st = growLayers(s, g.sampler(), o);
    for (std::size_t i = 0; i < s.numPoints(); ++i)
        EXPECT_NEAR(st.points[s.numPoints() + i].norm(), 1.0 - 5e-5, 1e-7);
    expectValid(st, s.signedVolume(), Side::In);
}

// Box: sharp convex edges and corners. Outside the paths fan out (full thickness everywhere);
// inside they converge at the edges — the layers are thinner than the 0.125 edge spacing, so the
// prisms stay valid at full thickness there too.
TEST(Layers, BoxSharpEdgesBothSidesTrianglesAndQuads)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 1);
    const GridField g([&](const Vec3& p) { return sdBox(p, lo, hi); }, Vec3::Constant(-0.3), Vec3::Constant(1.3), 0.02);
    for (bool tri : {true, false}) {
        const Surface s = voxelSurface(8, 8, 8, 0.125, lo, all(), tri);
        for (Side side : {Side::In, Side::Out}) {
            const LayerStack st = growLayers(s, g.sampler(), opts(10, 0.001, 1.2, side));
            SCOPED_TRACE(std::string(tri ? "triangles " : "quads ") + sideName(side));
            expectValid(st, 1.0, side);
            EXPECT_EQ(st.cells.count(tri ? CellType::Wedge : CellType::Hex), s.numFaces() * 10);
            if (side == Side::Out) EXPECT_DOUBLE_EQ(st.wallFacesFullThickness, 1.0);
            EXPECT_GT(st.thicknessReached, 0.95);
        }
    }
}

// Box inside with layers thicker than the edge spacing: the limit must act at the edges (paths
// merge on the bisector planes) and must not at the face centres (0.5 from every edge).
TEST(Layers, BoxInsideThickLayersLimitedAtEdgesOnly)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 1);
    const GridField g([&](const Vec3& p) { return sdBox(p, lo, hi); }, Vec3::Constant(-0.3), Vec3::Constant(1.3), 0.02);
    const Surface s = voxelSurface(10, 10, 10, 0.1, lo, all(), true);
    LayerOptions o = opts(5, 0.0, 1.2, Side::In);
    o.thickness = 0.15;
    const LayerStack st = growLayers(s, g.sampler(), o);
    expectValid(st, 1.0, Side::In);
    EXPECT_LT(st.minThicknessRatio, 1.0);
    // face centres (0.5 from every edge, no collision within T) are limited only through the
    // smoothness rule (ratio 1.3 / slope 0.5) from the edge region 0.4 away: they keep ≥ 90% of T
    for (std::size_t i = 0; i < s.numPoints(); ++i) {
        const Vec3& p = s.points[i];
        int onFace = 0;
        double de = 1;
        for (int a = 0; a < 3; ++a) {
            const bool on = p[a] < 1e-12 || p[a] > 1 - 1e-12;
            onFace += on;
            if (!on) de = std::min({de, p[a], 1 - p[a]});
        }
        if (onFace == 1 && de >= 0.5 - 1e-9) {
            EXPECT_GE(st.nodeThicknessRatio[i], 0.9) << p.transpose();
        }
    }
    // the smoothness rule holds over every surface edge: t_j ≤ max(r t_i, t_i + s |x_i − x_j|)
    for (const auto& f : s.faces)
        for (int e = 0; e < Surface::arity(f); ++e) {
            const int i = f[e], j = f[(e + 1) % Surface::arity(f)];
            for (auto [a, b] : {std::pair<int, int>{i, j}, std::pair<int, int>{j, i}}) {
                const double ta = st.nodeThicknessRatio[a] * o.thickness, tb = st.nodeThicknessRatio[b] * o.thickness;
                const double bound = std::max(o.maxThicknessRatio * ta,
                                              ta + o.maxThicknessSlope * (s.points[a] - s.points[b]).norm());
                EXPECT_LE(tb, bound * (1 + 1e-9)) << s.points[a].transpose() << " -> " << s.points[b].transpose();
            }
        }
    // a node next to an edge (0.1 away) cannot keep 0.15 of thickness without meeting the bisector
    bool limitedNearEdge = false;
    for (std::size_t i = 0; i < s.numPoints(); ++i)
        if (std::abs(s.points[i].x() - 0.1) < 1e-9 && s.points[i].z() < 1e-12 && st.nodeThicknessRatio[i] < 1)
            limitedNearEdge = true;
    EXPECT_TRUE(limitedNearEdge);
}

// Fichera block (unit cube minus the octant [0.5,1]^3): three concave edges and a re-entrant corner.
TEST(Layers, FicheraConcaveEdgesAndReentrantCorner)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 1), olo(0.5, 0.5, 0.5), ohi(1.5, 1.5, 1.5);
    auto phi = [&](const Vec3& p) { return std::max(sdBox(p, lo, hi), -sdBox(p, olo, ohi)); };
    const GridField g(phi, Vec3::Constant(-0.3), Vec3::Constant(1.3), 0.02);
    const Surface s = voxelSurface(10, 10, 10, 0.1, lo, [](int i, int j, int k) { return !(i >= 5 && j >= 5 && k >= 5); }, true);
    const double vol = 1.0 - 0.125;
    ASSERT_NEAR(s.signedVolume(), vol, 1e-12);
    for (Side side : {Side::In, Side::Out}) {
        SCOPED_TRACE(sideName(side));
        const LayerStack st = growLayers(s, g.sampler(), opts(10, 0.001, 1.2, side));
        expectValid(st, vol, side);
        EXPECT_GT(st.thicknessReached, 0.9);
    }
}

// Slot 0.1 wide cut into a block, fluid outside: T = 0.08 > half the slot, so the slot walls'
// layers must be limited below half the width; the outer faces, far from any collision, keep T.
TEST(Layers, SlotNarrowerThanTwiceTheThicknessIsLimited)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 1);
    const Vec3 slo(0.45, -0.5, 0.5), shi(0.55, 1.5, 1.5);
    auto phi = [&](const Vec3& p) { return std::max(sdBox(p, lo, hi), -sdBox(p, slo, shi)); };
    const GridField g(phi, Vec3::Constant(-0.3), Vec3::Constant(1.3), 0.0125);
    const Surface s = voxelSurface(20, 20, 20, 0.05, lo, [](int i, int, int k) { return !(i >= 9 && i < 11 && k >= 10); }, true);
    LayerOptions o = opts(6, 0, 1.2, Side::Out);
    o.thickness = 0.08;
    const LayerStack st = growLayers(s, g.sampler(), o);
    expectValid(st, s.signedVolume(), Side::Out);
    int slotWall = 0, slotOk = 0, outer = 0, outerFull = 0;
    for (std::size_t i = 0; i < s.numPoints(); ++i) {
        const Vec3& p = s.points[i];
        const bool wallX = std::abs(p.x() - 0.45) < 1e-9 || std::abs(p.x() - 0.55) < 1e-9;
        if (wallX && p.z() > 0.65 && p.y() > 0.15 && p.y() < 0.85) {
            ++slotWall;
            slotOk += st.nodeThicknessRatio[i] * o.thickness < 0.05; // tops do not meet
        }
        if (std::abs(p.z()) < 1e-12 && p.x() > 0.2 && p.x() < 0.8 && p.y() > 0.2 && p.y() < 0.8) {
            ++outer;
            outerFull += st.nodeThicknessRatio[i] == 1.0;
        }
    }
    ASSERT_GT(slotWall, 0);
    EXPECT_EQ(slotOk, slotWall);
    ASSERT_GT(outer, 0);
    EXPECT_EQ(outerFull, outer);
}

namespace {

/// Five layers of total thickness T inside the plate [0, 1]² × [0, 0.1] (20 × 20 × 2 cubes of 0.05),
/// the field sampled on a grid of spacing gridH; the stack checked by expectValid.
LayerStack plateInside(double T, double gridH, Surface& s)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 0.1);
    const GridField g([&](const Vec3& p) { return sdBox(p, lo, hi); }, Vec3(-0.2, -0.2, -0.2), Vec3(1.2, 1.2, 0.3), gridH);
    s = voxelSurface(20, 20, 2, 0.05, lo, all(), true);
    LayerOptions o = opts(5, 0, 1.2, Side::In);
    o.thickness = T;
    LayerStack st = growLayers(s, g.sampler(), o);
    expectValid(st, 0.1, Side::In);
    return st;
}

} // namespace

// A thin plate 0.1 thick, fluid inside: facing walls 0.1 apart, T = 0.08 — limited everywhere, the
// tops of facing walls do not cross the mid-plane.
TEST(Layers, ThinPlateInsideIsLimited)
{
    Surface s;
    const LayerStack st = plateInside(0.08, 0.01, s);
    // every node is limited, and the tops of the two facing walls stay on their side of z = 0.05
    const std::size_t np = s.numPoints();
    for (std::size_t i = 0; i < np; ++i) {
        EXPECT_LT(st.nodeThicknessRatio[i], 1.0) << s.points[i].transpose();
        const double z = s.points[i].z(), zt = st.points[5 * np + i].z();
        if (z < 1e-12) EXPECT_LT(zt, 0.05) << s.points[i].transpose();
        if (z > 0.1 - 1e-12) EXPECT_GT(zt, 0.05) << s.points[i].transpose();
    }
}

// The same plate with layers that leave the tops 0.0002 apart, less than the core's clearance (0.5 % of
// the edges, ~0.00035): the tops must open to the clearance, and at the cost of what opens it (here
// the cut's floor, 5 %), not of half the thickness (a gap a little short of the clearance used to
// halve both sides: ratio 0.5).
TEST(Layers, NearContactCostsOnlyTheClearance)
{
    // The field's spacing is the plate's thickness: as in a gap thinner than a voxel, the marching
    // paths do not see the facing wall, only the check of the layer tops does.
    Surface s;
    const LayerStack st = plateInside(0.0499, 0.1, s);
    const std::size_t np = s.numPoints();
    double worstRatio = 1, leastGap = 1;
    std::map<std::pair<long, long>, double> bottomTop; // (x, y) grid point -> top of the bottom wall's layers
    for (std::size_t i = 0; i < np; ++i) {
        const Vec3& p = s.points[i];
        if (p.x() < 0.2 || p.x() > 0.8 || p.y() < 0.2 || p.y() > 0.8) continue; // away from the rim's corners
        if (p.z() < 1e-12 || p.z() > 0.1 - 1e-12) worstRatio = std::min(worstRatio, st.nodeThicknessRatio[i]);
        if (p.z() < 1e-12) bottomTop[{std::lround(p.x() * 20), std::lround(p.y() * 20)}] = st.points[5 * np + i].z();
    }
    for (std::size_t i = 0; i < np; ++i) {
        const Vec3& p = s.points[i];
        const auto it = bottomTop.find({std::lround(p.x() * 20), std::lround(p.y() * 20)});
        if (p.z() > 0.1 - 1e-12 && it != bottomTop.end()) leastGap = std::min(leastGap, st.points[5 * np + i].z() - it->second);
    }
    std::printf("plate 0.1 with T = 0.0499: least thickness ratio %.4f, least gap between the tops %.6f\n", worstRatio, leastGap);
    EXPECT_GT(leastGap, 0.005 * 0.05);
    EXPECT_GT(worstRatio, 0.9);
}

// No-layer patch (the top of a box as an outlet): rim nodes slide on it, its faces stay on z = 1,
// the side quads of the prisms lie on it, and the volume balance still closes.
TEST(Layers, NoLayerPatchRimSlidesOnThePatch)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 1);
    const GridField g([&](const Vec3& p) { return sdBox(p, lo, hi); }, Vec3::Constant(-0.3), Vec3::Constant(1.3), 0.02);
    const Surface s = voxelSurface(8, 8, 8, 0.125, lo, all(), true,
                                   [](int dir, const Vec3&) { return dir == 5 ? 1 : 0; }, {"wall", "outlet"});
    LayerOptions o = opts(6, 0.002, 1.3, Side::In);
    o.noLayers = {"outlet"};
    const LayerStack st = growLayers(s, g.sampler(), o);
    expectValid(st, 1.0, Side::In);
    std::size_t sideQuads = 0;
    for (std::size_t f = 0; f < st.boundaryFaces.size(); ++f) {
        if (st.boundaryPatch[f] != 1) continue;
        ++sideQuads;
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(st.points[st.boundaryFaces[f][i]].z(), 1.0, 1e-12);
    }
    EXPECT_EQ(sideQuads, 4u * 8u * 6u);
    for (std::size_t f = 0; f < st.core.numFaces(); ++f) {
        if (!st.coreFaceIsBoundary[f]) continue;
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(st.core.points[st.core.faces[f][i]].z(), 1.0, 1e-12);
    }
    // layered faces keep no cells on the outlet
    for (std::size_t c = 0; c < st.cells.numCells(); ++c) EXPECT_EQ(st.cells.cellPatch[c], 0);
    EXPECT_THROW(growLayers(s, g.sampler(), [&] { LayerOptions b = o; b.noLayers = {"nope"}; return b; }()),
                 InputError);
}

TEST(Layers, ZeroLayersCoreIsTheSurface)
{
    const Surface s = icosphere(1.0, 1);
    const GridField g([](const Vec3& p) { return p.norm() - 1.0; }, Vec3::Constant(-1.3), Vec3::Constant(1.3), 0.1);
    for (Side side : {Side::In, Side::Out}) {
        const LayerStack st = growLayers(s, g.sampler(), opts(0, 0, 1.2, side));
        EXPECT_EQ(st.cells.numCells(), 0u);
        EXPECT_EQ(st.core.numFaces(), s.numFaces());
        EXPECT_NEAR(st.core.signedVolume(), side == Side::In ? s.signedVolume() : -s.signedVolume(), 1e-12);
    }
}

// A surface folded onto itself cannot get valid prisms: a MeshingError that says where.
TEST(Layers, DegenerateWallFaceIsAnInputError)
{
    Surface s = icosphere(1.0, 1);
    s.points[s.faces[0][1]] = s.points[s.faces[0][0]];
    const GridField g([](const Vec3& p) { return p.norm() - 1.0; }, Vec3::Constant(-1.3), Vec3::Constant(1.3), 0.1);
    EXPECT_THROW(growLayers(s, g.sampler(), opts(3, 0.01, 1.2, Side::In)), InputError);
}

// OpenFOAM face skewness (checkMesh's "highly skew faces", limit 4) against its closed form: a unit
// square face between cell centres (−0.5, 0, 0) and (0.5, 2δ, 0) is crossed by their line at y = δ,
// so skewness = δ / max(0.5, 0.2 |d|).
TEST(CellGeometry, FoamFaceSkewnessClosedForm)
{
    const Vec3 q[4] = {{0, -0.5, -0.5}, {0, 0.5, -0.5}, {0, 0.5, 0.5}, {0, -0.5, 0.5}};
    auto pt = [&](int i) -> const Vec3& { return q[i]; };
    for (double delta : {0.0, 0.1, 1.0, 3.0}) {
        const Vec3 own(-0.5, 0, 0), nei(0.5, 2 * delta, 0);
        const double want = delta / std::max(0.5, 0.2 * (nei - own).norm());
        EXPECT_NEAR(foamFaceSkewness(4, pt, own, nei), want, 1e-12) << delta;
        EXPECT_NEAR(foamFaceSkewness(4, pt, nei, own), want, 1e-12) << delta; // owner/neighbour symmetric
    }
    // a unit cube's OpenFOAM centre is its centroid
    const Vec3 c[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const Vec3 cc = foamCellCentre(CellType::Hex, [&](int i) -> const Vec3& { return c[i]; });
    EXPECT_NEAR((cc - Vec3(0.5, 0.5, 0.5)).norm(), 0.0, 1e-12);
}

namespace {

/// Worst OpenFOAM face skewness over the internal faces of the layer cells, found independently of
/// the stage: faces matched between cells by their sorted node ids.
double worstInternalSkewness(const LayerStack& st)
{
    std::map<std::array<std::int32_t, 4>, std::pair<std::size_t, std::array<std::int8_t, 4>>> open;
    double worst = 0;
    auto centre = [&](std::size_t c) {
        const std::int32_t* n = st.cells.cell(c);
        return foamCellCentre(st.cells.cellType[c], [&](int i) -> const Vec3& { return st.points[n[i]]; });
    };
    for (std::size_t c = 0; c < st.cells.numCells(); ++c) {
        std::array<std::int8_t, 4> fs[6];
        const int nf = cellFaces(st.cells.cellType[c], fs);
        const std::int32_t* n = st.cells.cell(c);
        for (int f = 0; f < nf; ++f) {
            const int m = fs[f][3] >= 0 ? 4 : 3;
            std::array<std::int32_t, 4> key{-1, -1, -1, -1};
            for (int i = 0; i < m; ++i) key[i] = n[fs[f][i]];
            std::sort(key.begin(), key.begin() + m);
            auto it = open.find(key);
            if (it == open.end()) {
                open.emplace(key, std::make_pair(c, fs[f]));
                continue;
            }
            const std::size_t o = it->second.first;
            const std::int32_t* on = st.cells.cell(o);
            const auto lf = it->second.second;
            const double sk = foamFaceSkewness(m, [&](int i) -> const Vec3& { return st.points[on[lf[i]]]; },
                                               centre(o), centre(c));
            worst = std::max(worst, sk);
            open.erase(it);
        }
    }
    return worst;
}

} // namespace

// Skewness of thin layers at a sharp edge does not depend on the layers: in the limit of cells much
// thinner than the wall faces, the side quad on the edge (height ~t) is crossed by the line between
// the two columns' centres (a third of the triangles' height H from the edge) at H/3 · |cos(θ/2)|
// from the edge, and checkMesh normalises by 0.2 |d| = 0.2 · 2H/3 · sin(θ/2): for centres facing
// each other across the edge skewness → 2.5 |cot(θ/2)| (less when they are staggered along it).
// So a box's edges give at most 2.5, and the same inside (θ = 90°) as outside (θ = 270°). The
// stage's reported worst value must equal an independent evaluation over the cells. With a bound
// in the check loop that shrinking cannot reach, skewness alone shrinks no node below skewFloor
// and never fails.
TEST(Layers, InternalFaceSkewnessReportedAndBounded)
{
    const Vec3 lo(0, 0, 0), hi(1, 1, 1);
    const GridField g([&](const Vec3& p) { return sdBox(p, lo, hi); }, Vec3::Constant(-0.3), Vec3::Constant(1.3), 0.02);
    const Surface s = voxelSurface(10, 10, 10, 0.1, lo, all(), true);
    LayerOptions o = opts(5, 1e-4, 1.2, Side::In);
    const LayerStack in = growLayers(s, g.sampler(), o);
    expectValid(in, 1.0, Side::In);
    const double wIn = worstInternalSkewness(in);
    EXPECT_NEAR(in.worstSkewness, wIn, 1e-9 * wIn);
    EXPECT_LE(wIn, 2.5 * 1.02);
    EXPECT_EQ(in.skewFaces, 0u);
    o.side = Side::Out;
    const LayerStack out = growLayers(s, g.sampler(), o);
    expectValid(out, 1.0, Side::Out);
    EXPECT_NEAR(out.worstSkewness, worstInternalSkewness(out), 1e-9 * out.worstSkewness);
    EXPECT_NEAR(out.worstSkewness, wIn, 0.05 * wIn); // |cot(θ/2)| equal for 90° and 270°
    // the bound in the loop: 0.8 · the thin limit cannot be reached by shrinking; stops at skewFloor
    o.side = Side::In;
    o.maxSkewness = 0.8 * wIn;
    const LayerStack b = growLayers(s, g.sampler(), o);
    expectValid(b, 1.0, Side::In);
    EXPECT_LT(b.minThicknessRatio, 1.0);
    EXPECT_GE(b.minThicknessRatio, o.skewFloor - 1e-12);
}

// Inside a duct 50 long and 1 wide the default first height follows the hydraulic diameter 4V/A, not
// the diagonal (which would make each layer a fortieth of the width); outside, the body's length rules.
TEST(LayerDistances, DefaultFirstHeightInsideFollowsTheHydraulicDiameter)
{
    Surface s = eiko::cubeSurface(40, 1.0, false);
    for (Vec3& p : s.points) p.x() *= 50;
    const double dh = 4 * 50.0 / (4 * 50.0 + 2);
    const double diagonal = std::sqrt(2500.0 + 2);
    EXPECT_NEAR(defaultFirstHeight(s, {}, Side::In), 1e-2 * dh, 1e-9);
    EXPECT_NEAR(defaultFirstHeight(s, {}, Side::Out), 5e-4 * diagonal, 1e-6);
    EXPECT_LT(defaultFirstHeight(s, {}, Side::In), 0.5 * defaultFirstHeight(s, {}, Side::Out));
    // A compact domain (the unit cube: 4V/A = 2/3) keeps the diagonal's, the smaller there.
    const Surface cube = eiko::cubeSurface(8, 1.0, false);
    EXPECT_NEAR(defaultFirstHeight(cube, {}, Side::In), 5e-4 * std::sqrt(3.0), 1e-9);
}

TEST(Layers, EdgesWhereTheLayersThinAreTheLongOnesAcrossAThicknessDrop)
{
    // Two triangles (0, 1, 2), (0, 2, 3) of a unit square: T = 0.1, so edges over 4 T = 0.4 are long.
    Surface s;
    s.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.05, 0.05, 0}};
    s.faces = {{0, 1, 2, -1}, {0, 2, 3, -1}, {0, 4, 1, -1}};
    LayerStack st;
    st.nodeThicknessRatio = {0.1, 1.0, 1.0, 0.7, 1.0}; // point 0 held down to 10 %, 3 to 70 %
    auto edges = edgesWhereLayersThin(s, st, 0.1, 4.0, 0.5);
    std::set<std::pair<int, int>> got;
    for (auto [a, b] : edges) got.insert({std::min(a, b), std::max(a, b)});
    // (0,1) and (0,2) drop 0.9 over 1 and 1.41; (0,3) drops 0.6 over 1; (1,2), (2,3) do not drop;
    // (4,1) is 0.95 long without a drop, (0,4) drops 0.9 over 0.07 only.
    EXPECT_EQ(got, (std::set<std::pair<int, int>>{{0, 1}, {0, 2}, {0, 3}}));
    // A node without layers (-1: a no-layer patch) is never an end; a node list of another surface is ignored.
    st.nodeThicknessRatio[0] = -1;
    EXPECT_TRUE(edgesWhereLayersThin(s, st, 0.1, 4.0, 0.5).empty());
    st.nodeThicknessRatio.pop_back();
    EXPECT_TRUE(edgesWhereLayersThin(s, st, 0.1, 4.0, 0.5).empty());
    // Layers as thick as the square: no edge is long.
    st.nodeThicknessRatio = {0.1, 1.0, 1.0, 0.7, 1.0};
    EXPECT_TRUE(edgesWhereLayersThin(s, st, 1.0, 4.0, 0.5).empty());
}
