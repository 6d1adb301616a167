// eikomesh — cutting the core's PLC into closed pieces by planes (see PlaneCuts.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/PlaneCuts.h"

#include "common/Release.h"
#include "surface/AabbTree.h"
#include "surface/SelfIntersection.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstring>
#include <cmath>
#include <deque>
#include <unordered_map>
#include <unordered_set>

namespace eiko {
namespace {

struct VertexInfo {
    std::int32_t id = -1; ///< point id; −1 not yet set
};
struct FaceInfo {
    int nesting = -1; ///< constrained edges crossed from the outside; odd = inside the domain
};
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag>;

constexpr const char* kCoincident = "two loop points project to one";

/// The points one cut reads and the cap points it adds: the pieces' points so far (shared, read-only
/// while the cuts of one bisection level run in parallel) and the cut's own, numbered after them.
class CutPoints {
public:
    explicit CutPoints(const std::vector<Vec3>& base) : base_(base), n0_(base.size()) {}
    const Vec3& operator[](std::size_t g) const { return g < n0_ ? base_[g] : added[g - n0_]; }
    Vec3& addedAt(std::size_t g) { return added[g - n0_]; }
    std::size_t size() const { return n0_ + added.size(); }
    void push_back(const Vec3& x) { added.push_back(x); }
    void resize(std::size_t n) { added.resize(n - n0_); }
    std::vector<Vec3> added;
    std::vector<double> addedSize; ///< the graded size h at each added point

private:
    const std::vector<Vec3>& base_;
    std::size_t n0_;
};

/// trianglesIntersect (surface/SelfIntersection.h) on CutPoints.
bool trianglesIntersect(const CutPoints& P, const Tri& t, const Tri& u)
{
    return eiko::trianglesIntersect({&P[t[0]], &P[t[1]], &P[t[2]]}, {&P[u[0]], &P[u[1]], &P[u[2]]}, t, u);
}

inline std::uint64_t edgeKey(std::int32_t a, std::int32_t b)
{
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

/// Nesting levels of the CDT's faces by flooding across unconstrained edges (CGAL's polygon-with-holes
/// example): the unbounded face is 0, each constrained edge crossed adds one.
void markNesting(CDT& cdt)
{
    for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
    std::deque<CDT::Edge> border;
    auto flood = [&](CDT::Face_handle start, int level) {
        if (start->info().nesting != -1) return;
        std::deque<CDT::Face_handle> queue{start};
        while (!queue.empty()) {
            CDT::Face_handle f = queue.front();
            queue.pop_front();
            if (f->info().nesting != -1) continue;
            f->info().nesting = level;
            for (int i = 0; i < 3; ++i) {
                CDT::Face_handle n = f->neighbor(i);
                if (n->info().nesting != -1) continue;
                if (cdt.is_constrained(CDT::Edge(f, i))) border.emplace_back(f, i);
                else queue.push_back(n);
            }
        }
    };
    flood(cdt.infinite_face(), 0);
    while (!border.empty()) {
        const CDT::Edge e = border.front();
        border.pop_front();
        CDT::Face_handle n = e.first->neighbor(e.second);
        if (n->info().nesting == -1) flood(n, e.first->info().nesting + 1);
    }
}

/// The cap closing `loop` (directed as in the left triangles of S) at x[a] = c, facing +a. nullptr: its
/// triangles in capTris, its interior points added to P. Else why not, P unchanged, and
/// `flip` the straddling (straddles[f]) triangles of S it crossed, round which the loop may go instead.
const char* buildCap(CutPoints& P, const std::vector<Tri>& S,
                     const std::vector<std::array<std::int32_t, 2>>& loop, const std::vector<char>& straddles, int a,
                     double c, const GradedSizeField& field, std::vector<Tri>& capTris, std::vector<std::int32_t>& flip,
                     bool sheared)
{
    const int u = (a + 1) % 3, v = (a + 2) % 3; // (u, v, a) right-handed: counter-clockwise in (u, v) faces +a
    // The projection: along the axis, or (sheared) along w = e_a - s e_u - t e_v, which separates loop
    // points one above the other (a wall of axis-parallel edges, as CAD boxes and homer's feet have) and
    // leaves the points on the plane where they are.
    const double shearU = sheared ? 0.0123 : 0.0, shearV = sheared ? 0.0077 : 0.0;
    auto pu = [&](std::int32_t g) { return P[g][u] + shearU * (P[g][a] - c); };
    auto pv = [&](std::int32_t g) { return P[g][v] + shearV * (P[g][a] - c); };
    Vec3 w = Vec3::Zero();
    w[a] = 1, w[u] = -shearU, w[v] = -shearV;
    // --- the cap: CDT of the projected loops and quadtree points ------------------------------------
    double lu = 1e300, lv = 1e300, hu = -1e300, hv = -1e300, longest = 0;
    for (const auto& e : loop) {
        for (const std::int32_t g : e) {
            lu = std::min(lu, pu(g)), hu = std::max(hu, pu(g));
            lv = std::min(lv, pv(g)), hv = std::max(hv, pv(g));
        }
        longest = std::max(longest, std::hypot(pu(e[0]) - pu(e[1]), pv(e[0]) - pv(e[1])));
    }

    // Interior points: quadtree leaf centres at h, clear of the PLC's points by 0.7 h (as the seeds)
    // and of the loop edges by 0.5 h (a grid of the edges, cells of the longest one).
    const double cell = std::max(longest, 1e-12 * std::max(hu - lu, hv - lv));
    std::unordered_map<std::uint64_t, std::vector<std::int32_t>> grid;
    auto cellOf = [&](double x, double lo) { return static_cast<std::int32_t>(std::floor((x - lo) / cell)); };
    for (std::size_t k = 0; k < loop.size(); ++k) {
        const double pu0 = pu(loop[k][0]), pu1 = pu(loop[k][1]), pv0 = pv(loop[k][0]), pv1 = pv(loop[k][1]);
        for (std::int32_t i = cellOf(std::min(pu0, pu1), lu); i <= cellOf(std::max(pu0, pu1), lu); ++i)
            for (std::int32_t j = cellOf(std::min(pv0, pv1), lv); j <= cellOf(std::max(pv0, pv1), lv); ++j)
                grid[edgeKey(i, j)].push_back(static_cast<std::int32_t>(k));
    }
    auto clearOfLoop = [&](double x, double y, double d) {
        const std::int32_t r = static_cast<std::int32_t>(std::ceil(std::min(d, 1.5 * cell) / cell)) + 1;
        const std::int32_t ci = cellOf(x, lu), cj = cellOf(y, lv);
        for (std::int32_t i = ci - r; i <= ci + r; ++i)
            for (std::int32_t j = cj - r; j <= cj + r; ++j) {
                auto it = grid.find(edgeKey(i, j));
                if (it == grid.end()) continue;
                for (const std::int32_t k : it->second) {
                    const double p0 = pu(loop[k][0]), p1 = pv(loop[k][0]);
                    const double ex = pu(loop[k][1]) - p0, ey = pv(loop[k][1]) - p1, l2 = ex * ex + ey * ey;
                    const double f = l2 > 0 ? std::clamp(((x - p0) * ex + (y - p1) * ey) / l2, 0.0, 1.0) : 0.0;
                    if (std::hypot(x - p0 - f * ex, y - p1 - f * ey) < d) return false;
                }
            }
        return true;
    };
    // The interior points go to P[firstNew ..] while the cap is tried; the unused ones leave at the end.
    const std::size_t firstNew = P.size();
    capTris.clear();
    flip.clear();
    auto refuse = [&](const char* why) {
        P.resize(firstNew);
        return why;
    };
    std::vector<double> innerSize;
    {
        const double side = std::max(hu - lu, hv - lv);
        struct Cell {
            double x, y, s;
            int depth;
        };
        std::vector<Cell> stack{{lu, lv, side, 0}};
        while (!stack.empty()) {
            const Cell q = stack.back();
            stack.pop_back();
            Vec3 x;
            x[a] = c, x[u] = q.x + 0.5 * q.s, x[v] = q.y + 0.5 * q.s;
            const double h = field(x);
            if (q.s > h && q.depth < 24) {
                const double s = 0.5 * q.s;
                for (int i = 0; i < 4; ++i) stack.push_back({q.x + (i & 1) * s, q.y + (i >> 1) * s, s, q.depth + 1});
                continue;
            }
            if (field.nearestSource(x) < 0.7 * h || !clearOfLoop(x[u], x[v], 0.5 * h)) continue;
            P.push_back(x);
            innerSize.push_back(h);
        }
    }
    // Interior points next to a fold or a crossing (where the lifted loop points tilt the cap's
    // triangles into the surface) are dropped and the cap triangulated again, a few times.
    std::vector<char> dropped(innerSize.size(), 0);
    for (int attempt = 0;; ++attempt) {
        if (attempt == 6) return refuse("the cap crosses the surface (after dropping the points next to it)");
        CDT cdt;
        std::unordered_map<std::int32_t, CDT::Vertex_handle> handle;
        try {
            for (const auto& e : loop)
                for (const std::int32_t g : e) {
                    if (handle.count(g)) continue;
                    CDT::Vertex_handle h = cdt.insert(K::Point_2(pu(g), pv(g)));
                    if (h->info().id != -1 && h->info().id != g) return refuse(kCoincident);
                    h->info().id = g;
                    handle.emplace(g, h);
                }
            for (const auto& e : loop) cdt.insert_constraint(handle[e[0]], handle[e[1]]);
        } catch (...) {
            return refuse("loop edges cross in projection");
        }
        try {
            for (std::size_t k = 0; k < innerSize.size(); ++k) {
                if (dropped[k]) continue;
                const auto g = static_cast<std::int32_t>(firstNew + k);
                CDT::Vertex_handle h = cdt.insert(K::Point_2(P[g][u], P[g][v]));
                if (h->info().id == -1) h->info().id = g;
            }
        } catch (...) {
            return refuse("a cap point on a loop edge");
        }
        // Every loop edge must still be an edge (no point landed on it) with the domain on one side only.
        markNesting(cdt);
        for (const auto& e : loop) {
            CDT::Face_handle f;
            int i = 0;
            if (!cdt.is_edge(handle[e[0]], handle[e[1]], f, i)) return refuse("a loop edge split");
            const CDT::Face_handle g = f->neighbor(i);
            if ((f->info().nesting % 2 == 1) == (g->info().nesting % 2 == 1))
                return refuse("the domain on both sides of a loop edge");
        }
        capTris.clear();
        bool bad = false, fixable = true;
        auto blame = [&](const Tri& t) { // drop the cap triangle's interior points
            bool any = false;
            for (const std::int32_t g : t)
                if (static_cast<std::size_t>(g) >= firstNew) dropped[g - firstNew] = 1, any = true;
            bad = true;
            fixable &= any;
        };
        for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) {
            if (f->info().nesting % 2 != 1) continue;
            const Tri t{f->vertex(0)->info().id, f->vertex(1)->info().id, f->vertex(2)->info().id};
            const Vec3 n = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
            // Folded (or on edge) once the loop points are lifted; steep is fine: the exact crossing
            // tests below decide, and refineAroundInterfaces re-refines bad tets next to the cap.
            if (!(n.dot(w) > 1e-3 * n.norm() * w.norm())) blame(t);
            capTris.push_back(t);
        }
        if (bad) {
            if (!fixable) return refuse("a cap triangle folds");
            continue;
        }
        // The loop edges' orientation: the cap (facing +a, out of the left side) must run each one
        // against the left triangle; a cap running along it means the loop winds the other way.
        {
            std::unordered_set<std::uint64_t> capEdge;
            for (const Tri& t : capTris)
                for (int k = 0; k < 3; ++k) capEdge.insert(edgeKey(t[k], t[(k + 1) % 3]));
            for (const auto& e : loop)
                if (!capEdge.count(edgeKey(e[1], e[0]))) return refuse("a loop winds against the cap");
        }
        // The cap must not cross the piece's surface nor itself (exact tests; shared points are not
        // crossings).
        std::vector<AabbBox> box(capTris.size());
        double alo = 1e300, ahi = -1e300;
        for (std::size_t t = 0; t < capTris.size(); ++t) {
            box[t] = {P[capTris[t][0]], P[capTris[t][0]]};
            for (int k = 1; k < 3; ++k)
                box[t].lo = box[t].lo.cwiseMin(P[capTris[t][k]]), box[t].hi = box[t].hi.cwiseMax(P[capTris[t][k]]);
            alo = std::min(alo, box[t].lo[a]), ahi = std::max(ahi, box[t].hi[a]);
        }
        const AabbTree tree(box);
        auto crossings = [&](const Tri& s, std::int64_t self) {
            AabbBox b{P[s[0]], P[s[0]]};
            for (int k = 1; k < 3; ++k) b.lo = b.lo.cwiseMin(P[s[k]]), b.hi = b.hi.cwiseMax(P[s[k]]);
            if (b.hi[a] < alo || b.lo[a] > ahi) return;
            tree.anyOverlapping(b, [&](std::int32_t t) {
                if (t != self && trianglesIntersect(P, s, capTris[t])) {
                    blame(capTris[t]);
                    if (self >= 0) blame(s);
                }
                return false;
            });
        };
        for (std::size_t f = 0; f < S.size(); ++f) {
            const bool before = bad;
            bad = false;
            crossings(S[f], -1);
            if (bad && straddles[f]) flip.push_back(static_cast<std::int32_t>(f));
            bad |= before;
        }
        if (!flip.empty()) return refuse("the cap crosses the surface");
        for (std::size_t t = 0; t < capTris.size(); ++t) crossings(capTris[t], static_cast<std::int64_t>(t));
        if (!bad) break;
        if (!fixable) return refuse("the cap crosses the surface or itself next to the loop");
    }
    // Keep the interior points the cap uses, in order.
    {
        std::vector<std::int32_t> renum(innerSize.size(), -1);
        for (const Tri& t : capTris)
            for (const std::int32_t g : t)
                if (static_cast<std::size_t>(g) >= firstNew) renum[g - firstNew] = 0;
        std::size_t next = firstNew;
        for (std::size_t k = 0; k < innerSize.size(); ++k) {
            if (renum[k] < 0) continue;
            renum[k] = static_cast<std::int32_t>(next);
            P.addedAt(next) = P[firstNew + k];
            P.addedSize.push_back(innerSize[k]);
            ++next;
        }
        P.resize(next);
        for (Tri& t : capTris)
            for (std::int32_t& g : t)
                if (static_cast<std::size_t>(g) >= firstNew) g = renum[g - firstNew];
    }

    return nullptr;
}

/// One cut of the closed piece `S` at x[a] = c into `left` and `right` (each closed, facing out of
/// itself), the cap's new points added to `P`. nullptr, or why the cap is refused (P unchanged).
const char* cutOnce(CutPoints& P, const std::vector<Tri>& S, int a, double c,
             const GradedSizeField& field, std::vector<Tri>& left, std::vector<Tri>& right, std::vector<Tri>& cap)
{
    auto centroidA = [&](const Tri& t) { return (P[t[0]][a] + P[t[1]][a] + P[t[2]][a]) / 3.0; };

    // Sides: each triangle by its centroid, then the ones that straddle x[a] = c join the side of two
    // or three of their neighbours (no islands or spikes for the cap to close); the loop edges lie
    // between a left triangle and a right one, and one of the two straddles.
    std::vector<char> isLeft(S.size());
    std::vector<std::int32_t> straddle;
    std::unordered_map<std::uint64_t, std::int32_t> straddleEdge; // directed edge -> 3 * straddle index + k
    for (std::size_t f = 0; f < S.size(); ++f) {
        const Tri& t = S[f];
        isLeft[f] = centroidA(t) < c;
        const double lo = std::min({P[t[0]][a], P[t[1]][a], P[t[2]][a]});
        const double hi = std::max({P[t[0]][a], P[t[1]][a], P[t[2]][a]});
        if (lo > c || hi < c) continue;
        for (int k = 0; k < 3; ++k)
            straddleEdge.emplace(edgeKey(t[k], t[(k + 1) % 3]), 3 * static_cast<std::int32_t>(straddle.size()) + k);
        straddle.push_back(static_cast<std::int32_t>(f));
    }
    if (straddle.empty()) return "no triangle crosses the plane";
    std::vector<std::array<std::int32_t, 3>> nb(straddle.size(), {-1, -1, -1});
    for (std::size_t g = 0; g < S.size(); ++g)
        for (int k = 0; k < 3; ++k) {
            auto it = straddleEdge.find(edgeKey(S[g][(k + 1) % 3], S[g][k]));
            if (it != straddleEdge.end()) nb[it->second / 3][it->second % 3] = static_cast<std::int32_t>(g);
        }
    for (int pass = 0; pass < 4; ++pass) {
        bool changed = false;
        for (std::size_t i = 0; i < straddle.size(); ++i) {
            int other = 0;
            for (const std::int32_t g : nb[i]) other += g >= 0 && isLeft[g] != isLeft[straddle[i]];
            if (other >= 2) isLeft[straddle[i]] ^= 1, changed = true;
        }
        if (!changed) break;
    }
    std::vector<char> straddles(S.size(), 0);
    for (const std::int32_t f : straddle) straddles[f] = 1;
    // A straddling triangle the cap crosses changes sides and the loop is drawn again: near-tangent
    // stretches, where the loop's zigzag folds over the cap in projection.
    std::vector<Tri> capTris;
    for (int redraw = 0;; ++redraw) {
        std::vector<std::array<std::int32_t, 2>> loop; // directed as in the left triangle
        std::vector<std::int32_t> along;
        std::unordered_set<std::uint64_t> seen;
        for (std::size_t i = 0; i < straddle.size(); ++i) {
            const Tri& t = S[straddle[i]];
            for (int k = 0; k < 3; ++k) {
                const std::int32_t g = nb[i][k];
                if (g < 0 || isLeft[g] == isLeft[straddle[i]]) continue;
                const std::int32_t p = t[k], q = t[(k + 1) % 3];
                const std::array<std::int32_t, 2> e = isLeft[straddle[i]] ? std::array<std::int32_t, 2>{p, q}
                                                                           : std::array<std::int32_t, 2>{q, p};
                if (!seen.insert(edgeKey(e[0], e[1])).second) continue;
                loop.push_back(e);
                // An edge along the axis projects to a point (a box's side split by the plane): its
                // straddling triangle goes over, which moves the loop off it.
                const Vec3 d = P[q] - P[p];
                if (std::hypot(d[(a + 1) % 3], d[(a + 2) % 3]) < 1e-6 * d.norm()) along.push_back(straddle[i]);
            }
        }
        if (loop.size() < 3) return "no loop";
        if (!along.empty() && redraw < 4) {
            for (const std::int32_t f : along) isLeft[f] ^= 1;
            continue;
        }
        std::vector<std::int32_t> flip;
        const char* why = buildCap(P, S, loop, straddles, a, c, field, capTris, flip, false);
        if (why && !std::strcmp(why, kCoincident)) why = buildCap(P, S, loop, straddles, a, c, field, capTris, flip, true);
        if (!why) break;
        if (flip.empty() || redraw == 8) return why;
        for (const std::int32_t f : flip) isLeft[f] ^= 1;
    }

    left.clear(), right.clear();
    for (std::size_t f = 0; f < S.size(); ++f) (isLeft[f] ? left : right).push_back(S[f]);
    for (const Tri& t : capTris) {
        left.push_back(t);
        right.push_back({t[0], t[2], t[1]});
    }
    cap = std::move(capTris);
    return nullptr;
}

} // namespace

std::int32_t PlcPieces::pieceOf(const Vec3& x, double clearance) const
{
    std::int32_t n = 0;
    while (!tree.empty() && tree[n].axis >= 0) {
        const double d = x[tree[n].axis] - tree[n].offset;
        if (std::abs(d) < clearance) return -1;
        n = d < 0 ? tree[n].left : tree[n].right;
    }
    return tree.empty() ? -1 : tree[n].piece;
}

namespace {

/// One piece's bisection: where it was cut (axis −1: no position passed) and its two halves, with ids
/// of the cap points it added numbered after the points it read.
struct Bisection {
    int axis = -1;
    double offset = 0;
    std::vector<Tri> left, right, cap;
    std::vector<Vec3> added;
    std::vector<double> addedSize;
    int refused = 0;
    std::map<std::string, int> refusals;
};

/// Cuts `S` (a closed piece of `parts` parts) in two: along the longest side of the piece's box, at the
/// quantile of the centroids that splits the parts in two; other quantiles nearby if the cap there is
/// refused, then the other two axes (a finer surface has more near-tangent stretches for a given plane:
/// homer at 10 M triangles refused all 13 positions of its first cut across the longest side).
Bisection bisect(const std::vector<Vec3>& points, const std::vector<Tri>& S, int parts, const GradedSizeField& field)
{
    Bisection out;
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Tri& t : S)
        for (const std::int32_t g : t) lo = lo.cwiseMin(points[g]), hi = hi.cwiseMax(points[g]);
    std::array<int, 3> axes{0, 1, 2};
    std::sort(axes.begin(), axes.end(), [&](int x, int y) { return hi[x] - lo[x] > hi[y] - lo[y]; });
    for (const int a : axes) {
        std::vector<double> cen(S.size());
        for (std::size_t f = 0; f < S.size(); ++f)
            cen[f] = (points[S[f][0]][a] + points[S[f][1]][a] + points[S[f][2]][a]) / 3.0;
        std::sort(cen.begin(), cen.end());
        std::vector<double> coord;
        coord.reserve(S.size());
        for (const Tri& t : S) coord.push_back(points[t[0]][a]);
        std::sort(coord.begin(), coord.end());
        coord.erase(std::unique(coord.begin(), coord.end()), coord.end());
        const double q0 = static_cast<double>(parts / 2) / parts;
        // Candidates near that quantile, those where the plane meets the surface most transversally
        // first: a cap fails where the surface runs nearly parallel to it (its loop folds over).
        std::vector<std::pair<std::size_t, double>> candidates; // (near-tangent straddling triangles, c)
        std::vector<double> tried;
        std::vector<std::pair<double, double>> tangentSpan; // x[a] range of each triangle facing along the axis
        for (const Tri& t : S) {
            const Vec3 &x = points[t[0]], &y = points[t[1]], &z = points[t[2]];
            const Vec3 n = (y - x).cross(z - x);
            if (std::abs(n[a]) > 0.9 * n.norm())
                tangentSpan.emplace_back(std::min({x[a], y[a], z[a]}), std::max({x[a], y[a], z[a]}));
        }
        for (int i = 0; i <= 12; ++i) {
            const double dq = (i % 2 ? 1 : -1) * 0.03 * ((i + 1) / 2);
            const double q = std::clamp(q0 + dq, 0.05, 0.95);
            const auto k = static_cast<std::size_t>(q * static_cast<double>(cen.size() - 1));
            // Through the surface point nearest that centroid: where the surface is a structured grid
            // of faces along the axis (a box), the loop then follows a grid line instead of zigzagging
            // across it (whose edges along the axis would project to points).
            const double t = cen[k];
            auto it = std::lower_bound(coord.begin(), coord.end(), t);
            double c = it == coord.end() ? coord.back() : *it;
            if (it != coord.begin() && std::abs(*std::prev(it) - t) < std::abs(c - t)) c = *std::prev(it);
            if (std::find(tried.begin(), tried.end(), c) != tried.end()) continue;
            tried.push_back(c);
            std::size_t tangent = 0;
            for (const auto& span : tangentSpan) tangent += span.first <= c && span.second >= c;
            candidates.emplace_back(tangent, c);
        }
        std::stable_sort(candidates.begin(), candidates.end(),
                         [](const auto& x, const auto& y) { return x.first < y.first; });
        for (const auto& cand : candidates) {
            CutPoints P(points);
            if (const char* why = cutOnce(P, S, a, cand.second, field, out.left, out.right, out.cap)) {
                ++out.refused;
                ++out.refusals[why];
                continue;
            }
            out.axis = a;
            out.offset = cand.second;
            out.added = std::move(P.added);
            out.addedSize = std::move(P.addedSize);
            return out;
        }
    }
    return out;
}

} // namespace

PlcPieces cutPlc(const std::vector<Vec3>& pts, const std::vector<Tri>& tris, int parts, const GradedSizeField& field)
{
    PlcPieces out;
    out.points = pts;
    struct Job {
        std::vector<Tri> S;
        int parts;
        std::int32_t node;
    };
    auto cuttable = [](const Job& job) { return job.parts > 1 && job.S.size() >= 8; };
    out.tree.emplace_back();
    std::vector<Job> level;
    level.push_back({tris, std::max(1, parts), 0});
    // Level by level: the pieces of one level are cut in parallel (each reads the points so far and keeps
    // its cap points to itself), then merged in order, so the result does not depend on the threads.
    while (!level.empty()) {
        std::vector<Bisection> cut(level.size());
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, level.size(), 1), [&](const tbb::blocked_range<std::size_t>& r) {
            for (std::size_t i = r.begin(); i < r.end(); ++i)
                if (cuttable(level[i])) {
                    cut[i] = bisect(out.points, level[i].S, level[i].parts, field);
                    if (cut[i].axis >= 0) release(level[i].S); // free before the next level's lists grow
                }
        });
        const std::size_t n0 = out.points.size();
        std::vector<Job> next;
        for (std::size_t i = 0; i < level.size(); ++i) {
            Job& job = level[i];
            Bisection& b = cut[i];
            out.refusedCuts += b.refused;
            for (const auto& [why, n] : b.refusals) out.refusals[why] += n;
            if (b.axis < 0) {
                out.uncut += cuttable(job); // tried, no position passed
                out.tree[job.node].piece = static_cast<std::int32_t>(out.tris.size());
                out.tris.push_back(std::move(job.S));
                continue;
            }
            const auto shift = static_cast<std::int32_t>(out.points.size() - n0);
            for (std::vector<Tri>* list : {&b.left, &b.right, &b.cap})
                for (Tri& t : *list)
                    for (std::int32_t& g : t)
                        if (static_cast<std::size_t>(g) >= n0) g += shift;
            out.points.insert(out.points.end(), b.added.begin(), b.added.end());
            out.capSize.insert(out.capSize.end(), b.addedSize.begin(), b.addedSize.end());
            out.caps.insert(out.caps.end(), b.cap.begin(), b.cap.end());
            const double nl = static_cast<double>(b.left.size()), nr = static_cast<double>(b.right.size());
            const int lp = std::clamp(static_cast<int>(std::lround(job.parts * nl / (nl + nr))), 1, job.parts - 1);
            const auto l = static_cast<std::int32_t>(out.tree.size());
            out.tree.emplace_back();
            out.tree.emplace_back();
            out.tree[job.node].axis = b.axis;
            out.tree[job.node].offset = b.offset;
            out.tree[job.node].left = l;
            out.tree[job.node].right = l + 1;
            next.push_back({std::move(b.left), lp, l});
            next.push_back({std::move(b.right), job.parts - lp, l + 1});
            b = Bisection{};
        }
        level = std::move(next);
    }
    return out;
}

} // namespace eiko
