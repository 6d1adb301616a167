// eikomesh — self-intersection detection. Broad phase: median-split AABB tree, self-traversal.
// Narrow phase: exact predicates (Shewchuk orient3d/orient2d). Two closed triangles intersect iff an
// edge of one meets the other (the end point of the intersection segment lies on an edge); for
// neighbours sharing an edge the only extra contact possible is coplanar overlap, and for neighbours
// sharing a vertex the contact extends beyond it iff an opposite edge meets the other triangle.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/SelfIntersection.h"

#include "surface/AabbTree.h"
#include "surface/ClosestPoints.h"
#include "surface/Predicates.h"

#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <iterator>

namespace eiko {
namespace {

using Tri = std::array<std::int32_t, 3>;

/// A coordinate axis along which the non-degenerate triangle (a,b,c) projects without degenerating.
int dropAxis(const Vec3& a, const Vec3& b, const Vec3& c, int& sign)
{
    for (int d = 0; d < 3; ++d) {
        sign = orient2d(a, b, c, d);
        if (sign != 0) return d;
    }
    return -1;
}

/// Is r on the closed segment [p, q], given that p, q, r are collinear in projection `drop`?
bool onSegment2(const Vec3& p, const Vec3& q, const Vec3& r, int drop)
{
    for (int k = 0; k < 3; ++k) {
        if (k == drop) continue;
        if (r[k] < std::min(p[k], q[k]) || r[k] > std::max(p[k], q[k])) return false;
    }
    return true;
}

/// Closed 2D segments [p,q] and [r,s] (projection `drop`) intersect.
bool segSeg2(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s, int drop)
{
    const int d1 = orient2d(p, q, r, drop), d2 = orient2d(p, q, s, drop);
    const int d3 = orient2d(r, s, p, drop), d4 = orient2d(r, s, q, drop);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    if (d1 == 0 && onSegment2(p, q, r, drop)) return true;
    if (d2 == 0 && onSegment2(p, q, s, drop)) return true;
    if (d3 == 0 && onSegment2(r, s, p, drop)) return true;
    if (d4 == 0 && onSegment2(r, s, q, drop)) return true;
    return false;
}

/// Closed point-in-triangle in projection `drop`; `orient` is the projected sign of (a,b,c).
bool inTri2(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c, int drop, int orient)
{
    return orient2d(a, b, x, drop) * orient >= 0 && orient2d(b, c, x, drop) * orient >= 0 &&
           orient2d(c, a, x, drop) * orient >= 0;
}

/// Closed segment [p,q] and closed triangle (a,b,c), all coplanar.
bool coplanarSegTri(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c)
{
    int o = 0;
    const int drop = dropAxis(a, b, c, o);
    if (drop < 0) return false;
    if (inTri2(p, a, b, c, drop, o) || inTri2(q, a, b, c, drop, o)) return true;
    return segSeg2(p, q, a, b, drop) || segSeg2(p, q, b, c, drop) || segSeg2(p, q, c, a, drop);
}

/// Closed segment [p,q] and closed non-degenerate triangle (a,b,c) in 3D.
bool segTri(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c)
{
    const int s1 = orient3d(a, b, c, p), s2 = orient3d(a, b, c, q);
    if (s1 * s2 > 0) return false;
    if (s1 == 0 && s2 == 0) return coplanarSegTri(p, q, a, b, c);
    // The line pq crosses the plane inside [p,q]; it hits the closed triangle iff the three
    // Plücker-type orientations do not disagree in sign.
    const int o1 = orient3d(p, q, a, b), o2 = orient3d(p, q, b, c), o3 = orient3d(p, q, c, a);
    const bool pos = o1 > 0 || o2 > 0 || o3 > 0, neg = o1 < 0 || o2 < 0 || o3 < 0;
    return !(pos && neg);
}

using Node = AabbTree::Node;
using Box = AabbBox;
using Tree = AabbTree;

/// Collects pairs of leaves whose boxes overlap (including a leaf with itself).
void leafPairs(const Tree& t, std::int32_t a, std::int32_t b, std::vector<std::pair<std::int32_t, std::int32_t>>& out)
{
    const Node& na = t.nodes[a];
    const Node& nb = t.nodes[b];
    if (a != b && !na.box.overlaps(nb.box)) return;
    const bool la = na.left < 0, lb = nb.left < 0;
    if (la && lb) {
        out.emplace_back(a, b);
        return;
    }
    if (a == b) {
        leafPairs(t, na.left, na.left, out);
        leafPairs(t, na.right, na.right, out);
        leafPairs(t, na.left, na.right, out);
        return;
    }
    // Descend the larger (or the only internal) node.
    const bool splitA = lb || (!la && (na.box.hi - na.box.lo).squaredNorm() >= (nb.box.hi - nb.box.lo).squaredNorm());
    if (splitA) {
        leafPairs(t, na.left, b, out);
        leafPairs(t, na.right, b, out);
    } else {
        leafPairs(t, a, nb.left, out);
        leafPairs(t, a, nb.right, out);
    }
}

} // namespace

bool trianglesIntersect(const std::array<const Vec3*, 3>& tp, const std::array<const Vec3*, 3>& up, const Tri& t, const Tri& u)
{
    // Shared vertices by index.
    int nShared = 0, ti[3] = {-1, -1, -1}, ui[3] = {-1, -1, -1};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (t[i] == u[j]) {
                ti[nShared] = i;
                ui[nShared] = j;
                ++nShared;
            }
    const Vec3 &a = *tp[0], &b = *tp[1], &c = *tp[2];
    const Vec3 &d = *up[0], &e = *up[1], &f = *up[2];
    if (nShared >= 3) return true; // the same triangle twice (duplicate faces)
    if (nShared == 2) {
        // Shared edge: contact beyond it only if coplanar and the apexes lie on the same side.
        const Vec3& x = *tp[3 - ti[0] - ti[1]];
        const Vec3& y = *up[3 - ui[0] - ui[1]];
        const Vec3& s0 = *tp[ti[0]];
        const Vec3& s1 = *tp[ti[1]];
        if (orient3d(s0, s1, x, y) != 0) return false;
        int o = 0;
        const int drop = dropAxis(s0, s1, x, o);
        return drop >= 0 && orient2d(s0, s1, y, drop) == o;
    }
    if (nShared == 1) {
        // Shared vertex: contact beyond it iff an opposite edge meets the other triangle.
        const int i = ti[0], j = ui[0];
        const Vec3& t1 = *tp[(i + 1) % 3];
        const Vec3& t2 = *tp[(i + 2) % 3];
        const Vec3& u1 = *up[(j + 1) % 3];
        const Vec3& u2 = *up[(j + 2) % 3];
        // Around a vertex of high valence (a CAD disc's fan: 4000 triangles) every pair's boxes overlap at
        // it; the opposite edge's box against the other triangle's rejects nearly all of them first.
        auto boxesMeet = [](const Vec3& p, const Vec3& q, const Vec3& x, const Vec3& y, const Vec3& z) {
            return (p.cwiseMin(q).array() <= x.cwiseMax(y).cwiseMax(z).array()).all() &&
                   (p.cwiseMax(q).array() >= x.cwiseMin(y).cwiseMin(z).array()).all();
        };
        return (boxesMeet(t1, t2, d, e, f) && segTri(t1, t2, d, e, f)) ||
               (boxesMeet(u1, u2, a, b, c) && segTri(u1, u2, a, b, c));
    }
    // Disjoint index sets: reject by the planes first.
    const int sd = orient3d(a, b, c, d), se = orient3d(a, b, c, e), sf = orient3d(a, b, c, f);
    if ((sd > 0 && se > 0 && sf > 0) || (sd < 0 && se < 0 && sf < 0)) return false;
    const int sa = orient3d(d, e, f, a), sb = orient3d(d, e, f, b), sc = orient3d(d, e, f, c);
    if ((sa > 0 && sb > 0 && sc > 0) || (sa < 0 && sb < 0 && sc < 0)) return false;
    return segTri(a, b, d, e, f) || segTri(b, c, d, e, f) || segTri(c, a, d, e, f) ||
           segTri(d, e, a, b, c) || segTri(e, f, a, b, c) || segTri(f, d, a, b, c);
}

bool trianglesIntersect(const std::vector<Vec3>& p, const Tri& t, const Tri& u)
{
    return trianglesIntersect({&p[t[0]], &p[t[1]], &p[t[2]]}, {&p[u[0]], &p[u[1]], &p[u[2]]}, t, u);
}

SelfIntersections findSelfIntersections(const Surface& s, const std::vector<char>& skip, const std::vector<double>& clearance,
                                        const std::vector<char>& moved)
{
    // Triangles: quads split along their 0-2 diagonal; each remembers its face.
    std::vector<Tri> tris;
    std::vector<std::int32_t> triFace;
    tris.reserve(s.faces.size() + s.numQuads());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        if (!skip.empty() && skip[f]) continue;
        const Surface::Face& q = s.faces[f];
        // a face with a repeated point (degenerate by index, reported by the checks) is no triangle to test
        if (q[0] == q[1] || q[1] == q[2] || q[0] == q[2] || (Surface::isQuad(q) && (q[3] == q[0] || q[3] == q[1] || q[3] == q[2])))
            continue;
        tris.push_back({q[0], q[1], q[2]});
        triFace.push_back(static_cast<std::int32_t>(f));
        if (Surface::isQuad(q)) {
            tris.push_back({q[0], q[2], q[3]});
            triFace.push_back(static_cast<std::int32_t>(f));
        }
    }
    SelfIntersections result;
    if (tris.size() < 2) return result;

    std::vector<Box> boxes(tris.size());
    for (std::size_t i = 0; i < tris.size(); ++i) {
        const Vec3 &a = s.points[tris[i][0]], &b = s.points[tris[i][1]], &c = s.points[tris[i][2]];
        const double grow = clearance.empty() ? 0.0 : clearance[triFace[i]]; // the boxes of a near pair overlap
        boxes[i].lo = a.cwiseMin(b).cwiseMin(c) - Vec3::Constant(grow);
        boxes[i].hi = a.cwiseMax(b).cwiseMax(c) + Vec3::Constant(grow);
    }
    std::vector<Vec3> unitNormal;
    if (!clearance.empty()) {
        unitNormal.resize(tris.size());
        for (std::size_t i = 0; i < tris.size(); ++i)
            unitNormal[i] = (s.points[tris[i][1]] - s.points[tris[i][0]]).cross(s.points[tris[i][2]] - s.points[tris[i][0]]).normalized();
    }
    const Tree tree(std::move(boxes));

    std::vector<std::pair<std::int32_t, std::int32_t>> leaves;
    leafPairs(tree, 0, 0, leaves);
    std::vector<char> leafMoved; // per tree node: a leaf holding a triangle of a moved face
    if (!moved.empty()) {
        leafMoved.assign(tree.nodes.size(), 0);
        for (std::size_t n = 0; n < tree.nodes.size(); ++n) {
            const Node& nd = tree.nodes[n];
            if (nd.left >= 0) continue;
            for (std::int32_t i = nd.begin; i < nd.end && !leafMoved[n]; ++i) leafMoved[n] = moved[triFace[tree.order[i]]];
        }
        leaves.erase(std::remove_if(leaves.begin(), leaves.end(),
                                    [&](const auto& pr) { return !leafMoved[pr.first] && !leafMoved[pr.second]; }),
                     leaves.end());
    }

    using PairList = std::vector<std::pair<std::int32_t, std::int32_t>>;
    tbb::combinable<PairList> found, nearFound;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 64), [&](const tbb::blocked_range<std::size_t>& r) {
        PairList& local = found.local();
        PairList& nearLocal = nearFound.local();
        for (std::size_t k = r.begin(); k != r.end(); ++k) {
            const Node& na = tree.nodes[leaves[k].first];
            const Node& nb = tree.nodes[leaves[k].second];
            const bool same = leaves[k].first == leaves[k].second;
            for (std::int32_t i = na.begin; i < na.end; ++i) {
                const std::int32_t ti = tree.order[i];
                for (std::int32_t j = same ? i + 1 : nb.begin; j < nb.end; ++j) {
                    const std::int32_t tj = tree.order[j];
                    const std::int32_t fi = triFace[ti], fj = triFace[tj];
                    if (fi == fj || (!moved.empty() && !moved[fi] && !moved[fj]) || !tree.box(ti).overlaps(tree.box(tj)))
                        continue;
                    if (trianglesIntersect(s.points, tris[ti], tris[tj])) {
                        local.emplace_back(std::min(fi, fj), std::max(fi, fj));
                        continue;
                    }
                    if (clearance.empty() || unitNormal[ti].dot(unitNormal[tj]) > -0.5) continue;
                    const Tri &t = tris[ti], &u = tris[tj];
                    bool sharesPoint = false;
                    for (int a = 0; a < 3; ++a)
                        for (int b = 0; b < 3; ++b) sharesPoint = sharesPoint || t[a] == u[b];
                    if (sharesPoint) continue;
                    const Vec3 tp[3] = {s.points[t[0]], s.points[t[1]], s.points[t[2]]};
                    const Vec3 up[3] = {s.points[u[0]], s.points[u[1]], s.points[u[2]]};
                    if (triangleDistance(tp, up) < std::max(clearance[fi], clearance[fj]))
                        nearLocal.emplace_back(std::min(fi, fj), std::max(fi, fj));
                }
            }
        }
    });
    found.combine_each([&](const PairList& l) { result.pairs.insert(result.pairs.end(), l.begin(), l.end()); });
    nearFound.combine_each([&](const PairList& l) { result.near.insert(result.near.end(), l.begin(), l.end()); });
    for (auto* v : {&result.pairs, &result.near}) {
        std::sort(v->begin(), v->end());
        v->erase(std::unique(v->begin(), v->end()), v->end());
    }
    // a face pair that intersects somewhere is not also "near"
    PairList near;
    std::set_difference(result.near.begin(), result.near.end(), result.pairs.begin(), result.pairs.end(), std::back_inserter(near));
    result.near.swap(near);
    return result;
}

} // namespace eiko
