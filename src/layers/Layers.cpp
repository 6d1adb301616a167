// eikomesh — the layers stage: eikonal normals, RK4 marching, thickness limiting, stitching.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Wang & Murgie, IMR 2006, §3 steps 2–4 (normals n = ∇φ/|∇φ| from the trilinear gradient, marching
// x_t = F n with F = 1, prisms stitched layer by layer). Beyond the paper (which stops at 3 layers
// to avoid the zero-volume prisms of its Fig. 11): paths that meet a medial axis are detected
// (the path turns, or |∇φ| drops below 1 after having been 1), the local total thickness is
// limited, smoothed over the surface (Lipschitz rule: maxThicknessRatio / maxThicknessSlope), and the stack is
// shrunk where a prism corner is invalid or the core surface self-intersects, until it is valid.
#include "layers/Layers.h"

#include "common/Error.h"
#include "common/Log.h"
#include "quality/CellGeometry.h"
#include "surface/ClosestPoints.h"
#include "surface/SelfIntersection.h"
#include "surface/ThinGaps.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <queue>
#include <set>
#include <sstream>

namespace eiko {

namespace {

using Face = Surface::Face;
constexpr double kInf = std::numeric_limits<double>::infinity();
/// Least distance between facing parts of the core surface, × their longest edge (aspect ratio ≲ 200; also
/// at most a quarter of the walls' distance there).
constexpr double kCoreClearance = 0.005;

/// The surface's adjacency as the layers need it.
struct Topology {
    std::vector<std::vector<std::int32_t>> nodeFaces; ///< faces around each point
    std::vector<char> faceLayered;                    ///< face grows layers
    std::vector<char> faceWall;                       ///< face not on a --no-layers patch (coverage counts it)
    std::vector<std::int32_t> wallId;                 ///< point -> wall index, -1 when no layers
    std::vector<std::int32_t> wallNodes;              ///< wall index -> point
    std::vector<char> rim;                            ///< point on a layered and a no-layer face
    std::vector<std::vector<std::int32_t>> wallNbr;   ///< wall index -> neighbouring wall indices
    std::vector<std::array<std::int32_t, 4>> faceAcross; ///< per face and edge (i, i+1): other face
};

Topology buildTopology(const Surface& s, const std::vector<char>& patchNoLayers, const std::vector<char>& dropped)
{
    Topology t;
    const std::size_t np = s.numPoints(), nf = s.numFaces();
    t.nodeFaces.resize(np);
    t.faceLayered.resize(nf);
    t.faceWall.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) {
        const Face& q = s.faces[f];
        const int p = s.facePatch.size() > f ? s.facePatch[f] : 0;
        t.faceWall[f] = !(p >= 0 && std::size_t(p) < patchNoLayers.size() && patchNoLayers[p]);
        t.faceLayered[f] = t.faceWall[f] && !(f < dropped.size() && dropped[f]);
        for (int i = 0; i < Surface::arity(q); ++i) t.nodeFaces[q[i]].push_back(std::int32_t(f));
    }
    t.wallId.assign(np, -1);
    t.rim.assign(np, 0);
    for (std::size_t i = 0; i < np; ++i) {
        bool lay = false, no = false;
        for (auto f : t.nodeFaces[i]) (t.faceLayered[f] ? lay : no) = true;
        if (lay) {
            t.wallId[i] = std::int32_t(t.wallNodes.size());
            t.wallNodes.push_back(std::int32_t(i));
        }
        t.rim[i] = lay && no;
    }
    // edges -> faces
    std::map<std::pair<std::int32_t, std::int32_t>, std::vector<std::int32_t>> edges;
    for (std::size_t f = 0; f < nf; ++f) {
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        for (int i = 0; i < m; ++i) {
            std::int32_t a = q[i], b = q[(i + 1) % m];
            edges[{std::min(a, b), std::max(a, b)}].push_back(std::int32_t(f));
        }
    }
    t.faceAcross.assign(nf, {-1, -1, -1, -1});
    t.wallNbr.resize(t.wallNodes.size());
    for (std::size_t f = 0; f < nf; ++f) {
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        for (int i = 0; i < m; ++i) {
            std::int32_t a = q[i], b = q[(i + 1) % m];
            const auto& fs = edges[{std::min(a, b), std::max(a, b)}];
            for (auto g : fs)
                if (g != std::int32_t(f)) t.faceAcross[f][i] = g;
        }
    }
    for (const auto& [e, fs] : edges) {
        bool lay = false;
        for (auto f : fs) lay = lay || t.faceLayered[f];
        if (!lay) continue;
        const auto wa = t.wallId[e.first], wb = t.wallId[e.second];
        if (wa >= 0 && wb >= 0) {
            t.wallNbr[wa].push_back(wb);
            t.wallNbr[wb].push_back(wa);
        }
    }
    return t;
}

/// How one wall node moves.
struct Guide {
    Vec3 x0 = Vec3::Zero();
    Vec3 dir = Vec3::Zero();  ///< initial direction (and the whole path when straight)
    bool straight = false;    ///< field unusable at the node: a straight path along dir
    int slide = 0;            ///< rim node: 1 = stay in the plane ⟂ slideN, 2 = along the line slideN
    Vec3 slideN = Vec3::Zero();
    std::vector<std::int32_t> slidePatches; ///< no-layer patches the node must stay on
    double visibility = 1;    ///< max over unit n of min over its faces of N_f·n (≤ 0: no valid fan)
};

/// Marching velocity at x: ±∇φ/|∇φ| (sign = +1 outward / Out, −1 inward / In), restricted to the
/// no-layer patch's tangent plane (or line) for rim nodes. `prev` is used where ∇φ vanishes.
bool velocity(const FieldSampler& field, double sign, const Guide& g, const Vec3& x, const Vec3& prev,
              Vec3& v, double& gn)
{
    if (g.straight) {
        v = g.dir;
        gn = 1;
        return true;
    }
    double phi = 0;
    Vec3 grad;
    if (!field(x, phi, grad) || !grad.allFinite()) return false;
    gn = grad.norm();
    v = gn > 1e-12 ? Vec3(sign * grad / gn) : prev;
    if (g.slide == 1) v -= v.dot(g.slideN) * g.slideN;
    else if (g.slide == 2) v = v.dot(g.slideN) * g.slideN;
    const double l = v.norm();
    if (l < 1e-6) v = prev;
    else v /= l;
    return true;
}

/// RK4 march of one node along the velocity field, recording x at arc lengths targets[0..n) exactly
/// (each gap split into ≥ 2 equal steps no longer than hmax). Where the path turns by more than 35°
/// from its start direction it has met a crease of φ (the bisector of a sharp edge, a medial
/// axis): following φ further would merge it with its neighbours' paths (the paper's Fig. 11), so
/// it continues straight from there (the validity check decides whether that is far enough). With
/// `detect`, stops where |∇φ| falls below 0.6 after having reached 0.9 (facing walls' medial axis).
/// Returns the number of targets reached; sStop = arc length of the stop (kInf when all were
/// reached), bandExit = stopped because the field was not available.
int marchNode(const FieldSampler& field, double sign, const Guide& g, const double* targets, int n,
              double hmax, Vec3* out, bool detect, double& sStop, bool& bandExit)
{
    static const double kTurn = std::cos(35.0 * 3.14159265358979323846 / 180.0);
    sStop = kInf;
    bandExit = false;
    Vec3 x = g.x0, v;
    double gn = 0, s = 0;
    if (!velocity(field, sign, g, x, g.dir, v, gn)) {
        sStop = 0;
        bandExit = true;
        return 0;
    }
    if (g.straight || v.dot(g.dir) < 0.5) v = g.dir; // start along the validated node direction
    const Vec3 v0 = v;
    Guide frozen; // straight continuation after a turn
    const Guide* cur = &g;
    double gnMax = gn;
    for (int k = 0; k < n; ++k) {
        const double gap = targets[k] - s;
        const int m = std::max(2, static_cast<int>(std::ceil(gap / hmax)));
        const double h = gap / m;
        for (int i = 0; i < m; ++i) {
            Vec3 k2, k3, k4, vn;
            double g2, g3, g4, gnn;
            const Vec3 k1 = v;
            if (!velocity(field, sign, *cur, x + 0.5 * h * k1, k1, k2, g2) ||
                !velocity(field, sign, *cur, x + 0.5 * h * k2, k2, k3, g3) ||
                !velocity(field, sign, *cur, x + h * k3, k3, k4, g4)) {
                sStop = s;
                bandExit = true;
                return k;
            }
            const Vec3 xn = x + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            if (!velocity(field, sign, *cur, xn, k4, vn, gnn)) {
                sStop = s;
                bandExit = true;
                return k;
            }
            if (cur == &g && vn.dot(v0) < kTurn) {
                // the step crossed a crease: redo it straight along the direction before it
                frozen = g;
                frozen.straight = true;
                frozen.dir = v;
                cur = &frozen;
                x = x + h * v;
                gnn = 1;
            } else {
                x = xn;
                v = vn;
            }
            s = i + 1 == m ? targets[k] : s + h;
            if (detect && cur == &g) {
                gnMax = std::max(gnMax, gnn);
                if (gnMax >= 0.9 && gnn < 0.6) {
                    sStop = s;
                    return k;
                }
            }
        }
        out[k] = x;
    }
    return n;
}

/// A direction seen from every face around a node: maximises min_f N_f·n over unit n (the fluid-
/// side unit face normals N_f) by projected subgradient ascent from their angle-weighted mean.
Vec3 visibilityNormal(const std::vector<Vec3>& normals, const std::vector<double>& weights, double* minDot = nullptr)
{
    Vec3 n = Vec3::Zero();
    for (std::size_t i = 0; i < normals.size(); ++i) n += weights[i] * normals[i];
    if (n.norm() < 1e-12) n = normals.front();
    n.normalize();
    Vec3 best = n;
    double bestDot = -kInf;
    for (int it = 0; it < 400; ++it) {
        std::size_t worst = 0;
        double md = kInf;
        for (std::size_t i = 0; i < normals.size(); ++i)
            if (normals[i].dot(n) < md) md = normals[i].dot(n), worst = i;
        if (md > bestDot) bestDot = md, best = n;
        if (md >= 0.5) break;
        n = (n + (0.5 / (1.0 + 0.05 * it)) * normals[worst]).normalized();
    }
    if (minDot) *minDot = bestDot;
    return best;
}

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a 64-bit mix for hashing positions.
std::uint64_t splitMix64(std::uint64_t x)
{
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

/// Everything the limiter loop works on.
struct Work {
    const Surface& s;
    const FieldSampler& field;
    const LayerOptions& opt;
    Topology topo;
    std::vector<double> d; ///< requested distances
    double T = 0, sign = 1, hmax = 0;
    int N = 0, nW = 0, nP = 0;
    std::vector<Guide> guide;
    std::vector<double> alpha;     ///< per wall node: share of T
    std::vector<char> strict;      ///< per wall node: smoothed by the ratio alone (found invalid ≥ 3 times)
    std::vector<Vec3> pos;         ///< [k * nW + w], layer k+1
    std::vector<std::array<std::int32_t, 4>> cellOrder; ///< per face: nodes in cell order (base normal into fluid)
    std::vector<std::array<double, 4>> cornerSin;       ///< sin of the face angle at each cell-order corner
    std::vector<Vec3> points;      ///< input points, no-layer interior ones slid
    std::vector<Vec3> disp;        ///< per point: displacement of no-layer interior nodes
    std::vector<char> fixedNoLayer; ///< no-layer node on ≥ 2 no-layer patches (kept in place)
    std::vector<std::vector<std::int32_t>> noLayerNbr; ///< per point: neighbours along no-layer faces
    std::vector<std::int32_t> patchOfNode; ///< no-layer interior node -> its patch
    std::vector<char> collapsed;   ///< per wall node: the layers end here (α = 0, no layer points)
    std::vector<char> onQuad;      ///< per wall node: on a layered quad (never collapses)
    std::vector<double> nodeEdge;  ///< per wall node: longest edge of its wall faces
    std::vector<std::int32_t> liveIdx; ///< per wall node: index among the live (uncollapsed) ones
    int nLive = 0;
    int bandExits = 0, straightNodes = 0;
    // diagnostics of the last check (EIKO_LAYERS_DEBUG=1 logs them per round)
    mutable std::atomic<std::size_t> badCells{0}, badNoLayer{0}, coreHits{0}, coreNear{0}, midHits{0}, skewFaces{0};
    mutable double worstSkew = 0;
    mutable Vec3 firstBadCell = Vec3::Zero();
    /// per wall node, from the last check: the factor a bad node's thickness is cut by (0.5; milder
    /// where only a near contact marked it: what opens the clearance there, see checkStack)
    mutable std::vector<double> shrink;
    /// per point, a hash of its positions on every layer when the mid-layer surfaces last all passed the
    /// self-intersection test (checkStack); empty before
    mutable std::vector<std::uint64_t> midPassedHash;

    Work(const Surface& s_, const FieldSampler& f_, const LayerOptions& o_) : s(s_), field(f_), opt(o_) {}

    /// Point id of layer k+1 (k = 0..N-1) of live wall node w, valid after renumber().
    std::int32_t layerId(int k, int w) const { return nP + k * nLive + liveIdx[w]; }
    bool isCollapsed(std::int32_t p) const { const int w = topo.wallId[p]; return w >= 0 && collapsed[w]; }
    /// Point id of point p's node on layer k (0 = wall; collapsed nodes are their wall point).
    std::int32_t idAt(int k, std::int32_t p) const { return k == 0 || isCollapsed(p) ? p : layerId(k - 1, topo.wallId[p]); }
    void renumber()
    {
        liveIdx.assign(nW, -1);
        nLive = 0;
        for (int w = 0; w < nW; ++w)
            if (!collapsed[w]) liveIdx[w] = nLive++;
    }
    /// Ends the layers at wall node w (all its layer positions on the wall). False on quads.
    bool collapse(int w)
    {
        if (onQuad[w]) return false;
        collapsed[w] = 1;
        alpha[w] = 0;
        for (int k = 0; k < N; ++k) pos[std::size_t(k) * nW + w] = guide[w].x0;
        return true;
    }
    const Vec3& at(int k, std::int32_t p) const ///< position of point p's node on layer k (0 = wall)
    {
        if (k == 0 || topo.wallId[p] < 0) return points[p];
        return pos[std::size_t(k - 1) * nW + topo.wallId[p]];
    }
};

/// The layer cell over wall face f between layers k-1 and k (k = 1..N), node i = (level[i], pt[i]).
/// Collapsed nodes merge their lateral edge: the wedge becomes a pyramid (one collapsed node: apex
/// on the wall, base = the opposite side quad), a tetrahedron (two) or nothing (three); orientation
/// as HybridMesh.h (the base's right-hand normal into the cell). sinIdx[c] = the base corner whose
/// face angle bounds corner c's quality (cellCorners order), −1 = positive Jacobian only (corners at
/// a collapsed node, whose lateral edge is the layer height: as thin as the cell, valid if > 0).
struct LayerCell {
    CellType type = CellType::Wedge;
    int n = 0; ///< node count, 0 = no cell
    std::array<int, 8> level{};
    std::array<std::int32_t, 8> pt{};
    std::array<signed char, 8> sinIdx{};
};

LayerCell layerCell(const Work& W, std::size_t f, int k)
{
    LayerCell c;
    const int m = Surface::arity(W.s.faces[f]);
    const auto& co = W.cellOrder[f];
    auto put = [&](int lv, std::int32_t p) {
        c.level[c.n] = lv;
        c.pt[c.n] = p;
        ++c.n;
    };
    int nz = 0, iz = -1, il = -1;
    for (int i = 0; i < m; ++i) {
        if (W.isCollapsed(co[i])) ++nz, iz = i;
        else il = i;
    }
    if (nz == 0) {
        for (int i = 0; i < m; ++i) put(k - 1, co[i]);
        for (int i = 0; i < m; ++i) put(k, co[i]);
        c.type = m == 3 ? CellType::Wedge : CellType::Hex;
        for (int i = 0; i < 2 * m; ++i) c.sinIdx[i] = static_cast<signed char>(i % m);
    } else if (m == 3 && nz == 1) {
        const int ib = (iz + 1) % 3, ic = (iz + 2) % 3;
        put(k - 1, co[ib]), put(k, co[ib]), put(k, co[ic]), put(k - 1, co[ic]), put(0, co[iz]);
        c.type = CellType::Pyramid;
        c.sinIdx = {static_cast<signed char>(ib), static_cast<signed char>(ib), static_cast<signed char>(ic),
                    static_cast<signed char>(ic), -1, -1, -1, -1};
    } else if (m == 3 && nz == 2) {
        put(0, co[(il + 1) % 3]), put(0, co[(il + 2) % 3]), put(k - 1, co[il]), put(k, co[il]);
        c.type = CellType::Tet;
        c.sinIdx = {-1, -1, static_cast<signed char>(il), static_cast<signed char>(il), -1, -1, -1, -1};
    } else if (m == 4) {
        throw std::logic_error("layers: a collapsed node on a quad face");
    }
    return c;
}

/// The side face of the layer-k cells along wall edge (a, c): (a, c) on layer k-1, then on layer k,
/// without the repeated nodes of collapsed ends. Returns the node count (2: no face).
int sideFace(const Work& W, int k, std::int32_t a, std::int32_t c, std::array<std::pair<int, std::int32_t>, 4>& out)
{
    int n = 0;
    out[n++] = {k - 1, a};
    out[n++] = {k - 1, c};
    if (!W.isCollapsed(c)) out[n++] = {k, c};
    if (!W.isCollapsed(a)) out[n++] = {k, a};
    return n;
}

/// Projects q onto the faces of `patch` near point `start` (local search over faces sharing nodes,
/// expanding while the faces are about as close as the best one).
Vec3 projectOntoPatch(const Work& W, const Vec3& q, std::int32_t start, std::int32_t patch)
{
    const Surface& s = W.s;
    std::vector<std::int32_t> stack, seen;
    for (auto f : W.topo.nodeFaces[start])
        if (s.facePatch[f] == patch && !W.topo.faceLayered[f]) stack.push_back(f);
    double best = kInf;
    Vec3 bp = q;
    while (!stack.empty() && seen.size() < 4000) {
        const std::int32_t f = stack.back();
        stack.pop_back();
        if (std::find(seen.begin(), seen.end(), f) != seen.end()) continue;
        seen.push_back(f);
        const Face& fa = s.faces[f];
        const Vec3 &a = s.points[fa[0]], &b = s.points[fa[1]], &c = s.points[fa[2]];
        Vec3 cp = closestOnTriangle(q, a, b, c);
        if (Surface::isQuad(fa)) {
            const Vec3 c2 = closestOnTriangle(q, a, c, s.points[fa[3]]);
            if ((c2 - q).squaredNorm() < (cp - q).squaredNorm()) cp = c2;
        }
        const double dd = (cp - q).norm();
        if (dd < best) best = dd, bp = cp;
        if (dd <= 1.5 * best + 1e-300)
            for (int i = 0; i < Surface::arity(fa); ++i)
                for (auto g : W.topo.nodeFaces[fa[i]])
                    if (s.facePatch[g] == patch && !W.topo.faceLayered[g] &&
                        std::find(seen.begin(), seen.end(), g) == seen.end())
                        stack.push_back(g);
    }
    return bp;
}

/// Sets up every wall node's guide: the eikonal direction at the node (one per node, also where
/// patches meet), validated against the fluid-side normals of its faces; a straight path along a
/// visibility normal where the field is unusable; the sliding constraint on no-layer rims.
void setupGuides(Work& W)
{
    const Surface& s = W.s;
    W.guide.resize(W.nW);
    std::atomic<int> straight{0};
    tbb::parallel_for(0, W.nW, [&](int w) {
        const std::int32_t p = W.topo.wallNodes[w];
        Guide& g = W.guide[w];
        g.x0 = s.points[p];
        std::vector<Vec3> nrm, wts;
        std::vector<double> ang;
        std::map<std::int32_t, Vec3> patchN;
        for (auto f : W.topo.nodeFaces[p]) {
            const Vec3 a = s.faceAreaVector(f);
            if (!W.topo.faceLayered[f]) {
                auto it = patchN.emplace(s.facePatch[f], Vec3::Zero()).first;
                it->second += a;
                continue;
            }
            nrm.push_back(W.sign * a.normalized());
            // corner angle at p
            const Face& q = s.faces[f];
            const int m = Surface::arity(q);
            int i = 0;
            while (q[i] != p) ++i;
            const Vec3 e1 = s.points[q[(i + 1) % m]] - g.x0, e2 = s.points[q[(i + m - 1) % m]] - g.x0;
            ang.push_back(std::atan2(e1.cross(e2).norm(), e1.dot(e2)));
        }
        if (!patchN.empty()) {
            for (auto& [pp, v] : patchN) g.slidePatches.push_back(pp), v.normalize();
            if (patchN.size() == 1) {
                g.slide = 1;
                g.slideN = patchN.begin()->second;
            } else {
                auto it = patchN.begin();
                const Vec3 n1 = it->second, n2 = (++it)->second;
                const Vec3 l = n1.cross(n2);
                if (l.norm() > 1e-6) {
                    g.slide = 2;
                    g.slideN = l.normalized();
                } else {
                    g.slide = 1;
                    g.slideN = n1;
                }
            }
        }
        double visDot = 0;
        Vec3 vis = visibilityNormal(nrm, ang, &visDot);
        g.visibility = visDot;
        auto constrain = [&](Vec3 v) {
            if (g.slide == 1) v -= v.dot(g.slideN) * g.slideN;
            else if (g.slide == 2) v = (v.dot(g.slideN) >= 0 ? 1.0 : -1.0) * g.slideN;
            return v.norm() > 1e-9 ? Vec3(v.normalized()) : v;
        };
        vis = constrain(vis);
        double phi = 0;
        Vec3 grad;
        bool ok = W.field(g.x0, phi, grad) && grad.allFinite() && grad.norm() > 1e-12;
        Vec3 n = ok ? constrain(W.sign * grad.normalized()) : Vec3::Zero();
        double md = kInf;
        for (const Vec3& fn : nrm) md = std::min(md, fn.dot(n));
        // The field's direction is taken where its faces see it at least a quarter as well as they see their
        // visibility normal: next to a wall about a voxel thick the band mixes both sides, and its gradient
        // can run along the wall (a baffle 1.3 voxels thick in a duct: 81 degrees off the normal of a flat
        // face, prisms sheared to checkMesh aspect ratio 1762). layers_models --side both: thickness reached
        // 77.30 -> 77.82 % on average, full-thickness faces 52.9 -> 53.3 % (at half as well: 77.08 %).
        if (!ok || n.norm() < 0.5 || md < std::max(0.03, 0.25 * visDot)) {
            g.straight = true;
            g.dir = vis.norm() > 0.5 ? vis : Vec3(nrm.front());
            ++straight;
        } else {
            g.dir = n;
        }
    });
    W.straightNodes = straight;
}

/// Layer distances of a node whose total thickness is α T: α d_k, or with keepFirstHeight the same
/// first height d_1 and the growth ratio re-solved (bisection) so that the last one is α T — uniform
/// layers once α T < N d_1.
void nodeTargets(const Work& W, double alpha, double* out)
{
    const int N = W.N;
    const double h1 = W.d[0], t = alpha * W.T;
    if (alpha >= 1.0 || !W.opt.keepFirstHeight || N < 2) {
        for (int k = 0; k < N; ++k) out[k] = alpha * W.d[k];
        return;
    }
    if (t <= N * h1) {
        for (int k = 0; k < N; ++k) out[k] = t * (k + 1) / N;
        return;
    }
    auto sum = [&](double r) { // h1 (1 + r + ... + r^(N-1))
        double acc = 0, p = h1;
        for (int k = 0; k < N; ++k) acc += p, p *= r;
        return acc;
    };
    double lo = 1.0, hi = 2.0;
    while (sum(hi) < t && hi < 1e6) hi *= 2;
    for (int it = 0; it < 100 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (sum(mid) < t ? lo : hi) = mid;
    }
    double acc = 0, p = h1;
    for (int k = 0; k < N; ++k) acc += p, p *= lo, out[k] = acc;
    out[N - 1] = t;
}

/// Marches the wall nodes in `which` (all when empty) to their scaled targets α_w d_k. With detect,
/// lowers α where a path meets a medial axis (gapFraction · s) or leaves the band (0.95 · s).
/// Returns nodes that could not reach their targets (without detect).
std::vector<int> marchAll(Work& W, const std::vector<int>& which, bool detect)
{
    const int cnt = which.empty() ? W.nW : int(which.size());
    std::vector<char> failed(cnt, 0);
    std::atomic<int> exits{0};
    tbb::parallel_for(0, cnt, [&](int i) {
        const int w = which.empty() ? i : which[i];
        if (W.collapsed[w]) return; // positions stay on the wall
        std::vector<double> tg(W.N);
        std::vector<Vec3> out(W.N);
        nodeTargets(W, W.alpha[w], tg.data());
        double sStop;
        bool bandExit;
        const int got = marchNode(W.field, W.sign, W.guide[w], tg.data(), W.N, W.hmax, out.data(), detect,
                                  sStop, bandExit);
        if (got < W.N) {
            if (detect) {
                const double lim = (bandExit ? 0.95 : W.opt.gapFraction) * sStop / W.T;
                W.alpha[w] = std::max(std::min(W.alpha[w], lim), W.opt.minThicknessRatio);
                if (bandExit) ++exits;
                if (bandExit && std::getenv("EIKO_LAYERS_DEBUG"))
                    logInfo("band exit at s " + std::to_string(sStop) + " from " + formatPoint(W.guide[w].x0));
            }
            failed[i] = 1;
            return;
        }
        for (int k = 0; k < W.N; ++k) W.pos[std::size_t(k) * W.nW + w] = out[k];
    });
    W.bandExits += exits;
    std::vector<int> f;
    for (int i = 0; i < cnt; ++i)
        if (failed[i]) f.push_back(which.empty() ? i : which[i]);
    return f;
}

/// Limits α so that the total thickness t = α T is smooth over the surface: over every wall edge
/// (i, j), t_j ≤ max(r t_i, t_i + s |x_i − x_j|) (r = maxThicknessRatio, s = maxThicknessSlope).
/// The bound is monotone in t_i and ≥ t_i, so Dijkstra from the smallest α gives the largest α
/// below the current one that satisfies it. Returns the nodes it lowered (and marks them in changed).
std::vector<int> smoothRatio(Work& W, std::vector<char>& changed)
{
    const double r = std::max(1.0 + 1e-9, W.opt.maxThicknessRatio);
    const double sT = W.T > 0 ? std::max(0.0, W.opt.maxThicknessSlope) / W.T : 0.0; // slope in α per length
    using QE = std::pair<double, int>;
    std::priority_queue<QE, std::vector<QE>, std::greater<QE>> q;
    for (int w = 0; w < W.nW; ++w)
        if (W.alpha[w] < 1.0) q.push({W.alpha[w], w});
    while (!q.empty()) {
        auto [a, w] = q.top();
        q.pop();
        if (a > W.alpha[w]) continue;
        for (int nb : W.topo.wallNbr[w]) {
            // nodes found invalid repeatedly propagate by the ratio alone: their neighbours are
            // usually in the same collision (a thin trailing edge), shrinking them together converges
            const double l = W.strict[w] && !W.collapsed[w] ? 0.0 : (W.guide[nb].x0 - W.guide[w].x0).norm();
            const double lim = std::max(a * r, a + sT * l);
            if (W.alpha[nb] > lim * (1 + 1e-12)) {
                W.alpha[nb] = lim;
                changed[nb] = 1;
                q.push({W.alpha[nb], nb});
            }
        }
    }
    std::vector<int> out;
    for (int w = 0; w < W.nW; ++w)
        if (changed[w]) out.push_back(w);
    return out;
}

/// The thinnest of a node's layers at share alpha of T (nodeTargets' distances); t: scratch of N.
double thinnestLayer(const Work& W, double alpha, std::vector<double>& t)
{
    t.resize(std::size_t(W.N));
    nodeTargets(W, alpha, t.data());
    double thin = t[0];
    for (int k = 1; k < W.N; ++k) thin = std::min(thin, t[k] - t[k - 1]);
    return thin;
}

/// Collapses the limited nodes whose thinnest layer is below nodeEdge / collapseAspect (when the
/// unlimited first layer was not: see LayerOptions::collapseAspect), then re-smooths around them.
/// Returns the nodes to re-march (smoothRatio's list).
std::vector<int> smoothAndEnd(Work& W, std::vector<char>& changed)
{
    std::vector<int> redo = smoothRatio(W, changed);
    const double A = W.opt.collapseAspect;
    if (!(A > 0) || !(W.opt.collapseRatio > 0) || W.N == 0) return redo;
    std::vector<double> t;
    bool any = false;
    for (int w = 0; w < W.nW; ++w) {
        if (W.collapsed[w] || W.alpha[w] >= 1.0) continue;
        const double lim = W.nodeEdge[w] / A;
        if (W.d[0] < lim) continue; // thinner than that at full thickness: the user's choice
        if (thinnestLayer(W, W.alpha[w], t) < lim && W.collapse(w)) changed[w] = 1, any = true;
    }
    return any ? smoothRatio(W, changed) : redo;
}

/// Rim nodes: every layer position projected back onto its no-layer patch(es) (alternating
/// projections where two meet). No-layer interior nodes: harmonic (Gauss–Seidel, uniform weights)
/// interpolation of the rim's top-layer displacement, projected back onto their patch.
void slideNoLayerPatches(Work& W)
{
    if (W.N == 0) return;
    tbb::parallel_for(0, W.nW, [&](int w) {
        const Guide& g = W.guide[w];
        if (g.slidePatches.empty()) return;
        const std::int32_t p = W.topo.wallNodes[w];
        for (int k = 0; k < W.N; ++k) {
            Vec3& x = W.pos[std::size_t(k) * W.nW + w];
            const int rounds = g.slidePatches.size() > 1 ? 8 : 1;
            for (int r = 0; r < rounds; ++r)
                for (auto pp : g.slidePatches) x = projectOntoPatch(W, x, p, pp);
        }
    });
    // harmonic displacement of the no-layer interior
    const std::size_t np = W.s.numPoints();
    bool any = false;
    for (std::size_t i = 0; i < np; ++i) any = any || !W.noLayerNbr[i].empty();
    if (!any) return;
    auto dispOf = [&](std::int32_t i) -> Vec3 {
        const int w = W.topo.wallId[i];
        if (w >= 0) return W.pos[std::size_t(W.N - 1) * W.nW + w] - W.s.points[i];
        return W.disp[i];
    };
    const double tol = 1e-4 * W.T;
    for (int sweep = 0; sweep < 400; ++sweep) {
        double change = 0;
        for (std::size_t i = 0; i < np; ++i) {
            if (W.noLayerNbr[i].empty() || W.topo.wallId[i] >= 0 || W.fixedNoLayer[i]) continue;
            Vec3 acc = Vec3::Zero();
            for (auto j : W.noLayerNbr[i]) acc += dispOf(j);
            acc /= double(W.noLayerNbr[i].size());
            change = std::max(change, (acc - W.disp[i]).norm());
            W.disp[i] = acc;
        }
        if (change < tol) break;
    }
    tbb::parallel_for(std::size_t(0), np, [&](std::size_t i) {
        if (W.noLayerNbr[i].empty() || W.topo.wallId[i] >= 0 || W.fixedNoLayer[i]) return;
        W.points[i] = projectOntoPatch(W, W.s.points[i] + W.disp[i], std::int32_t(i), W.patchOfNode[i]);
    });
}

/// The core surface: top faces of the last layer (out of the fluid core) and the no-layer faces with
/// their rim nodes on the top layer. coreSrc[i] = source face of core face i.
struct CoreBuild {
    Surface core;
    std::vector<std::int32_t> pointId;
    std::vector<std::int32_t> src;
    std::vector<std::uint8_t> isBoundary;
};

CoreBuild buildCore(const Work& W)
{
    CoreBuild cb;
    const Surface& s = W.s;
    std::vector<std::int32_t> map(std::size_t(W.nP) + std::size_t(W.N) * W.nLive, -1);
    auto use = [&](std::int32_t gid, const Vec3& x) {
        if (map[gid] < 0) {
            map[gid] = std::int32_t(cb.core.points.size());
            cb.core.points.push_back(x);
            cb.pointId.push_back(gid);
        }
        return map[gid];
    };
    auto nodeOf = [&](std::int32_t p) -> std::int32_t {
        const int w = W.topo.wallId[p];
        if (W.N == 0 || w < 0 || W.collapsed[w]) return use(p, W.points[p]);
        return use(W.layerId(W.N - 1, w), W.pos[std::size_t(W.N - 1) * W.nW + w]);
    };
    cb.core.patchNames = s.patchNames;
    cb.core.source = s.source;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        Face out{-1, -1, -1, -1};
        // out of the fluid core: the input orientation for In, reversed for Out (for layered faces:
        // the reverse of the cell order, whose normal points away from the wall)
        for (int i = 0; i < m; ++i) {
            const int j = W.sign < 0 ? i : (m - i) % m;
            out[i] = nodeOf(q[j]);
        }
        cb.core.faces.push_back(out);
        cb.core.facePatch.push_back(s.facePatch[f]);
        cb.src.push_back(std::int32_t(f));
        bool ended = true; // every node collapsed: the wall face itself bounds the core
        for (int i = 0; i < m && ended; ++i) ended = W.N > 0 && W.isCollapsed(q[i]);
        cb.isBoundary.push_back(W.N == 0 || !W.topo.faceLayered[f] || ended ? 1 : 0);
    }
    return cb;
}

/// OpenFOAM face skewness (quality/CellGeometry.h, foamFaceSkewness) of every internal face of
/// the layer cells: the side quads between neighbouring columns of the same layer and the faces
/// between consecutive layers of a column. Flags in faceBad the base faces of both cells of a face
/// above lim; counts them in W.skewFaces and keeps the worst value in W.worstSkew. nodeBad (per
/// wall node, optional) gets the wall nodes whose collapse removes such a face: the edge's two for
/// a side face, the column's for a face between layers. pairs (optional) gets the base faces of
/// the two cells of each such face ({f, f} between layers), once per pair. With `rims`, also the side faces
/// the layer cells have on a no-layer patch (boundary faces; in nodeBad the rim edge's two nodes): their
/// skewness is about 2.5 |cot φ| for a wall meeting the patch at fluid-side angle φ, whatever the layers'
/// thickness (a square duct's corner left by an oblique end cut, φ = 154°: 5.06), so only ending the layers
/// there mends it.
/// OpenFOAM's centre (quality/CellGeometry.h, foamCellCentre) of every layer cell, at f · N + (k − 1) for
/// layer k over wall face f (zero where there is none).
std::vector<Vec3> layerCellCentres(const Work& W)
{
    const std::size_t nf = W.s.numFaces();
    const int N = W.N;
    std::vector<Vec3> cc(nf * std::size_t(N), Vec3::Zero());
    tbb::parallel_for(std::size_t(0), nf, [&](std::size_t f) {
        if (!W.topo.faceLayered[f]) return;
        for (int k = 1; k <= N; ++k) {
            const LayerCell c = layerCell(W, f, k);
            if (c.n == 0) return;
            cc[f * N + (k - 1)] = foamCellCentre(c.type, [&](int i) -> const Vec3& { return W.at(c.level[i], c.pt[i]); });
        }
    });
    return cc;
}

void markSkewFaces(const Work& W, std::vector<char>& faceBad, double lim, std::vector<char>* nodeBad = nullptr,
                   std::vector<std::array<std::int32_t, 2>>* pairs = nullptr, bool rims = false)
{
    const Surface& s = W.s;
    const std::size_t nf = s.numFaces();
    const int N = W.N;
    const std::vector<Vec3> cc = layerCellCentres(W);
    std::vector<char> skew(nf, 0);
    std::vector<std::uint8_t> edgeSkew(nodeBad ? nf : 0, 0); // bit e: side face on edge e, bit 4: between layers
    std::atomic<std::size_t> count{0};
    tbb::enumerable_thread_specific<double> worst(0.0);
    tbb::enumerable_thread_specific<std::vector<std::array<std::int32_t, 2>>> pairsLocal;
    tbb::parallel_for(std::size_t(0), nf, [&](std::size_t f) {
        if (!W.topo.faceLayered[f]) return;
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        double& wl = worst.local();
        bool ended = true;
        for (int i = 0; i < m && ended; ++i) ended = W.isCollapsed(q[i]);
        if (ended) return;
        {
            // The wall face under layer 1: its checkMesh skewness grows with how far the march leans the cell
            // off the face's normal (a wing's tip at a sharp trailing edge, inside: 4.06 under one prism).
            const double sk = foamBoundaryFaceSkewness(m, [&](int i) -> const Vec3& { return W.at(0, q[i]); }, cc[f * N]);
            wl = std::max(wl, sk);
            if (sk > lim) {
                skew[f] = 1, ++count;
                if (nodeBad) edgeSkew[f] |= 16;
                if (pairs) pairsLocal.local().push_back({std::int32_t(f), std::int32_t(f)});
            }
        }
        for (int k = 1; k < N; ++k) { // between layer k and k+1 of this column
            const double sk = foamFaceSkewness(m, [&](int i) -> const Vec3& { return W.at(k, q[i]); },
                                               cc[f * N + (k - 1)], cc[f * N + k]);
            wl = std::max(wl, sk);
            if (sk > lim) {
                skew[f] = 1, ++count;
                if (nodeBad) edgeSkew[f] |= 16;
                if (pairs) pairsLocal.local().push_back({std::int32_t(f), std::int32_t(f)});
            }
        }
        for (int e = 0; e < m; ++e) {
            const std::int32_t g = W.topo.faceAcross[f][e];
            if (rims && g >= 0 && !W.topo.faceLayered[g]) {
                for (int k = 1; k <= N; ++k) {
                    std::array<std::pair<int, std::int32_t>, 4> sf;
                    const int n = sideFace(W, k, q[e], q[(e + 1) % m], sf);
                    if (n < 3) break;
                    const double sk = foamBoundaryFaceSkewness(
                        n, [&](int i) -> const Vec3& { return W.at(sf[i].first, sf[i].second); }, cc[f * N + (k - 1)]);
                    wl = std::max(wl, sk);
                    if (sk > lim) {
                        skew[f] = 1, ++count;
                        if (nodeBad) edgeSkew[f] |= std::uint8_t(1u << e);
                    }
                }
                continue;
            }
            if (g < 0 || std::size_t(g) <= f || !W.topo.faceLayered[g]) continue; // each pair once
            const std::int32_t a = q[e], c = q[(e + 1) % m];
            for (int k = 1; k <= N; ++k) {
                std::array<std::pair<int, std::int32_t>, 4> sf;
                const int n = sideFace(W, k, a, c, sf);
                if (n < 3) break;
                auto pt = [&](int i) -> const Vec3& { return W.at(sf[i].first, sf[i].second); };
                const double sk = foamFaceSkewness(n, pt, cc[f * N + (k - 1)], cc[std::size_t(g) * N + (k - 1)]);
                wl = std::max(wl, sk);
                if (sk > lim) {
                    skew[f] = 1, skew[g] = 1, ++count;
                    if (nodeBad) edgeSkew[f] |= std::uint8_t(1u << e);
                    if (pairs) pairsLocal.local().push_back({std::int32_t(f), g});
                }
            }
        }
    });
    double w = 0;
    for (double x : worst) w = std::max(w, x);
    W.worstSkew = w;
    W.skewFaces = count.load();
    for (std::size_t f = 0; f < nf; ++f)
        if (skew[f]) faceBad[f] = 1;
    if (pairs) {
        pairs->clear();
        for (const auto& v : pairsLocal) pairs->insert(pairs->end(), v.begin(), v.end());
        std::sort(pairs->begin(), pairs->end());
        pairs->erase(std::unique(pairs->begin(), pairs->end()), pairs->end());
    }
    if (!nodeBad) return;
    for (std::size_t f = 0; f < nf; ++f) {
        if (!edgeSkew[f]) continue;
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        for (int e = 0; e < m; ++e)
            if (edgeSkew[f] & (16u | (1u << e))) {
                (*nodeBad)[W.topo.wallId[q[e]]] = 1;
                (*nodeBad)[W.topo.wallId[q[(e + 1) % m]]] = 1;
            }
    }
}

/// checkMesh -allGeometry's face tets (quality/CellGeometry.h, foamFaceTetsOk) on the side quads of the layer
/// cells, between columns and on no-layer patches: over a sliver wall triangle (joint.off's, 0.5 mm wide under
/// 4.5 mm of layers) the lateral edges lean apart and twist the quad past the sliver prism's close centre. The
/// defect scales with the thickness over the triangle's width, so thinning mends it. Marks in nodeBad the live
/// nodes of the narrower wall face under the two cells of each failing face; returns the number of such faces.
std::size_t markFaceTets(const Work& W, std::vector<char>& nodeBad)
{
    const Surface& s = W.s;
    const int N = W.N;
    const std::vector<Vec3> cc = layerCellCentres(W);
    tbb::enumerable_thread_specific<std::vector<std::size_t>> narrower; // per failing face, the narrower wall face
    auto width = [&](std::size_t f) { // ~ inradius: area over perimeter
        const Face& q = s.faces[f];
        double perimeter = 0;
        for (int i = 0; i < Surface::arity(q); ++i)
            perimeter += (s.points[q[(i + 1) % Surface::arity(q)]] - s.points[q[i]]).norm();
        return s.faceAreaVector(f).norm() / std::max(perimeter, 1e-300);
    };
    std::atomic<std::size_t> count{0};
    tbb::parallel_for(std::size_t(0), s.numFaces(), [&](std::size_t f) {
        if (!W.topo.faceLayered[f]) return;
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        for (int e = 0; e < m; ++e) {
            const std::int32_t g = W.topo.faceAcross[f][e];
            const bool rim = g >= 0 && !W.topo.faceLayered[g];
            if (!rim && (g < 0 || std::size_t(g) <= f)) continue; // each pair once
            for (int k = 1; k <= N; ++k) {
                std::array<std::pair<int, std::int32_t>, 4> sf;
                const int n = sideFace(W, k, q[e], q[(e + 1) % m], sf);
                if (n < 3) break;
                const Vec3& own = cc[f * N + (k - 1)];
                const Vec3* nei = rim ? nullptr : &cc[std::size_t(g) * N + (k - 1)];
                Vec3 fc, fa;
                auto fwd = [&](int i) -> const Vec3& { return W.at(sf[i].first, sf[i].second); };
                auto rev = [&](int i) -> const Vec3& { return fwd((n - i) % n); };
                foamFaceCentre(n, fwd, fc, fa);
                // the normal out of this column's cell (only a face already folded could fool this)
                const bool outward = fa.dot(nei ? Vec3(*nei - own) : Vec3(fc - own)) >= 0;
                if (outward ? foamFaceTetsOk(n, fwd, fc, own, nei) : foamFaceTetsOk(n, rev, fc, own, nei)) continue;
                narrower.local().push_back(rim || width(f) <= width(std::size_t(g)) ? f : std::size_t(g));
                ++count;
            }
        }
    });
    // all its nodes (the edge's two among them): thinning only those would tilt the sliver's top across its width
    for (const auto& faces : narrower)
        for (const std::size_t f : faces)
            for (int i = 0; i < Surface::arity(s.faces[f]); ++i) {
                const int w = W.topo.wallId[s.faces[f][i]];
                if (w >= 0 && !W.collapsed[w]) nodeBad[w] = 1;
            }
    return count.load();
}

/// Levels the thickness across skewed layer faces: checkMesh's skewness of a face between two columns
/// grows with how much thicker one cell is than the face between them (at a 90° concave edge the edge
/// node's path runs on the medial axis and stops early, while its neighbours a triangle away go on;
/// with layers as thick as the triangles the side face between the two prisms across the edge reaches
/// skewness 5). Thickness is the distance reached, |φ| at the node's top, not the share α of the
/// marched length: a node on a concave edge of fluid angle θ reaches only sin(θ/2) of its arc length
/// (0.71 at 90°), so equal α there still leaves the layer surface dipping into the edge, and the
/// skewness grows layer by layer (screw_gmsh outside, 10 layers: 2.5 at layer 1, 4.4 at layer 9). For
/// each skewed face in `pairs` (markSkewFaces), the live nodes of both cells that reach more than
/// kLevel x the least reached by a live one are thinned towards it (at most to kLevelCut of their
/// thickness per round). Thinning the thick side leaves the thin node alone: ending the layers there
/// instead (collapseSkewness) moves the step to the next node along the edge, round after round. With
/// `steps`, faces at a node whose layers end (the least is 0) get their live nodes thinned by kLevelCut
/// too: the last resort once ending more nodes is not allowed. Returns true when a node changed
/// (marked in `changed`).
bool levelSkewFaces(Work& W, const std::vector<std::array<std::int32_t, 2>>& pairs, bool steps, std::vector<char>& changed)
{
    constexpr double kLevel = 1.25, kLevelCut = 0.7;
    const Surface& s = W.s;
    std::vector<double> reached(W.nW, -1.0); // per wall node of a pair: distance reached, 0 where collapsed
    for (const auto& pr : pairs)
        for (const std::int32_t f : pr) {
            const Face& q = s.faces[std::size_t(f)];
            for (int i = 0; i < Surface::arity(q); ++i) {
                const int w = W.topo.wallId[q[i]];
                if (w < 0 || reached[w] >= 0) continue;
                double phi = 0;
                Vec3 grad;
                reached[w] = W.collapsed[w] ? 0.0
                             : W.field(W.at(W.N, q[i]), phi, grad) && std::isfinite(phi) ? std::abs(phi)
                                                                                          : W.alpha[w] * W.T;
            }
        }
    std::vector<double> target(W.nW, 2.0); // per wall node: the factor its α is cut by
    for (const auto& pr : pairs) {
        double hmin = std::numeric_limits<double>::infinity();
        for (const std::int32_t f : pr) {
            const Face& q = s.faces[std::size_t(f)];
            for (int i = 0; i < Surface::arity(q); ++i) {
                const int w = W.topo.wallId[q[i]];
                if (w >= 0) hmin = std::min(hmin, reached[w]);
            }
        }
        const bool step = !(hmin > 0);
        if (!std::isfinite(hmin) || (step && !steps)) continue;
        for (const std::int32_t f : pr) {
            const Face& q = s.faces[std::size_t(f)];
            for (int i = 0; i < Surface::arity(q); ++i) {
                const int w = W.topo.wallId[q[i]];
                if (w < 0 || W.collapsed[w] || (!step && reached[w] <= kLevel * hmin * (1 + 1e-9))) continue;
                target[w] = std::min(target[w], std::max(kLevel * hmin / reached[w], kLevelCut));
            }
        }
    }
    bool any = false;
    for (int w = 0; w < W.nW; ++w)
        if (target[w] < 1) W.alpha[w] *= target[w], changed[w] = 1, any = true;
    return any;
}

/// Per wall node, its neighbours across wall edges that are concave for the fluid (the fluid-side normals
/// of the two faces turn towards each other by more than 45°: a 90° inner edge of a box inside,
/// a fillet-less root outside).
std::vector<std::vector<int>> concaveEdgeChains(const Work& W)
{
    constexpr double kChainTurnCos = 0.7071; // 45°
    const Surface& s = W.s;
    std::vector<std::vector<int>> nbr(std::size_t(W.nW));
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        if (!W.topo.faceLayered[f]) continue;
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        const Vec3 nf = W.sign * s.faceAreaVector(f).normalized();
        for (int e = 0; e < m; ++e) {
            const std::int32_t g = W.topo.faceAcross[f][e];
            if (g < 0 || std::size_t(g) < f || !W.topo.faceLayered[g]) continue;
            const Vec3 ng = W.sign * s.faceAreaVector(std::size_t(g)).normalized();
            if (nf.dot(ng) >= kChainTurnCos) continue;
            if ((s.faceCentroid(std::size_t(g)) - s.faceCentroid(f)).dot(nf) <= 0) continue; // convex
            const int a = W.topo.wallId[q[e]], c = W.topo.wallId[q[(e + 1) % m]];
            if (a < 0 || c < 0) continue;
            nbr[std::size_t(a)].push_back(c);
            nbr[std::size_t(c)].push_back(a);
        }
    }
    return nbr;
}

/// Where the layers end, the pyramids and tetrahedra next to collapsed nodes are flatter than the
/// prisms (OpenFOAM aspect ratio ~ L / h against ~0.4 L / h): marks in nodeBad the live nodes of
/// those above `lim`, whose collapse removes them. Prisms are left alone (their flatness is h1's).
void markFlatEnds(const Work& W, double lim, std::vector<char>& nodeBad)
{
    const Surface& s = W.s;
    std::vector<char> flat(s.numFaces(), 0);
    tbb::parallel_for(std::size_t(0), s.numFaces(), [&](std::size_t f) {
        if (!W.topo.faceLayered[f]) return;
        for (int k = 1; k <= W.N; ++k) {
            const LayerCell c = layerCell(W, f, k);
            if (c.n == 0 || c.type == CellType::Wedge || c.type == CellType::Hex) return;
            if (foamCellAspectRatio(c.type, [&](int i) -> const Vec3& { return W.at(c.level[i], c.pt[i]); }) > lim) {
                flat[f] = 1;
                return;
            }
        }
    });
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (flat[f])
            for (int i = 0; i < Surface::arity(s.faces[f]); ++i) nodeBad[W.topo.wallId[s.faces[f][i]]] = 1;
}

/// Validity of the current stack. Marks in `bad` the wall nodes to shrink: those of cells with a
/// corner below the corner-quality bound (or a non-positive Jacobian), of no-layer faces that flip
/// or collapse, of core faces that intersect, and (midLayers) of intersecting faces within a layer.
/// Returns the number of offending items and the first one's location.
std::size_t checkStack(const Work& W, std::vector<char>& bad, bool midLayers, Vec3& where, int& wherePatch)
{
    const Surface& s = W.s;
    bad.assign(W.nW, 0);
    W.shrink.assign(W.nW, 1.0);
    W.badCells = 0, W.badNoLayer = 0, W.coreHits = 0, W.coreNear = 0, W.midHits = 0;
    std::atomic<std::size_t> nBad{0};
    std::atomic<long long> firstFace{-1};
    const double kq = W.opt.minCornerQuality;
    auto markFace = [&](std::size_t f) {
        const Face& q = s.faces[f];
        bool marked = false;
        for (int i = 0; i < Surface::arity(q); ++i) {
            const int w = W.topo.wallId[q[i]];
            if (w >= 0 && !W.collapsed[w]) bad[w] = 1, marked = true;
        }
        if (!marked && W.topo.faceLayered[f]) { // layers ended on the face: shrink the ring around it
            for (int i = 0; i < Surface::arity(q); ++i)
                for (auto g : W.topo.nodeFaces[q[i]])
                    for (int j = 0; j < Surface::arity(s.faces[g]); ++j) {
                        const int w = W.topo.wallId[s.faces[g][j]];
                        if (w >= 0 && !W.collapsed[w]) bad[w] = 1, marked = true;
                    }
        }
        if (!marked && !W.topo.faceLayered[f]) { // a no-layer face away from the rim: shrink that patch's rim
            for (int w = 0; w < W.nW; ++w)
                for (auto pp : W.guide[w].slidePatches)
                    if (pp == s.facePatch[f]) bad[w] = 1;
        }
        long long expected = -1;
        firstFace.compare_exchange_strong(expected, (long long)f);
        ++nBad;
    };
    // cells and no-layer faces, in parallel: each face flags only itself, nodes are marked after
    std::vector<char> faceBad(s.numFaces(), 0);
    tbb::parallel_for(std::size_t(0), s.numFaces(), [&](std::size_t f) {
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        if (!W.topo.faceLayered[f]) {
            // no-layer face in its moved state must keep its orientation and most of its area
            const Vec3 a0 = s.faceAreaVector(f);
            Vec3 a1;
            const Vec3 &p0 = W.at(W.N, q[0]), &p1 = W.at(W.N, q[1]), &p2 = W.at(W.N, q[2]);
            if (m == 3) a1 = 0.5 * (p1 - p0).cross(p2 - p0);
            else a1 = 0.5 * (p2 - p0).cross(W.at(W.N, q[3]) - p1);
            bool okf = a1.dot(a0) >= 0.02 * a0.squaredNorm();
            // and every corner keeps turning the same way
            for (int i = 0; i < m && okf; ++i) {
                const Vec3 &x = W.at(W.N, q[i]), &xn = W.at(W.N, q[(i + 1) % m]), &xp = W.at(W.N, q[(i + m - 1) % m]);
                okf = (xn - x).cross(xp - x).dot(a0) > 0;
            }
            if (!okf) ++W.badNoLayer, faceBad[f] = 1;
            return;
        }
        for (int k = 1; k <= W.N; ++k) {
            const LayerCell lc = layerCell(W, f, k);
            if (lc.n == 0) break;
            auto pt = [&](int i) -> const Vec3& { return W.at(lc.level[i], lc.pt[i]); };
            double det[8], sc[8];
            const int nc = cornerJacobians(lc.type, pt, det, sc);
            bool ok = true;
            for (int c = 0; c < nc && ok; ++c) {
                const int si = lc.sinIdx[c];
                ok = det[c] > 0 && (si < 0 || sc[c] >= kq * W.cornerSin[f][si]);
            }
            if (!ok) {
                if (W.badCells++ == 0) W.firstBadCell = s.faceCentroid(f);
                faceBad[f] = 1;
                return;
            }
        }
    });
    if (W.opt.maxSkewness > 0) {
        // skewness alone never shrinks a node below skewFloor: for thin cells it is scale-invariant
        std::vector<char> skewBad(s.numFaces(), 0);
        markSkewFaces(W, skewBad, W.opt.maxSkewness);
        for (std::size_t f = 0; f < s.numFaces(); ++f) {
            if (!skewBad[f] || faceBad[f]) continue;
            const Face& q = s.faces[f];
            bool shrinkable = false;
            for (int i = 0; i < Surface::arity(q); ++i)
                shrinkable = shrinkable || W.alpha[W.topo.wallId[q[i]]] > W.opt.skewFloor * (1 + 1e-9);
            faceBad[f] = shrinkable;
        }
    }
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (faceBad[f]) markFace(f);
    // core surface self-intersections
    auto checkSurface = [&](const Surface& surf, const std::vector<std::int32_t>& src, std::atomic<std::size_t>& hits,
                            const std::vector<char>& moved) {
        const SelfIntersections si = findSelfIntersections(surf, {}, {}, moved);
        hits += si.pairs.size();
        for (const auto& [a, b] : si.pairs) {
            markFace(std::size_t(src[a]));
            markFace(std::size_t(src[b]));
        }
    };
    if (W.N > 0) {
        const CoreBuild cb = buildCore(W);
        // Facing parts of the core surface closer than kCoreClearance x their longest edge (layer tops
        // about to meet across a thin gap) leave only needles for the core between them (TetGen adds no
        // point on them: aspect ratio ~ edge / gap): shrink the layers there too.
        std::vector<double> clearance(cb.core.numFaces());
        for (std::size_t f = 0; f < clearance.size(); ++f) clearance[f] = kCoreClearance * cb.core.faceLongestEdge(f);
        const SelfIntersections si = findSelfIntersections(cb.core, {}, clearance);
        W.coreHits += si.pairs.size();
        for (const auto& [a, b] : si.pairs) {
            markFace(std::size_t(cb.src[a]));
            markFace(std::size_t(cb.src[b]));
        }
        for (int w = 0; w < W.nW; ++w)
            if (bad[w]) W.shrink[w] = 0.5; // invalid cells, intersecting tops
        for (const auto& [a, b] : si.near) {
            const double top = faceDistance(cb.core, std::size_t(a), std::size_t(b));
            const double base = faceDistance(s, std::size_t(cb.src[a]), std::size_t(cb.src[b]));
            if (std::getenv("EIKO_LAYERS_DEBUG"))
                logInfo("near contact: core faces " + std::to_string(a) + ", " + std::to_string(b) + " at " +
                        formatPoint(cb.core.faceCentroid(std::size_t(a))) + ": tops " + std::to_string(top) + " apart, walls " +
                        std::to_string(base) + ", clearance " + std::to_string(std::max(clearance[a], clearance[b])));
            // The clearance is at most a quarter of the gap between the walls: the layers keep at least 3/8
            // of it on each side, and a narrow place of the surface itself (a bevel strip, a step) is not theirs
            // to open.
            const double need = std::min(std::max(clearance[a], clearance[b]), 0.25 * base);
            if (!(top < need)) continue;
            // Halving both sides for a gap a little short of the clearance gave up half the thickness
            // (and, through the neighbour bound, that of large triangles around: part1.stl inside, 10
            // layers, 85.8 -> 41.3 % reached): cut each side by what opens the clearance (the tops' gap
            // grows by the walls' distance less the layers' both thicknesses), with a margin.
            const double cut = std::clamp((base - 1.2 * need) / std::max(base - top, 1e-300), 0.5, 0.95);
            bool marked = false; // only nodes that still have layers to give
            for (const std::int32_t g : {cb.src[a], cb.src[b]}) {
                const Face& q = s.faces[std::size_t(g)];
                for (int i = 0; i < Surface::arity(q); ++i) {
                    const int w = W.topo.wallId[q[i]];
                    if (w >= 0 && !W.collapsed[w] && W.alpha[w] > W.opt.minThicknessRatio * (1 + 1e-9)) {
                        bad[w] = 1, marked = true;
                        W.shrink[w] = std::min(W.shrink[w], cut);
                    }
                }
            }
            if (!marked) continue;
            ++W.coreNear;
            long long expected = -1;
            firstFace.compare_exchange_strong(expected, (long long)cb.src[a]);
            ++nBad;
        }
    }
    if (midLayers && nBad == 0 && W.N > 1) {
        // Two faces neither of whose nodes moved since the mid-layer surfaces last all passed still do not
        // intersect: only pairs with a moved face are tested (the thinning rounds move few nodes, and each
        // round re-tested all N - 1 surfaces whole).
        std::vector<std::uint64_t> hash(s.numPoints());
        tbb::parallel_for(std::size_t(0), s.numPoints(), [&](std::size_t p) {
            std::uint64_t h = 0x9e3779b97f4a7c15ull;
            for (int k = 1; k <= W.N; ++k) {
                const Vec3& x = W.at(k, std::int32_t(p));
                for (int d = 0; d < 3; ++d) {
                    std::uint64_t b;
                    std::memcpy(&b, &x[d], sizeof b);
                    h = splitMix64(h ^ b);
                }
            }
            hash[p] = h;
        });
        const bool incremental = !W.midPassedHash.empty();
        std::vector<char> moved;
        std::vector<std::int32_t> src;
        bool anyMoved = !incremental;
        for (std::size_t f = 0; f < s.numFaces(); ++f) {
            if (!W.topo.faceLayered[f]) continue;
            src.push_back(std::int32_t(f));
            if (!incremental) continue;
            const Face& q = s.faces[f];
            bool m = false;
            for (int i = 0; i < Surface::arity(q) && !m; ++i) m = hash[q[i]] != W.midPassedHash[q[i]];
            moved.push_back(m);
            anyMoved = anyMoved || m;
        }
        for (int k = 1; k < W.N && anyMoved; ++k) {
            Surface ls;
            ls.points.reserve(s.numPoints());
            for (std::size_t p = 0; p < s.numPoints(); ++p) ls.points.push_back(W.at(k, std::int32_t(p)));
            ls.faces.reserve(src.size());
            for (const std::int32_t f : src) {
                ls.faces.push_back(s.faces[std::size_t(f)]);
                ls.facePatch.push_back(s.facePatch[std::size_t(f)]);
            }
            checkSurface(ls, src, W.midHits, moved);
            if (nBad) break;
        }
        if (nBad == 0) W.midPassedHash.swap(hash);
    }
    if (firstFace >= 0) {
        where = s.faceCentroid(std::size_t(firstFace.load()));
        wherePatch = s.facePatch[std::size_t(firstFace.load())];
    }
    return nBad;
}

/// Final assembly of the LayerStack from a valid state.
LayerStack assemble(const Work& W)
{
    const Surface& s = W.s;
    LayerStack st;
    st.numLayers = W.N;
    st.layerDistance = W.d;
    st.points = W.points;
    st.points.reserve(std::size_t(W.nP) + std::size_t(W.N) * W.nLive);
    for (int k = 0; k < W.N; ++k)
        for (int w = 0; w < W.nW; ++w)
            if (!W.collapsed[w]) st.points.push_back(W.pos[std::size_t(k) * W.nW + w]);
    st.cells.patchNames = s.patchNames;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        if (!W.topo.faceLayered[f] || W.N == 0) continue;
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        const auto& co = W.cellOrder[f];
        if (layerCell(W, f, 1).n == 0) continue; // layers ended on this face: it bounds the core
        for (int k = 1; k <= W.N; ++k) {
            const LayerCell lc = layerCell(W, f, k);
            std::int32_t nodes[8];
            for (int i = 0; i < lc.n; ++i) nodes[i] = W.idAt(lc.level[i], lc.pt[i]);
            st.cells.addCell(lc.type, nodes, Region(k), s.facePatch[f]);
        }
        // wall base face, out of the fluid = reverse of the cell order
        Face b{-1, -1, -1, -1};
        for (int i = 0; i < m; ++i) b[i] = co[(m - i) % m];
        st.boundaryFaces.push_back(b);
        st.boundaryPatch.push_back(s.facePatch[f]);
        // side quads on no-layer patches: cell-order edge (ci, cj) -> (ci_k-1, cj_k-1, cj_k, ci_k)
        for (int i = 0; i < m; ++i) {
            const std::int32_t a = co[i], c = co[(i + 1) % m];
            // which input edge is (a, c)?
            std::int32_t g = -1;
            for (int e = 0; e < m; ++e) {
                const std::int32_t u = q[e], v = q[(e + 1) % m];
                if ((u == a && v == c) || (u == c && v == a)) g = W.topo.faceAcross[f][e];
            }
            if (g < 0 || W.topo.faceLayered[g]) continue;
            for (int k = 1; k <= W.N; ++k) {
                std::array<std::pair<int, std::int32_t>, 4> sf;
                const int n = sideFace(W, k, a, c, sf);
                if (n < 3) break;
                Face bf{-1, -1, -1, -1};
                for (int i = 0; i < n; ++i) bf[i] = W.idAt(sf[i].first, sf[i].second);
                st.boundaryFaces.push_back(bf);
                st.boundaryPatch.push_back(s.facePatch[g]);
            }
        }
    }
    CoreBuild cb = buildCore(W);
    st.core = std::move(cb.core);
    st.corePointId = std::move(cb.pointId);
    st.coreFaceIsBoundary = std::move(cb.isBoundary);
    // coverage
    st.nodeThicknessRatio.assign(s.numPoints(), -1.0);
    double minA = W.nW ? 1.0 : 0.0;
    int limited = 0;
    for (int w = 0; w < W.nW; ++w) {
        st.nodeThicknessRatio[W.topo.wallNodes[w]] = W.alpha[w];
        minA = std::min(minA, W.alpha[w]);
        limited += W.alpha[w] < 1.0 - 1e-12;
    }
    st.limitedNodes = limited;
    st.minThicknessRatio = minA;
    for (char c : W.collapsed) st.collapsedNodes += c != 0;
    double area = 0, reached = 0;
    std::size_t wallFaces = 0, full = 0, layered = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        if (!W.topo.faceWall[f]) continue;
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        double a = 0;
        bool all = true;
        for (int i = 0; i < m; ++i) {
            const double al = W.N && W.topo.faceLayered[f] ? W.alpha[W.topo.wallId[q[i]]] : 0.0;
            a += al / m;
            all = all && al >= 1.0 - 1e-12;
        }
        const double ar = s.faceArea(f);
        area += ar;
        reached += ar * a;
        ++wallFaces;
        full += all && W.N > 0;
        bool live = false;
        for (int i = 0; i < m && W.N > 0 && W.topo.faceLayered[f]; ++i) live = live || !W.isCollapsed(q[i]);
        layered += live;
    }
    st.wallFacesFullThickness = wallFaces ? double(full) / double(wallFaces) : 0.0;
    st.wallFacesAllLayers = wallFaces ? double(layered) / double(wallFaces) : 0.0;
    st.thicknessReached = area > 0 ? reached / area : 0.0;
    return st;
}

void prepare(Work& W, const LayerOptions& opt, double autoStep, const std::vector<char>& dropped);

/// Thrown inside growImpl to restart with more faces dropped.
struct Restart {};

LayerStack growOnce(const Surface& s, const FieldSampler& field, const LayerOptions& opt, double autoStep,
                    std::vector<char>& dropped, bool lastTry, bool mildCuts, bool capGaps = false);

/// The field sees a gap only a few voxels wide or more: across a narrower one (two bodies 0.001 apart on a
/// voxel of 0.012) the paths run straight into the other wall and only the top surface's intersection tests
/// catch them, one halving a round (80 rounds were not enough). This applies the field's own rule (α at most
/// gapFraction of the half gap over T, where the layers would reach the middle) from the facing wall faces
/// themselves: pairs closer than `voxel` (0: none, as for a bare sampler) and than twice a face's size, so
/// that small triangles do not make the query quadratic. Lowered nodes are appended to `lim`.
void capAcrossSubVoxelGaps(Work& W, double voxel, std::vector<int>& lim)
{
    if (!(voxel > 0) || !(W.T > 0)) return;
    const Surface& s = W.s;
    std::vector<double> clearance(s.numFaces(), 0.0);
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (W.topo.faceLayered[f]) clearance[f] = std::min({4 * W.T, 2 * s.faceLongestEdge(f), voxel});
    const SelfIntersections si = findSelfIntersections(s, {}, clearance);
    std::vector<char> inLim(W.nW, 0);
    for (int w : lim) inLim[w] = 1;
    for (const auto& [f, g] : si.near) {
        if (!facingThroughFluid(s, std::size_t(f), std::size_t(g), W.sign)) continue;
        // as the field's rule, only where the layers would reach the middle of the gap
        const double half = 0.5 * faceDistance(s, std::size_t(f), std::size_t(g));
        if (!(half < W.T)) continue;
        const double cap = W.opt.gapFraction * half / W.T;
        for (const std::int32_t h : {f, g}) {
            const Face& q = s.faces[std::size_t(h)];
            for (int k = 0, m = Surface::arity(q); k < m; ++k) {
                const int w = W.topo.wallId[q[k]];
                if (w < 0 || W.collapsed[w] || !(cap < W.alpha[w])) continue;
                W.alpha[w] = std::max(cap, W.opt.minThicknessRatio);
                if (!inLim[w]) inLim[w] = 1, lim.push_back(w);
            }
        }
    }
}

/// growOnce, restarted with the faces around hopeless nodes dropped (no layers there) when allowed.
LayerStack growImpl(const Surface& s, const FieldSampler& field, const LayerOptions& opt, double autoStep)
{
    {
        // N cells a wall face at ~100 B each (their nodes' positions, the cells, the rounds' per-layer
        // arrays; less than measured): refused before allocating what cannot fit
        const double n = opt.layers > 0 ? double(opt.layers) : double(layerDistances(opt).size());
        const double cells = n * double(s.numFaces());
        std::ostringstream what;
        what << s.source << ": layers: " << n << " layers (--layers) on " << s.numFaces() << " wall faces, " << cells
             << " cells,";
        requireMemory(cells * 100.0, what.str(), "fewer layers (or a coarser surface)");
    }
    std::vector<char> dropped(s.numFaces(), 0);
    for (int restart = 0;; ++restart) {
        try {
            LayerStack st;
            try {
                st = growOnce(s, field, opt, autoStep, dropped, restart >= 12 || !opt.dropInvalid, true);
            } catch (const MeshingError& e) {
                // The milder cuts at near contacts (checkStack) change the path the rounds take; where it
                // does not converge, the halving everywhere, as before them (NACA0012 inside with 10
                // layers: 80 rounds, then the halving's 22; the stage 4.8 -> 14.2 s there).
                logInfo(std::string("layers: ") + e.what() + "; again with every bad node's thickness halved");
                try {
                    st = growOnce(s, field, opt, autoStep, dropped, restart >= 12 || !opt.dropInvalid, false);
                } catch (const MeshingError& e2) {
                    // Across a gap narrower than a voxel the paths do not see the facing wall and the top's
                    // intersection tests may never converge (two boxes 0.001 apart on a voxel of 0.012):
                    // limited from the facing walls themselves. Last, as it costs layers the tests would
                    // have kept (triceratops.off's horns: 89.5 -> 68.6 % at full thickness).
                    logInfo(std::string("layers: ") + e2.what() + "; again limited across gaps narrower than a voxel");
                    st = growOnce(s, field, opt, autoStep, dropped, restart >= 12 || !opt.dropInvalid, false, true);
                }
            }
            std::size_t nd = 0;
            for (char d : dropped) nd += d != 0;
            st.droppedFaces = nd;
            if (nd) {
                for (std::size_t f = 0; f < dropped.size(); ++f)
                    if (dropped[f]) {
                        logWarning("layers: " + std::to_string(nd) + " wall faces get no layers (no valid prism "
                                   "possible there), first at " + formatPoint(s.faceCentroid(f)) + " on patch '" +
                                   s.patchNames[s.facePatch[f]] + "'");
                        break;
                    }
            }
            return st;
        } catch (const Restart&) {
        }
    }
}

LayerStack growOnce(const Surface& s, const FieldSampler& field, const LayerOptions& opt, double autoStep,
                    std::vector<char>& dropped, bool lastTry, bool mildCuts, bool capGaps)
{
    Work W(s, field, opt);
    prepare(W, opt, autoStep, dropped);
    // drop the layered faces around wall nodes in `nodes`; restart when allowed
    auto dropAround = [&](const std::vector<int>& nodes) {
        if (lastTry || nodes.empty()) return false;
        for (int w : nodes)
            for (auto f : W.topo.nodeFaces[W.topo.wallNodes[w]])
                if (W.topo.faceLayered[f]) dropped[f] = 1;
        throw Restart{};
    };
    if (W.N == 0) return assemble(W);

    // cell order (base normal into the fluid) and the base corner sines; degenerate faces are input errors
    W.cellOrder.resize(s.numFaces());
    W.cornerSin.resize(s.numFaces());
    const double diag = s.diagonal();
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const Face& q = s.faces[f];
        const int m = Surface::arity(q);
        auto& co = W.cellOrder[f];
        co = {-1, -1, -1, -1};
        for (int i = 0; i < m; ++i) co[i] = W.sign > 0 ? q[i] : q[(m - i) % m];
        if (!W.topo.faceLayered[f]) continue;
        for (int i = 0; i < m; ++i) {
            const Vec3& x = s.points[co[i]];
            const Vec3 e1 = s.points[co[(i + 1) % m]] - x, e2 = s.points[co[(i + m - 1) % m]] - x;
            const double l = e1.norm() * e2.norm();
            W.cornerSin[f][i] = l > 0 ? e1.cross(e2).norm() / l : 0.0;
            if (!(W.cornerSin[f][i] > 1e-12) || !(e1.norm() > 1e-14 * diag))
                throw InputError(s.source, "degenerate wall face " + std::to_string(f) + " at " +
                                               formatPoint(s.faceCentroid(f)) + " on patch '" +
                                               s.patchNames[s.facePatch[f]] + "': no prism can grow on it");
        }
    }
    // no-layer interior nodes
    W.disp.assign(s.numPoints(), Vec3::Zero());
    W.fixedNoLayer.assign(s.numPoints(), 0);
    W.noLayerNbr.resize(s.numPoints());
    W.patchOfNode.assign(s.numPoints(), -1);
    for (std::size_t i = 0; i < s.numPoints(); ++i) {
        if (W.topo.wallId[i] >= 0) continue;
        std::set<std::int32_t> pats, nb;
        for (auto f : W.topo.nodeFaces[i]) {
            pats.insert(s.facePatch[f]);
            const Face& q = s.faces[f];
            const int m = Surface::arity(q);
            for (int j = 0; j < m; ++j)
                if (q[j] == std::int32_t(i)) nb.insert(q[(j + 1) % m]), nb.insert(q[(j + m - 1) % m]);
        }
        if (pats.empty()) continue;
        W.patchOfNode[i] = *pats.begin();
        W.fixedNoLayer[i] = pats.size() > 1;
        W.noLayerNbr[i].assign(nb.begin(), nb.end());
    }

    W.alpha.assign(W.nW, 1.0);
    W.strict.assign(W.nW, 0);
    W.pos.assign(std::size_t(W.N) * W.nW, Vec3::Zero());
    setupGuides(W);
    const bool canCollapse = opt.collapseRatio > 0;
    {
        // a node whose faces see no common direction cannot carry a valid prism fan: the layers end
        // there (or, on quads, its faces get none)
        std::vector<int> blind;
        for (int w = 0; w < W.nW; ++w)
            if (W.guide[w].visibility < 2 * opt.minCornerQuality && !(canCollapse && W.collapse(w)))
                blind.push_back(w);
        dropAround(blind);
    }
    if (opt.collapseAngle > 0) {
        // wall edges where the fluid-side normals turn by more than collapseAngle (see Layers.h)
        const double ct = std::cos(opt.collapseAngle * 3.14159265358979323846 / 180.0);
        for (std::size_t f = 0; f < s.numFaces(); ++f) {
            if (!W.topo.faceLayered[f]) continue;
            const Face& q = s.faces[f];
            const int m = Surface::arity(q);
            const Vec3 nf = s.faceAreaVector(f).normalized();
            for (int e = 0; e < m; ++e) {
                const std::int32_t g = W.topo.faceAcross[f][e];
                if (g < 0 || std::size_t(g) < f || !W.topo.faceLayered[g]) continue;
                if (nf.dot(s.faceAreaVector(std::size_t(g)).normalized()) >= ct) continue;
                W.collapse(W.topo.wallId[q[e]]);
                W.collapse(W.topo.wallId[q[(e + 1) % m]]);
            }
        }
    }
    // first march at full thickness with collision detection; re-march the limited ones
    const bool debug = std::getenv("EIKO_LAYERS_DEBUG") != nullptr;
    if (debug) {
        int lo1 = 0, lo0 = 0;
        for (const Guide& g : W.guide) {
            lo1 += g.visibility < 0.01;
            lo0 += g.visibility <= 0;
            if (g.visibility < 0.01) logInfo("low visibility " + std::to_string(g.visibility) + " at " + formatPoint(g.x0));
        }
        logInfo("layers: visibility < 0.01 at " + std::to_string(lo1) + " nodes, <= 0 at " + std::to_string(lo0));
    }
    std::vector<int> lim = marchAll(W, {}, true);
    if (capGaps) capAcrossSubVoxelGaps(W, 4 * autoStep, lim);
    if (canCollapse)
        for (int w : lim)
            if (W.alpha[w] < opt.collapseRatio) W.collapse(w);
    if (debug) {
        int n = 0;
        double amin = 1;
        for (double a : W.alpha) amin = std::min(amin, a), n += a < 1;
        logInfo("layers: detection limited " + std::to_string(n) + " nodes (min ratio " + std::to_string(amin) +
                "), band exits " + std::to_string(W.bandExits) + ", straight " + std::to_string(W.straightNodes));
    }
    std::vector<char> changed(W.nW, 0);
    for (int w : lim) changed[w] = 1;
    std::vector<int> redo = smoothAndEnd(W, changed);
    int it = 0;
    Vec3 where = Vec3::Zero();
    int wherePatch = 0;
    std::vector<char> bad;
    std::vector<int> smoothed(W.nW, 0), badCount(W.nW, 0);
    std::vector<std::vector<int>> chainNbr;
    std::vector<char> skewEnded;
    int skewRounds = 0, levelRounds = 0, stepRounds = 0, tetRounds = 0;
    constexpr int kLevelRounds = 12, kTetRounds = 12;
    // The valid stack before a face-tets round, restored when that round breaks cells (pending while `thinned`
    // is not empty).
    struct TetUndo {
        std::vector<double> alpha;
        std::vector<char> collapsed;
        std::vector<Vec3> pos;
        std::vector<int> thinned;
    } tetUndo;
    std::vector<char> tetFrozen(W.nW, 0); // nodes whose thinning broke cells: no more face-tets rounds
    // One round of levelSkewFaces over the faces past collapseSkewness; false (and no more such rounds)
    // once it changes nothing.
    auto levelRound = [&](bool steps, int& rounds) {
        std::vector<char> faceSkew(s.numFaces(), 0);
        std::vector<std::array<std::int32_t, 2>> pairs;
        markSkewFaces(W, faceSkew, opt.collapseSkewness, nullptr, &pairs);
        std::fill(changed.begin(), changed.end(), 0);
        if (!levelSkewFaces(W, pairs, steps, changed)) {
            rounds = kLevelRounds;
            return false;
        }
        if (debug)
            logInfo("layers: skewness > " + std::to_string(opt.collapseSkewness) + " on " + std::to_string(W.skewFaces) +
                    (steps ? " faces: thinned at the layer ends" : " faces: thick sides thinned"));
        ++rounds;
        redo = smoothAndEnd(W, changed);
        return true;
    };
    for (;; ++it) {
        // re-march changed nodes; a node that still cannot reach its targets is shrunk
        for (int guard = 0; !redo.empty() && guard < 200; ++guard) {
            std::vector<int> fail = marchAll(W, redo, false);
            if (fail.empty()) break;
            std::fill(changed.begin(), changed.end(), 0);
            for (int w : fail) {
                if (canCollapse && 0.5 * W.alpha[w] < opt.collapseRatio && W.collapse(w)) {
                    changed[w] = 1;
                    continue;
                }
                if (W.alpha[w] <= opt.minThicknessRatio)
                    throw MeshingError("layers: the field does not cover the marching path at " +
                                       formatPoint(W.guide[w].x0) + " even at " + std::to_string(W.alpha[w] * W.T) +
                                       " thickness (is the band large enough?)");
                W.alpha[w] = std::max(0.5 * W.alpha[w], opt.minThicknessRatio);
                changed[w] = 1;
            }
            redo = smoothAndEnd(W, changed);
        }
        slideNoLayerPatches(W);
        W.renumber();
        const std::size_t nb = checkStack(W, bad, true, where, wherePatch);
        if (debug) {
            double amin = 1;
            int lim = 0;
            for (double a : W.alpha) amin = std::min(amin, a), lim += a < 1;
            logInfo("layers round " + std::to_string(it) + ": bad cells " + std::to_string(W.badCells) +
                    " (first " + formatPoint(W.firstBadCell) + "), no-layer faces " + std::to_string(W.badNoLayer) +
                    ", core intersections " + std::to_string(W.coreHits) + ", core near contacts " +
                    std::to_string(W.coreNear) + ", mid-layer intersections " +
                    std::to_string(W.midHits) + ", skew faces " + std::to_string(W.skewFaces) + " (worst " +
                    std::to_string(W.worstSkew) + "); limited " + std::to_string(lim) + ", min ratio " +
                    std::to_string(amin) + ", band exits " + std::to_string(W.bandExits) + ", straight " +
                    std::to_string(W.straightNodes));
        }
        if (!tetUndo.thinned.empty()) {
            if (nb > 0) {
                // the last face-tets thinning broke cells (sliver prisms next to the thinned ones tilt over):
                // back to the valid stack before it; the thinned nodes near the broken cells are left as they were
                // (thinning their neighbours along with them, tried, mends joint.off's last 12 faces at 8 % of its
                // layers' thickness)
                bool near = false;
                for (const int w : tetUndo.thinned) {
                    bool hit = bad[w] != 0;
                    for (const int v : W.topo.wallNbr[w]) hit = hit || bad[v];
                    if (hit) tetFrozen[w] = 1, near = true;
                }
                if (!near)
                    for (const int w : tetUndo.thinned) tetFrozen[w] = 1;
                W.alpha = std::move(tetUndo.alpha), W.collapsed = std::move(tetUndo.collapsed), W.pos = std::move(tetUndo.pos);
                tetUndo = TetUndo{};
                redo.clear();
                continue;
            }
            tetUndo = TetUndo{};
        }
        if (nb == 0 && opt.collapseSkewness > 0 && levelRounds < kLevelRounds) {
            // valid: first thin the thick side of skewed faces (the thin side's layers stay)
            if (levelRound(false, levelRounds)) continue;
        }
        if (nb == 0 && opt.faceTetsCut > 0 && tetRounds < kTetRounds) {
            // valid: thin the layers where checkMesh -allGeometry's face tets fail, down to skewFloor · T
            std::vector<char> nodeTets(W.nW, 0);
            const std::size_t n = markFaceTets(W, nodeTets);
            std::vector<std::pair<int, double>> cuts; // node, its new α
            std::vector<double> t;
            for (int w = 0; w < W.nW; ++w) {
                if (!nodeTets[w] || tetFrozen[w] || W.collapsed[w] || !(W.alpha[w] > opt.skewFloor * (1 + 1e-9))) continue;
                const double a = std::max(opt.faceTetsCut * W.alpha[w], opt.skewFloor);
                // not into cells flatter than smoothAndEnd lets live (checkMesh's aspect ratio)
                if (opt.collapseAspect > 0 && thinnestLayer(W, a, t) < W.nodeEdge[w] / opt.collapseAspect) continue;
                cuts.emplace_back(w, a);
            }
            TetUndo undo;
            if (!cuts.empty()) undo = TetUndo{W.alpha, W.collapsed, W.pos, {}};
            std::fill(changed.begin(), changed.end(), 0);
            for (const auto& [w, a] : cuts) W.alpha[w] = a, changed[w] = 1, undo.thinned.push_back(w);
            if (debug)
                logInfo("layers: face tets fail on " + std::to_string(n) + " side faces" +
                        (undo.thinned.empty() ? "" : ": " + std::to_string(undo.thinned.size()) + " nodes thinned"));
            ++tetRounds;
            if (!undo.thinned.empty()) {
                tetUndo = std::move(undo);
                redo = smoothAndEnd(W, changed);
                continue;
            }
            tetRounds = kTetRounds;
        }
        if (nb == 0 && canCollapse && (opt.collapseSkewness > 0 || opt.collapseAspect > 0) && skewRounds < 8) {
            // then end the layers where checkMesh's face skewness would still exceed its bound
            std::vector<char> faceSkew(s.numFaces(), 0), nodeSkew(W.nW, 0), nodeFlat(W.nW, 0);
            if (opt.collapseSkewness > 0) markSkewFaces(W, faceSkew, opt.collapseSkewness, &nodeSkew, nullptr, true);
            if (opt.collapseAspect > 0) markFlatEnds(W, 0.8 * 1000.0, nodeFlat);
            std::fill(changed.begin(), changed.end(), 0);
            int ended = 0;
            // Along a concave wall edge, ending one node at a time moves the step to the next node, round
            // after round (cubeandring inside, 10 layers: 4 nodes a round, never done): once a node ends next
            // to one that ended for skewness in an earlier round, the edge's limited nodes end together, so
            // the layers end along it evenly. Not before: one round is often enough (fandisk inside,
            // 10 layers: 7 nodes, where ending its edges whole costs 73.8 -> 64.3 % of the thickness).
            if (chainNbr.empty()) chainNbr = concaveEdgeChains(W), skewEnded.assign(W.nW, 0);
            std::vector<int> chain;
            for (int w = 0; w < W.nW; ++w)
                if ((nodeSkew[w] || nodeFlat[w]) && !W.collapsed[w] && W.collapse(w)) {
                    changed[w] = 1, ++ended;
                    if (!nodeSkew[w]) continue;
                    for (const int v : chainNbr[std::size_t(w)])
                        if (skewEnded[v]) {
                            chain.push_back(w);
                            break;
                        }
                }
            for (int w = 0; w < W.nW; ++w)
                if (nodeSkew[w] && W.collapsed[w]) skewEnded[w] = 1;
            while (!chain.empty()) {
                const int w = chain.back();
                chain.pop_back();
                for (const int v : chainNbr[std::size_t(w)])
                    if (!W.collapsed[v] && W.alpha[v] < 1 && W.collapse(v)) changed[v] = 1, ++ended, chain.push_back(v);
            }
            if (debug)
                logInfo("layers: skewness > " + std::to_string(opt.collapseSkewness) + " on " + std::to_string(W.skewFaces) +
                        " faces, or flat layer ends: " + std::to_string(ended) + " nodes end their layers");
            if (ended > 0) {
                ++skewRounds;
                redo = smoothAndEnd(W, changed);
                continue;
            }
        }
        if (nb == 0 && opt.collapseSkewness > 0 && stepRounds < kLevelRounds) {
            // what ending nodes left (its rounds used up: random CAD parts under 10 layers keep one face
            // of skewness 5 between two pyramids at a layer end): the live side of those steps thinned
            if (levelRound(true, stepRounds)) continue;
        }
        if (nb == 0) break;
        if (it >= opt.maxIterations) {
            MeshingError e("layers: no valid prism layer after " + std::to_string(it) +
                           " thickness reductions; still invalid near " + formatPoint(where) + " on patch '" +
                           s.patchNames[wherePatch] + "'");
            for (int w = 0; w < W.nW; ++w) // where the repairs remesh first (MeshingError::at)
                if (bad[w]) e.at.push_back({W.guide[w].x0.x(), W.guide[w].x0.y(), W.guide[w].x0.z()}), e.radius.push_back(2 * W.T);
            throw e;
        }
        std::fill(changed.begin(), changed.end(), 0);
        if (opt.dropRatio > 0) {
            std::vector<int> hopeless;
            for (int w = 0; w < W.nW; ++w)
                if (bad[w] && W.alpha[w] <= opt.dropRatio * (1 + 1e-9)) hopeless.push_back(w);
            dropAround(hopeless);
        }
        // where shrinking alone has not helped (α already ≤ 0.07), make the bad nodes' directions
        // more parallel first (average over the node's neighbours, kept if still seen from all its
        // faces; a straight path from then on); shrink when that was tried twice
        {
            std::vector<Vec3> nd(W.nW);
            std::vector<char> take(W.nW, 0);
            tbb::parallel_for(0, W.nW, [&](int w) {
                // only once shrinking has not helped (slivers, creases): parallel straight paths
                // are harmless for collisions at that thickness
                if (!bad[w] || smoothed[w] >= 2) return;
                if (canCollapse ? 0.5 * W.alpha[w] >= opt.collapseRatio : W.alpha[w] > 0.07) return;
                Vec3 a = W.guide[w].dir;
                for (int nb : W.topo.wallNbr[w]) a += W.guide[nb].dir;
                const Guide& g = W.guide[w];
                if (g.slide == 1) a -= a.dot(g.slideN) * g.slideN;
                else if (g.slide == 2) a = a.dot(g.slideN) * g.slideN;
                if (a.norm() < 1e-9) return;
                a.normalize();
                const std::int32_t p = W.topo.wallNodes[w];
                for (auto f : W.topo.nodeFaces[p])
                    if (W.topo.faceLayered[f] && W.sign * s.faceAreaVector(f).normalized().dot(a) < 2 * opt.minCornerQuality)
                        return;
                nd[w] = a;
                take[w] = 1;
            });
            for (int w = 0; w < W.nW; ++w)
                if (take[w]) {
                    W.guide[w].dir = nd[w];
                    W.guide[w].straight = true;
                    ++smoothed[w];
                    changed[w] = 1;
                    bad[w] = 0;
                }
        }
        for (int w = 0; w < W.nW; ++w) {
            if (!bad[w]) continue;
            // a node still too close after its milder cut gets the halving (the estimate assumes both
            // sides give way; NACA0012's trailing edge inside never converged without this)
            const double cut = mildCuts && W.shrink[w] < 1 && badCount[w] < 1 ? W.shrink[w] : 0.5;
            if (canCollapse && cut * W.alpha[w] < opt.collapseRatio && W.collapse(w)) {
                changed[w] = 1;
                continue;
            }
            if (W.alpha[w] <= opt.minThicknessRatio * (1 + 1e-9)) {
                MeshingError e("layers: prisms stay invalid near " + formatPoint(W.guide[w].x0) + " on patch '" +
                               s.patchNames[wherePatch] + "' even with the thickness reduced to " +
                               std::to_string(W.alpha[w] * W.T) + " (folded or self-intersecting surface there?)");
                e.at.push_back({W.guide[w].x0.x(), W.guide[w].x0.y(), W.guide[w].x0.z()}), e.radius.push_back(2 * W.T);
                throw e;
            }
            W.alpha[w] = std::max(cut * W.alpha[w], opt.minThicknessRatio);
            changed[w] = 1;
            if (++badCount[w] >= 3) W.strict[w] = 1;
        }
        redo = smoothAndEnd(W, changed);
    }
    if (W.bandExits > 0)
        logWarning("layers: " + std::to_string(W.bandExits) +
                   " marching paths left the solved distance field; their thickness was limited (next to walls thinner "
                   "than a few voxels, such as a trailing edge, a finer --voxel avoids it)");
    W.renumber();
    LayerStack st = assemble(W);
    st.iterations = it;
    {
        // OpenFOAM's checkMesh bound (4) on the faces of the layer cells, reported
        std::vector<char> skew(s.numFaces(), 0);
        markSkewFaces(W, skew, 4.0, nullptr, nullptr, true);
        st.skewFaces = W.skewFaces;
        st.worstSkewness = W.worstSkew;
        for (std::size_t f = 0; f < s.numFaces(); ++f)
            if (skew[f]) {
                logWarning("layers: " + std::to_string(st.skewFaces) + " layer faces have OpenFOAM skewness > 4 "
                           "(worst " + std::to_string(st.worstSkewness) + "), first by the wall face at " +
                           formatPoint(s.faceCentroid(f)) + " (sharp concave edge? thin cells in a fluid wedge "
                           "below ~64 degrees exceed it whatever their thickness)");
                break;
            }
    }
    logInfo("layers: " + std::to_string(W.N) + " layers on " + std::to_string(W.nW) + " nodes, " +
            std::to_string(st.limitedNodes) + " limited (" + std::to_string(st.collapsedNodes) +
            " where the layers end), " + std::to_string(W.straightNodes) +
            " straight, " + std::to_string(it) + " rounds; thickness reached " +
            std::to_string(100.0 * st.thicknessReached) + "%");
    return st;
}

/// Options and topology shared by growImpl and marchLayers.
void prepare(Work& W, const LayerOptions& opt, double autoStep, const std::vector<char>& dropped)
{
    const Surface& s = W.s;
    W.d = layerDistances(opt);
    W.N = int(W.d.size());
    W.T = W.N ? W.d.back() : 0.0;
    W.sign = opt.side == Side::Out ? 1.0 : -1.0;
    if (opt.side == Side::Both) throw std::invalid_argument("layers: side must be 'in' or 'out'");
    if (!(opt.maxThicknessRatio >= 1.0)) throw std::invalid_argument("layers: maxThicknessRatio must be >= 1");
    if (s.facePatch.size() != s.numFaces()) throw InputError(s.source, "facePatch does not match the faces");
    std::vector<char> noLay(s.numPatches(), 0);
    for (const std::string& name : opt.noLayers) {
        const int p = s.patchIndex(name);
        if (p < 0) {
            std::string all;
            for (const auto& n : s.patchNames) all += (all.empty() ? "" : ", ") + n;
            throw InputError(s.source, "no-layer patch '" + name + "' does not exist (patches: " + all + ")");
        }
        noLay[p] = 1;
    }
    W.nP = int(s.numPoints());
    W.points = s.points;
    W.topo = buildTopology(s, noLay, dropped);
    W.nW = W.N ? int(W.topo.wallNodes.size()) : 0;
    W.collapsed.assign(W.nW, 0);
    W.onQuad.assign(W.nW, 0);
    for (int w = 0; w < W.nW; ++w)
        for (auto f : W.topo.nodeFaces[W.topo.wallNodes[w]])
            if (W.topo.faceLayered[f] && Surface::isQuad(s.faces[f])) W.onQuad[w] = 1;
    W.nodeEdge.assign(W.nW, 0.0);
    for (int w = 0; w < W.nW; ++w)
        for (auto f : W.topo.nodeFaces[W.topo.wallNodes[w]]) {
            const Face& q = s.faces[f];
            for (int i = 0; i < Surface::arity(q); ++i)
                W.nodeEdge[w] = std::max(W.nodeEdge[w], (s.points[q[i]] - s.points[q[(i + 1) % Surface::arity(q)]]).norm());
        }
    W.renumber();
    W.hmax = opt.stepLength > 0 ? opt.stepLength : (autoStep > 0 ? autoStep : W.T / 20.0);
}

} // namespace

MarchResult marchLayers(const Surface& surface, const FieldSampler& field, const LayerOptions& options,
                        double autoStep)
{
    Work W(surface, field, options);
    prepare(W, options, autoStep, {});
    MarchResult r;
    if (W.N == 0) return r;
    W.alpha.assign(W.nW, 1.0);
    W.strict.assign(W.nW, 0);
    W.pos.assign(std::size_t(W.N) * W.nW, Vec3::Zero());
    auto run = [&] {
        setupGuides(W);
        std::vector<int> lim = marchAll(W, {}, true);
        if (!lim.empty()) marchAll(W, lim, false);
    };
    if (options.threads > 0) tbb::task_arena(options.threads).execute(run);
    else run();
    r.wallNodes = W.topo.wallNodes;
    r.positions = std::move(W.pos);
    r.thicknessRatio = std::move(W.alpha);
    return r;
}

LayerStack growLayersWithStep(const Surface& surface, const FieldSampler& field, const LayerOptions& options,
                              double autoStep)
{
    if (options.threads > 0) {
        tbb::task_arena arena(options.threads);
        return arena.execute([&] { return growImpl(surface, field, options, autoStep); });
    }
    return growImpl(surface, field, options, autoStep);
}

LayerStack growLayers(const Surface& surface, const FieldSampler& field, const LayerOptions& options)
{
    return growLayersWithStep(surface, field, options, 0.0);
}

HybridMesh layerMesh(const LayerStack& st, const std::vector<std::string>& patchNames)
{
    HybridMesh m = st.cells;
    m.points = st.points;
    m.patchNames = patchNames;
    m.boundaryFaces = st.boundaryFaces;
    m.boundaryPatch = st.boundaryPatch;
    if (st.numLayers > 0) {
        const std::int32_t cp = std::int32_t(m.patchNames.size());
        m.patchNames.push_back("core");
        // the core's top faces bound the layer cells; reversed: out of the layer region
        for (std::size_t f = 0; f < st.core.numFaces(); ++f) {
            if (st.coreFaceIsBoundary[f]) continue;
            const Face& q = st.core.faces[f];
            const int n = Surface::arity(q);
            Face o{-1, -1, -1, -1};
            for (int i = 0; i < n; ++i) o[i] = st.corePointId[q[(n - i) % n]];
            m.boundaryFaces.push_back(o);
            m.boundaryPatch.push_back(cp);
        }
    }
    return m;
}

} // namespace eiko
