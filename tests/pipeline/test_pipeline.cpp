// Tests of meshSurface (pipeline/MeshPipeline.h), the whole pipeline as a library call: a valid,
// conforming mesh whose boundary is the input surface, internal and external; the layer cells the
// options ask for; the repair ladder changing what checkMesh would fail; errors by kind.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Error.h"
#include "common/Log.h"
#include "io/SurfaceIO.h"
#include "mesh/MeshCheck.h"
#include "mesh_io/ScratchDir.h"
#include "pipeline/MeshPipeline.h"
#include "surface/Primitives.h"
#include "surface/SurfaceCheck.h"
#include "SharedData.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

using namespace eiko;

std::string written(const Surface& s, const std::string& name)
{
    const std::string path = (test::scratchDir("pipeline") / name).string();
    writeSurface(s, path);
    return path;
}

/// The cell data the writers take: one value per cell, the layer index that of the cell's region.
void expectCellData(const MeshResult& r)
{
    ASSERT_EQ(r.cellData.size(), 4u);
    const char* names[] = {"layer", "NES", "aspect_ratio", "volume"};
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(r.cellData[i].first, names[i]);
        EXPECT_EQ(r.cellData[i].second.size(), r.mesh.numCells());
    }
    for (std::size_t c = 0; c < r.mesh.numCells(); ++c) {
        ASSERT_EQ(r.cellData[0].second[c], r.mesh.cellRegion[c]);
        ASSERT_GT(r.cellData[3].second[c], 0) << "cell " << c;
    }
}

TEST(Pipeline, ASphereInsideGetsEveryLayerOnEveryFaceAndABoundaryEqualToIt)
{
    setQuiet(true);
    const Surface sphere = icosphere(3, 1.0); // 1280 triangles
    MeshJob job;
    job.surface = written(sphere, "sphere.stl");
    job.layers = 4;
    job.firstHeight = 0.01;
    const MeshResult r = meshSurface(job);

    EXPECT_EQ(r.mesh.count(CellType::Wedge), 4 * sphere.numFaces()); // no layer ends on a smooth body
    EXPECT_GT(r.mesh.count(CellType::Tet), 0u);
    EXPECT_EQ(r.distances.size(), 4u);
    EXPECT_NEAR(r.distances.front(), 0.01, 1e-12);
    EXPECT_NEAR(r.distances.back(), 0.01 * (1 + 1.2 + 1.44 + 1.728), 1e-9);
    EXPECT_DOUBLE_EQ(r.wallFacesFullThickness, 1.0);
    EXPECT_EQ(r.side, Side::In);
    EXPECT_EQ(r.invalidCells, 0u);
    EXPECT_EQ(r.needles, 0u);
    ASSERT_TRUE(r.foamCriteriaDone);
    EXPECT_EQ(r.foam.skewFaces, 0u);
    EXPECT_EQ(r.foam.wrongPyramids, 0u);
    EXPECT_EQ(r.triangles, sphere.numFaces());
    expectCellData(r);

    MeshCheckOptions o;
    o.surface = &sphere;
    const MeshCheckReport check = checkMesh(r.mesh, o);
    EXPECT_TRUE(check.ok()) << check.text();
    EXPECT_NEAR(check.cellVolume, sphere.signedVolume(), 1e-6 * sphere.signedVolume());
}

TEST(Pipeline, ACubeOutsideInABoxFarfieldFillsTheBoxMinusTheCube)
{
    setQuiet(true);
    const Surface cube = cubeSurface(4, 1.0, false, true);
    MeshJob job;
    job.surface = written(cube, "cube.obj");
    job.side = Side::Out;
    job.farfield.kind = FarfieldOptions::Kind::Box;
    job.farfield.padding = 1.0;
    job.layers = 3;
    const MeshResult r = meshSurface(job);

    EXPECT_EQ(r.side, Side::Out);
    EXPECT_GT(r.mesh.count(CellType::Wedge), 0u);
    MeshCheckOptions o;
    o.surface = &cube;
    const MeshCheckReport check = checkMesh(r.mesh, o);
    EXPECT_TRUE(check.external);
    EXPECT_TRUE(check.ok()) << check.text();
    // The box is the cube's bounding box grown by at least padding x its diagonal on every side (to whole
    // farfield triangles).
    const double side = 1 + 2 * std::sqrt(3.0);
    EXPECT_GE(check.cellVolume, side * side * side - 1);
    EXPECT_LE(check.cellVolume, std::pow(1.05 * side, 3) - 1);
    expectCellData(r);
}

TEST(Pipeline, ASurfaceCoarserThanTheCoreIsSplitToItsSizeExactly)
{
    // A CAD export's box: 12 triangles 1.41 long. As they were, the core was 12 tetrahedra and the prisms as
    // wide as the cube; split to the core's size (1.5 x 1/20 of the diagonal), the same cube in finer faces.
    setQuiet(true);
    const Surface cube = cubeSurface(1, 1.0, false, true);
    MeshJob job;
    job.surface = written(cube, "cube12.stl");
    const MeshResult r = meshSurface(job);
    const double longest = 1.5 * std::sqrt(3.0) / 20;
    EXPECT_GT(r.triangles, 12u * 100);
    for (std::size_t f = 0; f < r.mesh.boundaryFaces.size(); ++f) {
        const auto& q = r.mesh.boundaryFaces[f];
        for (int i = 0; i < 3; ++i)
            ASSERT_LE((r.mesh.points[q[i]] - r.mesh.points[q[(i + 1) % 3]]).norm(), longest) << "boundary face " << f;
    }
    EXPECT_GT(r.mesh.count(CellType::Tet), 1000u);
    MeshCheckOptions o;
    o.surface = &cube; // the input's geometry: every split point lies on it
    const MeshCheckReport check = checkMesh(r.mesh, o);
    EXPECT_TRUE(check.ok()) << check.text();
    EXPECT_NEAR(check.cellVolume, 1.0, 1e-9);

    job.remesh = "off"; // the triangles as they are
    const MeshResult kept = meshSurface(job);
    EXPECT_EQ(kept.triangles, 12u);
    EXPECT_TRUE(checkMesh(kept.mesh, o).ok());

    job.remesh = "0.5"; // remeshed at the length asked for, and not split below it
    const MeshResult remeshed = meshSurface(job);
    EXPECT_GT(remeshed.triangles, 12u);
    EXPECT_LT(remeshed.triangles, 200u);
    EXPECT_TRUE(checkMesh(remeshed.mesh).ok());
}

TEST(Pipeline, NoLayersIsTetrahedraOnly)
{
    setQuiet(true);
    MeshJob job;
    job.surface = written(icosphere(2, 1.0), "coarse.off");
    job.layers = 0;
    const MeshResult r = meshSurface(job);
    EXPECT_EQ(r.mesh.count(CellType::Wedge), 0u);
    EXPECT_EQ(r.mesh.numCells(), r.mesh.count(CellType::Tet));
    EXPECT_TRUE(checkMesh(r.mesh).ok());
}

TEST(Pipeline, TheRepairsRemeshASurfaceOfLongThinTrianglesTheLayersCannotCover)
{
    // Raw CSG: an 8-gon cylinder cut by boxes, triangles up to 551 : 1. As it is, the layers reach
    // under 3/4 of their thickness; the ladder meshes it again remeshed at the layers' scale.
    setQuiet(true);
    MeshJob job;
    job.surface = std::string(EIKO_SOURCE_DIR) + "/tests/data/csg_step_box.obj";
    MeshJob split = job; // the defaults split its long edges to the core's size first: no repair needed
    const MeshResult first = meshSurface(split);
    EXPECT_GT(first.thicknessReached, 0.9);
    EXPECT_NE(first.timings.front().first, "earlier attempts (surface repair)");
    EXPECT_TRUE(checkMesh(first.mesh).ok());
    job.maxSize = 10; // the ladder's rung: no split to the core's size (its longest edge is 2.24)
    MeshJob asIs = job;
    asIs.remesh = "off";
    const MeshResult kept = meshSurface(asIs);
    const MeshResult repaired = meshSurface(job);
    EXPECT_LT(kept.thicknessReached, 0.75);
    EXPECT_GT(repaired.thicknessReached, 0.9);
    EXPECT_GT(repaired.triangles, kept.triangles);
    EXPECT_EQ(repaired.needles, 0u);
    EXPECT_EQ(repaired.foam.skewFaces, 0u);
    EXPECT_EQ(repaired.foam.wrongPyramids, 0u);
    EXPECT_GT(repaired.timings.size(), 0u);
    EXPECT_EQ(repaired.timings.front().first, "earlier attempts (surface repair)");
    EXPECT_TRUE(checkMesh(repaired.mesh).ok());
}

TEST(Pipeline, RawCsgWithANeighbourATenthOfAVoxelAwayMeshesWithoutNeedles)
{
    // Raw CSG with needles 206 : 1 and a neighbour 0.0018 away, under an explicit first height 0.00042: the wall
    // edges longer than 1000 first layers are split at their midpoints, and the prisms on them reached
    // checkMesh's aspect ratio 1253, sheared along the walls by the field's gradient in the gap (a tenth of a
    // voxel), which no repair removed (the ladder's last try, the surface as it is unsplit, had none). The
    // layers no longer follow such a gradient: the split surface itself meshes without needles.
    setQuiet(true);
    MeshJob job;
    job.surface = std::string(EIKO_SOURCE_DIR) + "/tests/data/csg_neighbour_split.obj";
    job.fixOrientation = true;
    job.layers = 3;
    job.growth = 1.26;
    job.firstHeight = 0.00042;
    job.maxSize = 0.34;
    const MeshResult r = meshSurface(job);
    EXPECT_EQ(r.needles, 0u);
    EXPECT_TRUE(r.foam.ok());
    EXPECT_GT(r.triangles, 64u); // the split surface, not the input's own triangles
    EXPECT_TRUE(checkMesh(r.mesh).ok());
}

TEST(Pipeline, TheRepairsRemeshWhereTheCellsFailedAndKeepTheRest)
{
    // What a repair asks of the surface stage (PrepareOptions::remeshAround, the automatic length): the
    // faces near the failing cells remeshed, every point away from them where it was.
    setQuiet(true);
    const Surface input = icosphere(4, 1.0); // 5120 triangles
    PrepareOptions o;
    o.remesh = 0;
    o.remeshAround = {Vec3(0, 0, 1.01)};
    o.remeshAroundRadius = {0.1};
    SurfaceReport report;
    const Surface s = prepareSurface(written(input, "sphere_spot.off"), o, &report);
    EXPECT_TRUE(report.remeshedAround);
    EXPECT_FALSE(report.remeshed);
    EXPECT_TRUE(report.meshable());
    std::size_t kept = 0;
    for (const Vec3& q : input.points)
        kept += std::any_of(s.points.begin(), s.points.end(), [&](const Vec3& x) { return (x - q).norm() < 1e-12; });
    EXPECT_GT(kept, input.numPoints() * 9 / 10);
    EXPECT_LT(kept, input.numPoints()); // the faces at the pole were remeshed
    for (const Vec3& q : s.points) EXPECT_NEAR(q.norm(), 1.0, 0.01); // on the sphere still

    // Without the points the same call remeshes all of it.
    o.remeshAround.clear(), o.remeshAroundRadius.clear();
    const Surface all = prepareSurface(written(input, "sphere_all.off"), o, &report);
    EXPECT_TRUE(report.remeshed);
    std::size_t keptAll = 0;
    for (const Vec3& q : input.points)
        keptAll += std::any_of(all.points.begin(), all.points.end(), [&](const Vec3& x) { return (x - q).norm() < 1e-12; });
    EXPECT_LT(keptAll, input.numPoints() / 2);
}

/// A prism (the polygon `poly`, counter-clockwise in z = 0, extruded to z = 1) of quads: each side n x n,
/// the caps a fan of triangles from their centroid; the side on poly's edge `patchEdge` is patch "outlet",
/// the rest "wall".
Surface extrudedPolygon(const std::vector<Vec3>& poly, int patchEdge, int n)
{
    Surface s;
    s.patchNames = {"wall", "outlet"};
    const int m = static_cast<int>(poly.size());
    auto ring = [&](double z) { // the boundary points at height z, n per edge
        std::vector<std::int32_t> ids;
        for (int e = 0; e < m; ++e)
            for (int i = 0; i < n; ++i) {
                const Vec3 p = poly[e] + (poly[(e + 1) % m] - poly[e]) * (double(i) / n);
                ids.push_back(static_cast<std::int32_t>(s.points.size()));
                s.points.emplace_back(p.x(), p.y(), z);
            }
        return ids;
    };
    std::vector<std::vector<std::int32_t>> rings;
    for (int k = 0; k <= n; ++k) rings.push_back(ring(double(k) / n));
    const int per = m * n;
    for (int k = 0; k < n; ++k)
        for (int i = 0; i < per; ++i) {
            const int j = (i + 1) % per;
            s.faces.push_back({rings[k][i], rings[k][j], rings[k + 1][j], rings[k + 1][i]}); // outward: CCW seen from outside
            s.facePatch.push_back(i / n == patchEdge ? 1 : 0);
        }
    for (int cap = 0; cap < 2; ++cap) {
        Vec3 c = Vec3::Zero();
        for (const Vec3& p : poly) c += p / m;
        const auto centre = static_cast<std::int32_t>(s.points.size());
        s.points.emplace_back(c.x(), c.y(), cap);
        const auto& r = rings[cap ? n : 0];
        for (int i = 0; i < per; ++i) {
            const int j = (i + 1) % per;
            if (cap) s.faces.push_back({centre, r[i], r[j], -1});
            else s.faces.push_back({centre, r[j], r[i], -1});
            s.facePatch.push_back(0);
        }
    }
    return s;
}

TEST(Pipeline, LayersEndWhereAWallMeetsAnUnlayeredPatchAlmostFlat)
{
    // A wall meeting the un-layered outlet at a fluid-side angle of 154 degrees (a square duct's corner left
    // by an oblique end cut): the layer cells along that rim have a face on the outlet whose checkMesh
    // skewness is about 2.5 |cot 154°| = 5.1 however thin they are, so the layers end there; elsewhere
    // they stay.
    setQuiet(true);
    const double turn = 26 * M_PI / 180; // 180 - 154
    const Vec3 p3(2, 0.8, 0), p4 = p3 + 0.5 * Vec3(-std::sin(turn), std::cos(turn), 0);
    const Surface s = extrudedPolygon({Vec3(0, 0, 0), Vec3(2, 0, 0), p3, p4, Vec3(0, p4.y(), 0)}, 2, 6);
    ASSERT_GT(s.signedVolume(), 0);
    MeshJob job;
    job.surface = written(s, "shallow_rim.obj");
    job.keepQuads = false;
    job.remesh = "0.08";
    job.noLayers = {"outlet"};
    job.layers = 3;
    job.firstHeight = 0.003;
    const MeshResult r = meshSurface(job);
    ASSERT_TRUE(r.foamCriteriaDone);
    EXPECT_EQ(r.foam.skewFaces, 0u) << "worst skewness " << r.foam.maxSkewness;
    EXPECT_EQ(r.needles, 0u);
    EXPECT_GT(r.collapsedNodes, 0);
    EXPECT_GT(r.mesh.count(CellType::Wedge), 1000u);
    EXPECT_GT(r.wallFacesAllLayers, 0.9);
}

TEST(Pipeline, LayersThinWhereTheirQuadsFailCheckMeshsFaceTets)
{
    // joint.off's sliver wall triangles (0.5 mm wide under 4.5 mm of layers): the side quads of their prisms
    // twist past the slivers' centres, 15 of them failing checkMesh -allGeometry's face tets, unless the layers
    // there are thinned (LayerOptions::faceTetsCut) — where that does not break the slivers' neighbours.
    EIKO_REQUIRE_SHARED(path, "joint.off");
    setQuiet(true);
    MeshJob job;
    job.surface = path;
    job.maxSize = 10; // no split to the core's size (its longest edge is 1.09): split, no quad of theirs fails
    job.faceTetsCut = 0;
    const MeshResult off = meshSurface(job);
    ASSERT_TRUE(off.foamCriteriaDone);
    EXPECT_GT(off.foam.faceTets, 0u);
    job.faceTetsCut = MeshJob{}.faceTetsCut;
    const MeshResult r = meshSurface(job);
    ASSERT_TRUE(r.foamCriteriaDone);
    EXPECT_LT(r.foam.faceTets, off.foam.faceTets); // session 30: 15 -> 12
    EXPECT_EQ(r.invalidCells, 0u);
    EXPECT_TRUE(r.foam.ok()) << r.foam.text();
    EXPECT_EQ(r.mesh.count(CellType::Wedge), off.mesh.count(CellType::Wedge)); // thinner, not fewer
    EXPECT_GT(r.thicknessReached, 0.99);
}

TEST(Pipeline, ContradictoryOptionsAreUsageErrorsAndBadFilesInputErrors)
{
    setQuiet(true);
    MeshJob job;
    job.surface = written(icosphere(1, 1.0), "small.stl");
    MeshJob out = job;
    out.side = Side::Out; // no farfield
    EXPECT_THROW(meshSurface(out), UsageError);
    MeshJob far = job;
    far.farfield.kind = FarfieldOptions::Kind::Sphere; // inside
    EXPECT_THROW(meshSurface(far), UsageError);
    MeshJob layers = job;
    layers.thickness = 0.001, layers.firstHeight = 0.01;
    EXPECT_THROW(meshSurface(layers), UsageError);
    MeshJob patch = job;
    patch.noLayers = {"inlet"};
    EXPECT_THROW(meshSurface(patch), InputError);
    MeshJob missing = job;
    missing.surface = (test::scratchDir("pipeline") / "none.stl").string();
    try {
        meshSurface(missing);
        FAIL() << "a missing file meshed";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("none.stl"), std::string::npos) << e.what();
    }
    Surface open = icosphere(1, 1.0);
    open.faces.pop_back();
    open.facePatch.pop_back();
    MeshJob hole = job;
    hole.surface = written(open, "open.stl");
    EXPECT_THROW(meshSurface(hole), InputError);
}

} // namespace
