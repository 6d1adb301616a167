// eikomesh — short-edge collapse (see Defeature.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Defeature.h"

#include "surface/Remesh.h"
#include "surface/SelfIntersection.h"

#include "common/Keys.h"

#include <algorithm>
#include <limits>
#include <cmath>
#include <unordered_map>

namespace eiko {
namespace {

using Tri = std::array<std::int32_t, 3>;

Vec3 normalOf(const std::vector<Vec3>& p, const Surface::Face& f, std::int32_t moved, const Vec3& to)
{
    auto at = [&](std::int32_t v) -> const Vec3& { return v == moved ? to : p[v]; };
    return (at(f[1]) - at(f[0])).cross(at(f[2]) - at(f[0]));
}

/// The two faces of every edge (edgeKey), -1 where an edge has one.
std::unordered_map<std::uint64_t, std::array<std::int32_t, 2>> facesOfEdges(const Surface& s)
{
    std::unordered_map<std::uint64_t, std::array<std::int32_t, 2>> edgeFaces;
    edgeFaces.reserve(s.numFaces() * 2);
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const auto& F = s.faces[f];
        const int n = Surface::arity(F);
        for (int k = 0; k < n; ++k) {
            auto& e = edgeFaces.try_emplace(edgeKey(F[k], F[(k + 1) % n]), std::array<std::int32_t, 2>{-1, -1}).first->second;
            (e[0] < 0 ? e[0] : e[1]) = static_cast<std::int32_t>(f);
        }
    }
    return edgeFaces;
}

/// Splits, at the foot of its altitude, the edge opposite every triangle corner closer than minLength to
/// that edge (a strip sliver: a narrow bevel between two creases has no short edge to collapse, but the
/// edge from the corner to the foot is short). Each edge and each face at most once per call; the two
/// faces on the edge are both split, keeping their orientation and patch. Returns the splits made.
std::size_t splitAtShortAltitudes(Surface& s, double minLength)
{
    const std::size_t nf = s.numFaces();
    const auto edgeFaces = facesOfEdges(s);
    struct Cut {
        double h;
        std::int32_t a, b;
        Vec3 foot;
    };
    std::vector<Cut> cuts;
    for (std::size_t f = 0; f < nf; ++f) {
        const auto& F = s.faces[f];
        if (Surface::isQuad(F)) continue;
        for (int k = 0; k < 3; ++k) {
            const std::int32_t a = F[k], b = F[(k + 1) % 3], v = F[(k + 2) % 3];
            const Vec3 ab = s.points[b] - s.points[a];
            const double len2 = ab.squaredNorm();
            if (!(len2 > 0)) continue;
            const double t = (s.points[v] - s.points[a]).dot(ab) / len2;
            const Vec3 foot = s.points[a] + t * ab;
            const double h = (s.points[v] - foot).norm(), len = std::sqrt(len2);
            // Near an end the corner-to-end edge is already (almost) short: the collapses take it.
            if (h < minLength && t * len > 0.5 * minLength && (1 - t) * len > 0.5 * minLength) cuts.push_back({h, a, b, foot});
        }
    }
    if (cuts.empty()) return 0;
    std::sort(cuts.begin(), cuts.end(), [](const Cut& x, const Cut& y) { return x.h < y.h; });
    std::vector<char> touched(nf, 0);
    std::size_t made = 0;
    for (const Cut& c : cuts) {
        const auto it = edgeFaces.find(edgeKey(c.a, c.b));
        if (it == edgeFaces.end()) continue;
        const auto fs = it->second;
        if (fs[0] < 0 || fs[1] < 0 || touched[fs[0]] || touched[fs[1]]) continue;
        if (Surface::isQuad(s.faces[fs[0]]) || Surface::isQuad(s.faces[fs[1]])) continue;
        const auto m = static_cast<std::int32_t>(s.points.size());
        s.points.push_back(c.foot);
        for (const std::int32_t f : fs) {
            touched[f] = 1;
            Surface::Face F = s.faces[f];
            int k = 0;
            while (!((F[k] == c.a && F[(k + 1) % 3] == c.b) || (F[k] == c.b && F[(k + 1) % 3] == c.a))) ++k;
            const std::int32_t p = F[k], q = F[(k + 1) % 3], r = F[(k + 2) % 3];
            s.faces[f] = {p, m, r, -1};
            s.faces.push_back({m, q, r, -1});
            if (s.facePatch.size() + 1 == s.faces.size()) s.facePatch.push_back(s.facePatch[f]);
            touched.push_back(1);
        }
        ++made;
    }
    return made;
}

/// One round of short-edge collapses (see Defeature.h).
/// `keepOut`: boxes whose points must not move (where an earlier try of this round made the surface cut itself).
using Box = std::pair<Vec3, Vec3>;
DefeatureReport collapseOnce(Surface& s, double minLength, double featureAngle, double maxTurn, bool keepFeatures,
                             const std::vector<Box>& keepOut)
{
    DefeatureReport rep;
    const std::size_t np = s.numPoints(), nf = s.numFaces();
    if (!(minLength > 0) || nf < 5) return rep;

    // --- feature class of every point: 0 smooth, 1 crease, 2 corner --------------------------------
    const auto edgeFaces = facesOfEdges(s);
    const double cosFeature = std::cos(featureAngle * M_PI / 180.0);
    std::vector<int> featureEdges(np, 0);
    std::vector<std::vector<std::int32_t>> featureNb(keepFeatures ? np : 0); // the feature edges, kept up to date
    for (const auto& [key, fs] : edgeFaces) {
        if (fs[0] < 0 || fs[1] < 0) continue;
        const Vec3 n0 = s.faceAreaVector(fs[0]).normalized(), n1 = s.faceAreaVector(fs[1]).normalized();
        const bool feature = s.facePatch.size() == nf && s.facePatch[fs[0]] != s.facePatch[fs[1]];
        if (feature || n0.dot(n1) < cosFeature) {
            const auto u = static_cast<std::int32_t>(key >> 32), v = static_cast<std::int32_t>(key & 0xffffffffu);
            ++featureEdges[u], ++featureEdges[v];
            if (keepFeatures) featureNb[u].push_back(v), featureNb[v].push_back(u);
        }
    }
    auto isFeatureEdge = [&](std::int32_t a, std::int32_t b) {
        return std::find(featureNb[a].begin(), featureNb[a].end(), b) != featureNb[a].end();
    };
    auto featureClass = [&](std::int32_t v) {
        if (keepFeatures && featureNb[v].size() == 2) { // a crease turning sharply is a corner (as in Remesh.cpp)
            const Vec3 u = (s.points[v] - s.points[featureNb[v][0]]).normalized(),
                       w = (s.points[featureNb[v][1]] - s.points[v]).normalized();
            if (u.dot(w) < cosFeature) return 2;
        }
        return featureEdges[v] >= 3 ? 2 : featureEdges[v] >= 1 ? 1 : 0;
    };

    // --- faces around each point; quads freeze their points -----------------------------------------
    std::vector<std::vector<std::int32_t>> around(np);
    std::vector<char> frozen(np, 0), alive(nf, 1);
    for (std::size_t f = 0; f < nf; ++f) {
        const auto& F = s.faces[f];
        for (int k = 0; k < Surface::arity(F); ++k) {
            around[F[k]].push_back(static_cast<std::int32_t>(f));
            if (Surface::isQuad(F)) frozen[F[k]] = 1;
        }
    }
    for (std::size_t i = 0; i < np && !keepOut.empty(); ++i)
        for (const Box& b : keepOut)
            if ((s.points[i].array() >= b.first.array()).all() && (s.points[i].array() <= b.second.array()).all()) {
                frozen[i] = 1;
                break;
            }
    std::vector<char> gone(np, 0);
    const std::vector<Vec3> original = s.points;
    std::vector<std::int32_t> origin(np); // the input point each point's position came from (for maxMove)
    for (std::size_t i = 0; i < np; ++i) origin[i] = static_cast<std::int32_t>(i);
    std::vector<std::vector<std::int32_t>> merged(np); // input points merged into each point
    const double cosTurn = std::cos(maxTurn * M_PI / 180.0);

    auto tryCollapse = [&](std::int32_t a, std::int32_t b) -> bool {
        if (frozen[a] || frozen[b]) return false;
        // the two faces on edge ab, and the link condition
        std::vector<std::int32_t> shared, nbA, nbB;
        for (std::int32_t f : around[a]) {
            if (!alive[f]) continue;
            const auto& F = s.faces[f];
            const bool hasB = F[0] == b || F[1] == b || F[2] == b;
            if (hasB) shared.push_back(f);
            for (int k = 0; k < 3; ++k)
                if (F[k] != a) nbA.push_back(F[k]);
        }
        if (shared.size() != 2) return false;
        for (std::int32_t f : around[b]) {
            if (!alive[f]) continue;
            for (int k = 0; k < 3; ++k)
                if (s.faces[f][k] != b) nbB.push_back(s.faces[f][k]);
        }
        std::sort(nbA.begin(), nbA.end());
        nbA.erase(std::unique(nbA.begin(), nbA.end()), nbA.end());
        std::sort(nbB.begin(), nbB.end());
        nbB.erase(std::unique(nbB.begin(), nbB.end()), nbB.end());
        std::vector<std::int32_t> common;
        std::set_intersection(nbA.begin(), nbA.end(), nbB.begin(), nbB.end(), std::back_inserter(common));
        if (common.size() != 2) return false;
        // where the merged point goes
        const int ca = featureClass(a), cb = featureClass(b);
        Vec3 to = ca > cb ? s.points[a] : cb > ca ? s.points[b] : Vec3(0.5 * (s.points[a] + s.points[b]));
        if (keepFeatures) {
            // as a constrained remesher: corners stay, two creases never merge, a crease point slides
            // onto its neighbour along the crease (an input point, so the crease keeps its shape)
            if (ca == 2 && cb == 2) return false;
            if (ca >= 1 && cb >= 1 && !isFeatureEdge(a, b)) return false;
            if (ca == cb && ca == 1) to = s.points[a];
        }
        // no remaining face turns by more than maxTurn or degenerates
        for (std::int32_t v : {a, b})
            for (std::int32_t f : around[v]) {
                if (!alive[f] || f == shared[0] || f == shared[1]) continue;
                const Vec3 before = s.faceAreaVector(f);
                Surface::Face F = s.faces[f];
                for (int k = 0; k < 3; ++k)
                    if (F[k] == b) F[k] = a;
                const Vec3 after = normalOf(s.points, F, a, to);
                if (!(after.norm() > 1e-12 * before.norm()) || after.dot(before) < cosTurn * after.norm() * before.norm())
                    return false;
            }
        // collapse b into a
        alive[shared[0]] = alive[shared[1]] = 0;
        s.points[a] = to;
        for (std::int32_t f : around[b]) {
            if (!alive[f]) continue;
            for (int k = 0; k < 3; ++k)
                if (s.faces[f][k] == b) s.faces[f][k] = a;
            around[a].push_back(f);
        }
        around[b].clear();
        gone[b] = 1;
        featureEdges[a] = std::max(featureEdges[a], featureEdges[b]);
        if (keepFeatures) { // b's feature edges become a's; edge ab is gone
            auto& A = featureNb[a];
            A.erase(std::remove(A.begin(), A.end(), b), A.end());
            for (std::int32_t x : featureNb[b]) {
                if (x == a) continue;
                auto& X = featureNb[x];
                X.erase(std::remove(X.begin(), X.end(), b), X.end());
                if (std::find(X.begin(), X.end(), a) == X.end()) X.push_back(a), A.push_back(x);
                featureEdges[x] = static_cast<int>(X.size());
            }
            featureNb[b].clear();
            featureEdges[a] = static_cast<int>(A.size());
        }
        merged[a].push_back(b);
        for (std::int32_t m : merged[b]) merged[a].push_back(m);
        merged[b].clear();
        auto& A = around[a];
        A.erase(std::remove_if(A.begin(), A.end(), [&](std::int32_t f) { return !alive[f]; }), A.end());
        std::sort(A.begin(), A.end());
        A.erase(std::unique(A.begin(), A.end()), A.end());
        return true;
    };

    for (int pass = 0; pass < 8; ++pass) {
        // current short edges, shortest first
        std::vector<std::pair<double, std::pair<std::int32_t, std::int32_t>>> edges;
        for (std::size_t f = 0; f < nf; ++f) {
            if (!alive[f] || Surface::isQuad(s.faces[f])) continue;
            const auto& F = s.faces[f];
            for (int k = 0; k < 3; ++k) {
                const std::int32_t u = F[k], v = F[(k + 1) % 3];
                if (u > v) continue; // each interior edge once (its other face has it as v, u)
                const double len = (s.points[u] - s.points[v]).norm();
                if (len < minLength) edges.push_back({len, {u, v}});
            }
        }
        std::sort(edges.begin(), edges.end());
        std::size_t done = 0, left = 0;
        for (const auto& e : edges) {
            const std::int32_t u = e.second.first, v = e.second.second;
            if (gone[u] || gone[v] || (s.points[u] - s.points[v]).norm() >= minLength) continue;
            if (tryCollapse(u, v)) ++done;
            else ++left;
        }
        rep.collapsed += done;
        rep.refused = left;
        if (!done) break;
    }
    if (!rep.collapsed) return rep;

    // --- compact ---------------------------------------------------------------------------------
    std::vector<std::int32_t> newId(np, -1);
    std::vector<Vec3> pts;
    for (std::size_t i = 0; i < np; ++i)
        if (!gone[i]) {
            newId[i] = static_cast<std::int32_t>(pts.size());
            pts.push_back(s.points[i]);
            rep.maxMove = std::max(rep.maxMove, (s.points[i] - original[i]).norm());
            for (std::int32_t m : merged[i]) rep.maxMove = std::max(rep.maxMove, (s.points[i] - original[m]).norm());
        }
    std::vector<Surface::Face> faces;
    std::vector<std::int32_t> patch;
    for (std::size_t f = 0; f < nf; ++f) {
        if (!alive[f]) continue;
        Surface::Face F = s.faces[f];
        for (int k = 0; k < Surface::arity(F); ++k) F[k] = newId[F[k]];
        faces.push_back(F);
        if (s.facePatch.size() == nf) patch.push_back(s.facePatch[f]);
    }
    s.points = std::move(pts);
    s.faces = std::move(faces);
    if (s.facePatch.size() == nf) s.facePatch = std::move(patch);
    return rep;
}

} // namespace

DefeatureReport collapseShortEdges(Surface& s, double minLength, double featureAngle, double maxTurn, bool keepFeatures)
{
    DefeatureReport rep;
    if (!(minLength > 0) || s.numFaces() < 5) return rep;
    const Surface input = s;
    // The collapses look at the faces around the merged point only; a round that makes the surface cut
    // through itself elsewhere (a strip folded onto a face across a thin wall) is tried again with the
    // points near the cut frozen (a collapse moves a point by less than minLength), and undone whole only
    // when that does not settle it (a marching-tetrahedra lattice's needles across its thin sheets: one bad
    // collapse among hundreds had kept all of them).
    const bool cleanBefore = findSelfIntersections(s).pairs.empty();
    for (int round = 0; round < 4; ++round) {
        const Surface before = s;
        std::vector<Box> keepOut;
        std::size_t split = 0;
        DefeatureReport r;
        bool undone = false;
        for (int attempt = 0;; ++attempt) {
            split = keepFeatures ? 0 : splitAtShortAltitudes(s, minLength);
            r = collapseOnce(s, minLength, featureAngle, maxTurn, keepFeatures, keepOut);
            if (!(split || r.collapsed) || !cleanBefore) break;
            const SelfIntersections si = findSelfIntersections(s);
            if (si.pairs.empty()) break;
            if (attempt == 3 || si.pairs.size() > 1000) {
                s = before;
                undone = true;
                break;
            }
            const double inf = std::numeric_limits<double>::infinity();
            for (const auto& [f, g] : si.pairs) {
                Box b{Vec3::Constant(inf), Vec3::Constant(-inf)};
                for (const std::int32_t h : {f, g})
                    for (int k = 0; k < Surface::arity(s.faces[std::size_t(h)]); ++k) {
                        b.first = b.first.cwiseMin(s.points[s.faces[std::size_t(h)][k]]);
                        b.second = b.second.cwiseMax(s.points[s.faces[std::size_t(h)][k]]);
                    }
                b.first.array() -= minLength;
                b.second.array() += minLength;
                keepOut.push_back(b);
            }
            s = before;
        }
        if (undone) {
            rep.undoneRounds = 1;
            break;
        }
        rep.split += split;
        rep.collapsed += r.collapsed;
        rep.refused = r.refused;
        if (!r.collapsed) break;
    }
    // Both ways: a collapsed bevel leaves every new point on the input, but the bevel's own points off it.
    if (rep.collapsed) rep.maxMove = std::max(farthestPointDistance(s, input), farthestPointDistance(input, s));
    return rep;
}

} // namespace eiko
