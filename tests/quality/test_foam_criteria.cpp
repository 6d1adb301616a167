// eikomesh tests — checkMesh's two quality bounds over a mesh (quality/FoamCriteria.h): counts, maxima
// and where, on meshes with known values; `eikomesh check` fails on them as checkMesh does.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "quality/CellGeometry.h"
#include "quality/FoamCriteria.h"
#include "mesh/MeshFixtures.h"

#include <gtest/gtest.h>

using namespace eiko;

namespace {

HybridMesh tets(const std::vector<Vec3>& p, std::vector<std::array<std::int32_t, 4>> ts)
{
    HybridMesh m;
    m.points = p;
    for (auto& t : ts) {
        const Vec3& o = p[t[0]];
        if ((p[t[1]] - o).dot((p[t[2]] - o).cross(p[t[3]] - o)) < 0) std::swap(t[1], t[2]);
        m.addCell(CellType::Tet, t.data(), kCoreRegion);
    }
    return m;
}

} // namespace

TEST(FoamCriteria, KuhnBoxPasses)
{
    HybridMesh m;
    test::addKuhnBox(m, 3, Vec3::Zero(), Vec3::Ones());
    const FoamCriteria c = foamCriteria(m);
    EXPECT_TRUE(c.ok()) << c.text();
    EXPECT_GT(c.maxAspect, 1.0);
    EXPECT_LT(c.maxAspect, 10.0);
    EXPECT_GT(c.maxSkewness, 0.0);
    EXPECT_LT(c.maxSkewness, 1.0);
}

TEST(FoamCriteria, LeaningTetsAreOneSkewFaceBetweenThem)
{
    // Two tets on the face (1, 2, 3) in x = 0, their apexes 20 away to one side: the line between
    // their centres crosses the face's plane far from its centre.
    const std::vector<Vec3> p = {{-0.05, 20, 0.5}, {0, 0, 1}, {0, 1, 0}, {0, 1, 1}, {0.05, 20, 0.5}};
    const HybridMesh m = tets(p, {{0, 1, 2, 3}, {4, 1, 3, 2}});
    const FoamCriteria c = foamCriteria(m);
    auto centre = [&](int apex) { return Vec3(0.25 * (p[apex] + p[1] + p[2] + p[3])); };
    const double between = foamFaceSkewness(3, [&](int i) { return p[1 + i]; }, centre(0), centre(4));
    ASSERT_GT(between, 4.0);
    EXPECT_FALSE(c.ok());
    EXPECT_GE(c.skewFaces, 1u);
    EXPECT_GE(c.maxSkewness, between - 1e-12);
    EXPECT_EQ(c.highAspectCells, 0u) << c.text();
}

TEST(FoamCriteria, FlatTetIsAHighAspectCell)
{
    const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1e-5}};
    const HybridMesh m = tets(p, {{0, 1, 2, 3}});
    const FoamCriteria c = foamCriteria(m);
    const double aspect = foamCellAspectRatio(CellType::Tet, [&](int i) { return p[m.cell(0)[i]]; });
    ASSERT_GT(aspect, 1000.0);
    EXPECT_EQ(c.highAspectCells, 1u);
    EXPECT_NEAR(c.maxAspect, aspect, 1e-9 * aspect);
    EXPECT_FALSE(c.ok());
    EXPECT_EQ(c.toJson()["cells_past_aspect_1000"], 1);
}

TEST(FoamCriteria, ReportsTheWorstFaceItselfOnABoundary)
{
    // One prism on a cap 1 long and 0.002 wide, its top slid 0.2 across the cap's narrow side: the cell
    // centre is far off the base sideways (checkMesh's boundary skewness), what `eikomesh mesh` repairs
    // by collapsing the cap. The face reported must be the one of the reported skewness.
    HybridMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.002, 0}, {0, 0.2, 0.05}, {1, 0.2, 0.05}, {0.5, 0.202, 0.05}};
    const std::int32_t w[6] = {0, 1, 2, 3, 4, 5};
    m.addCell(CellType::Wedge, w, 1);
    auto pt = [&](int i) { return m.points[i]; };
    const Vec3 centre = foamCellCentre(CellType::Wedge, pt);
    const double base = foamBoundaryFaceSkewness(3, pt, centre);
    ASSERT_GT(base, 4.0);
    const FoamCriteria c = foamCriteria(m);
    EXPECT_FALSE(c.ok());
    EXPECT_TRUE(c.maxSkewnessOnBoundary);
    ASSERT_TRUE(c.maxSkewnessFaceSize == 3 || c.maxSkewnessFaceSize == 4);
    const double again = foamBoundaryFaceSkewness(c.maxSkewnessFaceSize, [&](int i) { return c.maxSkewnessFace[i]; }, centre);
    EXPECT_NEAR(again, c.maxSkewness, 1e-12 * c.maxSkewness);
    EXPECT_GE(c.maxSkewness, base - 1e-12);
}

TEST(FoamCriteria, APrismOnAStripWhoseCentreFallsOutsideAFaceIsAnInvertedPyramid)
{
    // The prism OpenFOAM's checkMesh failed ("Error in face pyramids: 1 faces are incorrectly oriented") in
    // the Manifold sweep (seed 2004): its base a strip 0.23 long, a step's edge 1e-3 wide beside it; every
    // corner Jacobian positive, the OpenFOAM cell centre outside one side quad.
    HybridMesh m;
    m.points = {{-0.4051613509654999, -0.3783102035522461, -0.03254913166165352},
                {-0.40684130787849426, -0.3765828609466553, -0.016890017315745354},
                {-0.4296025248564946, -0.35317343106057847, 0.19189322867883535},
                {-0.39915933621581645, -0.3798193856328351, -0.0305621267818881},
                {-0.40052681583283556, -0.3781234159864101, -0.016952309970201286},
                {-0.42490403209592476, -0.3486818732506208, 0.19190184370528215}};
    std::int32_t w[6] = {0, 1, 2, 3, 4, 5};
    auto pt = [&](int i) { return m.points[w[i]]; };
    double det[8], scaled[8];
    if (cornerJacobians(CellType::Wedge, pt, det, scaled) && det[0] < 0) std::swap(w[1], w[2]), std::swap(w[4], w[5]);
    const int n = cornerJacobians(CellType::Wedge, pt, det, scaled);
    for (int k = 0; k < n; ++k) ASSERT_GT(det[k], 0) << "corner " << k;
    m.addCell(CellType::Wedge, w, 1);
    const FoamCriteria c = foamCriteria(m);
    EXPECT_EQ(c.wrongPyramids, 1u) << c.text();
    EXPECT_FALSE(c.ok());
    EXPECT_EQ(c.wrongPyramidCell, 0);
    EXPECT_EQ(c.toJson()["inverted_face_pyramids"], 1);

    // The same prism over a base of normal shape: none.
    HybridMesh good;
    good.points = {{0, 0, 0}, {1, 0, 0}, {0.5, 0.8, 0}, {0, 0, 0.01}, {1, 0, 0.01}, {0.5, 0.8, 0.01}};
    const std::int32_t g[6] = {0, 1, 2, 3, 4, 5};
    good.addCell(CellType::Wedge, g, 1);
    EXPECT_EQ(foamCriteria(good).wrongPyramids, 0u);
}

namespace {

/// Wedges from (bottom, top) node triples, each turned so that its corner Jacobians are positive.
HybridMesh wedges(const std::vector<Vec3>& p, const std::vector<std::array<std::int32_t, 6>>& cells)
{
    HybridMesh m;
    m.points = p;
    for (std::array<std::int32_t, 6> w : cells) {
        auto pt = [&](int i) { return m.points[w[i]]; };
        double det[8], scaled[8];
        if (cornerJacobians(CellType::Wedge, pt, det, scaled) && det[0] < 0) std::swap(w[1], w[2]), std::swap(w[4], w[5]);
        m.addCell(CellType::Wedge, w.data(), 1);
    }
    return m;
}

} // namespace

TEST(FoamCriteria, ATwistedQuadBesideASliverPrismFailsFaceTetsAsCheckMeshDoes)
{
    // Two prisms of eikomesh's mesh of joint.off (session 30), 4.5e-3 thick, one over a sliver wall triangle
    // 5e-4 wide: checkMesh -allGeometry flagged their shared side quad ("Error in face tets"), the sliver's
    // centre on the wrong side of the plane through one of the quad's edges and its centre.
    const std::vector<Vec3> p = {{-0.3667194990386427, -0.49175745109331565, 0.151196},
                                 {-0.3682851306890297, -0.4931936475703974, 0.47038774136024536},
                                 {-0.36672511089436627, -0.44249537187103005, 0.29860573897091014},
                                 {-0.3666390581844618, -0.4385943939570456, 0.2825392910148423},
                                 {-0.3635014323167551, -0.4885776246946305, 0.151196},
                                 {-0.36566580255182696, -0.49059330408761476, 0.4677718015515261},
                                 {-0.36354610950105054, -0.4457018704894329, 0.2983233492820945},
                                 {-0.3634449001310024, -0.4415995815917789, 0.2814325702943258}};
    const std::vector<std::array<std::int32_t, 6>> cells = {{3, 1, 0, 7, 5, 4}, {2, 1, 3, 6, 5, 7}};
    auto sharedQuadOk = [&](const std::vector<Vec3>& q) {
        const HybridMesh m = wedges(q, cells);
        double det[8], scaled[8];
        Vec3 centre[2];
        for (std::size_t c = 0; c < 2; ++c) {
            auto pt = [&](int i) { return m.points[m.cell(c)[i]]; };
            const int n = cornerJacobians(CellType::Wedge, pt, det, scaled);
            for (int k = 0; k < n; ++k) EXPECT_GT(det[k], 0) << "cell " << c << " corner " << k;
            centre[c] = foamCellCentre(CellType::Wedge, pt);
        }
        const std::array<int, 4> quad = {3, 1, 5, 7}; // 0.19 long, 4.5e-3 high
        auto fwd = [&](int i) { return q[quad[std::size_t(i)]]; };
        auto rev = [&](int i) { return q[quad[std::size_t((4 - i) % 4)]]; };
        Vec3 fc, fa;
        foamFaceCentre(4, fwd, fc, fa);
        const bool outOfFirst = fa.dot(centre[1] - centre[0]) > 0;
        const bool ok = outOfFirst ? foamFaceTetsOk(4, fwd, fc, centre[0], &centre[1])
                                   : foamFaceTetsOk(4, rev, fc, centre[0], &centre[1]);
        // symmetric in which cell owns the face
        EXPECT_EQ(ok, outOfFirst ? foamFaceTetsOk(4, rev, fc, centre[1], &centre[0])
                                 : foamFaceTetsOk(4, fwd, fc, centre[1], &centre[0]));
        return ok;
    };
    EXPECT_FALSE(sharedQuadOk(p));
    const FoamCriteria c = foamCriteria(wedges(p, cells));
    EXPECT_GE(c.faceTets, 1u) << c.text();
    EXPECT_EQ(c.toJson()["face_tets_failing"], c.faceTets);

    // The same columns at a quarter of the thickness: the twist against the sliver's width shrinks with it.
    std::vector<Vec3> thin = p;
    for (int i = 4; i < 8; ++i) thin[i] = p[i - 4] + 0.25 * (p[i] - p[i - 4]);
    EXPECT_TRUE(sharedQuadOk(thin));
}

TEST(FoamCriteria, FaceTetsOfAKuhnBoxAndOfATetPass)
{
    HybridMesh m;
    test::addKuhnBox(m, 2, Vec3::Zero(), Vec3::Ones());
    EXPECT_EQ(foamCriteria(m).faceTets, 0u);
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0), own(0.25, 0.25, -0.5), nei(0.25, 0.25, 0.5);
    auto tri = [&](int i) { return i == 0 ? a : i == 1 ? b : c; }; // normal +z, out of `own`'s side
    const Vec3 fc = (a + b + c) / 3.0;
    EXPECT_TRUE(foamFaceTetsOk(3, tri, fc, own, &nei));
    EXPECT_TRUE(foamFaceTetsOk(3, tri, fc, own, nullptr));
    EXPECT_FALSE(foamFaceTetsOk(3, tri, fc, nei, &own)); // the normal into the owner
    EXPECT_GT(foamTetQuality(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)), 0.0);
}
