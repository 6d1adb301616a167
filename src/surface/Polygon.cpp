// eikomesh — polygons as triangles and convex quads (see Polygon.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Polygon.h"

#include "surface/Predicates.h"

#include <cmath>

namespace eiko {

void appendPolygonFaces(const std::vector<Vec3>& P, const std::vector<std::int32_t>& poly, std::vector<Surface::Face>& out)
{
    const std::size_t n = poly.size();
    if (n < 3) return;
    if (n == 3) {
        out.push_back({poly[0], poly[1], poly[2], -1});
        return;
    }
    auto fan = [&](const std::vector<std::int32_t>& v) {
        for (std::size_t i = 1; i + 1 < v.size(); ++i) out.push_back({v[0], v[i], v[i + 1], -1});
    };
    Vec3 normal = Vec3::Zero(); // Newell: twice the vector area, robust for non-planar polygons
    for (std::size_t i = 0; i < n; ++i) normal += P[poly[i]].cross(P[poly[(i + 1) % n]]);
    int drop = 0;
    normal.cwiseAbs().maxCoeff(&drop);
    if (!(std::abs(normal[drop]) > 0) || !std::isfinite(normal[drop])) {
        if (n == 4) out.push_back({poly[0], poly[1], poly[2], poly[3]});
        else fan(poly);
        return;
    }
    // orient2d drops `drop` and keeps (y, z), (x, z) or (x, y): (x, z) is the clockwise view of +y.
    const int sign = (normal[drop] > 0 ? 1 : -1) * (drop == 1 ? -1 : 1);
    auto turn = [&](std::int32_t a, std::int32_t b, std::int32_t c) { return sign * orient2d(P[a], P[b], P[c], drop); };

    if (n == 4) {
        int reflex = -1, bad = 0;
        for (int i = 0; i < 4; ++i)
            if (turn(poly[(i + 3) % 4], poly[i], poly[(i + 1) % 4]) <= 0) ++bad, reflex = i;
        if (bad == 0) {
            out.push_back({poly[0], poly[1], poly[2], poly[3]});
            return;
        }
        // One reflex corner: the diagonal from it splits the quad into two proper triangles.
        const int r = reflex;
        const std::int32_t a = poly[r], b = poly[(r + 1) % 4], c = poly[(r + 2) % 4], d = poly[(r + 3) % 4];
        if (bad == 1 && turn(a, b, c) > 0 && turn(a, c, d) > 0) {
            out.push_back({a, b, c, -1});
            out.push_back({a, c, d, -1});
        } else {
            out.push_back({poly[0], poly[1], poly[2], poly[3]}); // degenerate: left for the checks
        }
        return;
    }

    // Ear clipping on a doubly linked ring. Only reflex corners can lie inside an ear, and clipping an
    // ear only sharpens its neighbours' corners, so the reflex list only shrinks: a convex polygon (a
    // CAD cap of thousands of corners) is clipped in linear time.
    std::vector<std::int32_t> prev(n), next(n);
    for (std::size_t i = 0; i < n; ++i) prev[i] = std::int32_t((i + n - 1) % n), next[i] = std::int32_t((i + 1) % n);
    auto reflexNow = [&](std::int32_t i) { return turn(poly[prev[i]], poly[i], poly[next[i]]) <= 0; };
    std::vector<char> reflex(n);
    std::vector<std::int32_t> reflexList;
    for (std::size_t i = 0; i < n; ++i)
        if ((reflex[i] = reflexNow(std::int32_t(i)))) reflexList.push_back(std::int32_t(i));
    auto isEar = [&](std::int32_t i) {
        if (reflex[i]) return false;
        const std::int32_t a = poly[prev[i]], b = poly[i], c = poly[next[i]];
        for (std::int32_t j : reflexList) {
            if (!reflex[j] || j == prev[i] || j == next[i]) continue;
            const std::int32_t p = poly[j];
            if (p == a || p == b || p == c) continue;
            if (turn(a, b, p) >= 0 && turn(b, c, p) >= 0 && turn(c, a, p) >= 0) return false; // inside or on it
        }
        return true;
    };
    std::size_t left = n;
    std::int32_t i = 0;
    std::size_t misses = 0;
    while (left > 3) {
        if (isEar(i)) {
            out.push_back({poly[prev[i]], poly[i], poly[next[i]], -1});
            next[prev[i]] = next[i];
            prev[next[i]] = prev[i];
            for (std::int32_t k : {prev[i], next[i]})
                if (reflex[k] && !reflexNow(k)) reflex[k] = 0;
            i = prev[i];
            --left;
            misses = 0;
        } else {
            i = next[i];
            if (++misses > left) break; // no ear: degenerate
        }
    }
    std::vector<std::int32_t> rest;
    std::int32_t j = i;
    do {
        rest.push_back(poly[j]);
        j = next[j];
    } while (j != i && rest.size() <= n);
    fan(rest);
}

std::size_t splitQuads(Surface& s)
{
    const std::size_t quads = s.numQuads();
    if (quads == 0) return 0;
    std::vector<Surface::Face> faces;
    std::vector<std::int32_t> patch;
    faces.reserve(s.faces.size() + quads);
    patch.reserve(s.faces.size() + quads);
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const Surface::Face& q = s.faces[f];
        const std::int32_t p = s.facePatch.empty() ? 0 : s.facePatch[f];
        if (!Surface::isQuad(q)) {
            faces.push_back(q), patch.push_back(p);
            continue;
        }
        const bool d02 = (s.points[q[0]] - s.points[q[2]]).squaredNorm() <= (s.points[q[1]] - s.points[q[3]]).squaredNorm();
        if (d02) faces.push_back({q[0], q[1], q[2], -1}), faces.push_back({q[0], q[2], q[3], -1});
        else faces.push_back({q[1], q[2], q[3], -1}), faces.push_back({q[1], q[3], q[0], -1});
        patch.push_back(p), patch.push_back(p);
    }
    s.faces = std::move(faces);
    if (!s.facePatch.empty()) s.facePatch = std::move(patch);
    return quads;
}

} // namespace eiko
