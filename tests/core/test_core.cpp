// Core fill (TetGen) and hybrid mesh assembly: conformity, positive cells, exact volumes, -Y.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Error.h"
#include "core/Core.h"
#include "core/TetgenRun.h"
#include "mesh/FaceNeighbours.h"
#include "mesh/MeshCheck.h"
#include "quality/CellGeometry.h"
#include "mesh/MeshFixtures.h"
#include "io/SurfaceIO.h"
#include "surface/Primitives.h"
#include "SharedData.h"

#include "SortedFaces.h"

#include <gtest/gtest.h>

#include <set>

using namespace eiko;

namespace {

void expectValid(const HybridMesh& m, const Surface* surface, double tol = 1e-9)
{
    MeshCheckOptions o;
    o.surface = surface;
    o.volumeTolerance = tol;
    const MeshCheckReport r = checkMesh(m, o);
    EXPECT_TRUE(r.ok()) << r.text();
}

double boxVolume(const HybridMesh& m, std::int32_t patch)
{
    // volume enclosed by one patch's (closed) faces
    double v = 0;
    for (std::size_t b = 0; b < m.boundaryFaces.size(); ++b)
        if (m.boundaryPatch[b] == patch) {
            const auto& F = m.boundaryFaces[b];
            v += m.points[F[0]].dot(m.points[F[1]].cross(m.points[F[2]])) / 6.0;
        }
    return v;
}

} // namespace

TEST(Core, SphereInternalNoLayersKeepsSurfaceAndVolume)
{
    const Surface s = test::icosphere(2);
    const LayerStack L = noLayers(s, false);
    CoreOptions o;
    const HybridMesh m = buildHybridMesh(s, L, o);
    EXPECT_GT(m.count(CellType::Tet), s.numFaces() / 3);
    EXPECT_EQ(m.count(CellType::Tet), m.numCells());
    // -Y: the boundary is exactly the input triangles, on the input points (same ids).
    EXPECT_EQ(sortedFaces(m.boundaryFaces), sortedFaces(s.faces));
    for (std::size_t i = 0; i < s.numPoints(); ++i) EXPECT_EQ(m.points[i], s.points[i]);
    expectValid(m, &s);
    double vol = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) vol += cellVolume(m, c);
    EXPECT_NEAR(vol, s.signedVolume(), 1e-9 * s.signedVolume());
}

TEST(Core, MaxSizeBoundsTetEdges)
{
    const Surface s = test::icosphere(3);
    CoreOptions o;
    o.maxSize = 0.25;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), o);
    // TetGen's -a volume bound: no tet larger than that of a regular tet with edge maxSize.
    const double vmax = o.maxSize * o.maxSize * o.maxSize / (6 * std::sqrt(2.0));
    double worst = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) worst = std::max(worst, cellVolume(m, c));
    EXPECT_LE(worst, vmax * (1 + 1e-9));
    expectValid(m, &s);
}

// A --max-size whose tetrahedra cannot fit in memory (TetGen's volume bound makes volume / v_max a lower
// bound of their count) is refused before anything is allocated, naming the option; inside and outside.
TEST(Core, AMaxSizeBeyondMemoryIsRefusedUpFront)
{
    const Surface s = test::icosphere(2);
    for (const bool external : {false, true}) {
        SCOPED_TRACE(external);
        CoreOptions o;
        o.maxSize = 1e-7; // ~10^21 tetrahedra in the unit sphere
        if (external) o.farfield.kind = FarfieldOptions::Kind::Box;
        try {
            buildHybridMesh(s, noLayers(s, external), o);
            FAIL() << "no exception";
        } catch (const ResourceError& e) {
            EXPECT_NE(std::string(e.what()).find("--max-size"), std::string::npos) << e.what();
        }
    }
}

TEST(Core, SphereInBoxExternalVolumeIsBoxMinusBody)
{
    const Surface s = test::icosphere(2);
    CoreOptions o;
    o.farfield.kind = FarfieldOptions::Kind::Box;
    o.farfield.padding = 1.0;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, true), o);
    const int ff = [&] {
        for (std::size_t i = 0; i < m.patchNames.size(); ++i)
            if (m.patchNames[i] == "farfield") return int(i);
        return -1;
    }();
    ASSERT_GE(ff, 0);
    // box: body bbox grown by padding × diagonal on each side
    Vec3 lo, hi;
    s.bounds(lo, hi);
    const double pad = o.farfield.padding * (hi - lo).norm();
    const Vec3 e = hi - lo + Vec3::Constant(2 * pad);
    const double box = e.x() * e.y() * e.z();
    EXPECT_NEAR(boxVolume(m, ff), box, 1e-9 * box);
    double vol = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) vol += cellVolume(m, c);
    EXPECT_NEAR(vol, box - s.signedVolume(), 1e-9 * box);
    expectValid(m, &s);
    // no tet inside the body: every tet centroid is outside the sphere's inscribed radius
    const double rin = 0.95;
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        Vec3 g = Vec3::Zero();
        for (int k = 0; k < 4; ++k) g += 0.25 * m.points[m.cell(c)[k]];
        ASSERT_GT(g.norm(), rin * 0.5) << "tet inside the body";
    }
}

TEST(Core, SphereFarfieldIsClosedAndValid)
{
    const Surface s = test::icosphere(1);
    CoreOptions o;
    o.farfield.kind = FarfieldOptions::Kind::Sphere;
    o.farfield.padding = 1.5;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, true), o);
    expectValid(m, &s);
}

TEST(Core, PrismLayersInternalShareNodesWithTets)
{
    const Surface s = test::icosphere(2);
    const LayerStack L = test::extrude(s, {0.02, 0.045, 0.075}, false);
    const HybridMesh m = buildHybridMesh(s, L, CoreOptions{});
    EXPECT_EQ(m.count(CellType::Wedge), 3 * s.numFaces());
    EXPECT_GT(m.count(CellType::Tet), 0u);
    // regions: 1..3 for layers, 0 for tets
    for (std::size_t c = 0; c < m.numCells(); ++c)
        EXPECT_EQ(m.cellRegion[c] == kCoreRegion, m.cellType[c] == CellType::Tet);
    // every prism top triangle is exactly one tet face (conformity is checked by checkMesh too)
    expectValid(m, &s);
}

TEST(Core, PrismLayersExternalInBox)
{
    const Surface s = test::icosphere(2);
    const LayerStack L = test::extrude(s, {0.02, 0.05}, true);
    CoreOptions o;
    o.farfield.kind = FarfieldOptions::Kind::Box;
    o.farfield.padding = 1.0;
    const HybridMesh m = buildHybridMesh(s, L, o);
    EXPECT_EQ(m.count(CellType::Wedge), 2 * s.numFaces());
    expectValid(m, &s);
}

TEST(Core, HexLayersGetPyramidsAndStayConforming)
{
    const Surface s = test::quadCube(4, 1.0, true);
    const LayerStack L = test::extrude(s, {0.03, 0.07}, false);
    const HybridMesh m = buildHybridMesh(s, L, CoreOptions{});
    EXPECT_EQ(m.count(CellType::Hex), 2 * s.numFaces());
    EXPECT_EQ(m.count(CellType::Pyramid), s.numFaces());
    expectValid(m, &s);
    EXPECT_EQ(m.patchNames.size(), 6u);
}

TEST(Core, QuadSurfaceWithoutLayers)
{
    const Surface s = test::quadCube(3, 2.0);
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), CoreOptions{});
    EXPECT_EQ(m.count(CellType::Pyramid), s.numFaces());
    expectValid(m, &s);
}

TEST(Core, SelfIntersectingCoreIsAMeshingErrorWithWhere)
{
    // Two overlapping spheres as one "surface": the core boundary intersects itself.
    Surface a = test::icosphere(1), b = test::icosphere(1, 1.0, Vec3(0.7, 0.1, 0.05));
    const auto off = static_cast<std::int32_t>(a.numPoints());
    for (auto& p : b.points) a.points.push_back(p);
    for (auto f : b.faces) {
        for (int k = 0; k < 3; ++k) f[k] += off;
        a.faces.push_back(f);
        a.facePatch.push_back(0);
    }
    try {
        buildHybridMesh(a, noLayers(a, false), CoreOptions{});
        FAIL() << "expected a MeshingError";
    } catch (const MeshingError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("TetGen"), std::string::npos) << w;
        std::cout << "message: " << w << "\n";
        EXPECT_NE(w.find("("), std::string::npos) << "no location in: " << w;
    }
}

TEST(Core, TetgenPastItsTimeLimitIsAMeshingErrorThatSaysSo)
{
    // Every TetGen run of this core takes longer than 1 ms (the refined ones, the unrefined last resort):
    // each is killed at the limit, and the error names it (a run that never ends, TetGen's cycling walk,
    // fails the same way instead of hanging).
    const Surface s = test::icosphere(4);
    CoreOptions o;
    o.maxSize = 0.05;
    o.tetgenTimeLimit = 1e-3;
    try {
        buildHybridMesh(s, noLayers(s, false), o);
        FAIL() << "expected a MeshingError";
    } catch (const MeshingError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("time limit"), std::string::npos) << w;
        std::cout << "message: " << w << "\n";
    }
    // The limit is the run's, not the process's: the next core has its own default again.
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), CoreOptions{});
    expectValid(m, &s);
}

TEST(Core, AStalledTetgenRefinementEndsInSecondsAndTheCoreIsStillMade)
{
    // Every refinement spins at its 500th quality test (EIKO_TETGEN_STALL_AFTER: TetGen's cycling walk),
    // so each refined run is stopped by its watchdog (0.5 s of CPU time here, 20 s by default) instead of
    // the 600 s time limit, and the unrefined last resort makes the core: valid, conforming, the surface kept.
    const Surface s = test::icosphere(4);
    CoreOptions o;
    o.maxSize = 0.12;
    ::setenv("EIKO_TETGEN_STALL_AFTER", "500", 1);
    setTetgenStallSeconds(0.5);
    HybridMesh m;
    EXPECT_NO_THROW(m = buildHybridMesh(s, noLayers(s, false), o));
    ::unsetenv("EIKO_TETGEN_STALL_AFTER");
    setTetgenStallSeconds(20);
    expectValid(m, &s);
    EXPECT_GT(m.numCells(), 1000u);
}

TEST(Core, BadCorePointIdIsRejected)
{
    const Surface s = test::icosphere(0);
    LayerStack L = noLayers(s, false);
    L.corePointId[3] = 999;
    EXPECT_THROW(buildHybridMesh(s, L, CoreOptions{}), MeshingError);
}

TEST(Core, SharpModelFromSharedData)
{
    EIKO_REQUIRE_SHARED(path, "fichera_netgen.stl");
    const Surface s = readSurface(path);
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), CoreOptions{});
    expectValid(m, &s);
}

TEST(Core, TetgenAbortInTheBackgroundMeshFallsBackToTheSeeds)
{
    // fandisk's own surface as the core: TetGen 1.5 aborts (assertion in scoutpoint) locating points in
    // the -m background mesh, with and without seeds; the mesh is made without -m, sizes from the seeds.
    EIKO_REQUIRE_SHARED(path, "fandisk.off");
    const Surface s = readSurface(path);
    CoreOptions o;
    o.maxSize = 0.05 * s.diagonal();
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), o);
    expectValid(m, &s);
}

TEST(Core, InternalFlowAroundAnInnerBodyLeavesItEmpty)
{
    // Fluid between an outer sphere (r = 2, outward) and an inner one (r = 0.5, faces into the body):
    // no region/hole point is given, the flood fill from the faces' fluid sides must find the gap.
    Surface s = test::icosphere(2, 2.0);
    const Surface inner = test::icosphere(1, 0.5, Vec3(0.3, 0.1, 0));
    const auto off = static_cast<std::int32_t>(s.numPoints());
    for (auto& p : inner.points) s.points.push_back(p);
    for (auto f : inner.faces) {
        for (int k = 0; k < 3; ++k) f[k] += off;
        std::swap(f[1], f[2]);
        s.faces.push_back(f);
        s.facePatch.push_back(0);
    }
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), CoreOptions{});
    double vol = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) vol += cellVolume(m, c);
    EXPECT_NEAR(vol, s.signedVolume(), 1e-9 * vol); // outer minus inner
    EXPECT_LT(s.signedVolume(), test::icosphere(2, 2.0).signedVolume());
    expectValid(m, &s);
}

TEST(Core, TetgenAbortOnASymmetricPointSetIsRetriedWithTheSurfaceKept)
{
    // The core TetGen got from a unit cube centred in a 4-unit box, fluid between, 5 layers grown on
    // both (as TetGen's save_nodes wrote it): four corners on the box's diagonal, the rest symmetric
    // under permuting the axes. TetGen 1.5's Delaunay aborts on it (insphere_s: assertion oriB != 0).
    Surface s;
    s.points = {{-1.451391672346945, -1.451391672346945, -1.451391672346945},
                {-1.451643600920135, -1.451643600920135, 2.45093511926631},
                {-1.450513889333186, 2.451846419962675, 2.451846419962675},
                {-1.451643600920135, 2.45093511926631, -1.451643600920135},
                {2.45093511926631, -1.451643600920135, -1.451643600920135},
                {2.451846419962675, 2.451846419962675, -1.450513889333186},
                {2.451391672346946, 2.451391672346946, 2.451391672346946},
                {2.451846419962675, -1.450513889333186, 2.451846419962675},
                {-0.04924000650132653, 1.048285843391817, 1.048285843391817},
                {-0.04805406396109365, -0.04805406396109365, 1.049690422600556},
                {-0.04860832765305412, -0.04860832765305412, -0.04860832765305412},
                {-0.04805406396109365, 1.049690422600556, -0.04805406396109365},
                {1.048608327653055, 1.048608327653055, 1.048608327653055},
                {1.048285843210889, 1.048285843481523, -0.04924000659180498},
                {1.049690422600556, -0.04805406396109365, -0.04805406396109365},
                {1.048285843210889, -0.04924000659180498, 1.048285843481523}};
    const int tris[24][3] = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}, {0, 4, 7}, {0, 7, 1}, {3, 2, 6}, {3, 6, 5}, {0, 3, 5}, {0, 5, 4}, {1, 7, 6}, {1, 6, 2}, {8, 9, 10}, {11, 8, 10}, {12, 13, 14}, {15, 12, 14}, {15, 14, 10}, {9, 15, 10}, {12, 8, 11}, {13, 12, 11}, {13, 11, 10}, {14, 13, 10}, {12, 15, 9}, {8, 12, 9}};
    for (const auto& t : tris) s.faces.push_back({t[0], t[1], t[2], -1});
    s.facePatch.assign(s.faces.size(), 0);
    s.patchNames = {"wall"};
    {
        tetgenio in;
        in.firstnumber = 0;
        in.numberofpoints = static_cast<int>(s.numPoints());
        in.pointlist = new REAL[3 * s.numPoints()];
        for (std::size_t i = 0; i < s.numPoints(); ++i)
            for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = s.points[i][k];
        const TetOutput aborted = runTetgen("Q", in);
        ASSERT_LT(aborted.status, 0) << "premise: TetGen's Delaunay of these points aborts";
        // Its assertion is the run's message (the child's stderr), not a line on the user's terminal.
        EXPECT_NE(aborted.message.find("Assertion"), std::string::npos) << aborted.message;
        EXPECT_NE(tetgenReason(aborted).find(aborted.message), std::string::npos) << tetgenReason(aborted);
    }
    const HybridMesh m = buildHybridMesh(s, noLayers(s, false), CoreOptions{});
    double vol = 0;
    for (std::size_t c = 0; c < m.numCells(); ++c) vol += cellVolume(m, c);
    EXPECT_NEAR(vol, s.signedVolume(), 1e-9 * vol);
    expectValid(m, &s); // the surface's points exactly where they were: every wall triangle a tet face
}

TEST(Core, ThinPlateInAFarfieldBox)
{
    // A plate 1e-3 thick: no hole point could be placed reliably inside it; the flood fill needs none.
    Surface s = test::quadCube(2, 1.0);
    for (auto& p : s.points) p.z() *= 1e-3;
    const std::size_t numQuads = s.faces.size();
    for (std::size_t f = 0; f < numQuads; ++f) { // split quads: triangles only
        auto q = s.faces[f];
        s.faces[f] = {q[0], q[1], q[2], -1};
        s.faces.push_back({q[0], q[2], q[3], -1});
        s.facePatch.push_back(0);
    }
    CoreOptions o;
    o.farfield.kind = FarfieldOptions::Kind::Box;
    o.farfield.padding = 0.5;
    const HybridMesh m = buildHybridMesh(s, noLayers(s, true), o);
    expectValid(m, &s);
}

TEST(Core, ReportedSkewnessIsCheckMeshsOverTheCoreFaces)
{
    // checkMesh's skewness of every face of a core tet, from the assembled mesh (the cell behind a
    // face found independently of the core stage; OpenFOAM's cell centres): the core's report must
    // not exceed it, and must equal it wherever it passes the sliver target (2), which is where the
    // report resolves what stands behind a face (prism tops, walls).
    for (const double top : {0.05, 0.4}) {
        const Surface s = test::icosphere(1);
        const LayerStack L = test::extrude(s, {0.02, top}, false);
        CoreOptions o;
        o.maxSize = 0.3;
        CoreReport report;
        const HybridMesh m = buildHybridMesh(s, L, o, &report);
        const std::vector<std::int32_t> nb = faceNeighbours(m);
        auto centre = [&](std::size_t c) {
            const std::int32_t* v = m.cell(c);
            return foamCellCentre(m.cellType[c], [&](int i) { return m.points[v[i]]; });
        };
        double exact = 0;
        for (std::size_t c = 0; c < m.numCells(); ++c) {
            if (m.cellRegion[c] != kCoreRegion) continue;
            const std::int32_t* v = m.cell(c);
            std::array<std::int8_t, 4> fs[6];
            const int nf = cellFaces(m.cellType[c], fs);
            for (int f = 0; f < nf; ++f) {
                auto pt = [&](int i) { return m.points[v[fs[f][i]]]; };
                const std::int32_t u = nb[m.cellOffset[c] + f];
                exact = std::max(exact, u < 0 ? foamBoundaryFaceSkewness(3, pt, centre(c))
                                              : foamFaceSkewness(3, pt, centre(c), centre(u)));
            }
        }
        EXPECT_LE(report.slivers.worstSkewness, exact + 1e-9) << "top layer " << top;
        if (exact > SliverOptions{}.skewnessTarget) EXPECT_NEAR(report.slivers.worstSkewness, exact, 1e-9) << "top layer " << top;
    }
}

// TetGen takes points closer than 1e-8 of its input's size for one and drops one of them (a 120-long
// OpenSCAD logo, 7e-5 apart, in a farfield 50 times larger): the core is made again with a tolerance near
// round-off, and the surface kept.
TEST(Core, PointsCloserThanTetgensToleranceAreKept)
{
    Surface s = cubeSurface(1, 1.0, false, true);
    // Split one edge 1e-7 from its end, in both faces on it: a conforming surface with two points 1e-7 apart.
    const std::int32_t a = s.faces[0][0], b = s.faces[0][1];
    const std::int32_t p = static_cast<std::int32_t>(s.points.size());
    s.points.push_back(s.points[a] + 1e-7 * (s.points[b] - s.points[a]).normalized());
    const std::size_t n = s.faces.size();
    for (std::size_t f = 0; f < n; ++f)
        for (int k = 0; k < 3; ++k) {
            const std::int32_t u = s.faces[f][k], v = s.faces[f][(k + 1) % 3], w = s.faces[f][(k + 2) % 3];
            if ((u == a && v == b) || (u == b && v == a)) {
                s.faces[f] = {u, p, w, -1};
                s.faces.push_back({p, v, w, -1});
                s.facePatch.push_back(s.facePatch[f]);
                break;
            }
        }
    CoreOptions o;
    o.farfield.kind = FarfieldOptions::Kind::Box;
    o.farfield.padding = 100; // a box ~350 across: TetGen's default tolerance 3.5e-6 there
    const HybridMesh m = buildHybridMesh(s, noLayers(s, true), o);
    expectValid(m, &s);
}
