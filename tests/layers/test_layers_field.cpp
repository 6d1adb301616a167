// eikomesh tests — the layers stage on the real distance field (computeDistanceField) of the
// public netgen models fichera_netgen.stl (re-entrant corner) and lshape3d_netgen.stl (re-entrant
// edge), both sides; h1 far below the voxel. Skips when ../shared/data is absent.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "Fixtures.h"
#include "SharedData.h"

#include "field/DistanceField.h"
#include "io/SurfaceIO.h"
#include "layers/Layers.h"
#include "quality/CellGeometry.h"
#include "surface/SelfIntersection.h"
#include "surface/Weld.h"

#include <cmath>

#include <gtest/gtest.h>

using namespace eiko;

namespace {

/// The real field for the layers `o` on `s`: on their side, a band four voxels deeper than they are thick.
DistanceField fieldFor(const Surface& s, const LayerOptions& o, double voxel)
{
    FieldOptions fo;
    fo.voxel = voxel;
    fo.band = layerDistances(o).back() + 4 * voxel;
    fo.side = o.side;
    return computeDistanceField(s, fo);
}

/// Cells of the stack with a non-positive Jacobian at some corner, and their total volume.
std::size_t invalidCells(const LayerStack& st, double& volume)
{
    std::size_t invalid = 0;
    volume = 0;
    for (std::size_t c = 0; c < st.cells.numCells(); ++c) {
        const std::int32_t* n = st.cells.cell(c);
        auto pt = [&](int i) -> const Vec3& { return st.points[n[i]]; };
        double det[8], sc[8];
        const int nc = cornerJacobians(st.cells.cellType[c], pt, det, sc);
        for (int k = 0; k < nc; ++k)
            if (!(det[k] > 0)) {
                ++invalid;
                break;
            }
        volume += cellVolume(st.cells.cellType[c], pt);
    }
    return invalid;
}

void growAndCheck(const std::string& path, Side side)
{
    const Surface s = readSurface(path);
    const double diag = s.diagonal();
    LayerOptions o;
    o.layers = 10;
    o.growth = 1.2;
    o.firstHeight = diag / 1000; // ≈ 1/5 voxel
    o.side = side;
    const DistanceField f = fieldFor(s, o, diag / 200);
    const LayerStack st = growLayers(s, f, o);
    // one cell per layer over every face that keeps a live node (layers end at collapsed nodes)
    std::size_t liveFaces = 0;
    for (const auto& q : s.faces) {
        bool live = false;
        for (int i = 0; i < Surface::arity(q); ++i) live = live || st.nodeThicknessRatio[q[i]] > 0;
        liveFaces += live;
    }
    ASSERT_EQ(st.cells.numCells(), liveFaces * 10);
    EXPECT_LT(st.collapsedNodes, int(s.numPoints() / 10));
    double vol = 0;
    const std::size_t invalid = invalidCells(st, vol);
    EXPECT_EQ(invalid, 0u);
    EXPECT_TRUE(findSelfIntersections(st.core).pairs.empty());
    // no overlap, no gap: layers + core = fluid volume
    const double V = s.signedVolume();
    if (side == Side::In) EXPECT_NEAR(vol + st.core.signedVolume(), V, 1e-9 * V);
    else EXPECT_NEAR(-st.core.signedVolume(), V + vol, 1e-9 * V);
    // first layer at arc length h1 where the thickness is not limited: the chord |x1 - x0| is at
    // most h1 and, the path being nearly straight over h1 ≈ voxel/5, within 0.1% of it
    std::vector<std::int32_t> above(s.numPoints(), -1); // layer-1 node of each wall node, from the prisms
    for (std::size_t c = 0; c < st.cells.numCells(); ++c)
        if (st.cells.cellRegion[c] == 1 && st.cells.cellType[c] == CellType::Wedge)
            for (int k = 0; k < 3; ++k) above[st.cells.cell(c)[k]] = st.cells.cell(c)[k + 3];
    std::size_t checked = 0;
    for (std::size_t i = 0; i < s.numPoints(); ++i) {
        if (st.nodeThicknessRatio[i] != 1.0 || above[i] < 0) continue;
        const double chord = (st.points[above[i]] - s.points[i]).norm();
        EXPECT_LE(chord, o.firstHeight * (1 + 1e-9));
        EXPECT_GE(chord, o.firstHeight * (1 - 1e-3));
        ++checked;
    }
    EXPECT_GT(checked, s.numPoints() / 4);
    EXPECT_GT(st.thicknessReached, 0.5);
}

} // namespace

TEST(LayersRealField, FicheraBothSides)
{
    EIKO_REQUIRE_SHARED(path, "fichera_netgen.stl");
    growAndCheck(path, Side::In);
    growAndCheck(path, Side::Out);
}

TEST(LayersRealField, LShapeBothSides)
{
    EIKO_REQUIRE_SHARED(path, "lshape3d_netgen.stl");
    growAndCheck(path, Side::In);
    growAndCheck(path, Side::Out);
}

namespace {

/// A solid wedge: cross-section triangle with apex angle `apexDeg` at the origin (legs of length
/// L, bisector along +x), extruded over z in [0, H]; every face split into a regular grid of
/// triangles (n along the cross-section edges, m along z), outward, welded.
Surface wedgeSolid(double apexDeg, double L, double H, int n, int m)
{
    const double h = 0.5 * apexDeg * 3.14159265358979323846 / 180.0;
    const Vec3 P[3] = {Vec3(0, 0, 0), Vec3(L * std::cos(h), -L * std::sin(h), 0), Vec3(L * std::cos(h), L * std::sin(h), 0)};
    Surface s;
    s.patchNames = {"wall"};
    auto tri = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        const auto i = std::int32_t(s.points.size());
        s.points.insert(s.points.end(), {a, b, c});
        s.faces.push_back({i, i + 1, i + 2, -1});
        s.facePatch.push_back(0);
    };
    for (int e = 0; e < 3; ++e) { // side rectangles, outward (P0 -> P1 -> P2 is counter-clockwise in z)
        const Vec3 &a = P[e], &b = P[(e + 1) % 3], up(0, 0, H);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < m; ++j) {
                const Vec3 p00 = a + (b - a) * (double(i) / n) + up * (double(j) / m);
                const Vec3 p10 = a + (b - a) * (double(i + 1) / n) + up * (double(j) / m);
                const Vec3 p01 = p00 + up / m, p11 = p10 + up / m;
                tri(p00, p10, p11);
                tri(p00, p11, p01);
            }
    }
    for (int cap = 0; cap < 2; ++cap) { // barycentric grid on both ends
        const Vec3 z = cap ? Vec3(0, 0, H) : Vec3::Zero();
        auto G = [&](int i, int j) { return z + P[0] + (P[1] - P[0]) * (double(i) / n) + (P[2] - P[0]) * (double(j) / n); };
        for (int i = 0; i < n; ++i)
            for (int j = 0; i + j < n; ++j) {
                if (cap) tri(G(i, j), G(i + 1, j), G(i, j + 1));
                else tri(G(i, j), G(i, j + 1), G(i + 1, j));
                if (i + j + 1 < n) {
                    if (cap) tri(G(i + 1, j), G(i + 1, j + 1), G(i, j + 1));
                    else tri(G(i + 1, j), G(i, j + 1), G(i + 1, j + 1));
                }
            }
    }
    weldPoints(s, 1e-9 * L);
    return s;
}

} // namespace

// Internal flow in a 30° wedge: along the apex edge the fluid angle is 30°, where thin prisms on
// both faces would give OpenFOAM skewness ~ 2.5 cot 15° ≈ 9. With the defaults the layers end on
// that edge (pyramids and tetrahedra next to it), every cell is valid, no layer face exceeds
// checkMesh's skewness bound, the volume balance closes, and the faces away from the apex keep
// the full thickness. With collapseAngle and collapseSkewness 0 the prisms stay (and are valid),
// but their skewness is over 4: the reason for ending them.
TEST(LayersRealField, AcuteWedgeLayersEndOnTheApexEdge)
{
    const Surface s = wedgeSolid(30.0, 1.0, 0.5, 12, 6);
    ASSERT_GT(s.signedVolume(), 0.0);
    LayerOptions o;
    o.layers = 5;
    o.growth = 1.2;
    o.firstHeight = 0.002;
    o.side = Side::In;
    const DistanceField f = fieldFor(s, o, 0.01);
    for (int ending = 1; ending >= 0; --ending) {
        LayerOptions oo = o;
        if (!ending) oo.collapseAngle = 0, oo.collapseSkewness = 0;
        const LayerStack st = growLayers(s, f, oo);
        double vol = 0;
        const std::size_t invalid = invalidCells(st, vol);
        const std::size_t pyr = st.cells.count(CellType::Pyramid), tet = st.cells.count(CellType::Tet);
        EXPECT_EQ(invalid, 0u);
        EXPECT_TRUE(findSelfIntersections(st.core).pairs.empty());
        EXPECT_NEAR(vol + st.core.signedVolume(), s.signedVolume(), 1e-9 * s.signedVolume());
        if (ending) {
            for (std::size_t i = 0; i < s.numPoints(); ++i)
                if (std::abs(s.points[i].y()) < 1e-12 && std::abs(s.points[i].x()) < 1e-12)
                    EXPECT_EQ(st.nodeThicknessRatio[i], 0.0) << "apex edge node " << s.points[i].transpose();
            EXPECT_GT(pyr + tet, 0u);
            EXPECT_EQ(st.skewFaces, 0u) << "worst " << st.worstSkewness;
            EXPECT_LT(st.worstSkewness, 4.0);
            EXPECT_GT(st.thicknessReached, 0.6);
        } else {
            EXPECT_EQ(st.collapsedNodes, 0);
            EXPECT_EQ(pyr + tet, 0u);
            EXPECT_GT(st.worstSkewness, 4.0);
        }
    }
}

// Layers as thick as the triangles at the 90° inner edges of a box (cubeandring inside: 10 layers,
// T = 2.6 % of the diagonal, 2.6 × the edge triangles). The edge nodes' paths run on the medial axis
// and stop early while their neighbours go on; ending the layers node by node there moved the step
// along the edge round after round and left 17 faces past checkMesh's skewness 4 (worst 5.19). Thinning
// the thick side of a skewed face, and ending a concave edge whole once its step moves, leave none.
TEST(LayersRealField, ThickLayersAtTheInnerEdgesOfABoxStayBelowCheckMeshsSkewness)
{
    EIKO_REQUIRE_SHARED(path, "cubeandring_netgen.stl");
    const Surface s = readSurface(path);
    const double diag = s.diagonal();
    LayerOptions o;
    o.layers = 10;
    o.growth = 1.2;
    o.firstHeight = diag / 1000;
    o.side = Side::In;
    const DistanceField f = fieldFor(s, o, diag / 200);
    const LayerStack st = growLayers(s, f, o);
    double vol = 0;
    EXPECT_EQ(invalidCells(st, vol), 0u);
    EXPECT_TRUE(findSelfIntersections(st.core).pairs.empty());
    EXPECT_EQ(st.skewFaces, 0u) << "worst " << st.worstSkewness;
    EXPECT_LT(st.worstSkewness, 4.0);
    // what it costs: the layers end on the inner edges' nodes, not on the faces around them
    EXPECT_LT(st.collapsedNodes, int(s.numPoints() / 20));
    EXPECT_GT(st.thicknessReached, 0.8);
}

// Two boxes a gap of a tenth of a voxel apart, outside: the field cannot see the gap. The layers in it stay
// on their side of the middle, or end; the stack is valid and its top does not cut itself.
TEST(LayersRealField, AGapNarrowerThanAVoxelLimitsTheLayersFromTheFacingWalls)
{
    const double gap = 0.002, h = 0.05;
    // Two 0.5 x 0.5 x 0.5 boxes of 10^3 cells, triangles, the second shifted by 0.5 + gap along x.
    const Surface s = withShiftedCopy(
        test::voxelSurface(10, 10, 10, h, Vec3::Zero(), [](int, int, int) { return true; }, true), Vec3(0.5 + gap, 0, 0));
    LayerOptions o;
    o.layers = 5;
    o.growth = 1.2;
    o.firstHeight = 0.002;
    o.side = Side::Out;
    const double T = layerDistances(o).back();
    const DistanceField f = fieldFor(s, o, 0.02);
    const LayerStack st = growLayers(s, f, o);
    double vol = 0;
    EXPECT_EQ(invalidCells(st, vol), 0u);
    EXPECT_TRUE(findSelfIntersections(st.core).pairs.empty());
    EXPECT_NEAR(-st.core.signedVolume(), s.signedVolume() + vol, 1e-9);
    std::size_t inGap = 0;
    for (std::size_t i = 0; i < s.numPoints(); ++i) {
        const Vec3& p = s.points[i];
        const bool facing = std::abs(p.x() - 0.5) < 1e-12 || std::abs(p.x() - 0.5 - gap) < 1e-12;
        if (!facing || p.y() < 0.1 || p.y() > 0.4 || p.z() < 0.1 || p.z() > 0.4) continue; // off the rims
        ++inGap;
        EXPECT_LT(st.nodeThicknessRatio[i] * T, 0.5 * gap) << p.transpose();
    }
    EXPECT_GT(inGap, 0u);
    // away from the gap the layers are whole
    EXPECT_GT(st.thicknessReached, 0.6);
}
