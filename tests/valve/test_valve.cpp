// eikomesh tests — the ball valve's four-surface points (Wang & Murgie, IMR 2006, §2 Fig. 2, the
// "singularity points" where the pipe wall, the ball seen from the pipe, the bore cylinder and the
// ball cap inside the bore meet; two of those surfaces have opposite outward normals there, so no
// average of face normals is a marching direction). The eikonal normal n = ∇φ/|∇φ| must still give
// exactly one marching path per surface node there, and every prism around it must be valid.
// Input: data/ball_valve.stl (committed, inches); the points are listed in data/README.md.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "field/DistanceField.h"
#include "layers/Layers.h"
#include "quality/Quality.h"
#include "surface/SurfaceCheck.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

using namespace eiko;

namespace {

const std::string kValve = std::string(EIKO_SOURCE_DIR) + "/data/ball_valve.stl";

/// The analytic four-surface points (data/README.md): x² + y² = 0.25, x² + y² + z² = 0.64, at
/// distance 0.5 from the bore axis (1, 0, 1)/√2; x and z have the same sign.
std::vector<Vec3> analyticFourSurfacePoints()
{
    const double z = std::sqrt(0.39), x = std::sqrt(2 * 0.39) - z, y = std::sqrt(0.25 - x * x);
    return {Vec3(-x, y, -z), Vec3(-x, -y, -z), Vec3(x, -y, z), Vec3(x, y, z)};
}

/// Surface vertices where at least `minPatches` distinct patches meet, after splitting a copy of
/// `s` along edges sharper than `featureAngle` degrees. Output: vertex ids.
std::vector<std::int32_t> patchJunctions(const Surface& s, double featureAngle, std::size_t minPatches)
{
    Surface split = s;
    splitPatchesByFeatureAngle(split, featureAngle);
    std::vector<std::set<std::int32_t>> around(split.numPoints());
    for (std::size_t f = 0; f < split.numFaces(); ++f)
        for (int k = 0; k < Surface::arity(split.faces[f]); ++k) around[split.faces[f][k]].insert(split.facePatch[f]);
    std::vector<std::int32_t> out;
    for (std::size_t v = 0; v < around.size(); ++v)
        if (around[v].size() >= minPatches) out.push_back(static_cast<std::int32_t>(v));
    return out;
}

/// The four-surface points of the mesh: for each analytic point, the nearest patch junction
/// (≥ 3 patches after a 30° split). Fails the test when one is farther than `tol`.
std::vector<std::int32_t> findFourSurfacePoints(const Surface& s, double tol)
{
    const std::vector<std::int32_t> junctions = patchJunctions(s, 30.0, 3);
    std::vector<std::int32_t> found;
    for (const Vec3& p : analyticFourSurfacePoints()) {
        std::int32_t best = -1;
        double bestDist = 1e300;
        for (std::int32_t v : junctions)
            if ((s.points[v] - p).norm() < bestDist) bestDist = (s.points[v] - p).norm(), best = v;
        EXPECT_LT(bestDist, tol) << "no junction of >= 3 patches near (" << p.transpose() << ")";
        found.push_back(best);
    }
    return found;
}

LayerStack growValveLayers(const Surface& s, const SurfaceReport& rep, const LayerOptions& lo)
{
    FieldOptions fo;
    fo.voxel = rep.suggestedVoxel > 0 ? rep.suggestedVoxel : s.diagonal() / 256;
    fo.band = layerDistances(lo).back() + 3 * fo.voxel;
    fo.side = Side::In;
    return growLayers(s, computeDistanceField(s, fo), lo);
}

/// Grows `layers` layers (growth 1.2, first height h1, inlet and outlet without layers) on the
/// ball valve, then checks at each four-surface point v: the prisms of layer k around the path
/// (those whose base holds the path's node at layer k−1) are as many as the wall faces around v,
/// and all of them put the same node above it — one chain v = n_0, n_1, ..., n_N — and every one
/// of them has positive volume and a positive Jacobian at all six corners. The paper's property,
/// so with the layers kept on the 51° pipe–ball edge (collapseAngle and collapseSkewness 0; by default they end there).
void checkFourSurfacePoints(int layers, double h1)
{
    PrepareOptions prep;
    SurfaceReport rep;
    const Surface s = prepareSurface(kValve, prep, &rep);
    const std::vector<std::int32_t> corners = findFourSurfacePoints(s, 1e-4);
    ASSERT_EQ(corners.size(), 4u);
    ASSERT_EQ(std::set<std::int32_t>(corners.begin(), corners.end()).size(), 4u);

    LayerOptions lo;
    lo.layers = layers;
    lo.firstHeight = h1;
    lo.growth = 1.2;
    lo.noLayers = {"inlet", "outlet"};
    lo.collapseAngle = 0;
    lo.collapseSkewness = 0;
    const LayerStack st = growValveLayers(s, rep, lo);
    ASSERT_EQ(st.numLayers, layers);

    HybridMesh m = st.cells;
    m.points = st.points;
    const std::vector<CellQuality> q = cellQuality(m);

    const int wall = s.patchIndex("wall");
    ASSERT_GE(wall, 0);
    for (std::int32_t v : corners) {
        std::size_t wallFaces = 0; // all four surfaces at these points belong to patch "wall"
        for (std::size_t f = 0; f < s.numFaces(); ++f)
            for (int k = 0; k < Surface::arity(s.faces[f]); ++k) wallFaces += s.faces[f][k] == v && s.facePatch[f] == wall;
        ASSERT_GE(wallFaces, 3u);
        EXPECT_GT(st.nodeThicknessRatio[v], 0.0) << "the four-surface point grows no layers";

        std::int32_t below = v;
        std::set<std::int32_t> chain{v};
        for (int layer = 1; layer <= layers; ++layer) {
            std::set<std::int32_t> above;
            std::size_t prisms = 0;
            for (std::size_t c = 0; c < m.numCells(); ++c) {
                if (m.cellRegion[c] != layer || m.cellType[c] != CellType::Wedge) continue;
                const std::int32_t* n = m.cell(c);
                for (int k = 0; k < 3; ++k)
                    if (n[k] == below) {
                        ++prisms;
                        above.insert(n[k + 3]);
                        EXPECT_GT(q[c].minJacobian, 0.0)
                            << "prism " << c << " of layer " << layer << " at (" << s.points[v].transpose() << ")";
                        EXPECT_GT(q[c].volume, 0.0) << "prism " << c << " of layer " << layer;
                    }
            }
            EXPECT_EQ(prisms, wallFaces) << "layer " << layer << " at (" << s.points[v].transpose() << ")";
            ASSERT_EQ(above.size(), 1u) << "marching paths at layer " << layer << " from (" << s.points[v].transpose()
                                        << "): " << above.size();
            below = *above.begin();
            EXPECT_TRUE(chain.insert(below).second) << "the path revisits a node at layer " << layer;
            // The path moves into the fluid: each layer node lies strictly off the wall node.
            EXPECT_GT((st.points[below] - s.points[v]).norm(), 0.0);
        }
        EXPECT_EQ(chain.size(), static_cast<std::size_t>(layers) + 1);
    }
}

} // namespace

TEST(BallValve, FourSurfacePointsAreThePapersFour)
{
    PrepareOptions prep;
    const Surface s = prepareSurface(kValve, prep);
    const std::vector<std::int32_t> v = findFourSurfacePoints(s, 1e-4);
    ASSERT_EQ(std::set<std::int32_t>(v.begin(), v.end()).size(), 4u);
    // Each is a junction of the four surfaces of the paper's Fig. 2 (pipe wall, ball on the pipe
    // side, bore cylinder, ball cap): at a 30° split, four patches meet there.
    const std::vector<std::int32_t> four = patchJunctions(s, 30.0, 4);
    for (std::int32_t p : v) EXPECT_TRUE(std::find(four.begin(), four.end(), p) != four.end()) << s.points[p].transpose();
}

TEST(BallValve, OneMarchingPathAtFourSurfacePoints3Layers) { checkFourSurfacePoints(3, 0.005); }

TEST(BallValve, OneMarchingPathAtFourSurfacePoints10Layers) { checkFourSurfacePoints(10, 0.002); }

// With the defaults the layers end along the 51° pipe–ball edge (a fluid wedge where thin prisms on
// both sides give OpenFOAM skewness ~5, over checkMesh's 4): the four-surface points, which lie
// on it, carry no layer; every cell is valid, none of the layer faces is skewed beyond 4, and the
// rest of the wall keeps its full thickness.
TEST(BallValve, LayersEndAtTheAcuteEdgeWithValidCellsAndNoSkewFaces)
{
    PrepareOptions prep;
    SurfaceReport rep;
    const Surface s = prepareSurface(kValve, prep, &rep);
    LayerOptions lo;
    lo.layers = 10;
    lo.firstHeight = 0.002;
    lo.growth = 1.2;
    lo.noLayers = {"inlet", "outlet"};
    const LayerStack st = growValveLayers(s, rep, lo);
    for (std::int32_t v : findFourSurfacePoints(s, 1e-4)) EXPECT_EQ(st.nodeThicknessRatio[v], 0.0);
    EXPECT_GT(st.collapsedNodes, 0);
    EXPECT_LT(st.collapsedNodes, 100) << "only the edge's nodes";
    EXPECT_EQ(st.skewFaces, 0u) << "worst " << st.worstSkewness;
    EXPECT_LT(st.worstSkewness, 4.0);
    EXPECT_GT(st.thicknessReached, 0.9);
    HybridMesh m = st.cells;
    m.points = st.points;
    std::size_t pyramids = 0, tets = 0;
    const std::vector<CellQuality> q = cellQuality(m);
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        EXPECT_GT(q[c].minJacobian, 0.0) << cellTypeName(m.cellType[c]) << " " << c;
        EXPECT_GT(q[c].volume, 0.0) << cellTypeName(m.cellType[c]) << " " << c;
        pyramids += m.cellType[c] == CellType::Pyramid;
        tets += m.cellType[c] == CellType::Tet;
    }
    EXPECT_GT(pyramids + tets, 0u);
}
