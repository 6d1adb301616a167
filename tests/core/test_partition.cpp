// core/Partition.h: recursive bisection into parts of about equal size, interfaces cleaned of bad faces.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Keys.h"
#include "core/Partition.h"

#include <gtest/gtest.h>

#include <cmath>
#include <unordered_map>

using namespace eiko;

namespace {

/// n³ cubes of the unit cube, 6 Kuhn tets each (all share the cube's main diagonal); neighbours by faces.
void kuhnGrid(int n, std::vector<Vec3>& pts, std::vector<std::array<std::int32_t, 4>>& tets,
              std::vector<std::array<std::int32_t, 4>>& nbs)
{
    auto id = [&](int i, int j, int k) { return static_cast<std::int32_t>((i * (n + 1) + j) * (n + 1) + k); };
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j)
            for (int k = 0; k <= n; ++k) pts.emplace_back(double(i) / n, double(j) / n, double(k) / n);
    const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                for (const auto& p : perm) {
                    int c[3] = {i, j, k};
                    std::array<std::int32_t, 4> t;
                    t[0] = id(c[0], c[1], c[2]);
                    for (int s = 0; s < 3; ++s) {
                        ++c[p[s]];
                        t[s + 1] = id(c[0], c[1], c[2]);
                    }
                    tets.push_back(t);
                }
    std::unordered_map<TriKey, std::int64_t, TriKeyHash> open;
    nbs.assign(tets.size(), {-1, -1, -1, -1});
    for (std::size_t t = 0; t < tets.size(); ++t)
        for (int j = 0; j < 4; ++j) {
            std::int32_t f[3], m = 0;
            for (int i = 0; i < 4; ++i)
                if (i != j) f[m++] = tets[t][i];
            auto [it, fresh] = open.emplace(triKey(f[0], f[1], f[2]), 4 * static_cast<std::int64_t>(t) + j);
            if (fresh) continue;
            nbs[t][j] = static_cast<std::int32_t>(it->second / 4);
            nbs[it->second / 4][it->second % 4] = static_cast<std::int32_t>(t);
        }
}

} // namespace

TEST(Partition, TriangleRadiusEdge)
{
    EXPECT_NEAR(triangleRadiusEdge(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0.5, std::sqrt(0.75), 0)), 1 / std::sqrt(3.0), 1e-12);
    EXPECT_NEAR(triangleRadiusEdge(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), std::sqrt(0.5), 1e-12);
    EXPECT_TRUE(std::isinf(triangleRadiusEdge(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0))));
}

TEST(Partition, EqualPartsAlongTheLongestSide)
{
    std::vector<Vec3> pts;
    std::vector<std::array<std::int32_t, 4>> tets, nbs;
    kuhnGrid(8, pts, tets, nbs); // 3072 tets, every face radius-edge ≤ 1 (right isosceles)
    for (int parts : {1, 3, 4, 7}) {
        PartitionReport r;
        const auto part = partitionTets(pts, tets, nbs, parts, 2.0, 6, &r);
        ASSERT_EQ(part.size(), tets.size());
        std::vector<std::size_t> count(parts, 0);
        for (auto p : part) {
            ASSERT_GE(p, 0);
            ASSERT_LT(p, parts);
            ++count[p];
        }
        for (int p = 0; p < parts; ++p) EXPECT_NEAR(double(count[p]), double(tets.size()) / parts, 1.0) << parts;
        EXPECT_EQ(r.badBefore, 0u); // no bad faces: nothing moves
        EXPECT_EQ(r.moved, 0u);
        if (parts > 1) EXPECT_GT(r.interfaceFaces, 0u);
    }
}

TEST(Partition, BadInterfaceFacesMoveToOneSide)
{
    std::vector<Vec3> pts;
    std::vector<std::array<std::int32_t, 4>> tets, nbs;
    kuhnGrid(8, pts, tets, nbs);
    // Squash the grid along y in a band: the interface faces in the bisection plane x = 0.5 turn thin
    // there (radius-edge 10), past a threshold above the grid's own faces; the moves must take some of
    // them off the interface without emptying a part.
    for (auto& p : pts)
        if (p.y() > 0.3) p.y() = p.y() < 0.5 ? 0.3 + 0.1 * (p.y() - 0.3) : p.y() - 0.18;
    PartitionReport r;
    const auto part = partitionTets(pts, tets, nbs, 2, 3.0, 6, &r);
    EXPECT_GT(r.badBefore, 0u);
    EXPECT_LT(r.badAfter, r.badBefore);
    EXPECT_GT(r.moved, 0u);
    std::size_t in0 = 0;
    for (auto p : part) in0 += p == 0;
    EXPECT_GT(in0, tets.size() / 4);
    EXPECT_LT(in0, 3 * tets.size() / 4);
}
