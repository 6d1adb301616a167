// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Surface.h"

#include <algorithm>
#include <cstdio>

namespace eiko {

std::size_t Surface::numTriangles() const
{
    return static_cast<std::size_t>(
        std::count_if(faces.begin(), faces.end(), [](const Face& f) { return !isQuad(f); }));
}

void Surface::bounds(Vec3& lo, Vec3& hi) const
{
    if (points.empty()) {
        lo = hi = Vec3::Zero();
        return;
    }
    lo = hi = points.front();
    for (const Vec3& p : points) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
}

double Surface::diagonal() const
{
    Vec3 lo, hi;
    bounds(lo, hi);
    return (hi - lo).norm();
}

Vec3 Surface::faceAreaVector(std::size_t f) const
{
    const Face& q = faces[f];
    const Vec3& a = points[q[0]];
    const Vec3& b = points[q[1]];
    const Vec3& c = points[q[2]];
    if (!isQuad(q)) return 0.5 * (b - a).cross(c - a);
    const Vec3& d = points[q[3]];
    return 0.5 * (c - a).cross(d - b);
}

Vec3 Surface::faceCentroid(std::size_t f) const
{
    const Face& q = faces[f];
    const int n = arity(q);
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < n; ++i) c += points[q[i]];
    return c / n;
}

double Surface::faceLongestEdge(std::size_t f) const
{
    const Face& q = faces[f];
    const int n = arity(q);
    double longest = 0;
    for (int i = 0; i < n; ++i) longest = std::max(longest, (points[q[(i + 1) % n]] - points[q[i]]).norm());
    return longest;
}

double Surface::signedVolume() const
{
    // Sum of signed tetra volumes (origin, triangle); quads split along the 0-2 diagonal.
    // Points are shifted by the first point to limit cancellation on far-from-origin models.
    if (points.empty()) return 0.0;
    const Vec3 o = points.front();
    double v6 = 0.0;
    for (const Face& q : faces) {
        const Vec3 a = points[q[0]] - o, b = points[q[1]] - o, c = points[q[2]] - o;
        v6 += a.dot(b.cross(c));
        if (isQuad(q)) {
            const Vec3 d = points[q[3]] - o;
            v6 += a.dot(c.cross(d));
        }
    }
    return v6 / 6.0;
}

int Surface::patchIndex(const std::string& name) const
{
    for (std::size_t i = 0; i < patchNames.size(); ++i)
        if (patchNames[i] == name) return static_cast<int>(i);
    return -1;
}

std::string formatPoint(const Vec3& p)
{
    char b[96];
    std::snprintf(b, sizeof b, "(%.6g, %.6g, %.6g)", p.x(), p.y(), p.z());
    return b;
}

} // namespace eiko
