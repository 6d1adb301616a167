// eikomesh — point welding by a sorted cell grid and union-find.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Weld.h"
#include "surface/UnionFind.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <vector>

namespace eiko {

namespace {

/// Face f's corners mapped to their cluster roots with repeats removed (a corner equal to the one before
/// it, cyclically); m receives how many are left: < 3 means the face collapsed to a segment or a point.
Surface::Face collapsed(const Surface::Face& f, UnionFind& uf, int& m)
{
    Surface::Face g{-1, -1, -1, -1};
    m = 0;
    const int a = Surface::arity(f);
    for (int k = 0; k < a; ++k) {
        const std::int32_t r = uf.find(f[k]);
        if (m == 0 || g[m - 1] != r) g[m++] = r;
    }
    while (m > 1 && g[m - 1] == g[0]) g[--m] = -1;
    if (m == 4 && (g[0] == g[2] || g[1] == g[3])) m = 0; // a bow tie (a, b, a, c): no area either
    if (m < 3) g = {-1, -1, -1, -1};
    return g;
}

/// The clusters whose root is cut merge identical points only (sorted, so equal coordinates are neighbours).
void identicalOnly(const Surface& s, UnionFind& uf, const std::vector<char>& cut)
{
    const std::size_t n = s.points.size();
    UnionFind next(n);
    std::vector<std::int32_t> exact;
    for (std::size_t i = 0; i < n; ++i) {
        const std::int32_t r = uf.find(static_cast<std::int32_t>(i));
        if (!cut[r]) next.unite(static_cast<std::int32_t>(i), r);
        else exact.push_back(static_cast<std::int32_t>(i));
    }
    std::sort(exact.begin(), exact.end(), [&](std::int32_t a, std::int32_t b) {
        const Vec3 &p = s.points[a], &q = s.points[b];
        return std::tie(p.x(), p.y(), p.z(), a) < std::tie(q.x(), q.y(), q.z(), b);
    });
    for (std::size_t i = 1; i < exact.size(); ++i)
        if (s.points[exact[i]] == s.points[exact[i - 1]]) next.unite(exact[i], exact[i - 1]);
    uf = std::move(next);
}

/// A cluster of points within the tolerance that holds two distinct corners of one face collapses that
/// face. It may: a UV sphere's pole copies 1e-16 apart, the corners of an exported needle rounded together,
/// where the dropped faces had no area to lose. It must not where the merge pinches or folds the surface (a
/// wing's trailing edge 3e-6 thick, welded at 1e-7 of a wind tunnel's diagonal, would join the two sides at
/// some stations only). So such a cluster keeps its merge only if, with the collapsed faces dropped, every
/// edge at its point has one face each way and those faces make one fan; otherwise it merges identical
/// points only. Rounds repeat as undoing one cluster can change a neighbouring cluster's faces.
void settleCollapsingClusters(const Surface& s, UnionFind& uf)
{
    const std::size_t n = s.points.size();
    // Clusters that collapse a face whose corners are not all identical points (usually none: nothing
    // below is built then, as a 10 M-triangle STL's 30 M unwelded points would make it costly).
    auto collapsingRoots = [&] {
        std::vector<std::int32_t> roots;
        for (const auto& f : s.faces) {
            const int m = Surface::arity(f);
            for (int k = 0; k < m; ++k)
                for (int l = k + 1; l < m; ++l)
                    if (f[k] != f[l] && s.points[f[k]] != s.points[f[l]] && uf.find(f[k]) == uf.find(f[l]))
                        roots.push_back(uf.find(f[k]));
        }
        std::sort(roots.begin(), roots.end());
        roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
        return roots;
    };
    std::vector<std::int32_t> roots = collapsingRoots();
    if (roots.empty()) return;
    std::vector<std::int32_t> start(n + 1, 0), incident;
    for (const auto& f : s.faces)
        for (int k = 0; k < Surface::arity(f); ++k) ++start[f[k] + 1];
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    incident.resize(static_cast<std::size_t>(start[n]));
    {
        std::vector<std::int32_t> at(start.begin(), start.end() - 1);
        for (std::size_t f = 0; f < s.faces.size(); ++f)
            for (int k = 0; k < Surface::arity(s.faces[f]); ++k) incident[at[s.faces[f][k]]++] = static_cast<std::int32_t>(f);
    }
    for (int round = 0; round < 8 && !roots.empty(); ++round) {
        // (root, member) pairs of the collapsing clusters, grouped by root.
        std::vector<std::array<std::int32_t, 2>> members;
        for (std::size_t i = 0; i < n; ++i) {
            const std::int32_t r = uf.find(static_cast<std::int32_t>(i));
            if (std::binary_search(roots.begin(), roots.end(), r)) members.push_back({r, static_cast<std::int32_t>(i)});
        }
        std::sort(members.begin(), members.end());
        std::vector<std::int32_t> undo;
        for (const std::int32_t r : roots) {
            // The faces around r after the merge: each contributes its edge leaving r and its edge entering r.
            std::vector<std::int32_t> faces;
            auto m0 = std::lower_bound(members.begin(), members.end(), std::array<std::int32_t, 2>{r, 0});
            for (auto it = m0; it != members.end() && (*it)[0] == r; ++it)
                for (std::int32_t j = start[(*it)[1]]; j < start[(*it)[1] + 1]; ++j) faces.push_back(incident[j]);
            std::sort(faces.begin(), faces.end());
            faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
            std::vector<std::array<std::int32_t, 2>> fan; // (point after r, point before r) per face
            for (const std::int32_t f : faces) {
                int m = 0;
                const Surface::Face g = collapsed(s.faces[f], uf, m);
                for (int k = 0; k < m; ++k)
                    if (g[k] == r) fan.push_back({g[(k + 1) % m], g[(k + m - 1) % m]});
            }
            // One face each way per edge: each neighbour is once an "after" and once a "before", and
            // walking after -> the face whose before it is goes round all of them in one cycle.
            bool ok = fan.size() >= 3;
            std::vector<std::int32_t> afters, befores;
            for (const auto& e : fan) afters.push_back(e[0]), befores.push_back(e[1]);
            std::sort(afters.begin(), afters.end());
            std::sort(befores.begin(), befores.end());
            ok = ok && afters == befores && std::adjacent_find(afters.begin(), afters.end()) == afters.end();
            if (ok) {
                std::size_t walked = 1;
                std::size_t cur = 0;
                while (walked <= fan.size()) {
                    std::size_t next = fan.size();
                    for (std::size_t i = 0; i < fan.size(); ++i)
                        if (fan[i][1] == fan[cur][0]) next = i;
                    if (next == fan.size() || next == 0) break;
                    cur = next;
                    ++walked;
                }
                ok = walked == fan.size();
            }
            if (!ok) undo.push_back(r);
        }
        if (undo.empty()) return;
        std::vector<char> cut(n, 0);
        for (const std::int32_t r : undo) cut[r] = 1;
        identicalOnly(s, uf, cut);
        roots = collapsingRoots();
    }
    // Still unsettled after the rounds: no cluster collapses a face of distinct points.
    std::vector<char> cut(n, 0);
    for (const std::int32_t r : roots) cut[r] = 1;
    identicalOnly(s, uf, cut);
}

} // namespace

std::size_t weldPoints(Surface& s, double tol, std::size_t* dropped)
{
    const std::size_t n = s.points.size();
    if (n == 0) return 0;
    UnionFind uf(n);
    using Key = std::array<std::int64_t, 3>;
    Vec3 lo, hi;
    s.bounds(lo, hi);
    // Cell keys must fit in 64 bits; a tolerance that small is identical coordinates anyway.
    if (!(std::isfinite(tol) && (hi - lo).maxCoeff() / tol <= 1e14)) tol = 0;
    if (!(tol > 0)) {
        identicalOnly(s, uf, std::vector<char>(n, 1));
    } else {
        // Cells of 16 tol, sorted: a point only looks into a neighbouring cell along the axes where
        // it lies within tol of the cell's side, so almost every point meets only its own cell.
        const double cell = 16.0 * tol;
        struct Entry {
            Key key;
            std::int32_t id;
        };
        std::vector<Entry> e(n);
        for (std::size_t i = 0; i < n; ++i) {
            for (int k = 0; k < 3; ++k) e[i].key[k] = static_cast<std::int64_t>(std::floor((s.points[i][k] - lo[k]) / cell));
            e[i].id = static_cast<std::int32_t>(i);
        }
        std::sort(e.begin(), e.end(), [](const Entry& x, const Entry& y) { return x.key != y.key ? x.key < y.key : x.id < y.id; });
        // Runs of equal keys, found by binary search on the sorted entries.
        auto run = [&](const Key& k) {
            auto lb = std::lower_bound(e.begin(), e.end(), k, [](const Entry& x, const Key& v) { return x.key < v; });
            auto ub = lb;
            while (ub != e.end() && ub->key == k) ++ub;
            return std::make_pair(lb, ub);
        };
        const double tol2 = tol * tol;
        std::size_t b = 0;
        while (b < n) {
            std::size_t m = b + 1;
            while (m < n && e[m].key == e[b].key) ++m;
            // Within the cell: sweep along x.
            std::vector<std::int32_t> ids;
            ids.reserve(m - b);
            for (std::size_t i = b; i < m; ++i) ids.push_back(e[i].id);
            std::sort(ids.begin(), ids.end(), [&](std::int32_t x, std::int32_t y) { return s.points[x].x() < s.points[y].x(); });
            for (std::size_t i = 0; i < ids.size(); ++i)
                for (std::size_t j = i + 1; j < ids.size() && s.points[ids[j]].x() - s.points[ids[i]].x() <= tol; ++j)
                    if ((s.points[ids[i]] - s.points[ids[j]]).squaredNorm() <= tol2) uf.unite(ids[i], ids[j]);
            // Across cell sides: from points within tol of a side, into the cells beyond it; of
            // each pair of cells only the lexicographically forward offset is visited.
            const Key& kc = e[b].key;
            const double reach = 1.01 * tol; // generous against rounding in the cell keys
            for (std::size_t i = b; i < m; ++i) {
                const Vec3& p = s.points[e[i].id];
                int from[3], to[3];
                for (int k = 0; k < 3; ++k) {
                    const double x = p[k] - lo[k];
                    from[k] = x - reach < kc[k] * cell ? -1 : 0;
                    to[k] = x + reach >= (kc[k] + 1) * cell ? 1 : 0;
                }
                for (int dx = from[0]; dx <= to[0]; ++dx)
                    for (int dy = from[1]; dy <= to[1]; ++dy)
                        for (int dz = from[2]; dz <= to[2]; ++dz) {
                            const int firstNonZero = dx != 0 ? dx : dy != 0 ? dy : dz;
                            if (firstNonZero <= 0) continue; // (0,0,0) or a backward offset
                            const auto [first, last] = run(Key{kc[0] + dx, kc[1] + dy, kc[2] + dz});
                            for (auto it = first; it != last; ++it)
                                if ((p - s.points[it->id]).squaredNorm() <= tol2) uf.unite(e[i].id, it->id);
                        }
            }
            b = m;
        }
    }
    if (tol > 0) settleCollapsingClusters(s, uf);
    // Remap faces to cluster roots and drop what collapsed, then keep only referenced points (in order of
    // first index).
    std::vector<std::int32_t> newId(n, -1);
    std::vector<char> used(n, 0);
    std::size_t kept = 0;
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        int m = 0;
        const Surface::Face g = collapsed(s.faces[f], uf, m);
        if (m < 3) continue;
        s.faces[kept] = g;
        if (!s.facePatch.empty()) s.facePatch[kept] = s.facePatch[f];
        ++kept;
        for (int k = 0; k < m; ++k) used[g[k]] = 1;
    }
    if (dropped) *dropped = s.faces.size() - kept;
    s.faces.resize(kept);
    if (!s.facePatch.empty()) s.facePatch.resize(kept);
    std::vector<Vec3> pts;
    pts.reserve(static_cast<std::size_t>(std::count(used.begin(), used.end(), char(1)))); // exact: a 10 M-triangle STL keeps 1/6 of its points
    for (std::size_t i = 0; i < n; ++i)
        if (used[i]) {
            newId[i] = static_cast<std::int32_t>(pts.size());
            pts.push_back(s.points[i]);
        }
    for (auto& f : s.faces)
        for (int k = 0; k < Surface::arity(f); ++k) f[k] = newId[f[k]];
    const std::size_t removed = n - pts.size();
    s.points = std::move(pts);
    return removed;
}

std::size_t dropRepeatedFaces(Surface& s)
{
    // Each face as its corners rotated to start at the lowest index: equal keys, same face same way round.
    std::vector<std::pair<Surface::Face, std::int32_t>> keys(s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        Surface::Face k = s.faces[f];
        const int m = Surface::arity(k);
        std::rotate(k.begin(), std::min_element(k.begin(), k.begin() + m), k.begin() + m);
        keys[f] = {k, static_cast<std::int32_t>(f)};
    }
    std::sort(keys.begin(), keys.end());
    std::vector<char> repeat(s.faces.size(), 0);
    std::size_t n = 0;
    for (std::size_t i = 1; i < keys.size(); ++i)
        if (keys[i].first == keys[i - 1].first) repeat[keys[i].second] = 1, ++n;
    if (n == 0) return 0;
    std::size_t kept = 0;
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        if (repeat[f]) continue;
        s.faces[kept] = s.faces[f];
        if (!s.facePatch.empty()) s.facePatch[kept] = s.facePatch[f];
        ++kept;
    }
    s.faces.resize(kept);
    if (!s.facePatch.empty()) s.facePatch.resize(kept);
    return n;
}

} // namespace eiko
