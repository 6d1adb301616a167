// eikomesh — point-in-closed-surface by exact ray parity (see Inside.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Inside.h"

#include "surface/Predicates.h"

#include <cmath>

namespace eiko {
namespace {

/// Does the segment p + t·d, t ∈ [0, 1], meet the box (grown by a relative margin, so that rounding
/// in the slab test can only add candidates)?
bool segmentMeetsBox(const Vec3& p, const Vec3& d, const AabbBox& b)
{
    double t0 = 0, t1 = 1;
    for (int k = 0; k < 3; ++k) {
        const double margin = 1e-9 * (std::abs(b.lo[k]) + std::abs(b.hi[k])) + 1e-300;
        const double lo = b.lo[k] - margin, hi = b.hi[k] + margin;
        if (d[k] == 0) {
            if (p[k] < lo || p[k] > hi) return false;
            continue;
        }
        double a = (lo - p[k]) / d[k], c = (hi - p[k]) / d[k];
        if (a > c) std::swap(a, c);
        t0 = std::max(t0, a), t1 = std::min(t1, c);
        if (t0 > t1) return false;
    }
    return true;
}

enum class Hit { None, Cross, OnSurface, Degenerate };

/// Segment [p, q] (q outside the surface's box) against triangle (a, b, c), exactly.
Hit crossing(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c)
{
    const int s1 = orient3d(a, b, c, p), s2 = orient3d(a, b, c, q);
    if (s1 * s2 > 0) return Hit::None;
    if (s2 == 0) return s1 == 0 ? Hit::Degenerate : Hit::None; // in the plane / meets it at q, far outside
    const int o1 = orient3d(p, q, a, b), o2 = orient3d(p, q, b, c), o3 = orient3d(p, q, c, a);
    const bool pos = o1 > 0 || o2 > 0 || o3 > 0, neg = o1 < 0 || o2 < 0 || o3 < 0;
    if (pos && neg) return Hit::None; // the line passes beside the closed triangle
    if (s1 == 0) return Hit::OnSurface; // the line meets the plane at p, inside the closed triangle
    if (o1 == 0 || o2 == 0 || o3 == 0) return Hit::Degenerate; // through an edge or a vertex
    return Hit::Cross;
}

} // namespace

InsideTest::InsideTest(std::vector<Vec3> points, const std::vector<std::array<std::int32_t, 3>>& triangles)
    : pts_(std::move(points)), tris_(triangles)
{
    std::vector<AabbBox> boxes(tris_.size());
    Vec3 lo = Vec3::Constant(INFINITY), hi = -lo;
    for (std::size_t i = 0; i < tris_.size(); ++i) {
        const Vec3 &a = pts_[tris_[i][0]], &b = pts_[tris_[i][1]], &c = pts_[tris_[i][2]];
        boxes[i].lo = a.cwiseMin(b).cwiseMin(c);
        boxes[i].hi = a.cwiseMax(b).cwiseMax(c);
        lo = lo.cwiseMin(boxes[i].lo), hi = hi.cwiseMax(boxes[i].hi);
    }
    if (!tris_.empty()) centre_ = 0.5 * (lo + hi), reach_ = 2.0 * (hi - lo).norm() + 1.0;
    tree_ = AabbTree(std::move(boxes));
}

bool InsideTest::operator()(const Vec3& x) const
{
    if (tree_.nodes.empty()) return false;
    // Directions with no rational relation to the axes (CAD surfaces are full of axis-aligned edges
    // and planes); the next one is tried whenever a segment grazes an edge or a vertex.
    static const double kDirs[][3] = {{0.8017, 0.4591, 0.3826}, {-0.3271, 0.8734, 0.3609}, {0.2903, -0.4128, 0.8634},
                                      {-0.6913, -0.5237, 0.4977}, {0.5402, 0.1763, -0.8229}, {-0.1477, -0.7719, -0.6183}};
    const double len = reach_ + (x - centre_).norm();
    for (const auto& dir : kDirs) {
        const Vec3 d = len * Vec3(dir[0], dir[1], dir[2]).normalized();
        const Vec3 q = x + d;
        int crossings = 0;
        bool retry = false;
        std::int32_t stack[128];
        int top = 0;
        stack[top++] = 0;
        while (top && !retry) {
            const AabbTree::Node& n = tree_.nodes[stack[--top]];
            if (!segmentMeetsBox(x, d, n.box)) continue;
            if (n.left >= 0) {
                if (top + 2 > 128) return false; // cannot happen for a median split
                stack[top++] = n.left, stack[top++] = n.right;
                continue;
            }
            for (std::int32_t i = n.begin; i < n.end; ++i) {
                const auto& t = tris_[tree_.order[i]];
                const Hit h = crossing(x, q, pts_[t[0]], pts_[t[1]], pts_[t[2]]);
                if (h == Hit::OnSurface) return true;
                if (h == Hit::Degenerate) {
                    retry = true;
                    break;
                }
                crossings += h == Hit::Cross;
            }
        }
        if (!retry) return crossings % 2 == 1;
    }
    return false; // every direction grazed something: x is on (or within round-off of) the surface
}

} // namespace eiko
