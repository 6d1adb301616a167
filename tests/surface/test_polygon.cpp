// Polygons of a surface file as triangles and convex quads (surface/Polygon.h): every face turns the
// polygon's way and together they cover it exactly once.
#include "surface/Polygon.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace eiko;

namespace {

Vec3 faceArea(const std::vector<Vec3>& p, const Surface::Face& f)
{
    Vec3 a = (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]);
    if (Surface::isQuad(f)) a += (p[f[2]] - p[f[0]]).cross(p[f[3]] - p[f[0]]);
    return 0.5 * a;
}

/// The faces of polygon 0..n-1 of `p`: each triangle (and each half of a quad) turns the polygon's way
/// by at least `minShare` of the polygon's area / n, and their vector areas add up to the polygon's.
std::vector<Surface::Face> checkedFaces(const std::vector<Vec3>& p, double minShare = 1e-6)
{
    std::vector<std::int32_t> poly(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) poly[i] = std::int32_t(i);
    std::vector<Surface::Face> out;
    appendPolygonFaces(p, poly, out);
    Vec3 newell = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) newell += 0.5 * p[i].cross(p[(i + 1) % p.size()]);
    const Vec3 n = newell.normalized();
    Vec3 sum = Vec3::Zero();
    for (const auto& f : out) {
        for (int k = 0; k < Surface::arity(f) - 2; ++k) {
            const Vec3 tri = 0.5 * (p[f[k + 1]] - p[f[0]]).cross(p[f[k + 2]] - p[f[0]]);
            EXPECT_GT(tri.dot(n), minShare * newell.norm() / double(p.size()))
                << "face " << f[0] << " " << f[1] << " " << f[2] << " " << f[3] << " turns against the polygon";
        }
        sum += faceArea(p, f);
    }
    EXPECT_NEAR((sum - newell).norm(), 0.0, 1e-12 * newell.norm());
    return out;
}

} // namespace

TEST(Polygon, AConvexQuadStaysAQuad)
{
    const auto f = checkedFaces({{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {0, 1, 0}});
    ASSERT_EQ(f.size(), 1u);
    EXPECT_TRUE(Surface::isQuad(f[0]));
}

TEST(Polygon, ANonConvexQuadIsSplitFromItsReflexCorner)
{
    // An arrowhead: corner 2 is reflex; the diagonal 0-2 would leave a triangle turned over outside it.
    for (int reflex = 0; reflex < 4; ++reflex) {
        std::vector<Vec3> p = {{0, 0, 0}, {2, 1, 0}, {0.8, 1, 0}, {0, 2, 0}};
        std::rotate(p.begin(), p.begin() + reflex, p.end());
        const auto f = checkedFaces(p);
        ASSERT_EQ(f.size(), 2u) << "reflex corner at " << (2 - reflex + 4) % 4;
        EXPECT_FALSE(Surface::isQuad(f[0]) || Surface::isQuad(f[1]));
    }
}

TEST(Polygon, APentagonWithAReflexCornerIsNotFolded)
{
    // The shape of double-torus-example.off's pentagons: a fan from corner 0 turns its second triangle over.
    const std::vector<Vec3> p = {{0, 0, 0}, {3, 0, 0}, {3, 2, 0}, {1.2, 0.6, 0}, {0, 2, 0}};
    const auto f = checkedFaces(p);
    EXPECT_EQ(f.size(), 3u);
    Vec3 fanSecond = (p[2] - p[0]).cross(p[3] - p[0]);
    EXPECT_LT(fanSecond.z(), 0) << "the fixture no longer folds as a fan";
}

TEST(Polygon, EveryPlaneAndBothOrientations)
{
    // A comb (three teeth: reflex corners between them), in each coordinate plane and a tilted one,
    // both ways round: orient2d drops a different axis in each, with its own sign.
    const std::vector<std::array<double, 2>> comb = {{0, 0}, {5, 0}, {5, 3}, {4, 3}, {4, 1}, {3, 1}, {3, 3},
                                                     {2, 3}, {2, 1}, {1, 1}, {1, 3}, {0, 3}};
    const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    for (int plane = 0; plane < 4; ++plane)
        for (int reversed = 0; reversed < 2; ++reversed) {
            std::vector<Vec3> p;
            for (const auto& c : comb) {
                Vec3 x = plane == 0 ? Vec3(c[0], c[1], 0) : plane == 1 ? Vec3(c[0], 0, c[1]) : plane == 2 ? Vec3(0, c[0], c[1]) : tilt * Vec3(c[0], c[1], 0);
                p.push_back(x + Vec3(10, -20, 30));
            }
            if (reversed) std::reverse(p.begin(), p.end());
            SCOPED_TRACE("plane " + std::to_string(plane) + (reversed ? " reversed" : ""));
            EXPECT_EQ(checkedFaces(p).size(), comb.size() - 2);
        }
}

TEST(Polygon, ALargeConvexCapIsLinearAndExact)
{
    // A cylinder's end cap exported as one polygon (CAD OBJ files): 20000 corners, no reflex one.
    std::vector<Vec3> p;
    const int n = 20000;
    for (int i = 0; i < n; ++i) p.emplace_back(std::cos(2 * M_PI * i / n), std::sin(2 * M_PI * i / n), 0.5);
    EXPECT_EQ(checkedFaces(p, 0.0).size(), std::size_t(n - 2));
}

TEST(Polygon, SplitQuadsKeepsTheSurfaceItsPatchesAndTakesTheShorterDiagonal)
{
    Surface s; // a unit cube of quads
    for (int i = 0; i < 8; ++i) s.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    s.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    s.facePatch = {0, 1, 1, 1, 1, 1};
    s.patchNames = {"bottom", "rest"};
    const Surface before = s;
    EXPECT_EQ(splitQuads(s), 6u);
    EXPECT_EQ(s.numQuads(), 0u);
    EXPECT_EQ(s.numTriangles(), 12u);
    EXPECT_EQ(s.points, before.points);
    EXPECT_EQ(std::count(s.facePatch.begin(), s.facePatch.end(), 0), 2);
    EXPECT_NEAR(s.signedVolume(), 1.0, 1e-15); // same orientation, same faces
    EXPECT_EQ(splitQuads(s), 0u);
    // a rhombus: the short diagonal 1-3 gives two fat triangles, the long one two slivers
    Surface r;
    r.points = {{0, 0, 0}, {1, 0.1, 0}, {2, 0, 0}, {1, -0.1, 0}};
    r.faces = {{0, 3, 2, 1}};
    splitQuads(r);
    ASSERT_EQ(r.faces.size(), 2u);
    for (const auto& f : r.faces) {
        const bool has1 = f[0] == 1 || f[1] == 1 || f[2] == 1, has3 = f[0] == 3 || f[1] == 3 || f[2] == 3;
        EXPECT_TRUE(has1 && has3);
    }
}
