// eikomesh — the core by subdomains (see Subdomains.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Subdomains.h"

#include "common/Keys.h"
#include "common/Log.h"
#include "core/Partition.h"
#include "quality/CellGeometry.h"

#include <algorithm>
#include <functional>
#include <cerrno>
#include <sstream>
#include <unordered_map>


namespace eiko {

namespace {

using OpenFaces = std::unordered_map<TriKey, std::int64_t, TriKeyHash>; // face -> 4 * tet + corner

/// Appends the tets of the piece output `r` with keep[t] == 1 to `all`: r's points v < global.size()
/// are global[v], the others (Steiner points, seeds) are appended when a kept tet first uses them.
/// A face without a neighbour in r waits in `open` for the piece on its other side (PLC faces stay).
void appendPiece(TetOutput& all, OpenFaces& open, const TetOutput& r, const std::vector<std::int8_t>& keep,
                 const std::vector<std::int32_t>& global)
{
    const int nLocal = static_cast<int>(global.size());
    std::vector<std::int32_t> toGlobal(r.numberofpoints, -1);
    for (int v = 0; v < nLocal; ++v) toGlobal[v] = global[v];
    auto id = [&](int v) {
        if (toGlobal[v] < 0) {
            toGlobal[v] = static_cast<std::int32_t>(all.points.size() / 3);
            all.points.insert(all.points.end(), r.pointlist + 3 * v, r.pointlist + 3 * v + 3);
        }
        return toGlobal[v];
    };
    std::vector<std::int32_t> tetId(r.numberoftetrahedra, -1);
    std::int64_t next = static_cast<std::int64_t>(all.tets.size() / 4);
    for (int t = 0; t < r.numberoftetrahedra; ++t)
        if (keep[t] == 1) tetId[t] = static_cast<std::int32_t>(next++);
    for (int t = 0; t < r.numberoftetrahedra; ++t) {
        if (tetId[t] < 0) continue;
        const int* v = r.tetrahedronlist + 4 * t;
        for (int j = 0; j < 4; ++j) all.tets.push_back(id(v[j]));
        for (int j = 0; j < 4; ++j) {
            const int u = r.neighborlist[4 * t + j];
            const std::int32_t nb = u >= 0 && u < r.numberoftetrahedra ? tetId[u] : -1;
            all.neighbors.push_back(nb);
            if (nb >= 0) continue;
            std::int32_t f[3], k = 0;
            for (int i = 0; i < 4; ++i)
                if (i != j) f[k++] = toGlobal[v[i]];
            const TriKey key = triKey(f[0], f[1], f[2]);
            auto it = open.find(key);
            if (it == open.end()) { // a PLC face, or the first side of an interface
                open.emplace(key, 4 * static_cast<std::int64_t>(tetId[t]) + j);
            } else {
                all.neighbors.back() = static_cast<int>(it->second / 4);
                all.neighbors[it->second] = tetId[t];
                open.erase(it);
            }
        }
    }
}

/// A piece's TetGen output made usable: a run that failed on TetGen's coplanarity tolerance is repeated
/// with one near round-off (as for the whole PLC, core/Core.cpp), and status 2 when the run dropped or
/// moved one of the piece's input points (points[global[v]] for its first global.size() points).
void retryAndVerify(TetOutput& r, const std::string& switches, const std::function<void(tetgenio&)>& fill,
                    const std::vector<Vec3>& points, const std::vector<std::int32_t>& global)
{
    if (tetgenToleranceFailure(r.status)) {
        tetgenio in;
        fill(in);
        r = runTetgen(switches + "T1e-15", in);
    }
    const int nLocal = static_cast<int>(global.size());
    if (r.status == 0 && r.numberofpoints < nLocal) r.status = 2;
    for (int v = 0; r.status == 0 && v < nLocal; ++v)
        for (int k = 0; k < 3; ++k)
            if (r.pointlist[3 * v + k] != points[global[v]][k]) r.status = 2; // moved an input point
}

} // namespace

TetSet toTetSet(const TetOutput& out, const std::vector<std::int8_t>& side)
{
    TetSet m;
    m.points.resize(out.numberofpoints);
    for (int v = 0; v < out.numberofpoints; ++v)
        m.points[v] = Vec3(out.pointlist[3 * v], out.pointlist[3 * v + 1], out.pointlist[3 * v + 2]);
    std::vector<std::int32_t> index(out.numberoftetrahedra, -1);
    for (int t = 0; t < out.numberoftetrahedra; ++t)
        if (side.empty() || side[t] == 1) {
            index[t] = static_cast<std::int32_t>(m.tets.size());
            const int* v = out.tetrahedronlist + 4 * t;
            m.tets.push_back({v[0], v[1], v[2], v[3]});
        }
    m.nbs.resize(m.tets.size());
    for (int t = 0; t < out.numberoftetrahedra; ++t)
        if (index[t] >= 0)
            for (int j = 0; j < 4; ++j) {
                const int u = out.neighborlist ? out.neighborlist[4 * t + j] : -1;
                m.nbs[index[t]][j] = u >= 0 && u < out.numberoftetrahedra ? index[u] : -1;
            }
    return m;
}

TetOutput fromTetSet(const TetSet& set)
{
    TetOutput out;
    out.points.reserve(3 * set.points.size());
    for (const Vec3& x : set.points) out.points.insert(out.points.end(), {x[0], x[1], x[2]});
    out.tets.reserve(4 * set.tets.size());
    out.neighbors.reserve(4 * set.tets.size());
    for (std::size_t t = 0; t < set.tets.size(); ++t) {
        out.tets.insert(out.tets.end(), set.tets[t].begin(), set.tets[t].end());
        out.neighbors.insert(out.neighbors.end(), set.nbs[t].begin(), set.nbs[t].end());
    }
    out.status = 0;
    out.bind();
    return out;
}

int refinePieces(const TetSet& set, const std::vector<std::int32_t>& part, int parts, const std::vector<char>& refine,
                 const std::string& switches, int jobs, const std::string& where, bool verbose, TetOutput& all)
{
    const std::vector<Vec3>& points = set.points;
    const std::vector<std::array<std::int32_t, 4>>& tets = set.tets;
    const std::vector<std::array<std::int32_t, 4>>& nbs = set.nbs;
    std::vector<std::vector<std::int32_t>> members(parts);
    for (std::size_t t = 0; t < tets.size(); ++t) members[part[t]].push_back(static_cast<std::int32_t>(t));

    // One piece's PLC: local point ids (its vertices, boundary ones and interior ones alike), its
    // boundary triangles oriented away from its tets.
    struct Piece {
        std::vector<std::int32_t> global; // local -> whole's point id
        std::vector<Tri> tris;            // local ids
    };
    auto makePiece = [&](int p) {
        Piece pc;
        std::unordered_map<std::int32_t, std::int32_t> local;
        auto id = [&](std::int32_t g) {
            auto it = local.emplace(g, static_cast<std::int32_t>(pc.global.size()));
            if (it.second) pc.global.push_back(g);
            return it.first->second;
        };
        for (const std::int32_t t : members[p])
            for (int j = 0; j < 4; ++j) {
                const std::int32_t u = nbs[t][j];
                id(tets[t][j]);
                if (u >= 0 && part[u] == p) continue;
                std::int32_t f[3], k = 0;
                for (int i = 0; i < 4; ++i)
                    if (i != j) f[k++] = tets[t][i];
                const Vec3 n = (points[f[1]] - points[f[0]]).cross(points[f[2]] - points[f[0]]);
                if (n.dot(points[tets[t][j]] - points[f[0]]) > 0) std::swap(f[1], f[2]);
                pc.tris.push_back({id(f[0]), id(f[1]), id(f[2])});
            }
        return pc;
    };
    auto fill = [](const Piece& pc, const std::vector<Vec3>& pts, tetgenio& in) {
        in.firstnumber = 0;
        in.numberofpoints = static_cast<int>(pc.global.size());
        in.pointlist = new REAL[pc.global.size() * 3];
        for (std::size_t i = 0; i < pc.global.size(); ++i)
            for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = pts[pc.global[i]][k];
        setTriangleFacets(in, pc.tris);
    };

    all = TetOutput{};
    // Reserved for the copied pieces and ~1.25x the refined ones: growing by doubling could hold
    // twice the mesh (refineAroundInterfaces copies nearly all of it).
    std::size_t copied = 0;
    for (int p = 0; p < parts; ++p)
        if (!refine[p]) copied += members[p].size();
    const std::size_t expect = copied + (tets.size() - copied) * 5 / 4 + 1024;
    all.tets.reserve(4 * expect);
    all.neighbors.reserve(4 * expect);
    all.points.reserve(3 * (points.size() + (tets.size() - copied) / 2 + 1024));
    for (const Vec3& x : points) all.points.insert(all.points.end(), {x[0], x[1], x[2]});
    OpenFaces open;
    // A pool of `jobs` TetGen children; outputs are merged in piece order, so the mesh does not depend
    // on which finished first.
    std::vector<Piece> pieces(parts);
    TetgenPool pool(parts, jobs, switches, [&](int p, tetgenio& in) {
        if (!refine[p] || members[p].empty()) return false; // copied as it is, below / nothing to mesh
        pieces[p] = makePiece(p);
        fill(pieces[p], points, in);
        return true;
    });
    std::vector<std::int32_t> copiedId(refine.size() == static_cast<std::size_t>(parts) &&
                                               std::find(refine.begin(), refine.end(), 0) != refine.end()
                                           ? tets.size()
                                           : 0,
                                       -1);
    for (int p = 0; p < parts; ++p) {
        if (!refine[p]) {
            // A piece kept as it is: its tets and their neighbours within it, joined at its boundary.
            std::int64_t next = static_cast<std::int64_t>(all.tets.size() / 4);
            for (const std::int32_t t : members[p]) copiedId[t] = static_cast<std::int32_t>(next++);
            for (const std::int32_t t : members[p]) {
                for (int j = 0; j < 4; ++j) all.tets.push_back(tets[t][j]);
                for (int j = 0; j < 4; ++j) {
                    const std::int32_t u = nbs[t][j];
                    all.neighbors.push_back(u >= 0 && part[u] == p ? copiedId[u] : -1);
                    if (u >= 0 && part[u] == p) continue;
                    std::int32_t f[3], k = 0;
                    for (int i = 0; i < 4; ++i)
                        if (i != j) f[k++] = tets[t][i];
                    const TriKey key = triKey(f[0], f[1], f[2]);
                    auto it = open.find(key);
                    if (it == open.end()) {
                        open.emplace(key, 4 * static_cast<std::int64_t>(copiedId[t]) + j);
                    } else {
                        all.neighbors.back() = static_cast<int>(it->second / 4);
                        all.neighbors[it->second] = copiedId[t];
                        open.erase(it);
                    }
                }
            }
            continue;
        }
        TetOutput r = pool.take(p);
        if (members[p].empty()) continue;
        {
            const Piece& pc = pieces[p];
            retryAndVerify(r, switches, [&](tetgenio& in) { fill(pc, points, in); }, points, pc.global);
            if (r.status != 0) {
                logInfo("core fill: subdomain " + std::to_string(p) + " failed (" + tetgenReason(r) + ")");
                return r.status;
            }
            const int nLocal = static_cast<int>(pc.global.size());
            if (verbose) {
                Vec3 lo = points[pc.global[0]], hi = lo;
                for (const std::int32_t g : pc.global) lo = lo.cwiseMin(points[g]), hi = hi.cwiseMax(points[g]);
                logInfo("core fill: subdomain " + std::to_string(p) + ": " + std::to_string(members[p].size()) +
                        " tets before, " + std::to_string(pc.tris.size()) + " boundary triangles, " +
                        std::to_string(r.numberofpoints - nLocal) + " Steiner points, box " + formatPoint(lo) + " – " + formatPoint(hi));
            }
            const std::vector<std::int8_t> keep = fluidSide(r, pc.tris, nLocal, where);
            appendPiece(all, open, r, keep, pc.global);
        }
        pieces[p] = Piece{};
    }
    // Every interface face found its other side and every outer face is there once: else a piece's
    // output does not fill its boundary (the caller falls back to one run).
    std::size_t outer = 0;
    for (const auto& n : nbs)
        for (int j = 0; j < 4; ++j) outer += n[j] < 0;
    if (open.size() != outer) {
        logInfo("core fill: the refined subdomains leave " + std::to_string(open.size()) + " open faces for " +
                std::to_string(outer) + " on the boundary");
        return 2;
    }
    all.status = 0;
    all.bind();
    return 0;
}

TetOutput refineAroundInterfaces(TetOutput all, const std::vector<char>& onInterface, const std::string& switches,
                                 int jobs, const std::string& where, bool verbose)
{
    Stopwatch again;
    TetSet set = toTetSet(all, {});
    std::vector<std::int32_t> secondPart(set.tets.size(), 1);
    std::vector<std::int32_t> frontier;
    for (std::size_t t = 0; t < set.tets.size(); ++t) {
        const auto& v = set.tets[t];
        bool touches = false;
        for (int i = 0; i < 4; ++i)
            touches |= static_cast<std::size_t>(v[i]) < onInterface.size() && onInterface[v[i]];
        if (!touches) continue;
        if (foamCellAspectRatio(CellType::Tet, [&](int i) { return set.points[v[i]]; }) > 100)
            secondPart[t] = 0, frontier.push_back(static_cast<std::int32_t>(t));
    }
    const std::size_t bad = frontier.size();
    if (!bad) return all;
    all = TetOutput{}; // the set holds the same mesh (issue #7: GBs at 10 M surface triangles)
    for (int ring = 0; ring < 3; ++ring) {
        std::vector<std::int32_t> next;
        for (const std::int32_t t : frontier)
            for (int j = 0; j < 4; ++j) {
                const std::int32_t u = set.nbs[t][j];
                if (u >= 0 && secondPart[u]) secondPart[u] = 0, next.push_back(u);
            }
        frontier.swap(next);
    }
    std::size_t region = 0;
    for (auto p : secondPart) region += p == 0;
    TetOutput fixed;
    if (const int status = refinePieces(set, secondPart, 2, {1, 0}, switches, jobs, where, verbose, fixed)) {
        logInfo("core fill: refining around the bad tets at the interfaces failed (" + tetgenReason(status) +
                "); kept as they were");
        return fromTetSet(set);
    }
    logInfo("core fill: " + std::to_string(bad) + " tets past aspect ratio 100 at the interfaces: their neighbourhoods (" +
            std::to_string(region) + " tets) refined again as one piece → " +
            std::to_string(fixed.numberoftetrahedra - (set.tets.size() - region)) + " tets (" +
            std::to_string(again.seconds()) + " s)");
    return fixed;
}

TetOutput refineBySubdomains(const TetOutput& whole, const std::vector<Tri>& tris, int numPlcPoints,
                             const std::string& switches, int parts, int jobs, const std::string& where,
                             bool verbose)
{
    Stopwatch watch;
    TetSet set = toTetSet(whole, fluidSide(whole, tris, numPlcPoints, where));
    PartitionReport pr;
    const std::vector<std::int32_t> part = partitionTets(set.points, set.tets, set.nbs, parts, kInterfaceRadiusEdge, 6, &pr);
    std::ostringstream msg;
    msg << "core fill: " << parts << " subdomains of " << set.tets.size() << " unrefined tets, " << pr.interfaceFaces
        << " interface faces (" << pr.badBefore << " → " << pr.badAfter << " past radius-edge " << kInterfaceRadiusEdge
        << ", " << pr.moved << " tets moved)";
    logInfo(msg.str());
    std::vector<char> onInterface(set.points.size(), 0);
    for (std::size_t t = 0; t < set.tets.size(); ++t)
        for (int j = 0; j < 4; ++j) {
            const std::int32_t u = set.nbs[t][j];
            if (u < 0 || part[u] == part[t]) continue;
            for (int i = 0; i < 4; ++i)
                if (i != j) onInterface[set.tets[t][i]] = 1;
        }
    TetOutput all;
    if (const int status = refinePieces(set, part, parts, std::vector<char>(parts, 1), switches, jobs, where, verbose, all)) {
        TetOutput failed;
        failed.status = status;
        return failed;
    }
    logInfo("core fill: " + std::to_string(parts) + " subdomains refined: " + std::to_string(all.numberoftetrahedra) +
            " tets, " + std::to_string(all.numberofpoints - set.points.size()) + " Steiner points (" +
            std::to_string(watch.seconds()) + " s)");

    return refineAroundInterfaces(std::move(all), onInterface, switches, jobs, where, verbose);
}


} // namespace eiko

namespace eiko {

TetOutput refineByPlaneCuts(const PlcPieces& pieces, std::size_t numPlcTris, const std::vector<Vec3>& seeds,
                            const std::vector<double>& seedSize, const std::string& switches, int jobs,
                            const std::string& where, bool verbose)
{
    Stopwatch watch;
    const int parts = static_cast<int>(pieces.tris.size());
    std::vector<std::vector<std::int32_t>> pieceSeeds(parts);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        const std::int32_t p = pieces.pieceOf(seeds[i], 0.7 * seedSize[i]);
        if (p >= 0) pieceSeeds[p].push_back(static_cast<std::int32_t>(i));
    }
    struct Piece {
        std::vector<std::int32_t> global; // local -> pieces.points id
        std::vector<Tri> tris;            // local ids
    };
    std::vector<Piece> local(parts);
    auto makePiece = [&](int p) {
        Piece pc;
        std::unordered_map<std::int32_t, std::int32_t> id;
        for (const Tri& t : pieces.tris[p]) {
            Tri l;
            for (int k = 0; k < 3; ++k) {
                auto it = id.emplace(t[k], static_cast<std::int32_t>(pc.global.size()));
                if (it.second) pc.global.push_back(t[k]);
                l[k] = it.first->second;
            }
            pc.tris.push_back(l);
        }
        return pc;
    };
    auto fill = [&](int p, tetgenio& in) {
        const Piece& pc = local[p];
        const std::size_t n = pc.global.size() + pieceSeeds[p].size();
        in.firstnumber = 0;
        in.numberofpoints = static_cast<int>(n);
        in.pointlist = new REAL[3 * n];
        for (std::size_t i = 0; i < n; ++i) {
            const Vec3& x = i < pc.global.size() ? pieces.points[pc.global[i]] : seeds[pieceSeeds[p][i - pc.global.size()]];
            for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = x[k];
        }
        setTriangleFacets(in, pc.tris);
    };
    TetgenPool pool(parts, jobs, switches, [&](int p, tetgenio& in) {
        local[p] = makePiece(p);
        fill(p, in);
        return true;
    });
    TetOutput all;
    all.points.reserve(3 * pieces.points.size());
    for (const Vec3& x : pieces.points) all.points.insert(all.points.end(), {x[0], x[1], x[2]});
    OpenFaces open;
    int bounded = 0; // pieces whose quality refinement stopped at its bound
    for (int p = 0; p < parts; ++p) {
        TetOutput r = pool.take(p);
        const Piece& pc = local[p];
        retryAndVerify(r, switches, [&](tetgenio& in) { fill(p, in); }, pieces.points, pc.global);
        const int nLocal = static_cast<int>(pc.global.size());
        if (r.status != 0) {
            logInfo("core fill: plane-cut piece " + std::to_string(p) + " failed (" + tetgenReason(r) + ")");
            TetOutput failed;
            failed.status = r.status;
            return failed;
        }
        // Progress, and the per-piece cost that varies 20-fold between pieces (benchmarks/scale_NOTES.md).
        std::ostringstream m;
        m << "core fill: piece " << p + 1 << " of " << parts << ": " << pc.tris.size() << " boundary triangles, "
          << pieceSeeds[p].size() << " seeds -> " << r.numberoftetrahedra << " tets, "
          << r.numberofpoints - nLocal - static_cast<int>(pieceSeeds[p].size()) << " Steiner points in "
          << r.seconds << " s" << (r.qualityBounded ? ", its quality refinement stopped at the bound" : "");
        logInfo(m.str());
        bounded += r.qualityBounded;
        appendPiece(all, open, r, fluidSide(r, pc.tris, nLocal, where), pc.global);
        local[p] = Piece{};
    }
    // Every cap face found its other side and every PLC face is there once.
    if (open.size() != numPlcTris) {
        logInfo("core fill: the plane-cut pieces leave " + std::to_string(open.size()) + " open faces for " +
                std::to_string(numPlcTris) + " on the boundary");
        TetOutput failed;
        failed.status = 2;
        return failed;
    }
    all.status = 0;
    all.bind();
    logInfo("core fill: " + std::to_string(parts) + " plane-cut pieces meshed: " + std::to_string(all.numberoftetrahedra) +
            " tets (" + std::to_string(watch.seconds()) + " s)" +
            (bounded ? "; the quality refinement of " + std::to_string(bounded) + " stopped at its bound (core/TetgenRun.cpp), "
                       "the sliver removal takes their bad tets" : std::string()));
    std::vector<char> onInterface(pieces.points.size(), 0);
    for (const Tri& t : pieces.caps)
        for (const std::int32_t g : t) onInterface[g] = 1;
    return refineAroundInterfaces(std::move(all), onInterface, switches, jobs, where, verbose);
}

} // namespace eiko
