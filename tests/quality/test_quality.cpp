// eikomesh tests — cell quality: NES (equiangular skewness), prism aspect ratio (Wang & Murgie eq. 4),
// volumes and corner Jacobians on elements with known values; the Tables 1–4 summary.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "quality/Quality.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace eiko;

namespace {

HybridMesh single(CellType t, const std::vector<Vec3>& p, Region region = 0)
{
    HybridMesh m;
    m.points = p;
    std::vector<std::int32_t> n(p.size());
    for (std::size_t i = 0; i < n.size(); ++i) n[i] = std::int32_t(i);
    m.addCell(t, n.data(), region);
    return m;
}

/// Equilateral prism: unit equilateral triangle base in z = 0, lateral edges of length h along +z.
std::vector<Vec3> prism(double h, double shearX = 0)
{
    const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(3.0) / 2, 0), up(shearX, 0, h);
    return {a, b, c, a + up, b + up, c + up};
}

} // namespace

TEST(Quality, RegularTetAndEquilateralPrismHaveZeroSkewness)
{
    const double s = 1 / std::sqrt(2.0);
    const std::vector<Vec3> tet = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    // orientation: det(p1-p0, p2-p0, p3-p0) must be positive; fix it if needed
    HybridMesh m = single(CellType::Tet, tet);
    auto q = cellQuality(m);
    if (q[0].volume < 0) {
        m = single(CellType::Tet, {tet[0], tet[2], tet[1], tet[3]});
        q = cellQuality(m);
    }
    EXPECT_NEAR(q[0].nes, 0.0, 1e-12);
    EXPECT_NEAR(q[0].volume, 8.0 / 3.0, 1e-12); // regular tet of edge 2√2: a³/(6√2)
    EXPECT_GT(q[0].minJacobian, 0.0);
    EXPECT_EQ(q[0].aspectRatio, 0.0);
    (void)s;
    const auto qp = cellQuality(single(CellType::Wedge, prism(1.0)));
    EXPECT_NEAR(qp[0].nes, 0.0, 1e-12);
    EXPECT_NEAR(qp[0].volume, std::sqrt(3.0) / 4, 1e-12);
    EXPECT_NEAR(qp[0].minJacobian, std::sqrt(3.0) / 2, 1e-12); // sin 60° at every corner
}

TEST(Quality, PrismAspectRatioIsLateralOverCircumradius)
{
    // circumradius of the unit equilateral triangle = 1/√3; lateral edges h
    for (double h : {1.0, 0.01, 1e-5}) {
        const auto q = cellQuality(single(CellType::Wedge, prism(h)));
        EXPECT_NEAR(q[0].aspectRatio, h * std::sqrt(3.0), 1e-12 * std::max(1.0, h));
    }
}

TEST(Quality, CheckMeshAspectRatio)
{
    // OpenFOAM's cell aspect ratio: the larger of (1/6) Σ|S| / V^(2/3) and the largest over the smallest
    // component of Σ_f |S_f| (the cell's extents). Regular tet of edge 2√2: every component 8, Σ|S| = 24,
    // V = 8/3, so 4 / (8/3)^(2/3).
    const std::vector<Vec3> tet = {{1, 1, 1}, {-1, 1, -1}, {1, -1, -1}, {-1, -1, 1}};
    auto q = cellQuality(single(CellType::Tet, tet));
    if (q[0].volume < 0) q = cellQuality(single(CellType::Tet, {tet[0], tet[2], tet[1], tet[3]}));
    EXPECT_NEAR(q[0].foamAspect, 4 / std::pow(8.0 / 3.0, 2.0 / 3.0), 1e-9);
    // Prism of height h on the unit equilateral triangle: components x = √3 h, y = 2h, z = √3/2, so
    // 1 / (2h) — checkMesh fails it past h = 5e-4.
    for (double h : {1e-2, 1e-4}) {
        const auto qp = cellQuality(single(CellType::Wedge, prism(h)));
        EXPECT_NEAR(qp[0].foamAspect, 1 / (2 * h), 1e-6 / h);
    }
}

TEST(Quality, KnownSkewedElements)
{
    // corner tet: three right isosceles faces (90-45-45: skew max(30/120, 15/60) = 0.25), one equilateral
    const auto q = cellQuality(single(CellType::Tet, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}));
    EXPECT_NEAR(q[0].nes, 0.25, 1e-12);
    EXPECT_NEAR(q[0].volume, 1.0 / 6.0, 1e-15);
    // hex sheared to a 60°/120° parallelepiped: quad skew (120-90)/90 = 1/3, volume sin 60°
    const double c = 0.5, s = std::sqrt(3.0) / 2;
    std::vector<Vec3> hex = {{0, 0, 0}, {1, 0, 0}, {1 + c, s, 0}, {c, s, 0}};
    for (int i = 0; i < 4; ++i) hex.push_back(hex[i] + Vec3(0, 0, 1));
    const auto qh = cellQuality(single(CellType::Hex, hex));
    EXPECT_NEAR(qh[0].nes, 1.0 / 3.0, 1e-12);
    EXPECT_NEAR(qh[0].volume, s, 1e-12);
    EXPECT_NEAR(qh[0].minJacobian, s, 1e-12);
    // sheared prism: lateral edge tilted 45° in x: quads with 45°/135° angles -> skew 0.5
    const auto qs = cellQuality(single(CellType::Wedge, prism(1.0, 1.0)));
    EXPECT_NEAR(qs[0].nes, 0.5, 1e-12);
    EXPECT_NEAR(qs[0].volume, std::sqrt(3.0) / 4, 1e-12); // shear keeps the volume
}

TEST(Quality, InvertedPrismHasNegativeJacobianAndCountsInvalid)
{
    std::vector<Vec3> p = prism(1.0);
    std::swap(p[1], p[2]); // base now points out of the cell
    std::swap(p[4], p[5]);
    HybridMesh m = single(CellType::Wedge, p, 1);
    const auto q = cellQuality(m);
    EXPECT_LT(q[0].minJacobian, 0.0);
    EXPECT_LT(q[0].volume, 0.0);
    const QualityReport r = summarizeQuality(m, q);
    EXPECT_EQ(r.invalidCells, 1u);
    // one top node pushed below the base plane: only that corner region goes negative
    std::vector<Vec3> f = prism(1.0);
    f[5] = Vec3(0.5, std::sqrt(3.0) / 2, -0.2);
    EXPECT_LT(cellQuality(single(CellType::Wedge, f))[0].minJacobian, 0.0);
}

TEST(Quality, SummaryTablesHistogramsAndLayers)
{
    HybridMesh m;
    // layer 1: prisms of height 0.1 and 0.2; layer 2: height 0.3; a tet in the core
    for (int i = 0; i < 3; ++i) {
        const double h = 0.1 * (i + 1);
        const std::int32_t o = std::int32_t(m.points.size());
        for (const Vec3& p : prism(h)) m.points.push_back(p + Vec3(3.0 * i, 0, 0));
        const std::int32_t n[6] = {o, o + 1, o + 2, o + 3, o + 4, o + 5};
        m.addCell(CellType::Wedge, n, i < 2 ? 1 : 2);
    }
    const std::int32_t o = std::int32_t(m.points.size());
    for (const Vec3& p : std::vector<Vec3>{{0, 0, 5}, {1, 0, 5}, {0, 1, 5}, {0, 0, 6}}) m.points.push_back(p);
    const std::int32_t t[4] = {o, o + 1, o + 2, o + 3};
    m.addCell(CellType::Tet, t, 0);
    const auto q = cellQuality(m);
    const QualityReport r = summarizeQuality(m, q);
    ASSERT_EQ(r.layerVolume.size(), 2u);
    EXPECT_EQ(r.layerVolume[0].count, 2u);
    EXPECT_NEAR(r.layerVolume[0].min, 0.1 * std::sqrt(3.0) / 4, 1e-12);
    EXPECT_NEAR(r.layerVolume[0].max, 0.2 * std::sqrt(3.0) / 4, 1e-12);
    EXPECT_EQ(r.layerVolume[1].count, 1u);
    EXPECT_EQ(r.prisms, 3u);
    std::size_t histTotal = 0;
    for (auto c : r.aspectHistogram) histTotal += c;
    EXPECT_EQ(histTotal, 3u);
    EXPECT_EQ(r.aspectHistogram[0], 1u);
    EXPECT_EQ(r.aspectHistogram[9], 1u);
    EXPECT_NEAR(r.aspectMean, 0.2 * std::sqrt(3.0), 1e-12);
    std::size_t nesTotal = 0;
    for (auto c : r.nesClasses) nesTotal += c;
    EXPECT_EQ(nesTotal, 4u);
    EXPECT_EQ(r.nesClassesPrisms[0] + r.nesClassesPrisms[1] + r.nesClassesPrisms[2] + r.nesClassesPrisms[3] +
                  r.nesClassesPrisms[4],
              3u);
    EXPECT_EQ(r.invalidCells, 0u);
    const std::string txt = r.tables();
    for (const char* key : {"Table 1", "Table 2", "Table 3", "Table 4", "Excellent", "Bad", "prism", "tetrahedron"})
        EXPECT_NE(txt.find(key), std::string::npos) << key;
    const auto j = r.toJson();
    EXPECT_EQ(j["cells"], 4);
    EXPECT_EQ(j["aspectRatio"]["histogram"].size(), 10u);
    EXPECT_EQ(j["nes"]["classes"].size(), 5u);
}

TEST(Quality, NesClassBoundaries)
{
    EXPECT_EQ(nesClassOf(0.0), 0);
    EXPECT_EQ(nesClassOf(0.2499), 0);
    EXPECT_EQ(nesClassOf(0.25), 1);
    EXPECT_EQ(nesClassOf(0.5), 2);
    EXPECT_EQ(nesClassOf(0.75), 3);
    EXPECT_EQ(nesClassOf(0.9), 4);
    EXPECT_EQ(nesClassOf(1.0), 4);
    EXPECT_STREQ(nesClassLabel(0), "Excellent");
    EXPECT_STREQ(nesClassLabel(4), "Bad");
}
