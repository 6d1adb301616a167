// eikomesh — closest points between triangles and segments (Ericson, Real-Time Collision Detection,
// Morgan Kaufmann 2005: §5.1.5 point–triangle, §5.1.9 segment–segment).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace eiko {

/// Closest point to p on the triangle (a, b, c).
inline Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c)
{
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return a;
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return b;
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return c;
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    const double den = 1.0 / (va + vb + vc);
    return a + ab * (vb * den) + ac * (vc * den);
}

/// Squared distance between the segments [p1, q1] and [p2, q2].
inline double segmentSegmentDistance2(const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2)
{
    const Vec3 d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
    double s = 0, t = 0;
    if (a <= 0 && e <= 0) return r.squaredNorm();
    if (a <= 0) {
        t = std::clamp(f / e, 0.0, 1.0);
    } else {
        const double c = d1.dot(r);
        if (e <= 0) {
            s = std::clamp(-c / a, 0.0, 1.0);
        } else {
            const double b = d1.dot(d2), den = a * e - b * b;
            s = den > 0 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) t = 0, s = std::clamp(-c / a, 0.0, 1.0);
            else if (t > 1) t = 1, s = std::clamp((b - c) / a, 0.0, 1.0);
        }
    }
    return ((p1 + s * d1) - (p2 + t * d2)).squaredNorm();
}

/// Distance between two triangles that do not intersect (for intersecting ones it is an upper bound):
/// the least of the vertex–triangle and edge–edge distances.
inline double triangleDistance(const Vec3* t, const Vec3* u)
{
    double d2 = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i) {
        d2 = std::min(d2, (t[i] - closestOnTriangle(t[i], u[0], u[1], u[2])).squaredNorm());
        d2 = std::min(d2, (u[i] - closestOnTriangle(u[i], t[0], t[1], t[2])).squaredNorm());
        for (int j = 0; j < 3; ++j)
            d2 = std::min(d2, segmentSegmentDistance2(t[i], t[(i + 1) % 3], u[j], u[(j + 1) % 3]));
    }
    return std::sqrt(d2);
}

/// Distance between faces f and g of a surface (quads as their triangles (0,1,2) and (0,2,3)); for faces
/// that intersect, an upper bound.
inline double faceDistance(const Surface& s, std::size_t f, std::size_t g)
{
    auto halves = [&](std::size_t h, Vec3 (&t)[2][3]) {
        const Surface::Face& q = s.faces[h];
        t[0][0] = s.points[q[0]], t[0][1] = s.points[q[1]], t[0][2] = s.points[q[2]];
        if (!Surface::isQuad(q)) return 1;
        t[1][0] = s.points[q[0]], t[1][1] = s.points[q[2]], t[1][2] = s.points[q[3]];
        return 2;
    };
    Vec3 a[2][3], b[2][3];
    const int na = halves(f, a), nb = halves(g, b);
    double d = std::numeric_limits<double>::infinity();
    for (int i = 0; i < na; ++i)
        for (int j = 0; j < nb; ++j) d = std::min(d, triangleDistance(a[i], b[j]));
    return d;
}

} // namespace eiko
