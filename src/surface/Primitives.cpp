// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Primitives.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>

namespace eiko {

Surface icosphere(int levels, double radius, const Vec3& centre, const std::string& patch)
{
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                           {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                         {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                         {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                         {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
    for (auto& p : v) p.normalize();
    for (int l = 0; l < levels; ++l) {
        std::unordered_map<std::uint64_t, int> mid;
        auto midpoint = [&](int a, int b) {
            const std::uint64_t k = (std::uint64_t(std::min(a, b)) << 32) | std::uint32_t(std::max(a, b));
            auto it = mid.find(k);
            if (it != mid.end()) return it->second;
            v.push_back((v[a] + v[b]).normalized());
            mid.emplace(k, int(v.size()) - 1);
            return int(v.size()) - 1;
        };
        std::vector<std::array<int, 3>> g;
        g.reserve(f.size() * 4);
        for (const auto& tr : f) {
            const int ab = midpoint(tr[0], tr[1]), bc = midpoint(tr[1], tr[2]), ca = midpoint(tr[2], tr[0]);
            g.push_back({tr[0], ab, ca});
            g.push_back({tr[1], bc, ab});
            g.push_back({tr[2], ca, bc});
            g.push_back({ab, bc, ca});
        }
        f.swap(g);
    }
    Surface s;
    s.points.reserve(v.size());
    for (const auto& p : v) s.points.push_back(centre + radius * p);
    s.faces.reserve(f.size());
    for (const auto& tr : f) s.faces.push_back({tr[0], tr[1], tr[2], -1});
    s.facePatch.assign(s.faces.size(), 0);
    s.patchNames = {patch};
    s.source = "icosphere";
    return s;
}

Surface withShiftedCopy(const Surface& s, const Vec3& shift)
{
    Surface two = s;
    const auto n = static_cast<std::int32_t>(s.points.size());
    for (const Vec3& p : s.points) two.points.push_back(p + shift);
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        Surface::Face F = s.faces[f];
        for (int k = 0; k < Surface::arity(F); ++k) F[k] += n;
        two.faces.push_back(F);
        if (f < s.facePatch.size()) two.facePatch.push_back(s.facePatch[f]);
    }
    return two;
}

Surface cubeSurface(int n, double a, bool sixPatches, bool triangles)
{
    Surface s;
    std::map<std::array<int, 3>, std::int32_t> id;
    auto pid = [&](int i, int j, int k) {
        auto it = id.find({i, j, k});
        if (it != id.end()) return it->second;
        s.points.emplace_back(a * i / n, a * j / n, a * k / n);
        return id[{i, j, k}] = static_cast<std::int32_t>(s.points.size() - 1);
    };
    for (int axis = 0; axis < 3; ++axis) {
        const int u = (axis + 1) % 3, v = (axis + 2) % 3;
        for (int side = 0; side < 2; ++side)
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    auto P = [&](int ii, int jj) {
                        int c[3];
                        c[axis] = side * n, c[u] = ii, c[v] = jj;
                        return pid(c[0], c[1], c[2]);
                    };
                    const std::int32_t q0 = P(i, j), q1 = P(i + 1, j), q2 = P(i + 1, j + 1), q3 = P(i, j + 1);
                    const Surface::Face f = side ? Surface::Face{q0, q1, q2, q3} : Surface::Face{q0, q3, q2, q1};
                    const std::int32_t patch = sixPatches ? axis * 2 + side : 0;
                    if (triangles) {
                        s.faces.push_back({f[0], f[1], f[2], -1});
                        s.faces.push_back({f[0], f[2], f[3], -1});
                        s.facePatch.push_back(patch);
                    } else {
                        s.faces.push_back(f);
                    }
                    s.facePatch.push_back(patch);
                }
    }
    if (sixPatches) s.patchNames = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
    else s.patchNames = {"wall"};
    s.source = "cube";
    return s;
}

Surface facetedCylinder(int n, double r, double h)
{
    Surface s;
    s.source = "faceted cylinder";
    for (int z = 0; z < 2; ++z)
        for (int k = 0; k < n; ++k)
            s.points.emplace_back(r * std::cos(2 * M_PI * k / n), r * std::sin(2 * M_PI * k / n), z * h);
    s.points.emplace_back(0, 0, 0);
    s.points.emplace_back(0, 0, h);
    const auto c0 = static_cast<std::int32_t>(2 * n), c1 = c0 + 1;
    for (std::int32_t k = 0; k < n; ++k) {
        const std::int32_t j = (k + 1) % n;
        s.faces.push_back({k, j, n + j, -1});
        s.faces.push_back({k, n + j, n + k, -1});
        s.faces.push_back({c0, j, k, -1});
        s.faces.push_back({c1, n + k, n + j, -1});
    }
    s.patchNames = {"wall"};
    s.facePatch.assign(s.faces.size(), 0);
    return s;
}

} // namespace eiko
