// Sliver removal (core/Slivers.h): the boundary stays face for face, tets stay positive and fill the
// same volume, and a flat tet on a crease of the boundary — the case TetGen -Y leaves — is gone.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Slivers.h"
#include "quality/CellGeometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

using namespace eiko;

namespace {

using Tet = std::array<std::int32_t, 4>;
using Face = std::array<std::int32_t, 3>;

double volume6(const std::vector<Vec3>& p, const Tet& t)
{
    return (p[t[1]] - p[t[0]]).dot((p[t[2]] - p[t[0]]).cross(p[t[3]] - p[t[0]]));
}

/// Faces (sorted vertex ids) by how many tets hold them.
std::map<Face, int> faceUse(const std::vector<Tet>& tets)
{
    std::map<Face, int> use;
    for (const Tet& t : tets)
        for (int i = 0; i < 4; ++i) {
            Face f;
            int n = 0;
            for (int j = 0; j < 4; ++j)
                if (j != i) f[n++] = t[j];
            std::sort(f.begin(), f.end());
            ++use[f];
        }
    return use;
}

std::set<Face> boundary(const std::vector<Tet>& tets)
{
    std::set<Face> b;
    for (const auto& [f, n] : faceUse(tets)) {
        EXPECT_LE(n, 2) << "a face shared by more than two tets";
        if (n == 1) b.insert(f);
    }
    return b;
}

double maxAspect(const std::vector<Vec3>& p, const std::vector<Tet>& tets)
{
    double worst = 0;
    for (const Tet& t : tets)
        worst = std::max(worst, foamCellAspectRatio(CellType::Tet, [&](int i) { return p[t[i]]; }));
    return worst;
}

/// A square pyramid whose base (a, b, d, c) is folded down by `fold` along its diagonal bc, filled
/// by the flat tet (a, b, c, d) on the two base triangles and two tets to the apex e over the
/// other diagonal ad — a crease sliver resting on two boundary triangles.
void creasePyramid(double fold, std::vector<Vec3>& p, std::vector<Tet>& tets)
{
    p = {{0, 0, 0}, {1, 0, -fold}, {0, 1, -fold}, {1, 1, 0}, {0.5, 0.5, 0.7}};
    const std::int32_t a = 0, b = 1, c = 2, d = 3, e = 4;
    tets = {{a, b, c, d}, {a, b, d, e}, {a, d, c, e}};
    for (Tet& t : tets)
        if (volume6(p, t) < 0) std::swap(t[2], t[3]);
}

} // namespace

TEST(Slivers, CreaseSliverOnTwoBoundaryFacesIsReplaced)
{
    std::vector<Vec3> p;
    std::vector<Tet> tets;
    creasePyramid(1e-4, p, tets);
    double vol0 = 0;
    for (const Tet& t : tets) vol0 += volume6(p, t);
    const std::set<Face> bnd0 = boundary(tets);
    ASSERT_EQ(bnd0.size(), 6u);
    ASSERT_GT(maxAspect(p, tets), 1000) << "the fixture must fail checkMesh's aspect ratio";

    const SliverReport r = removeSlivers(p, tets);
    EXPECT_GE(r.improved, 1u);
    EXPECT_EQ(p.size(), 5u + r.addedPoints);
    EXPECT_EQ(boundary(tets), bnd0) << "the boundary must be kept face for face";
    double vol = 0;
    for (const Tet& t : tets) {
        EXPECT_GT(volume6(p, t), 0);
        vol += volume6(p, t);
    }
    EXPECT_NEAR(vol, vol0, 1e-12);
    EXPECT_LT(maxAspect(p, tets), 100);
    EXPECT_EQ(r.badAfter, 0u);
}

TEST(Slivers, GoodMeshIsLeftAlone)
{
    // The same pyramid without a fold has no flat tet: nothing to do, nothing changed.
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0.7}};
    std::vector<Tet> tets = {{0, 1, 3, 4}, {0, 3, 2, 4}};
    for (Tet& t : tets)
        if (volume6(p, t) < 0) std::swap(t[2], t[3]);
    const std::vector<Tet> before = tets;
    const SliverReport r = removeSlivers(p, tets);
    EXPECT_EQ(r.badBefore, 0u);
    EXPECT_EQ(r.improved, 0u);
    EXPECT_EQ(tets, before);
    EXPECT_EQ(p.size(), 5u);
}

TEST(Slivers, EmptyKernelLeavesTheMeshUnchanged)
{
    // A lone flat tet: its cavity is itself, no interior point sees all four faces from inside
    // well enough (the kernel of a flat tet is flat), so it must stay as it is rather than break.
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 1e-6}};
    std::vector<Tet> tets = {{0, 1, 2, 3}};
    if (volume6(p, tets[0]) < 0) std::swap(tets[0][2], tets[0][3]);
    const std::vector<Tet> before = tets;
    const SliverReport r = removeSlivers(p, tets);
    EXPECT_EQ(r.badBefore, 1u);
    EXPECT_EQ(boundary(tets), boundary(before));
    for (const Tet& t : tets) EXPECT_GT(volume6(p, t), 0);
}

TEST(Slivers, ReportsTheWorstSkewnessAndTheSkewBoundaryFaces)
{
    // Between two tets sharing a face: that face's skewness is checkMesh's (exact, both centres
    // known). A lone tet leaning far over a small face: no face between tets, and its faces past the
    // target are reported for the caller (who knows what stands behind them) rather than guessed.
    std::vector<Vec3> p = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}, {3, 3, 0.01}};
    std::vector<Tet> tets = {{0, 1, 2, 3}};
    if (volume6(p, tets[0]) < 0) std::swap(tets[0][2], tets[0][3]);
    SliverReport r = removeSlivers(p, tets);
    EXPECT_EQ(r.worstSkewness, 0);
    ASSERT_FALSE(r.skewBoundaryFaces.empty());
    for (const auto& f : r.skewBoundaryFaces) {
        const double s = foamBoundaryFaceSkewness(3, [&](int i) { return p[f[i]]; },
                                                  0.25 * (p[f[0]] + p[f[1]] + p[f[2]] + p[f[3]]));
        EXPECT_GT(s, SliverOptions{}.skewnessTarget);
    }

    // Two tets leaning over their shared face (1, 2, 3): apexes 0 and 4 far to one side of it.
    p = {{0, 0, 0}, {0, 0, 1}, {0, 1, 0}, {0, 1, 1}, {0.05, 10, 0.5}};
    p[0] = {-0.05, 10, 0.5};
    tets = {{0, 1, 2, 3}, {4, 1, 3, 2}};
    for (Tet& t : tets)
        if (volume6(p, t) < 0) std::swap(t[2], t[3]);
    SliverOptions o;
    o.passes = 0; // report on the mesh as it is
    r = removeSlivers(p, tets, o);
    auto centre = [&](const Tet& t) { return Vec3(0.25 * (p[t[0]] + p[t[1]] + p[t[2]] + p[t[3]])); };
    const double expected = foamFaceSkewness(3, [&](int i) { return p[1 + i]; }, centre(tets[0]), centre(tets[1]));
    EXPECT_GT(expected, 2);
    EXPECT_NEAR(r.worstSkewness, expected, 1e-12);
    EXPECT_NEAR((r.worstSkewnessAt - (p[1] + p[2] + p[3]) / 3.0).norm(), 0, 1e-12);
    EXPECT_NEAR(r.worstSkewnessEdge, 1.0, 1e-12);
}
