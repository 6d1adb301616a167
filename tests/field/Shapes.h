// Test surfaces with an analytic signed distance: icosphere, torus, box (triangles or quads).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"
#include "surface/Primitives.h"

#include <cmath>
#include <map>
#include <utility>

namespace eiko::test {

/// Sphere of radius r about c: a subdivided icosahedron (20·4^level triangles), outward.
inline Surface icosphere(double r, int level, const Vec3& c = Vec3::Zero())
{
    return eiko::icosphere(level, r, c, "sphere");
}

inline double sphereDistance(const Vec3& p, double r, const Vec3& c = Vec3::Zero()) { return (p - c).norm() - r; }

/// Torus about the z axis, major radius R, minor r, nu × nv quads split into triangles (or kept as
/// quads), outward.
inline Surface torus(double R, double r, int nu, int nv, bool quads = false)
{
    Surface s;
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const double u = 2 * M_PI * i / nu, v = 2 * M_PI * j / nv;
            s.points.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                                  r * std::sin(v));
        }
    auto id = [&](int i, int j) { return std::int32_t(((i + nu) % nu) * nv + (j + nv) % nv); };
    for (int i = 0; i < nu; ++i)
        for (int j = 0; j < nv; ++j) {
            const auto a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
            if (quads) s.faces.push_back({a, b, c, d});
            else {
                s.faces.push_back({a, b, c, -1});
                s.faces.push_back({a, c, d, -1});
            }
        }
    s.facePatch.assign(s.faces.size(), 0);
    s.patchNames = {"torus"};
    s.source = "torus";
    return s;
}

inline double torusDistance(const Vec3& p, double R, double r)
{
    const double q = std::hypot(p.x(), p.y()) - R;
    return std::hypot(q, p.z()) - r;
}

/// Axis-aligned box [-a, a] × [-b, b] × [-c, c] translated by t: 6 faces, each an n × n grid of
/// quads (or two triangles per quad), outward.
inline Surface box(const Vec3& half, int n, bool quads = false, const Vec3& t = Vec3::Zero())
{
    Surface s;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const std::int32_t base = std::int32_t(s.points.size());
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    Vec3 p;
                    p[axis] = sign * half[axis];
                    p[u] = half[u] * (2.0 * i / n - 1);
                    p[v] = half[v] * (2.0 * j / n - 1);
                    s.points.push_back(p + t);
                }
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    std::int32_t a = base + i * (n + 1) + j, b = a + (n + 1), c = b + 1, d = a + 1;
                    // (u, v, axis) is right-handed: counter-clockwise in (u, v) faces +axis.
                    if (sign < 0) std::swap(b, d);
                    if (quads) s.faces.push_back({a, b, c, d});
                    else {
                        s.faces.push_back({a, b, c, -1});
                        s.faces.push_back({a, c, d, -1});
                    }
                }
        }
    s.facePatch.assign(s.faces.size(), 0);
    s.patchNames = {"box"};
    s.source = "box";
    return s;
}

inline double boxDistance(const Vec3& p, const Vec3& half, const Vec3& t = Vec3::Zero())
{
    const Vec3 q = (p - t).cwiseAbs() - half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

} // namespace eiko::test
