// eikomesh — validity checks of a hybrid volume mesh: conformity, corner Jacobians, closed boundary,
// boundary == input surface, volume balance (divergence theorem).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "mesh/MeshCheck.h"

#include "common/Keys.h"
#include "mesh/FaceNeighbours.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

namespace eiko {

namespace {

constexpr std::size_t kMaxWhere = 5;

const CellFaceTable kTet = {4, {3, 3, 3, 3}, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}}};
const CellFaceTable kPyramid = {5, {4, 3, 3, 3, 3}, {{0, 3, 2, 1}, {0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}}};
const CellFaceTable kWedge = {5, {3, 3, 4, 4, 4}, {{0, 2, 1}, {3, 4, 5}, {0, 1, 4, 3}, {1, 2, 5, 4}, {2, 0, 3, 5}}};
const CellFaceTable kHex = {6,
                            {4, 4, 4, 4, 4, 4},
                            {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};

/// Corner Jacobians: for corner i, the three neighbours (a, b, c) with det(a-i, b-i, c-i) > 0 on a
/// valid cell. The pyramid apex (4 edges) is covered by the base corners' tets.
struct CornerTable {
    int n;
    int nb[8][4];
};
const CornerTable kTetCorners = {4, {{0, 1, 2, 3}, {1, 2, 0, 3}, {2, 0, 1, 3}, {3, 0, 2, 1}}};
const CornerTable kPyramidCorners = {4, {{0, 1, 3, 4}, {1, 2, 0, 4}, {2, 3, 1, 4}, {3, 0, 2, 4}}};
const CornerTable kWedgeCorners = {6, {{0, 1, 2, 3}, {1, 2, 0, 4}, {2, 0, 1, 5}, {3, 5, 4, 0}, {4, 3, 5, 1}, {5, 4, 3, 2}}};
const CornerTable kHexCorners = {8,
                                 {{0, 1, 3, 4}, {1, 2, 0, 5}, {2, 3, 1, 6}, {3, 0, 2, 7},
                                  {4, 7, 5, 0}, {5, 4, 6, 1}, {6, 5, 7, 2}, {7, 6, 4, 3}}};

const CornerTable& cellCorners(CellType t)
{
    switch (t) {
    case CellType::Tet: return kTetCorners;
    case CellType::Pyramid: return kPyramidCorners;
    case CellType::Wedge: return kWedgeCorners;
    case CellType::Hex: return kHexCorners;
    }
    return kTetCorners;
}

inline FaceKey sortedKey(const std::int32_t* v, int n) { return faceKey(v, n); }

/// The face rotated so that its smallest node comes first (keeps orientation).
FaceKey canonical(const std::int32_t* v, int n)
{
    int m = 0;
    for (int i = 1; i < n; ++i)
        if (v[i] < v[m]) m = i;
    FaceKey k{-1, -1, -1, -1};
    for (int i = 0; i < n; ++i) k[i] = v[(m + i) % n];
    return k;
}
FaceKey canonicalReversed(const std::int32_t* v, int n)
{
    std::int32_t r[4];
    for (int i = 0; i < n; ++i) r[i] = v[n - 1 - i];
    return canonical(r, n);
}

void record(MeshCheckItem& item, const std::string& where)
{
    if (item.where.size() < kMaxWhere) item.where.push_back(where);
    ++item.count;
}

Vec3 cellCentroid(const HybridMesh& m, std::size_t c)
{
    const int n = cellNodeCount(m.cellType[c]);
    Vec3 s = Vec3::Zero();
    for (int i = 0; i < n; ++i) s += m.points[m.cell(c)[i]];
    return s / n;
}

std::string cellWhere(const HybridMesh& m, std::size_t c)
{
    return "cell " + std::to_string(c) + " (" + cellTypeName(m.cellType[c]) + ") at " + formatPoint(cellCentroid(m, c));
}

/// Distance from p to the faces of `patch` of S (all faces when patch < 0); quads as two triangles.
double distanceToSurface(const Surface& S, int patch, const Vec3& p)
{
    auto triDist = [&](const Vec3& a, const Vec3& b, const Vec3& c) {
        // Ericson, Real-Time Collision Detection §5.1.5: closest point on a triangle.
        const Vec3 ab = b - a, ac = c - a, ap = p - a;
        const double d1 = ab.dot(ap), d2 = ac.dot(ap);
        if (d1 <= 0 && d2 <= 0) return (p - a).norm();
        const Vec3 bp = p - b;
        const double d3 = ab.dot(bp), d4 = ac.dot(bp);
        if (d3 >= 0 && d4 <= d3) return (p - b).norm();
        const double vc = d1 * d4 - d3 * d2;
        if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
        const Vec3 cp = p - c;
        const double d5 = ab.dot(cp), d6 = ac.dot(cp);
        if (d6 >= 0 && d5 <= d6) return (p - c).norm();
        const double vb = d5 * d2 - d1 * d6;
        if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
        const double va = d3 * d6 - d5 * d4;
        if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
            return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
        const double denom = 1.0 / (va + vb + vc);
        return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
    };
    double best = INFINITY;
    for (std::size_t f = 0; f < S.numFaces(); ++f) {
        if (patch >= 0 && S.facePatch[f] != patch) continue;
        const auto& F = S.faces[f];
        best = std::min(best, triDist(S.points[F[0]], S.points[F[1]], S.points[F[2]]));
        if (Surface::isQuad(F)) best = std::min(best, triDist(S.points[F[0]], S.points[F[2]], S.points[F[3]]));
    }
    return best;
}

std::string faceWhere(const HybridMesh& m, const std::int32_t* v, int n)
{
    Vec3 s = Vec3::Zero();
    for (int i = 0; i < n; ++i) s += m.points[v[i]];
    return formatPoint(s / n);
}

/// Signed volume contribution of a face (fan from its centroid for quads), relative to `o`.
double faceVolume(const std::vector<Vec3>& P, const std::int32_t* v, int n, const Vec3& o)
{
    if (n == 3) return (P[v[0]] - o).dot((P[v[1]] - o).cross(P[v[2]] - o)) / 6.0;
    Vec3 c = Vec3::Zero();
    for (int i = 0; i < n; ++i) c += P[v[i]];
    c = c / n - o;
    double s = 0;
    for (int i = 0; i < n; ++i) s += c.dot((P[v[i]] - o).cross(P[v[(i + 1) % n]] - o));
    return s / 6.0;
}

/// The cells holding one face (the first two) and how many there are.
struct Use {
    std::int32_t cell[2] = {-1, -1};
    std::uint8_t face[2] = {0, 0};
    int count = 0;
};

} // namespace

const CellFaceTable& cellFaces(CellType t)
{
    switch (t) {
    case CellType::Tet: return kTet;
    case CellType::Pyramid: return kPyramid;
    case CellType::Wedge: return kWedge;
    case CellType::Hex: return kHex;
    }
    return kTet;
}

double cellVolume(const HybridMesh& mesh, std::size_t c)
{
    const auto* v = mesh.cell(c);
    const auto& T = cellFaces(mesh.cellType[c]);
    const Vec3 o = mesh.points[v[0]];
    double vol = 0;
    for (int f = 0; f < T.numFaces; ++f) {
        std::int32_t fv[4];
        for (int k = 0; k < T.faceSize[f]; ++k) fv[k] = v[T.node[f][k]];
        vol += faceVolume(mesh.points, fv, T.faceSize[f], o);
    }
    return vol;
}

bool MeshCheckReport::ok() const
{
    for (const auto* it : items())
        if (it->count) return false;
    if (volumeChecked && !(volumeError <= volumeTolerance)) return false;
    return cells > 0;
}

std::vector<const MeshCheckItem*> MeshCheckReport::items() const
{
    return {&badCells,           &negativeJacobian, &misorientedFaces, &overSharedFaces,
            &unmatchedCellFaces, &badBoundaryFaces, &openBoundaryEdges, &surfaceMismatch};
}

nlohmann::json MeshCheckReport::toJson() const
{
    nlohmann::json j;
    j["ok"] = ok();
    j["points"] = points;
    j["cells"] = cells;
    j["boundary_faces"] = boundaryFaces;
    j["cells_by_type"] = {{"tetrahedron", tets}, {"pyramid", pyramids}, {"prism", prisms}, {"hexahedron", hexes}};
    j["external"] = external;
    nlohmann::json checks = nlohmann::json::object();
    for (const auto* it : items()) checks[it->name] = {{"count", it->count}, {"where", it->where}};
    j["checks"] = checks;
    j["volume"] = {{"cells", cellVolume},   {"expected", expectedVolume},   {"relative_error", volumeError},
                   {"tolerance", volumeTolerance}, {"checked", volumeChecked}, {"min_cell", minCellVolume}};
    return j;
}

std::string MeshCheckReport::text(bool verdict) const
{
    std::ostringstream o;
    o << "mesh: " << points << " points, " << cells << " cells (" << tets << " tetrahedra, " << pyramids
      << " pyramids, " << prisms << " prisms, " << hexes << " hexahedra), " << boundaryFaces << " boundary faces, "
      << (external ? "external" : "internal") << " flow\n";
    for (const auto* it : items()) {
        o << (it->count ? "  FAIL " : "  ok   ") << it->name << ": " << it->count;
        for (std::size_t i = 0; i < it->where.size(); ++i) o << (i ? "; " : "  first: ") << it->where[i];
        o << "\n";
    }
    char b[256];
    std::snprintf(b, sizeof b, "%s volume: cells %.12g, expected %.12g, relative error %.3g (tolerance %.3g)%s\n",
                  (!volumeChecked || volumeError <= volumeTolerance) ? "  ok  " : "  FAIL", cellVolume, expectedVolume,
                  volumeError, volumeTolerance, volumeChecked ? "" : " [not checked]");
    o << b << "  min cell volume " << minCellVolume << "\n";
    if (verdict) o << (ok() ? "Mesh OK" : "Mesh has errors") << "\n";
    return o.str();
}

namespace {

struct PointHash {
    std::size_t operator()(const Vec3& p) const
    {
        std::uint64_t h = 1469598103934665603ull, x[3];
        std::memcpy(x, p.data(), sizeof x);
        for (auto w : x) h = (h ^ w) * 1099511628211ull;
        return static_cast<std::size_t>(h);
    }
};

/// Surface point ids by exact position: how the mesh's boundary faces are matched to the surface's.
class SurfaceIds {
public:
    explicit SurfaceIds(const Surface& S)
    {
        for (std::size_t i = 0; i < S.numPoints(); ++i) id_.emplace(S.points[i], static_cast<std::int32_t>(i));
    }
    /// The surface ids of the n points of mesh face F in `out`; false when one is out of range or no
    /// surface point.
    bool of(const HybridMesh& mesh, const std::int32_t* F, int n, std::int32_t* out) const
    {
        for (int i = 0; i < n; ++i) {
            if (F[i] < 0 || std::size_t(F[i]) >= mesh.points.size()) return false;
            auto it = id_.find(mesh.points[F[i]]);
            if (it == id_.end()) return false;
            out[i] = it->second;
        }
        return true;
    }

private:
    std::unordered_map<Vec3, std::int32_t, PointHash> id_;
};

/// The surface with each quad replaced by the two triangles of it the mesh's boundary holds (on either
/// diagonal), where it holds them. A warped quad has no area or enclosed volume of its own, only its
/// triangulation's: `eikomesh mesh` splits quads on the shorter diagonal by default, and the input's quads
/// would otherwise neither match face for face nor balance the volume (0.2 % off on a recombined gmsh surface).
Surface quadsAsMeshed(const Surface& S, const HybridMesh& mesh)
{
    const SurfaceIds ids(S);
    std::unordered_set<FaceKey, FaceKeyHash> tris; // boundary triangles, in surface point ids
    for (const auto& F : mesh.boundaryFaces) {
        std::int32_t t[3];
        if (!Surface::isQuad(F) && ids.of(mesh, F.data(), 3, t)) tris.insert(faceKey(t, 3));
    }
    Surface out = S;
    out.faces.clear();
    out.facePatch.clear();
    for (std::size_t f = 0; f < S.numFaces(); ++f) {
        const auto& q = S.faces[f];
        const std::int32_t patch = S.facePatch.empty() ? 0 : S.facePatch[f];
        bool split = false;
        if (Surface::isQuad(q))
            for (int d = 0; d < 2 && !split; ++d) {
                const std::int32_t a[3] = {q[d], q[d + 1], q[d + 2]}, b[3] = {q[d], q[d + 2], q[(d + 3) % 4]};
                if (tris.count(faceKey(a, 3)) && tris.count(faceKey(b, 3))) {
                    out.faces.push_back({a[0], a[1], a[2], -1});
                    out.faces.push_back({b[0], b[1], b[2], -1});
                    out.facePatch.push_back(patch), out.facePatch.push_back(patch);
                    split = true;
                }
            }
        if (!split) out.faces.push_back(q), out.facePatch.push_back(patch);
    }
    if (S.facePatch.empty()) out.facePatch.clear();
    return out;
}

} // namespace

MeshCheckReport checkMesh(const HybridMesh& mesh, const MeshCheckOptions& given)
{
    MeshCheckOptions options = given;
    Surface asMeshed;
    if (options.surface && options.surface->numQuads() > 0) {
        asMeshed = quadsAsMeshed(*options.surface, mesh);
        options.surface = &asMeshed;
    }
    MeshCheckReport r;
    const auto& P = mesh.points;
    const auto np = static_cast<std::int64_t>(P.size());
    r.points = P.size();
    r.cells = mesh.numCells();
    r.boundaryFaces = mesh.boundaryFaces.size();
    r.volumeTolerance = options.volumeTolerance;
    std::int32_t farfield = -1;
    for (std::size_t i = 0; i < mesh.patchNames.size(); ++i)
        if (mesh.patchNames[i] == "farfield") farfield = static_cast<std::int32_t>(i);
    r.external = options.external || farfield >= 0;

    // --- cells: validity, corner Jacobians, volumes ------------------------------------------------
    if (mesh.numCells() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw std::length_error("checkMesh: more than 2^31 cells");
    std::vector<std::uint8_t> valid(mesh.numCells(), 1);
    double volume = 0;
    r.minCellVolume = mesh.numCells() ? INFINITY : 0;
    for (std::size_t c = 0; c < mesh.numCells(); ++c) {
        const CellType t = mesh.cellType[c];
        const int n = cellNodeCount(t);
        if (!(t == CellType::Tet || t == CellType::Pyramid || t == CellType::Wedge || t == CellType::Hex) ||
            mesh.cellOffset.size() != mesh.numCells() + 1 || mesh.cellOffset[c + 1] - mesh.cellOffset[c] != n) {
            record(r.badCells, "cell " + std::to_string(c) + ": bad type or node count");
            valid[c] = 0;
            continue;
        }
        const auto* v = mesh.cell(c);
        bool inRange = true;
        for (int i = 0; i < n; ++i) inRange = inRange && v[i] >= 0 && v[i] < np;
        for (int i = 0; i < n && inRange; ++i)
            for (int j = i + 1; j < n; ++j) inRange = inRange && v[i] != v[j];
        if (!inRange) {
            record(r.badCells, "cell " + std::to_string(c) + ": node index out of range or repeated");
            valid[c] = 0;
            continue;
        }
        switch (t) {
        case CellType::Tet: ++r.tets; break;
        case CellType::Pyramid: ++r.pyramids; break;
        case CellType::Wedge: ++r.prisms; break;
        case CellType::Hex: ++r.hexes; break;
        }
        const auto& C = cellCorners(t);
        bool positive = true;
        for (int k = 0; k < C.n && positive; ++k) {
            const Vec3& o = P[v[C.nb[k][0]]];
            const double det = (P[v[C.nb[k][1]]] - o).dot((P[v[C.nb[k][2]]] - o).cross(P[v[C.nb[k][3]]] - o));
            positive = det > 0;
        }
        if (!positive) record(r.negativeJacobian, cellWhere(mesh, c));
        const double cv = cellVolume(mesh, c);
        volume += cv;
        r.minCellVolume = std::min(r.minCellVolume, cv);
    }
    r.cellVolume = volume;
    // Which cells hold a face: a node -> cells index of the valid cells (~20 B per cell; a sorted table
    // of all cell faces was 24 B per face, ~100 B per cell: issue #7, 100 M cells).
    const NodeCells index(mesh, &valid);
    auto faceNodes = [&](std::int64_t c, int f, std::int32_t* fv) {
        const auto& T = cellFaces(mesh.cellType[c]);
        for (int k = 0; k < T.faceSize[f]; ++k) fv[k] = mesh.cell(c)[T.node[f][k]];
        return T.faceSize[f];
    };

    // --- boundary faces: on exactly one cell, pointing out of it --------------------------------
    std::unordered_map<FaceKey, std::size_t, FaceKeyHash> bfaces;
    bfaces.reserve(mesh.boundaryFaces.size());
    for (std::size_t b = 0; b < mesh.boundaryFaces.size(); ++b) {
        const auto& F = mesh.boundaryFaces[b];
        const int n = Surface::arity(F);
        bool inRange = true;
        for (int i = 0; i < n; ++i) inRange = inRange && F[i] >= 0 && F[i] < np;
        if (!inRange) {
            record(r.badBoundaryFaces, "boundary face " + std::to_string(b) + ": node index out of range");
            continue;
        }
        const FaceKey key = sortedKey(F.data(), n);
        if (!bfaces.emplace(key, b).second) {
            record(r.badBoundaryFaces, "boundary face " + std::to_string(b) + " duplicated at " + faceWhere(mesh, F.data(), n));
            continue;
        }
        Use use;
        use.count = index.cellsWithFace(F.data(), n, -1, use.cell, use.face, 2);
        if (use.count == 0) {
            record(r.badBoundaryFaces, "boundary face " + std::to_string(b) + " is no cell's face, at " + faceWhere(mesh, F.data(), n));
            continue;
        }
        if (use.count != 1) {
            record(r.badBoundaryFaces, "boundary face " + std::to_string(b) + " lies between cells, at " + faceWhere(mesh, F.data(), n));
            continue;
        }
        std::int32_t fv[4];
        faceNodes(use.cell[0], use.face[0], fv);
        if (canonical(fv, n) != canonical(F.data(), n))
            record(r.badBoundaryFaces, "boundary face " + std::to_string(b) + " points into the domain, at " + faceWhere(mesh, F.data(), n));
    }

    // --- interior faces: two cells, opposite orientation; none shared by 3+ ------------------------
    // Each face once, from the lowest cell that has it; parallel over chunks of cells, each chunk's
    // findings merged in chunk order (the same report as one serial pass).
    {
        constexpr std::size_t kChunk = 1 << 16;
        const std::size_t chunks = (mesh.numCells() + kChunk - 1) / kChunk;
        struct Found {
            MeshCheckItem overShared, misoriented, unmatched;
        };
        std::vector<Found> found(chunks);
        tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t k) {
            Found& F = found[k];
            for (std::size_t c = k * kChunk; c < std::min(mesh.numCells(), (k + 1) * kChunk); ++c) {
                if (!valid[c]) continue;
                const auto& T = cellFaces(mesh.cellType[c]);
                for (int f = 0; f < T.numFaces; ++f) {
                    std::int32_t a[4], b[4];
                    const int n = faceNodes(static_cast<std::int64_t>(c), f, a);
                    Use u;
                    u.count = 1 + index.cellsWithFace(a, n, static_cast<std::int64_t>(c), u.cell + 1, u.face + 1, 1);
                    if (u.count > 1 && u.cell[1] < static_cast<std::int32_t>(c)) continue;
                    u.cell[0] = static_cast<std::int32_t>(c), u.face[0] = static_cast<std::uint8_t>(f);
                    if (u.count >= 3) {
                        record(F.overShared, "face at " + faceWhere(mesh, a, n) + " shared by " + std::to_string(u.count) +
                                                 " cells, e.g. " + cellWhere(mesh, u.cell[0]) + " and cell " +
                                                 std::to_string(u.cell[1]));
                    } else if (u.count == 2) {
                        faceNodes(u.cell[1], u.face[1], b);
                        if (canonical(a, n) != canonicalReversed(b, n))
                            record(F.misoriented, "face at " + faceWhere(mesh, a, n) + " between cells " +
                                                      std::to_string(u.cell[0]) + " and " + std::to_string(u.cell[1]));
                    } else if (!bfaces.count(sortedKey(a, n))) {
                        record(F.unmatched, "face " + std::to_string(f) + " of " + cellWhere(mesh, u.cell[0]) +
                                                ", face centre " + faceWhere(mesh, a, n));
                    }
                }
            }
        });
        auto merge = [](MeshCheckItem& into, const MeshCheckItem& from) {
            for (const auto& w : from.where)
                if (into.where.size() < kMaxWhere) into.where.push_back(w);
            into.count += from.count;
        };
        for (const Found& F : found) {
            merge(r.overSharedFaces, F.overShared);
            merge(r.misorientedFaces, F.misoriented);
            merge(r.unmatchedCellFaces, F.unmatched);
        }
    }
    std::unordered_map<FaceKey, std::size_t, FaceKeyHash>().swap(bfaces);

    // --- the boundary is closed: each edge used twice, in opposite directions --------------------
    {
        std::unordered_map<std::uint64_t, std::array<int, 2>> edges; // (forward uses, backward uses)
        edges.reserve(mesh.boundaryFaces.size() * 2);
        for (const auto& F : mesh.boundaryFaces) {
            const int n = Surface::arity(F);
            bool inRange = true;
            for (int i = 0; i < n; ++i) inRange = inRange && F[i] >= 0 && F[i] < np;
            if (!inRange) continue;
            for (int i = 0; i < n; ++i) {
                const auto a = F[i], b = F[(i + 1) % n];
                const std::uint64_t k = (std::uint64_t(std::uint32_t(std::min(a, b))) << 32) | std::uint32_t(std::max(a, b));
                ++edges[k][a < b ? 0 : 1];
            }
        }
        for (const auto& [k, use] : edges)
            if (use[0] != use[1] || use[0] == 0) {
                const std::int32_t ab[2] = {std::int32_t(k >> 32), std::int32_t(k & 0xffffffffu)};
                record(r.openBoundaryEdges, "edge " + std::to_string(ab[0]) + "-" + std::to_string(ab[1]) + " at " +
                                                faceWhere(mesh, ab, 2) + " used " + std::to_string(use[0]) + "+" +
                                                std::to_string(use[1]) + " times");
            }
    }

    // --- volume balance ---------------------------------------------------------------------------
    Vec3 o = Vec3::Zero();
    if (!P.empty()) {
        Vec3 lo = P[0], hi = P[0];
        for (const auto& p : P) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
        o = 0.5 * (lo + hi);
    }
    double enclosed = 0, farVolume = 0;
    for (std::size_t b = 0; b < mesh.boundaryFaces.size(); ++b) {
        const auto& F = mesh.boundaryFaces[b];
        const int n = Surface::arity(F);
        bool inRange = true;
        for (int i = 0; i < n; ++i) inRange = inRange && F[i] >= 0 && F[i] < np;
        if (!inRange) continue;
        const double fv = faceVolume(P, F.data(), n, o);
        enclosed += fv;
        if (b < mesh.boundaryPatch.size() && mesh.boundaryPatch[b] == farfield && farfield >= 0) farVolume += fv;
    }
    r.expectedVolume = enclosed;
    if (options.surface) {
        const double sv = std::abs(options.surface->signedVolume());
        r.expectedVolume = r.external ? farVolume - sv : sv;
    }
    r.volumeChecked = r.cells > 0;
    r.volumeError = r.expectedVolume != 0 ? std::abs(r.cellVolume - r.expectedVolume) / std::abs(r.expectedVolume)
                                          : (r.cellVolume == 0 ? 0.0 : INFINITY);

    // --- boundary (without the far field) == input surface ------------------------------------------
    if (options.surface) {
        const Surface& S = *options.surface;
        const SurfaceIds ids(S);
        std::unordered_map<FaceKey, int, FaceKeyHash> sfaces;
        for (const auto& F : S.faces) ++sfaces[sortedKey(F.data(), Surface::arity(F))];
        std::vector<std::size_t> restitched; // boundary faces that are not input faces
        for (std::size_t b = 0; b < mesh.boundaryFaces.size(); ++b) {
            if (b < mesh.boundaryPatch.size() && mesh.boundaryPatch[b] == farfield && farfield >= 0) continue;
            const auto& F = mesh.boundaryFaces[b];
            const int n = Surface::arity(F);
            std::int32_t s[4];
            auto it = ids.of(mesh, F.data(), n, s) ? sfaces.find(sortedKey(s, n)) : sfaces.end();
            if (it != sfaces.end() && it->second > 0)
                --it->second;
            else
                restitched.push_back(b);
        }
        // Faces the layers re-stitched (prism side faces and shifted faces on patches without layers)
        // are not input faces, but every one of their points must lie on the input surface (of the patch
        // with the same name, when there is one), and together they must cover exactly the input faces
        // left unmatched: equal area to a relative 1e-6 of the surface area.
        const double tol = 1e-6 * S.diagonal();
        double leftArea = 0, restitchedArea = 0;
        std::size_t firstLeft = S.numFaces();
        for (std::size_t f = 0; f < S.numFaces(); ++f) {
            auto it = sfaces.find(sortedKey(S.faces[f].data(), Surface::arity(S.faces[f])));
            if (it != sfaces.end() && it->second > 0) {
                --it->second;
                leftArea += S.faceArea(f);
                firstLeft = std::min(firstLeft, f);
            }
        }
        for (std::size_t b : restitched) {
            const auto& F = mesh.boundaryFaces[b];
            const int n = Surface::arity(F);
            const bool okIdx = std::all_of(F.begin(), F.begin() + n, [&](std::int32_t x) { return x >= 0 && x < np; });
            const int patch = b < mesh.boundaryPatch.size() && mesh.boundaryPatch[b] >= 0 &&
                                      std::size_t(mesh.boundaryPatch[b]) < mesh.patchNames.size()
                                  ? S.patchIndex(mesh.patchNames[mesh.boundaryPatch[b]])
                                  : -1;
            bool onSurface = okIdx;
            for (int i = 0; i < n && onSurface; ++i) onSurface = distanceToSurface(S, patch, P[F[i]]) <= tol;
            if (!onSurface) {
                record(r.surfaceMismatch, "boundary face " + std::to_string(b) + " not on the surface" +
                                              (okIdx ? ", at " + faceWhere(mesh, F.data(), n) : std::string()));
                continue;
            }
            Vec3 a = Vec3::Zero();
            for (int i = 1; i + 1 < n; ++i) a += (P[F[i]] - P[F[0]]).cross(P[F[i + 1]] - P[F[0]]);
            restitchedArea += 0.5 * a.norm();
        }
        double area = 0;
        for (std::size_t f = 0; f < S.numFaces(); ++f) area += S.faceArea(f);
        if (std::abs(leftArea - restitchedArea) > 1e-6 * area)
            record(r.surfaceMismatch, "the boundary covers " + std::to_string(restitchedArea) + " of the " + std::to_string(leftArea) +
                                          " surface area not matched face for face (first such surface face " +
                                          std::to_string(firstLeft) + ")");
    }
    return r;
}

} // namespace eiko
