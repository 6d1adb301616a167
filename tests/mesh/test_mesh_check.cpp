// checkMesh: passes on valid meshes (hand-made and TetGen-filled), fails on meshes broken on purpose.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Core.h"
#include "mesh/MeshCheck.h"
#include "surface/Polygon.h"
#include "mesh/MeshFixtures.h"

#include <gtest/gtest.h>

using namespace eiko;

namespace {

/// Unit cube as one hex, with its 6 boundary quads (outward).
HybridMesh unitHex()
{
    HybridMesh m;
    const Surface c = test::quadCube(1);
    m.points = c.points;
    // quadCube(1) numbers the corners by first use; find them by coordinates.
    auto id = [&](double x, double y, double z) {
        for (std::size_t i = 0; i < m.points.size(); ++i)
            if (m.points[i] == Vec3(x, y, z)) return static_cast<std::int32_t>(i);
        return -1;
    };
    const std::int32_t n[8] = {id(0, 0, 0), id(1, 0, 0), id(1, 1, 0), id(0, 1, 0),
                               id(0, 0, 1), id(1, 0, 1), id(1, 1, 1), id(0, 1, 1)};
    m.addCell(CellType::Hex, n, 1, 0);
    m.boundaryFaces = c.faces;
    m.boundaryPatch.assign(c.faces.size(), 0);
    m.patchNames = {"wall"};
    return m;
}

HybridMesh layeredSphere()
{
    const Surface s = test::icosphere(1);
    return buildHybridMesh(s, test::extrude(s, {0.05, 0.12}, false), CoreOptions{});
}

std::size_t firstCellOf(const HybridMesh& m, CellType t)
{
    for (std::size_t c = 0; c < m.numCells(); ++c)
        if (m.cellType[c] == t) return c;
    return m.numCells();
}

} // namespace

TEST(MeshCheck, UnitHexIsValidWithExactVolume)
{
    const HybridMesh m = unitHex();
    const MeshCheckReport r = checkMesh(m);
    EXPECT_TRUE(r.ok()) << r.text();
    EXPECT_NEAR(r.cellVolume, 1.0, 1e-14);
    EXPECT_NEAR(r.expectedVolume, 1.0, 1e-14);
    EXPECT_EQ(r.hexes, 1u);
}

TEST(MeshCheck, CellVolumesOfReferenceCells)
{
    HybridMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 0}, {0.5, 0.5, 1}, {1, 0, 1}, {0, 1, 1}};
    const std::int32_t tet[4] = {0, 1, 2, 3};
    const std::int32_t wedge[6] = {0, 1, 2, 3, 6, 7}; // unit right prism of height 1
    const std::int32_t pyr[5] = {0, 1, 4, 2, 5};       // unit square base, height 1
    m.addCell(CellType::Tet, tet, 0);
    m.addCell(CellType::Wedge, wedge, 1);
    m.addCell(CellType::Pyramid, pyr, 0);
    EXPECT_NEAR(cellVolume(m, 0), 1.0 / 6.0, 1e-15);
    EXPECT_NEAR(cellVolume(m, 1), 0.5, 1e-15);
    EXPECT_NEAR(cellVolume(m, 2), 1.0 / 3.0, 1e-15);
}

TEST(MeshCheck, HybridSphereIsValid)
{
    const HybridMesh m = layeredSphere();
    const MeshCheckReport r = checkMesh(m);
    EXPECT_TRUE(r.ok()) << r.text();
    EXPECT_GT(r.prisms, 0u);
    EXPECT_GT(r.tets, 0u);
    EXPECT_LT(r.volumeError, 1e-10);
}

TEST(MeshCheck, FlippedPrismFails)
{
    HybridMesh m = layeredSphere();
    const std::size_t c = firstCellOf(m, CellType::Wedge);
    ASSERT_LT(c, m.numCells());
    std::int32_t* v = m.cellNodes.data() + m.cellOffset[c];
    std::swap(v[1], v[2]);
    std::swap(v[4], v[5]);
    const MeshCheckReport r = checkMesh(m);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.negativeJacobian.count, 1u) << r.text();
    EXPECT_GT(r.misorientedFaces.count + r.badBoundaryFaces.count, 0u);
    ASSERT_FALSE(r.negativeJacobian.where.empty());
    EXPECT_NE(r.negativeJacobian.where[0].find("cell " + std::to_string(c)), std::string::npos);
}

TEST(MeshCheck, DuplicatedCellFails)
{
    HybridMesh m = layeredSphere();
    const std::size_t c = firstCellOf(m, CellType::Tet);
    std::vector<std::int32_t> n(m.cell(c), m.cell(c) + 4);
    m.addCell(CellType::Tet, n.data(), kCoreRegion);
    const MeshCheckReport r = checkMesh(m);
    EXPECT_FALSE(r.ok());
    EXPECT_GT(r.overSharedFaces.count + r.misorientedFaces.count, 0u) << r.text();
    EXPECT_GT(r.volumeError, 1e-6); // the duplicate's volume is counted twice
}

TEST(MeshCheck, HoleInBoundaryFails)
{
    HybridMesh m = layeredSphere();
    m.boundaryFaces.erase(m.boundaryFaces.begin() + 7);
    m.boundaryPatch.erase(m.boundaryPatch.begin() + 7);
    const MeshCheckReport r = checkMesh(m);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.unmatchedCellFaces.count, 1u) << r.text();
    EXPECT_EQ(r.openBoundaryEdges.count, 3u);
}

TEST(MeshCheck, MissingCellFails)
{
    HybridMesh m = layeredSphere();
    // drop the last tet: its faces become hanging, the volume balance breaks
    m.cellType.pop_back();
    m.cellRegion.pop_back();
    m.cellPatch.pop_back();
    m.cellOffset.pop_back();
    m.cellNodes.resize(m.cellOffset.back());
    const MeshCheckReport r = checkMesh(m);
    EXPECT_FALSE(r.ok());
    EXPECT_GT(r.unmatchedCellFaces.count, 0u);
    EXPECT_GT(r.volumeError, 0.0);
}

TEST(MeshCheck, InwardBoundaryFaceFails)
{
    HybridMesh m = unitHex();
    std::swap(m.boundaryFaces[2][1], m.boundaryFaces[2][3]);
    const MeshCheckReport r = checkMesh(m);
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(r.badBoundaryFaces.count, 1u) << r.text();
}

TEST(MeshCheck, SurfaceComparison)
{
    const Surface s = test::icosphere(1);
    const HybridMesh m = buildHybridMesh(s, test::extrude(s, {0.05}, false), CoreOptions{});
    MeshCheckOptions o;
    o.surface = &s;
    EXPECT_TRUE(checkMesh(m, o).ok());
    Surface other = test::icosphere(1, 1.01);
    o.surface = &other;
    const MeshCheckReport r = checkMesh(m, o);
    EXPECT_FALSE(r.ok());
    // every boundary face is off the surface, and the area left unmatched is reported once
    EXPECT_EQ(r.surfaceMismatch.count, s.numFaces() + 1);
}

// A boundary triangulated differently from the input surface (as the layers re-stitch the patches that
// get no layers) is still "the input surface" when every point lies on it and the areas agree.
TEST(MeshCheck, SurfaceComparisonAcceptsARetriangulatedPatch)
{
    const Surface quads = test::quadCube(2);
    Surface tris = quads;
    tris.faces.clear();
    tris.facePatch.clear();
    for (std::size_t f = 0; f < quads.numFaces(); ++f) {
        const auto& q = quads.faces[f];
        tris.faces.push_back({q[0], q[1], q[2], -1});
        tris.faces.push_back({q[0], q[2], q[3], -1});
        tris.facePatch.insert(tris.facePatch.end(), 2, quads.facePatch[f]);
    }
    const HybridMesh m = buildHybridMesh(tris, noLayers(tris, false), CoreOptions{});
    MeshCheckOptions o;
    o.surface = &quads;
    const MeshCheckReport ok = checkMesh(m, o);
    EXPECT_TRUE(ok.ok()) << ok.text();

    // the same mesh against a surface with one point pushed out: the faces around it are off the surface
    Surface moved = quads;
    moved.points[0] += Vec3(-0.01, -0.01, -0.01);
    o.surface = &moved;
    const MeshCheckReport bad = checkMesh(m, o);
    EXPECT_FALSE(bad.ok());
    EXPECT_GT(bad.surfaceMismatch.count, 0u);
}

// Warped quads have no area or volume of their own, only their triangulation's: a mesh of the quads split
// (on either diagonal, as `eikomesh mesh` does by default) is checked against the quad surface as split.
TEST(MeshCheck, WarpedQuadsAreComparedAsTheMeshSplitThem)
{
    Surface quads = test::quadCube(3);
    for (auto& p : quads.points) p *= 1.0 + 0.06 * std::sin(7 * p.x() + 3 * p.y() + 5 * p.z()); // no quad planar
    Surface tris = quads;
    ASSERT_EQ(splitQuads(tris), quads.numFaces());
    ASSERT_GT(std::abs(tris.signedVolume() - quads.signedVolume()), 1e-6 * tris.signedVolume()); // the split matters
    const HybridMesh m = buildHybridMesh(tris, noLayers(tris, false), CoreOptions{});
    MeshCheckOptions o;
    o.surface = &quads;
    const MeshCheckReport r = checkMesh(m, o);
    EXPECT_TRUE(r.ok()) << r.text();
    EXPECT_LT(r.volumeError, 1e-12);
    EXPECT_EQ(r.surfaceMismatch.count, 0u);
}

TEST(MeshCheck, JsonAndTextNameTheFailures)
{
    HybridMesh m = unitHex();
    m.points[6] = Vec3(-1, -1, -1); // fold a corner through the cell
    const MeshCheckReport r = checkMesh(m);
    EXPECT_FALSE(r.ok());
    const auto j = r.toJson();
    EXPECT_FALSE(j["ok"].get<bool>());
    EXPECT_GT(j["checks"]["non-positive-jacobian-cells"]["count"].get<int>(), 0);
    EXPECT_NE(r.text().find("FAIL non-positive-jacobian-cells"), std::string::npos);
}
