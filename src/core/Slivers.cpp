// eikomesh — sliver removal by vertex insertion (Klingner & Shewchuk, IMR 2007, §3).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Slivers.h"

#include "common/Keys.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>
#include <limits>
#include <utility>

#include "quality/CellGeometry.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace eiko {

namespace {

using Tet = std::array<std::int32_t, 4>;

TriKey faceOpposite(const Tet& t, int i)
{
    static const int others[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    return triKey(t[others[i][0]], t[others[i][1]], t[others[i][2]]);
}

/// The tet mesh with face adjacency, edited in place.
struct TetMesh {
    std::vector<Vec3>& pts;
    std::vector<Tet>& tets;
    std::vector<std::array<std::int32_t, 4>> nb; // across the face opposite vertex i; -1: boundary
    std::vector<char> alive;

    TetMesh(std::vector<Vec3>& p, std::vector<Tet>& t, const std::vector<std::array<std::int32_t, 4>>* given)
        : pts(p), tets(t), nb(t.size()), alive(t.size(), 1)
    {
        if (given && given->size() == tets.size() && consistent(*given)) {
            nb = *given;
            return;
        }
        std::unordered_map<TriKey, std::pair<std::int32_t, int>, TriKeyHash> open;
        open.reserve(2 * tets.size());
        for (std::size_t t = 0; t < tets.size(); ++t)
            for (int i = 0; i < 4; ++i) {
                nb[t][i] = -1;
                const TriKey k = faceOpposite(tets[t], i);
                auto it = open.find(k);
                if (it == open.end()) {
                    open.emplace(k, std::make_pair(static_cast<std::int32_t>(t), i));
                } else {
                    nb[t][i] = it->second.first;
                    nb[it->second.first][it->second.second] = static_cast<std::int32_t>(t);
                    open.erase(it);
                }
            }
    }
    /// Each given neighbour holds the three vertices of the face it is across.
    bool consistent(const std::vector<std::array<std::int32_t, 4>>& g) const
    {
        for (std::size_t t = 0; t < tets.size(); ++t)
            for (int i = 0; i < 4; ++i) {
                const std::int32_t u = g[t][i];
                if (u < 0) continue;
                if (static_cast<std::size_t>(u) >= tets.size()) return false;
                for (int j = 0; j < 4; ++j)
                    if (j != i && std::find(tets[u].begin(), tets[u].end(), tets[t][j]) == tets[u].end()) return false;
            }
        return true;
    }
    Vec3 centre(std::int32_t t) const
    {
        const Tet& v = tets[t];
        return 0.25 * (pts[v[0]] + pts[v[1]] + pts[v[2]] + pts[v[3]]);
    }
};

/// checkMesh's aspect ratio of the tet (a, b, c, d).
double tetAspect(const Vec3* x)
{
    return foamCellAspectRatio(CellType::Tet, [&](int i) { return x[i]; });
}

/// checkMesh's skewness of the triangle (a, b, c) between cells centred at p and q; q == nullptr: a
/// face without a tet behind it (a boundary or prism top), taken as OpenFOAM takes boundary faces:
/// the offset of p's projection from the face centre.
double triSkewness(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const Vec3* q)
{
    const Vec3 x[3] = {a, b, c};
    auto pt = [&](int i) { return x[i]; };
    return q ? foamFaceSkewness(3, pt, p, *q) : foamBoundaryFaceSkewness(3, pt, p);
}

/// How far a tet is from checkMesh's limits, 1 at the targets (aspect ratio 100, face skewness 2):
/// the worst of its aspect ratio and its faces' skewness, each over its target.
struct Targets {
    double aspect = 100, skewness = 2;
};

/// A cavity: its tets and its boundary faces (tet, opposite vertex), and the badness of its star.
struct Cavity {
    std::vector<std::int32_t> tets;
    std::vector<std::pair<std::int32_t, int>> faces;
    std::vector<Vec3> outside;     // centre of the tet behind each face
    std::vector<char> hasOutside;
    std::vector<std::array<int, 4>> inner; // star faces through p: (star tet, its face, star tet, its face)
    double oldBad = 0;
    double scale = 0; // mean edge length
    Targets targets;

    /// The star's badness at p; +inf if any star tet is not positive.
    double starBadness(const TetMesh& m, const Vec3& p) const
    {
        const double inf = std::numeric_limits<double>::infinity();
        const std::size_t n = faces.size();
        thread_local std::vector<std::array<Vec3, 4>> x;
        thread_local std::vector<Vec3> cen;
        x.resize(n), cen.resize(n);
        double bad = 0;
        for (std::size_t s = 0; s < n; ++s) {
            const auto [t, i] = faces[s];
            for (int k = 0; k < 4; ++k) x[s][k] = k == i ? p : m.pts[m.tets[t][k]];
            const double v = (x[s][1] - x[s][0]).dot((x[s][2] - x[s][0]).cross(x[s][3] - x[s][0]));
            if (!(v > 1e-12 * scale * scale * scale)) return inf;
            cen[s] = 0.25 * (x[s][0] + x[s][1] + x[s][2] + x[s][3]);
            bad = std::max(bad, tetAspect(x[s].data()) / targets.aspect);
            Vec3 f[3];
            int k = 0;
            for (int j = 0; j < 4; ++j)
                if (j != i) f[k++] = x[s][j];
            bad = std::max(bad, triSkewness(f[0], f[1], f[2], cen[s], hasOutside[s] ? &outside[s] : nullptr) /
                                    targets.skewness);
        }
        for (const auto& q : inner) {
            Vec3 f[3];
            int k = 0;
            for (int j = 0; j < 4; ++j)
                if (j != q[1]) f[k++] = x[q[0]][j];
            bad = std::max(bad, triSkewness(f[0], f[1], f[2], cen[q[0]], &cen[q[2]]) / targets.skewness);
        }
        return bad;
    }
};

/// Badness of the tets `ts` (and of all their faces) as they are.
double meshBadness(const TetMesh& m, const std::vector<std::int32_t>& ts, const Targets& tg)
{
    double bad = 0;
    for (std::int32_t t : ts) {
        const Tet& v = m.tets[t];
        const Vec3 x[4] = {m.pts[v[0]], m.pts[v[1]], m.pts[v[2]], m.pts[v[3]]};
        const Vec3 c = m.centre(t);
        bad = std::max(bad, tetAspect(x) / tg.aspect);
        for (int i = 0; i < 4; ++i) {
            Vec3 f[3];
            int k = 0;
            for (int j = 0; j < 4; ++j)
                if (j != i) f[k++] = x[j];
            const std::int32_t u = m.nb[t][i];
            const Vec3 cu = u >= 0 ? m.centre(u) : Vec3::Zero();
            bad = std::max(bad, triSkewness(f[0], f[1], f[2], c, u >= 0 ? &cu : nullptr) / tg.skewness);
        }
    }
    return bad;
}

/// The worst aspect ratio over the live tets into r.worstAspect; the worst skewness over the faces
/// between them into r.worstSkewness, where it is and that face's shortest edge (the caller's repair collapses edges about that short); the faces with no tet
/// behind past `bound` into r.skewBoundaryFaces.
void worstFaceSkewness(const TetMesh& m, double bound, SliverReport& r)
{
    struct Worst {
        double skew = 0, aspect = 0;
        std::int32_t tet = -1;
        int face = 0;
        std::vector<std::array<std::int32_t, 4>> boundary;
    };
    auto face = [&](std::int32_t t, int i) {
        const Tet& v = m.tets[t];
        return std::array<std::int32_t, 4>{v[(i + 1) % 4], v[(i + 2) % 4], v[(i + 3) % 4], v[i]};
    };
    Worst w = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, m.tets.size(), 4096), Worst{},
        [&](const tbb::blocked_range<std::size_t>& rg, Worst acc) {
            for (std::size_t t = rg.begin(); t != rg.end(); ++t) {
                if (!m.alive[t]) continue;
                const auto ti = static_cast<std::int32_t>(t);
                const Vec3 c = m.centre(ti);
                const Vec3 x[4] = {m.pts[m.tets[t][0]], m.pts[m.tets[t][1]], m.pts[m.tets[t][2]], m.pts[m.tets[t][3]]};
                acc.aspect = std::max(acc.aspect, tetAspect(x));
                for (int i = 0; i < 4; ++i) {
                    const std::int32_t u = m.nb[t][i];
                    if (u >= 0 && u < ti) continue; // each interior face once
                    const auto f = face(ti, i);
                    const Vec3 cu = u >= 0 ? m.centre(u) : Vec3::Zero();
                    const double s = triSkewness(m.pts[f[0]], m.pts[f[1]], m.pts[f[2]], c, u >= 0 ? &cu : nullptr);
                    if (u < 0) {
                        if (s > bound) acc.boundary.push_back(f);
                    } else if (s > acc.skew) {
                        acc.skew = s, acc.tet = ti, acc.face = i;
                    }
                }
            }
            return acc;
        },
        [](Worst x, Worst y) {
            Worst& best = y.skew > x.skew ? y : x;
            Worst& other = y.skew > x.skew ? x : y;
            best.aspect = std::max(best.aspect, other.aspect);
            best.boundary.insert(best.boundary.end(), other.boundary.begin(), other.boundary.end());
            return std::move(best);
        });
    r.worstSkewness = w.skew;
    r.worstAspect = w.aspect;
    r.skewBoundaryFaces = std::move(w.boundary);
    if (w.tet < 0) return;
    const auto f = face(w.tet, w.face);
    const Vec3 &a = m.pts[f[0]], &b = m.pts[f[1]], &d = m.pts[f[2]];
    r.worstSkewnessAt = (a + b + d) / 3.0;
    r.worstSkewnessEdge = std::min({(b - a).norm(), (d - b).norm(), (a - d).norm()});
}

/// `seed` and its neighbours `rings` times across interior faces.
std::vector<std::int32_t> grow(const TetMesh& m, std::int32_t seed, int rings)
{
    std::vector<std::int32_t> ts(1, seed);
    for (int r = 0; r < rings; ++r) {
        const std::size_t n = ts.size();
        for (std::size_t k = 0; k < n; ++k)
            for (int i = 0; i < 4; ++i) {
                const std::int32_t u = m.nb[ts[k]][i];
                if (u >= 0 && std::find(ts.begin(), ts.end(), u) == ts.end()) ts.push_back(u);
            }
    }
    return ts;
}

/// The cavity made of the tets `ts`; false if its boundary is not a closed 2-manifold sphere
/// (then a star could not tile it).
bool buildCavity(const TetMesh& m, std::vector<std::int32_t> ts, Cavity& c)
{
    if (m.nb.empty() || ts.empty()) return false;
    c.tets = std::move(ts);
    c.faces.clear();
    c.outside.clear();
    c.hasOutside.clear();
    c.inner.clear();
    c.oldBad = meshBadness(m, c.tets, c.targets);
    std::map<std::uint64_t, int> edges;
    std::vector<std::int32_t> verts;
    for (std::int32_t t : c.tets) {
        for (int i = 0; i < 4; ++i) {
            const std::int32_t u = m.nb[t][i];
            if (u >= 0 && std::find(c.tets.begin(), c.tets.end(), u) != c.tets.end()) continue;
            c.faces.emplace_back(t, i);
            c.hasOutside.push_back(u >= 0);
            c.outside.push_back(u >= 0 ? m.centre(u) : Vec3::Zero());
            const Tet& v = m.tets[t];
            std::int32_t f[3], n = 0;
            for (int j = 0; j < 4; ++j)
                if (j != i) f[n++] = v[j];
            for (int j = 0; j < 3; ++j) {
                ++edges[edgeKey(f[j], f[(j + 1) % 3])];
                verts.push_back(f[j]);
            }
        }
    }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    double len = 0;
    for (const auto& [e, count] : edges) {
        if (count != 2) return false;
        len += (m.pts[static_cast<std::int32_t>(e >> 32)] - m.pts[static_cast<std::int32_t>(e & 0xffffffffu)]).norm();
    }
    c.scale = len / static_cast<double>(edges.size());
    // Star faces through p, paired by their edge on the cavity boundary.
    std::unordered_map<std::uint64_t, std::pair<int, int>> open;
    for (std::size_t s = 0; s < c.faces.size(); ++s) {
        const auto [t, i] = c.faces[s];
        for (int j = 0; j < 4; ++j) {
            if (j == i) continue;
            std::int32_t e[2], n = 0;
            for (int k = 0; k < 4; ++k)
                if (k != i && k != j) e[n++] = m.tets[t][k];
            auto [it, fresh] = open.emplace(edgeKey(e[0], e[1]), std::make_pair(static_cast<int>(s), j));
            if (!fresh) {
                c.inner.push_back({it->second.first, it->second.second, static_cast<int>(s), j});
                open.erase(it);
            }
        }
    }
    if (!open.empty()) return false;
    // Euler characteristic of a sphere: V − E + F = 2.
    return static_cast<long>(verts.size()) - static_cast<long>(edges.size()) + static_cast<long>(c.faces.size()) == 2;
}

/// Compass search maximising f from x (f(x) must be finite); returns the best value.
template <class F> double compassSearch(const F& f, Vec3& x, double step, double minStep)
{
    static const int dirs[14][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},  {0, -1, 0},  {0, 0, 1},   {0, 0, -1},  {1, 1, 1},
                                    {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1}, {-1, -1, 1}, {-1, -1, -1}};
    double fx = f(x);
    for (int it = 0; it < 400 && step > minStep; ++it) {
        Vec3 next = x;
        double fn = fx;
        for (const auto& d : dirs) {
            const Vec3 cand = x + step * Vec3(d[0], d[1], d[2]).normalized();
            const double fc = f(cand);
            if (fc > fn) fn = fc, next = cand;
        }
        if (fn > fx) fx = fn, x = next;
        else step *= 0.5;
    }
    return fx;
}

/// The point minimising the star's badness: first the point deepest inside every boundary face's
/// half-space (the cavity's kernel, where the star is valid), then the least badness from there.
/// Returns +inf if the kernel is empty.
double bestPoint(const TetMesh& m, const Cavity& c, Vec3& best)
{
    Vec3 centroid = Vec3::Zero();
    for (std::int32_t t : c.tets) {
        const Tet& v = m.tets[t];
        centroid += 0.25 * (m.pts[v[0]] + m.pts[v[1]] + m.pts[v[2]] + m.pts[v[3]]);
    }
    centroid /= static_cast<double>(c.tets.size());
    // Inward unit normals of the boundary faces: the side of the vertex that p replaces.
    std::vector<std::pair<Vec3, Vec3>> planes; // (point on face, inward normal)
    for (const auto& [t, i] : c.faces) {
        const Tet& v = m.tets[t];
        Vec3 f[3];
        int n = 0;
        for (int j = 0; j < 4; ++j)
            if (j != i) f[n++] = m.pts[v[j]];
        Vec3 nrm = (f[1] - f[0]).cross(f[2] - f[0]);
        if (nrm.dot(m.pts[v[i]] - f[0]) < 0) nrm = -nrm;
        const double len = nrm.norm();
        if (!(len > 0)) return std::numeric_limits<double>::infinity();
        planes.emplace_back(f[0], nrm / len);
    }
    auto depth = [&](const Vec3& p) {
        double d = 1e300;
        for (const auto& [a, nrm] : planes) d = std::min(d, nrm.dot(p - a));
        return d;
    };
    best = centroid;
    if (compassSearch(depth, best, 0.25 * c.scale, 1e-4 * c.scale) <= 1e-6 * c.scale)
        return std::numeric_limits<double>::infinity();
    auto goodness = [&](const Vec3& p) { return -c.starBadness(m, p); };
    return -compassSearch(goodness, best, 0.1 * c.scale, 1e-4 * c.scale);
}

/// Replaces the cavity by the star of a new point p.
void replaceByStar(TetMesh& m, const Cavity& c, const Vec3& p)
{
    const auto pi = static_cast<std::int32_t>(m.pts.size());
    m.pts.push_back(p);
    for (std::int32_t t : c.tets) m.alive[t] = 0;
    std::unordered_map<std::uint64_t, std::pair<std::int32_t, int>> open; // p-face by its other edge
    for (const auto& [t, i] : c.faces) {
        Tet v = m.tets[t];
        v[i] = pi;
        const auto nt = static_cast<std::int32_t>(m.tets.size());
        const std::int32_t outside = m.nb[t][i];
        m.tets.push_back(v);
        m.nb.push_back({-1, -1, -1, -1});
        m.alive.push_back(1);
        m.nb[nt][i] = outside;
        if (outside >= 0)
            for (int j = 0; j < 4; ++j)
                if (m.nb[outside][j] == t) m.nb[outside][j] = nt;
        for (int j = 0; j < 4; ++j) {
            if (j == i) continue;
            std::int32_t e[2], n = 0;
            for (int k = 0; k < 4; ++k)
                if (k != i && k != j) e[n++] = v[k];
            const std::uint64_t key = edgeKey(e[0], e[1]);
            auto it = open.find(key);
            if (it == open.end()) {
                open.emplace(key, std::make_pair(nt, j));
            } else {
                m.nb[nt][j] = it->second.first;
                m.nb[it->second.first][it->second.second] = nt;
                open.erase(it);
            }
        }
    }
}

} // namespace

SliverReport removeSlivers(std::vector<Vec3>& points, std::vector<Tet>& tets, const SliverOptions& options,
                           const std::vector<std::array<std::int32_t, 4>>* neighbours)
{
    SliverReport r;
    TetMesh m(points, tets, neighbours);
    Targets targets;
    targets.aspect = options.aspectTarget, targets.skewness = options.skewnessTarget;
    auto badnessOf = [&](std::int32_t t) {
        const std::vector<std::int32_t> one(1, t);
        return meshBadness(m, one, targets);
    };
    // Badness of every tet, kept up to date for the tets a star creates or borders.
    std::vector<double> bad(m.tets.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m.tets.size(), 4096), [&](const tbb::blocked_range<std::size_t>& rg) {
        for (std::size_t t = rg.begin(); t != rg.end(); ++t) bad[t] = badnessOf(static_cast<std::int32_t>(t));
    });
    auto count = [&](double& worst, std::size_t& n) {
        worst = 0, n = 0;
        for (std::size_t t = 0; t < bad.size(); ++t)
            if (m.alive[t]) worst = std::max(worst, bad[t]), n += bad[t] > 1;
    };
    count(r.worstBefore, r.badBefore);
    // A tet on a boundary triangle far thinner than the target stays as thin whatever replaces it (the
    // triangle is kept): trying costs a cavity search each and, on a surface of slivers, minutes.
    const double hopelessAspect = 100 * options.aspectTarget; // 10^4: checkMesh fails past 10^3
    auto hopeless = [&](std::int32_t t) {
        for (int i = 0; i < 4; ++i) {
            if (m.nb[t][i] >= 0) continue;
            const Vec3& a = m.pts[m.tets[t][(i + 1) % 4]];
            const Vec3& b = m.pts[m.tets[t][(i + 2) % 4]];
            const Vec3& c = m.pts[m.tets[t][(i + 3) % 4]];
            const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
            if (l2 > hopelessAspect * (b - a).cross(c - a).norm()) return true; // longest / altitude
        }
        return false;
    };
    std::vector<std::pair<double, std::int32_t>> queue;
    for (std::size_t t = 0; t < bad.size(); ++t)
        if (bad[t] > 1) {
            if (hopeless(static_cast<std::int32_t>(t))) ++r.hopeless;
            else queue.emplace_back(-bad[t], static_cast<std::int32_t>(t));
        }
    for (int pass = 0; pass < options.passes && !queue.empty(); ++pass) {
        std::sort(queue.begin(), queue.end());
        std::vector<std::pair<double, std::int32_t>> next;
        for (const auto& entry : queue) {
            const std::int32_t t = entry.second;
            if (!m.alive[t]) continue;
            ++r.tried;
            Cavity best;
            Vec3 bestP;
            double bestBad = std::numeric_limits<double>::infinity();
            // Candidate cavities: the tet grown by 1–3 rings of face neighbours, and the ball of
            // tets around each of its edges (a crease sliver's interior edge: the star must replace
            // the whole ring around it).
            std::vector<std::vector<std::int32_t>> candidates;
            for (int rings = 1; rings <= 3; ++rings) candidates.push_back(grow(m, t, rings));
            const std::vector<std::int32_t> near = candidates.back(); // a copy: candidates grows below
            static const int edgeEnds[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
            for (const auto& e : edgeEnds) {
                if (!options.edgeBalls) break;
                const std::int32_t u = m.tets[t][e[0]], v = m.tets[t][e[1]];
                std::vector<std::int32_t> ball;
                for (std::int32_t x : near) {
                    const Tet& X = m.tets[x];
                    if (std::find(X.begin(), X.end(), u) != X.end() && std::find(X.begin(), X.end(), v) != X.end())
                        ball.push_back(x);
                }
                if (ball.size() > 1) candidates.push_back(std::move(ball));
            }
            for (auto& ts : candidates) {
                if (bestBad <= 1) break;
                Cavity c;
                c.targets = targets;
                if (ts.size() > 64 || !buildCavity(m, std::move(ts), c)) continue;
                Vec3 p;
                const double b = bestPoint(m, c, p);
                if (b < bestBad && b * options.minGain < c.oldBad) bestBad = b, bestP = p, best = std::move(c);
            }
            if (!(bestBad < std::numeric_limits<double>::infinity())) continue;
            const std::size_t first = m.tets.size();
            replaceByStar(m, best, bestP);
            ++r.improved;
            bad.resize(m.tets.size());
            for (std::size_t u = first; u < m.tets.size(); ++u) {
                bad[u] = badnessOf(static_cast<std::int32_t>(u));
                if (bad[u] > 1 && !hopeless(static_cast<std::int32_t>(u))) next.emplace_back(-bad[u], static_cast<std::int32_t>(u));
                const std::int32_t o = m.nb[u][std::find(m.tets[u].begin(), m.tets[u].end(),
                                                         static_cast<std::int32_t>(m.pts.size() - 1)) - m.tets[u].begin()];
                if (o >= 0) bad[o] = badnessOf(o); // its face towards the star changed neighbour
            }
        }
        queue.swap(next);
    }
    count(r.worstAfter, r.badAfter);
    r.addedPoints = r.improved;
    worstFaceSkewness(m, options.skewnessTarget, r);
    std::vector<Tet> kept;
    kept.reserve(m.tets.size());
    for (std::size_t t = 0; t < m.tets.size(); ++t)
        if (m.alive[t]) kept.push_back(m.tets[t]);
    tets.swap(kept);
    return r;
}

} // namespace eiko
