// eikomesh — TetGen core fill and hybrid mesh assembly.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Wang & Murgie, "Hybrid Mesh Generation for Viscous Flow Simulation", IMR 2006, §3 step 5: the
// top surface of the prism layers (plus the patches without layers) closes the core, which is
// tetrahedralised by TetGen 1.5 (H. Si, "TetGen, a Delaunay-based quality tetrahedral mesh
// generator", ACM TOMS 41(2), 2015) as a piecewise linear complex with -Y (no Steiner points on the
// boundary), so that the prisms and the tets share their faces exactly.
#include "core/Core.h"

#include "common/Error.h"
#include "common/Keys.h"
#include "common/Log.h"
#include "common/Release.h"
#include "core/PlaneCuts.h"
#include "core/Seeds.h"
#include "core/SizeField.h"
#include "core/Slivers.h"
#include "core/Subdomains.h"
#include "core/TetgenRun.h"
#include "quality/CellGeometry.h"
#include "surface/Primitives.h"

#include <tetgen.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

namespace eiko {

namespace {

/// The far field around the body box [lo, hi]: a box grown by padding x its diagonal on every side,
/// or a sphere about its centre of radius (0.5 + padding) x the diagonal.
struct FarfieldShape {
    Vec3 lo, hi, centre;
    double pad = 0, radius = 0;
    bool box = true;
    double volume() const
    {
        return box ? (hi - lo).prod() : 4.0 / 3.0 * 3.14159265358979323846 * radius * radius * radius;
    }
    double area() const
    {
        const Vec3 e = hi - lo;
        return box ? 2 * (e.x() * e.y() + e.y() * e.z() + e.z() * e.x()) : 4 * 3.14159265358979323846 * radius * radius;
    }
};
FarfieldShape farfieldShape(const FarfieldOptions& ff, const Vec3& lo, const Vec3& hi)
{
    FarfieldShape f;
    const double diag = (hi - lo).norm();
    f.pad = ff.padding * diag;
    f.lo = lo - Vec3::Constant(f.pad);
    f.hi = hi + Vec3::Constant(f.pad);
    f.centre = 0.5 * (lo + hi);
    f.radius = (0.5 + ff.padding) * diag;
    f.box = ff.kind == FarfieldOptions::Kind::Box;
    return f;
}

/// The far-field boundary triangles (outward), appended to pts/tris; returns the point where the
/// fluid region lies for TetGen -A (inside the far field, outside the body).
Vec3 addFarfield(const FarfieldOptions& ff, const Vec3& lo, const Vec3& hi, double size,
                 std::vector<Vec3>& pts, std::vector<std::array<std::int32_t, 3>>& tris)
{
    const FarfieldShape shape = farfieldShape(ff, lo, hi);
    const double diag = (hi - lo).norm(), pad = shape.pad;
    const Vec3 c = shape.centre;
    if (shape.box) {
        const Vec3 blo = shape.lo, bhi = shape.hi;
        // Each of the 6 faces as an n×m grid of quads split into triangles; the grid points on
        // shared box edges are merged through a coordinate-keyed map.
        std::unordered_map<std::string, std::int32_t> index;
        auto pointId = [&](const Vec3& p) {
            char k[128];
            std::snprintf(k, sizeof k, "%.12e %.12e %.12e", p.x(), p.y(), p.z());
            auto it = index.find(k);
            if (it != index.end()) return it->second;
            const auto id = static_cast<std::int32_t>(pts.size());
            pts.push_back(p);
            index.emplace(k, id);
            return id;
        };
        for (int axis = 0; axis < 3; ++axis) {
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            const int nu = std::max(1, static_cast<int>(std::ceil((bhi[u] - blo[u]) / size)));
            const int nv = std::max(1, static_cast<int>(std::ceil((bhi[v] - blo[v]) / size)));
            for (int side = 0; side < 2; ++side) {
                std::vector<std::int32_t> g((nu + 1) * (nv + 1));
                for (int j = 0; j <= nv; ++j)
                    for (int i = 0; i <= nu; ++i) {
                        Vec3 p;
                        p[axis] = side ? bhi[axis] : blo[axis];
                        // exact end values so that neighbouring faces share their edge points
                        p[u] = i == nu ? bhi[u] : blo[u] + (bhi[u] - blo[u]) * i / nu;
                        p[v] = j == nv ? bhi[v] : blo[v] + (bhi[v] - blo[v]) * j / nv;
                        g[j * (nu + 1) + i] = pointId(p);
                    }
                for (int j = 0; j < nv; ++j)
                    for (int i = 0; i < nu; ++i) {
                        std::int32_t a = g[j * (nu + 1) + i], b = g[j * (nu + 1) + i + 1];
                        std::int32_t cc = g[(j + 1) * (nu + 1) + i + 1], d = g[(j + 1) * (nu + 1) + i];
                        // (u, v, axis) is right-handed: a-b-c-d has normal +axis
                        if (side) {
                            tris.push_back({a, b, cc});
                            tris.push_back({a, cc, d});
                        } else {
                            tris.push_back({a, cc, b});
                            tris.push_back({a, d, cc});
                        }
                    }
            }
        }
        return blo + Vec3::Constant(0.5 * pad);
    }
    // Sphere: an icosphere of radius R, subdivided until its edges are no longer than `size`.
    const double R = shape.radius;
    Surface sphere = icosphere(0, R, c);
    auto edgeLen = [&]() { return (sphere.points[sphere.faces[0][0]] - sphere.points[sphere.faces[0][1]]).norm(); };
    for (int level = 1; edgeLen() > size && sphere.faces.size() < 2000000; ++level) sphere = icosphere(level, R, c);
    const auto base = static_cast<std::int32_t>(pts.size());
    pts.insert(pts.end(), sphere.points.begin(), sphere.points.end());
    for (const auto& tr : sphere.faces) tris.push_back({base + tr[0], base + tr[1], base + tr[2]});
    // midway between the body's bounding sphere and the far field
    return c + Vec3(0.5 * (0.5 * diag + R * std::cos(std::asin(std::min(1.0, edgeLen() / R)))), 0, 0);
}

} // namespace

FarfieldOptions::Kind parseFarfieldKind(const std::string& s)
{
    if (s == "box") return FarfieldOptions::Kind::Box;
    if (s == "sphere") return FarfieldOptions::Kind::Sphere;
    if (s == "none" || s.empty()) return FarfieldOptions::Kind::None;
    throw std::invalid_argument("unknown far field '" + s + "' (expected box, sphere or none)");
}

namespace {

/// The core's faces the sliver removal saw with no tet behind and a boundary skewness past checkMesh's
/// bound (`faces`: three mesh points, then the tet's fourth): a prism top or a pyramid's base where
/// layers stand behind, whose real skewness takes that cell's centre (found in one pass over the
/// cells before `firstTet`), or a wall or far-field face, whose value stands. The worst of them
/// joins r's worst skewness between tets.
void resolveBoundarySkewness(const HybridMesh& mesh, std::size_t firstTet,
                             const std::vector<std::array<std::int32_t, 4>>& faces, SliverReport& r)
{
    if (faces.empty()) return;
    std::unordered_map<TriKey, std::size_t, TriKeyHash> which;
    std::vector<char> mark(mesh.points.size(), 0);
    for (std::size_t k = 0; k < faces.size(); ++k) {
        which.emplace(triKey(faces[k][0], faces[k][1], faces[k][2]), k);
        for (int i = 0; i < 3; ++i) mark[faces[k][i]] = 1;
    }
    std::vector<std::int64_t> behind(faces.size(), -1);
    for (std::size_t c = 0; c < firstTet; ++c) {
        const std::int32_t* v = mesh.cell(c);
        const CellType t = mesh.cellType[c];
        const int n = cellNodeCount(t);
        if (std::none_of(v, v + n, [&](std::int32_t p) { return mark[p] != 0; })) continue;
        std::array<std::int8_t, 4> fs[6];
        const int nf = cellFaces(t, fs);
        for (int f = 0; f < nf; ++f) {
            if (fs[f][3] >= 0) continue;
            const auto it = which.find(triKey(v[fs[f][0]], v[fs[f][1]], v[fs[f][2]]));
            if (it != which.end()) behind[it->second] = static_cast<std::int64_t>(c);
        }
    }
    for (std::size_t k = 0; k < faces.size(); ++k) {
        const auto& f = faces[k];
        auto pt = [&](int i) { return mesh.points[f[i]]; };
        const Vec3 own = 0.25 * (pt(0) + pt(1) + pt(2) + pt(3));
        double s;
        if (behind[k] < 0) {
            s = foamBoundaryFaceSkewness(3, pt, own);
        } else {
            const std::int32_t* v = mesh.cell(behind[k]);
            s = foamFaceSkewness(3, pt, own, foamCellCentre(mesh.cellType[behind[k]], [&](int i) { return mesh.points[v[i]]; }));
        }
        if (s <= r.worstSkewness) continue;
        r.worstSkewness = s;
        r.worstSkewnessAt = (pt(0) + pt(1) + pt(2)) / 3.0;
        r.worstSkewnessEdge = std::min({(pt(1) - pt(0)).norm(), (pt(2) - pt(1)).norm(), (pt(0) - pt(2)).norm()});
    }
}

} // namespace

LayerStack noLayers(const Surface& surface, bool external)
{
    LayerStack ls;
    ls.points = surface.points;
    ls.core = surface;
    if (external)
        for (auto& f : ls.core.faces) {
            if (Surface::isQuad(f)) std::swap(f[1], f[3]);
            else std::swap(f[1], f[2]);
        }
    ls.corePointId.resize(surface.numPoints());
    for (std::size_t i = 0; i < surface.numPoints(); ++i) ls.corePointId[i] = static_cast<std::int32_t>(i);
    ls.coreFaceIsBoundary.assign(surface.numFaces(), 1);
    ls.numLayers = 0;
    ls.wallFacesFullThickness = 0;
    return ls;
}

HybridMesh buildHybridMesh(const Surface& surface, const LayerStack& layers, const CoreOptions& options,
                           CoreReport* report)
{
    LayerStack copy = layers;
    return buildHybridMesh(surface, std::move(copy), options, report);
}

HybridMesh buildHybridMesh(const Surface& surface, LayerStack&& layers, const CoreOptions& options,
                           CoreReport* report)
{
    CoreReport local;
    if (!report) report = &local;
    double* tetgenSeconds = &report->tetgenSeconds;
    setTetgenTimeLimit(options.tetgenTimeLimit);
    const Surface& core = layers.core;
    const bool external = options.farfield.kind != FarfieldOptions::Kind::None;
    const std::string where = core.source.empty() ? surface.source : core.source;
    if (core.numFaces() == 0) throw MeshingError("core fill: the core surface is empty");
    if (core.numPoints() != layers.corePointId.size())
        throw MeshingError("core fill: corePointId has " + std::to_string(layers.corePointId.size()) +
                           " entries for " + std::to_string(core.numPoints()) + " core points");
    for (auto id : layers.corePointId)
        if (id < 0 || static_cast<std::size_t>(id) >= layers.points.size())
            throw MeshingError("core fill: corePointId " + std::to_string(id) + " out of range");

    HybridMesh mesh;
    mesh.points = std::move(layers.points);
    mesh.cellType = std::move(layers.cells.cellType);
    mesh.cellOffset = std::move(layers.cells.cellOffset);
    mesh.cellNodes = std::move(layers.cells.cellNodes);
    mesh.cellRegion = std::move(layers.cells.cellRegion);
    mesh.cellPatch = std::move(layers.cells.cellPatch);
    layers.cells = HybridMesh{};
    if (mesh.cellOffset.empty()) mesh.cellOffset.push_back(0);
    mesh.patchNames = surface.patchNames;

    auto patchOf = [&](const std::string& name) {
        for (std::size_t i = 0; i < mesh.patchNames.size(); ++i)
            if (mesh.patchNames[i] == name) return static_cast<std::int32_t>(i);
        mesh.patchNames.push_back(name);
        return static_cast<std::int32_t>(mesh.patchNames.size() - 1);
    };
    auto checkedPatch = [&](std::int32_t p) {
        return (p >= 0 && static_cast<std::size_t>(p) < mesh.patchNames.size()) ? p : patchOf("wall");
    };
    for (std::size_t i = 0; i < layers.boundaryFaces.size(); ++i) {
        mesh.boundaryFaces.push_back(layers.boundaryFaces[i]);
        mesh.boundaryPatch.push_back(checkedPatch(i < layers.boundaryPatch.size() ? layers.boundaryPatch[i] : -1));
    }

    // --- the PLC: core points (TetGen ids 0..n-1 = core ids), pyramid apexes, far field --------------
    std::vector<Vec3> pts = core.points;
    std::vector<double> size(pts.size(), 0.0);
    std::vector<int> sizeCount(pts.size(), 0);
    std::vector<std::array<std::int32_t, 3>> tris;
    tris.reserve(core.numFaces() * 2);
    std::vector<std::int32_t> tetgenToMesh(core.points.size());
    for (std::size_t i = 0; i < core.points.size(); ++i) tetgenToMesh[i] = layers.corePointId[i];

    const bool boundaryFlags = !layers.coreFaceIsBoundary.empty();
    double maxEdge = 0;
    for (std::size_t f = 0; f < core.numFaces(); ++f) {
        const auto& F = core.faces[f];
        const int n = Surface::arity(F);
        for (int k = 0; k < n; ++k) {
            const auto a = F[k], b = F[(k + 1) % n];
            if (a < 0 || b < 0 || static_cast<std::size_t>(a) >= pts.size() || static_cast<std::size_t>(b) >= pts.size())
                throw MeshingError("core fill: core face " + std::to_string(f) + " has an invalid point index");
            const double l = (pts[a] - pts[b]).norm();
            size[a] += l, size[b] += l;
            ++sizeCount[a], ++sizeCount[b];
            maxEdge = std::max(maxEdge, l);
        }
    }
    for (std::size_t i = 0; i < size.size(); ++i) size[i] = sizeCount[i] ? size[i] / sizeCount[i] : 0;

    for (std::size_t f = 0; f < core.numFaces(); ++f) {
        const auto& F = core.faces[f];
        const bool bnd = boundaryFlags ? layers.coreFaceIsBoundary[f] != 0 : layers.numLayers == 0;
        const std::int32_t patch = bnd ? (f < core.facePatch.size() && core.facePatch[f] >= 0 &&
                                                  static_cast<std::size_t>(core.facePatch[f]) < core.patchNames.size()
                                              ? patchOf(core.patchNames[core.facePatch[f]])
                                              : patchOf("wall"))
                                       : -1;
        if (!Surface::isQuad(F)) {
            tris.push_back({F[0], F[1], F[2]});
            if (bnd) {
                mesh.boundaryFaces.push_back({tetgenToMesh[F[0]], tetgenToMesh[F[1]], tetgenToMesh[F[2]], -1});
                mesh.boundaryPatch.push_back(patch);
            }
            continue;
        }
        // A quad (top of a hex column, or an un-layered quad): a pyramid into the core, whose four
        // triangles face TetGen. Its base normal points into the pyramid, i.e. against the core
        // face's normal (which points out of the fluid core).
        Vec3 c = Vec3::Zero(), nrm = Vec3::Zero();
        double h = 0;
        for (int k = 0; k < 4; ++k) {
            c += 0.25 * pts[F[k]];
            h += 0.25 * (pts[F[k]] - pts[F[(k + 1) % 4]]).norm();
        }
        nrm = 0.5 * (pts[F[2]] - pts[F[0]]).cross(pts[F[3]] - pts[F[1]]);
        if (nrm.norm() <= 0) throw MeshingError("core fill: degenerate quad on the core surface at " + formatPoint(c));
        const auto apex = static_cast<std::int32_t>(pts.size());
        pts.push_back(c - 0.25 * h * nrm.normalized());
        size.push_back(h);
        for (int k = 0; k < 4; ++k) tris.push_back({F[k], F[(k + 1) % 4], apex});
        const auto apexMesh = static_cast<std::int32_t>(mesh.points.size());
        mesh.points.push_back(pts.back());
        tetgenToMesh.push_back(apexMesh);
        const std::int32_t pyr[5] = {tetgenToMesh[F[0]], tetgenToMesh[F[3]], tetgenToMesh[F[2]], tetgenToMesh[F[1]],
                                     apexMesh};
        mesh.addCell(CellType::Pyramid, pyr, kCoreRegion, -1);
        if (bnd) {
            mesh.boundaryFaces.push_back({tetgenToMesh[F[0]], tetgenToMesh[F[1]], tetgenToMesh[F[2]], tetgenToMesh[F[3]]});
            mesh.boundaryPatch.push_back(patch);
        }
    }
    const std::size_t numBodyPoints = pts.size();
    const std::size_t numBodyTris = tris.size();

    Vec3 lo, hi;
    core.bounds(lo, hi);
    const double coreDiag = (hi - lo).norm();
    double maxSize = options.maxSize;
    if (!(maxSize > 0)) {
        // Derived: a twentieth of the domain's extent, never finer than the surface itself.
        const double extent = external ? (1.0 + 2.0 * options.farfield.padding) * coreDiag : coreDiag;
        maxSize = std::max(maxEdge, extent / (external ? 10.0 : 20.0));
    }
    {
        // TetGen's volume bound (-a below) caps every tetrahedron at the regular one of edge maxSize, so
        // the domain's volume over that is a lower bound of the count (and the far field's triangles at
        // its size one of theirs): refuse up front what cannot fit in memory (at ~100 B a tetrahedron,
        // less than measured) rather than allocate the far field, the seeds' lattice and TetGen's mesh
        // until the kernel kills the process (--max-size 1e-9 on a unit cube did).
        double body = 0;
        for (const auto& t : tris) body += pts[t[0]].dot(pts[t[1]].cross(pts[t[2]]));
        body = std::abs(body) / 6.0;
        double volume = body, ffTriangles = 0;
        if (external) {
            const FarfieldShape ff = farfieldShape(options.farfield, lo, hi);
            const double ffSize = options.farfield.size > 0 ? options.farfield.size : maxSize;
            volume = std::max(ff.volume() - body, 0.0);
            ffTriangles = 2 * ff.area() / (ffSize * ffSize) * (ff.box ? 1.0 : 0.5);
        }
        const double atLeast = volume / (maxSize * maxSize * maxSize / (6.0 * std::sqrt(2.0))) + ffTriangles / 2;
        if (options.tetgenRefine) {
            std::ostringstream what;
            what << where << ": core fill: a largest tetrahedron edge of " << maxSize << " (--max-size), at least "
                 << atLeast << " tetrahedra in a core of volume " << volume << ",";
            requireMemory(atLeast * 100.0, what.str(), "choose a larger --max-size");
        }
    }
    std::int32_t farfieldPatch = -1;
    if (external) {
        const double ffSize = options.farfield.size > 0 ? options.farfield.size : maxSize;
        addFarfield(options.farfield, lo, hi, ffSize, pts, tris);
        farfieldPatch = patchOf("farfield");
    }
    for (auto& s : size) s = std::min(std::max(s, 1e-300), maxSize);
    // Sizing (-m): the graded field h(x) = min(maxSize, min_s h_s + (g − 1)·|x − s|) over the body's
    // core-surface points s (SizeField.h), given to TetGen as a background mesh. Without one TetGen
    // interpolates the sizes of the PLC points linearly over tets that span the core from wall to
    // wall, so the whole interior gets the walls' edge length and never grows towards maxSize.
    // The far-field points take the field (at most their own triangle size) and are sources too.
    // The cap: TetGen splits a tet whose circumradius exceeds the size at any of its vertices
    // (tetgen.cxx checktet4split()) and no edge is longer than the circumdiameter, so a cap of
    // 0.75 maxSize keeps every refined tet's edges within 1.5 maxSize; the volume bound (-a, a
    // regular tet of edge maxSize) keeps the typical edge there near maxSize.
    BackgroundPoints background;
    std::unique_ptr<GradedSizeField> fieldPtr;
    std::vector<Vec3> seeds;
    std::vector<double> seedSize;
    if (options.sizeMetric && !pts.empty()) {
        Stopwatch sizing;
        const double cap = 0.75 * maxSize;
        for (auto& s : size) s = std::min(s, cap);
        Vec3 plo = pts[0], phi = pts[0];
        for (const auto& p : pts) plo = plo.cwiseMin(p), phi = phi.cwiseMax(p);
        if (external) {
            const GradedSizeField bodyField(std::vector<Vec3>(pts.begin(), pts.begin() + numBodyPoints), size,
                                            options.growthRate, cap);
            const double ffSize = options.farfield.size > 0 ? options.farfield.size : maxSize;
            for (std::size_t i = numBodyPoints; i < pts.size(); ++i)
                size.push_back(std::max(std::min(ffSize, bodyField(pts[i])), 1e-300));
        }
        fieldPtr = std::make_unique<GradedSizeField>(pts, size, options.growthRate, cap);
        const GradedSizeField& field = *fieldPtr;
        background = backgroundPoints(field, plo, phi);
        if (options.seedInterior) {
            CoreSeeds cs = coreSeeds(pts, tris, field, plo, phi);
            seeds = std::move(cs.points);
            seedSize = std::move(cs.size);
            logInfo("core fill: graded size field and " + std::to_string(seeds.size()) + " interior seed points (" +
                    std::to_string(sizing.seconds()) + " s)");
        }
        // Octree points inside the PLC's box are what the background adds: with none (a thin body
        // such as a wing, whose interior is all near a wall) it interpolates over the PLC points
        // alone, as TetGen does without one, and would only cost a look-up per tried Steiner point.
        std::size_t inside = 0;
        for (std::size_t i = pts.size(); i < background.points.size(); ++i) {
            const Vec3& p = background.points[i];
            inside += (p.array() > plo.array()).all() && (p.array() < phi.array()).all();
        }
        if (options.verbose)
            logInfo("core fill: graded size field, " + std::to_string(background.points.size() - pts.size()) +
                    " octree points (" + std::to_string(inside) + " inside the core's box) + " +
                    std::to_string(pts.size()) + " surface points in the background mesh (" +
                    std::to_string(sizing.seconds()) + " s)");
        if (inside == 0) background.points.clear();
    } else {
        size.resize(pts.size(), maxSize);
    }

    const bool metric = options.sizeMetric && options.tetgenMetric;

    // The seeds go in after the PLC's points as isolated vertices: TetGen inserts them with the PLC's
    // points in its initial Delaunay tetrahedralization (Hilbert order, a few µs each); its -i route
    // locates each added point from scratch after boundary recovery (120 µs each on homer L2).
    auto fillPlc = [&](tetgenio& in, bool withSeeds) {
        in.firstnumber = 0;
        const std::size_t numIn = pts.size() + (withSeeds ? seeds.size() : 0);
        in.numberofpoints = static_cast<int>(numIn);
        in.pointlist = new REAL[numIn * 3];
        for (std::size_t i = 0; i < numIn; ++i)
            for (int k = 0; k < 3; ++k) in.pointlist[3 * i + k] = i < pts.size() ? pts[i][k] : seeds[i - pts.size()][k];
        if (metric) {
            in.numberofpointmtrs = 1;
            in.pointmtrlist = new REAL[numIn];
            for (std::size_t i = 0; i < numIn; ++i) in.pointmtrlist[i] = i < pts.size() ? size[i] : seedSize[i - pts.size()];
        }
        setTriangleFacets(in, tris);
        in.facetmarkerlist = new int[tris.size()];
        for (std::size_t f = 0; f < tris.size(); ++f) in.facetmarkerlist[f] = f < numBodyTris ? 1 : 2;
    };
    // The plain PLC (no seeds) only when a fallback needs it: at 10 M triangles it is a GB more.
    tetgenio in;
    bool inFilled = false;
    auto plainPlc = [&]() -> tetgenio& {
        if (!inFilled) fillPlc(in, false), inFilled = true;
        return in;
    };

    const double maxVolume = maxSize * maxSize * maxSize / (6.0 * std::sqrt(2.0));
    std::ostringstream sw;
    sw << "pY";
    if (options.tetgenRefine) {
        if (options.radiusEdge > 0) sw << "q" << options.radiusEdge << "/" << options.minDihedral;
        sw << (metric ? "m" : "") << "a" << maxVolume;
    }
    sw << "n"
       << (options.verbose ? "V" : "Q");
    std::string switches = sw.str();
    if (options.verbose) logInfo("core fill: tetgen -" + switches);

    Stopwatch watch;
    const BackgroundPoints* bg = background.points.empty() || !metric ? nullptr : &background;
    auto geometric = [](int code) { return tetgenToleranceFailure(code) || code < 0; };
    TetOutput out;
    bool seededOut = false;
    // Issue #7: a large core is refined by subdomains of one unrefined tetrahedralization
    // (refineBySubdomains), the seeds carrying the sizes (no -m), two TetGen runs at a time.
    const std::size_t perPart = options.subdomainFaces;
    const int parts = perPart > 0 && tris.size() > 4 * perPart && options.tetgenRefine
                          ? static_cast<int>((tris.size() + perPart - 1) / perPart)
                          : 1;
    bool split = false;
    std::ostringstream ps; // the pieces': quality and volume bounds, the seeds carry the sizes
    ps << "pY";
    if (options.radiusEdge > 0) ps << "q" << options.radiusEdge << "/" << options.minDihedral;
    ps << "a" << maxVolume << "n" << (options.verbose ? "V" : "Q");
    // Verbose: one at a time, so that TetGen's phase reports do not interleave.
    const int jobs = options.verbose ? 1 : static_cast<int>(std::max<std::size_t>(
        1, std::min<std::size_t>(2, tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism))));
    // A subdomain path whose pieces' output leaks or lacks neighbours (MeshingError) fails like a TetGen
    // run, so that the next path is tried.
    auto guarded = [](const auto& run) {
        try {
            return run();
        } catch (const MeshingError& e) {
            logInfo(std::string("core fill: ") + e.what());
            TetOutput failed;
            failed.status = 2;
            return failed;
        }
    };
    if (parts > 1 && options.planeCuts && fieldPtr) {
        // No tetrahedralization of the whole: the PLC cut into closed pieces first (core/PlaneCuts.h).
        Stopwatch cutting;
        const PlcPieces pieces = cutPlc(pts, tris, parts, *fieldPtr);
        std::ostringstream m;
        m << "core fill: the core cut by planes into " << pieces.tris.size() << " pieces (" << pieces.caps.size()
          << " cap triangles, " << pieces.points.size() - pts.size() << " cap points; " << pieces.refusedCuts
          << " cut positions refused, " << pieces.uncut << " pieces left uncut; " << cutting.seconds() << " s)";
        for (const auto& [why, n] : pieces.refusals) m << "; " << n << " x " << why;
        logInfo(m.str());
        if (pieces.tris.size() > 1) {
            out = guarded([&] {
                return refineByPlaneCuts(pieces, tris.size(), seeds, seedSize, ps.str(), jobs, where, options.verbose);
            });
            split = out.status == 0;
            seededOut = split && !seeds.empty();
            if (!split) logInfo("core fill: by plane cuts failed (" + tetgenReason(out) + "); by subdomains of one unrefined run instead:");
        }
    }
    if (parts > 1 && !split) {
        {
            tetgenio whole;
            fillPlc(whole, !seeds.empty());
            out = runTetgen(std::string("pYn") + (options.verbose ? "V" : "Q"), whole);
        }
        if (out.status == 0) {
            TetOutput whole = std::move(out);
            whole.bind();
            out = guarded([&] {
                return refineBySubdomains(whole, tris, static_cast<int>(pts.size()), ps.str(), parts, jobs, where,
                                          options.verbose);
            });
        }
        split = out.status == 0;
        seededOut = split && !seeds.empty();
        if (!split) logInfo("core fill: by subdomains failed (" + tetgenReason(out) + "); one TetGen run instead:");
    }
    if (!split && !seeds.empty()) {
        tetgenio seeded;
        fillPlc(seeded, true);
        out = runTetgen(switches, seeded, bg);
        seededOut = out.status == 0;
        if (out.status != 0 && !(out.status < 0 && bg)) // the seeds are an optimisation: never the reason a mesh is not made
            logInfo("core fill: TetGen failed with interior seeds (" + tetgenReason(out) + "); without them:");
    }
    // A crash under -m goes to the run without -m below first: TetGen 1.5.0 tests -m's size before the
    // tetunsuitable callback, so it splits caps (four nearly coplanar corners) at circumcentres far outside
    // the domain, then locates them by walks meant for convex meshes. flange.stl scaled 0.84 x 0.92 x 0.38,
    // from outside: with the seeds and without, -m aborted in the background mesh (scoutpoint, `ori4 != 0`),
    // and the next retry with -m (-T1e-15) walked through the same 1,410 tets for 15 minutes.
    const bool crashedUnderMetric = !split && !seeds.empty() && out.status < 0 && bg;
    if (!split && (seeds.empty() || out.status != 0) && !crashedUnderMetric) out = runTetgen(switches, plainPlc(), bg);
    out.bind();
    // A retry that succeeded replaces the failed run; `seeded`: it was given the interior seeds.
    auto adopt = [&](TetOutput&& retry, bool seeded, const std::string& how) {
        if (retry.status != 0) return;
        logInfo("core fill: TetGen failed (" + tetgenReason(out) + ")" + how);
        out = std::move(retry);
        out.bind();
        seededOut = seeded;
    };
    if (out.status < 0 && bg && !split) {
        // TetGen 1.5 can abort locating points in the background mesh of -m (an assertion in scoutpoint
        // on a degenerate orientation: fandisk.off with --layers 0, with and without seeds and -T; flange
        // above), so that comes first: without it (and its own tolerance) before -T1e-15 with it. The seeds
        // alone then carry the graded sizes (coarser: bullet.stl 84 k tets against 151 k with -m, mean tet
        // NES 0.56 against 0.47).
        std::string noMetric = switches;
        noMetric.erase(std::remove(noMetric.begin(), noMetric.end(), 'm'), noMetric.end());
        tetgenio seeded;
        fillPlc(seeded, !seeds.empty());
        adopt(runTetgen(noMetric, seeded, nullptr), !seeds.empty(),
              " with the background size mesh (-m); succeeded without it");
    }
    // A run killed at its time limit is retried only in ways that change what TetGen walks through: without
    // -m above, without refinement below; not with another tolerance or points moved by 1e-9.
    if (geometric(out.status) && !out.timedOut) {
        // TetGen's coplanarity tolerance (-T, 1e-8 relative) takes sliver triangles such as a
        // wing's trailing edge (1 long, 3e-6 wide) for intersecting or coincident facets; our own
        // intersection check already passed, so retry with a tolerance near round-off first.
        adopt(runTetgen(switches + "T1e-15", plainPlc(), bg), seededOut,
              " with its default tolerance; succeeded with -T1e-15");
    }
    if (out.status < 0 && !split && !out.timedOut) {
        // TetGen's Delaunay aborts on some exactly symmetric point sets (runTetgenJittered says which):
        // every point moved by up to 1e-9 of the core's size for the run, the PLC's put back after.
        tetgenio jittered;
        fillPlc(jittered, !seeds.empty());
        adopt(runTetgenJittered(switches, jittered, bg, 1e-9 * coreDiag, static_cast<int>(pts.size())), !seeds.empty(),
              "; succeeded with the points moved by up to 1e-9 of the core's size, the surface's put back");
    }
    if (out.timedOut && !split && options.tetgenRefine) {
        // The last resort after a run that did not end: no refinement, so no point for TetGen to locate; the
        // seeds carry the sizes and the sliver removal the quality (as with tetgenRefine off).
        tetgenio unrefined;
        fillPlc(unrefined, !seeds.empty());
        adopt(runTetgen(std::string("pYn") + (options.verbose ? "V" : "Q"), unrefined), !seeds.empty(),
              "; succeeded without its refinement (the seeds and the sliver removal instead)");
    }
    if (out.status != 0) {
        const int code = out.status;
        std::string msg = "core fill (TetGen) failed: " +
                          (code < 0 ? "TetGen " + tetgenReason(out) : tetgenReason(code));
        if (geometric(code)) {
            // Locate the offending faces with TetGen's -d (detect intersections) on the same PLC.
            const TetOutput diag = runTetgen("pdQ", plainPlc());
            if (diag.numberoftrifaces > 0) {
                msg = "core fill (TetGen) failed: the core surface (layer top + un-layered patches) intersects "
                      "itself (TetGen -d finds " + std::to_string(diag.numberoftrifaces) + " intersecting faces); near";
                for (int t = 0; t < std::min(diag.numberoftrifaces, 3); ++t) {
                    Vec3 c = Vec3::Zero();
                    for (int k = 0; k < 3; ++k) {
                        const int v = diag.trifacelist[3 * t + k];
                        if (v >= 0 && v < diag.numberofpoints)
                            c += Vec3(diag.pointlist[3 * v], diag.pointlist[3 * v + 1], diag.pointlist[3 * v + 2]) / 3.0;
                    }
                    msg += " " + formatPoint(c);
                }
            }
        }
        if (!where.empty()) msg += " [" + where + "]";
        if (tetgenSeconds) *tetgenSeconds = watch.seconds();
        throw MeshingError(msg);
    }
    if (tetgenSeconds) *tetgenSeconds = watch.seconds();
    if (out.qualityBounded)
        logInfo("core fill: TetGen's quality refinement stopped at its bound (core/TetgenRun.cpp), the sliver "
                "removal takes the bad tets left");

    // TetGen takes input points closer than its tolerance (-T, 1e-8 of the PLC's size) for one point and
    // drops the second: with a farfield box 50 times the body, 7e-5 apart on a 120-long OpenSCAD logo. Our
    // checks passed the surface, so the run is made again with a tolerance near round-off.
    // The first input point TetGen did not give back unchanged in its place: -1 when all came back,
    // pts.size() when it gave back fewer points.
    auto movedInputPoint = [&](const TetOutput& o) -> std::ptrdiff_t {
        if (o.numberofpoints < static_cast<int>(pts.size())) return static_cast<std::ptrdiff_t>(pts.size());
        for (std::size_t i = 0; i < pts.size(); ++i)
            for (int k = 0; k < 3; ++k)
                if (o.pointlist[3 * i + k] != pts[i][k]) return static_cast<std::ptrdiff_t>(i);
        return -1;
    };
    if (out.status == 0 && !split && movedInputPoint(out) >= 0) {
        tetgenio again;
        fillPlc(again, seededOut);
        TetOutput retry = runTetgen(switches + "T1e-15", again, bg);
        retry.bind();
        if (retry.status == 0 && movedInputPoint(retry) < 0) {
            logInfo("core fill: TetGen merged input points closer than its tolerance; run again with -T1e-15");
            out = std::move(retry);
            out.bind();
            switches += "T1e-15"; // for the run without seeds below too
        }
    }
    // --- map TetGen's points: the input ones must come back unchanged, in order -------------------
    if (const std::ptrdiff_t i = movedInputPoint(out); i >= 0) {
        if (i == static_cast<std::ptrdiff_t>(pts.size()))
            throw MeshingError("core fill: TetGen dropped input points (duplicated core points?)");
        throw MeshingError("core fill: TetGen moved input point " + std::to_string(i) + " at " + formatPoint(pts[std::size_t(i)]));
    }
    const int numPlcPoints = static_cast<int>(pts.size());
    // The fluid tets of a TetGen output, slivers removed: tetPts (TetGen's points, plus those sliver
    // removal adds) and kept (positively oriented). Throws MeshingError when -Y was not honoured.
    // `out` is released once read (issue #7: at 10 M surface triangles TetGen's lists are GBs).
    auto fluidTets = [&](TetOutput& out, std::vector<Vec3>& tetPts,
                         std::vector<std::array<std::int32_t, 4>>& kept) -> SliverReport {
        std::vector<std::int8_t> side = fluidSide(out, tris, numPlcPoints, where);

        // --- tets: keep the fluid, orient positively, and check -Y held -------------------------------
        // -Y check: count how often each PLC triangle is a face of a kept tet (it must be exactly once).
        std::unordered_map<TriKey, int, TriKeyHash> faceUse;
        faceUse.reserve(tris.size());
        for (const auto& tr : tris) faceUse.emplace(triKey(tr[0], tr[1], tr[2]), 0);
        kept.clear();
        std::vector<std::array<int, 4>> keptFrom; // (TetGen tet, corner order) of each kept tet
        std::vector<std::int32_t> keptIndex(out.numberoftetrahedra, -1);
        for (int t = 0; t < out.numberoftetrahedra; ++t) {
            if (side[t] != 1) continue;
            const int* v = out.tetrahedronlist + 4 * t;
            std::int32_t n[4];
            Vec3 p[4];
            for (int k = 0; k < 4; ++k) {
                if (v[k] < 0 || v[k] >= out.numberofpoints) throw MeshingError("core fill: TetGen returned a bad tet");
                p[k] = Vec3(out.pointlist[3 * v[k]], out.pointlist[3 * v[k] + 1], out.pointlist[3 * v[k] + 2]);
            }
            const double det = (p[1] - p[0]).dot((p[2] - p[0]).cross(p[3] - p[0]));
            int order[4] = {0, 1, 2, 3};
            if (det < 0) std::swap(order[2], order[3]);
            if (det == 0) throw MeshingError("core fill: TetGen returned a flat tet at " + formatPoint(0.25 * (p[0] + p[1] + p[2] + p[3])));
            for (int k = 0; k < 4; ++k) n[k] = v[order[k]];
            const int fv[4][3] = {{0, 1, 2}, {0, 1, 3}, {1, 2, 3}, {0, 2, 3}};
            for (auto& f : fv) {
                if (v[f[0]] >= numPlcPoints || v[f[1]] >= numPlcPoints || v[f[2]] >= numPlcPoints) continue;
                auto it = faceUse.find(triKey(v[f[0]], v[f[1]], v[f[2]]));
                if (it != faceUse.end()) ++it->second;
            }
            keptIndex[t] = static_cast<std::int32_t>(kept.size());
            kept.push_back({n[0], n[1], n[2], n[3]});
            keptFrom.push_back({t, order[2], order[3], 0});
        }
        if (kept.empty()) throw MeshingError("core fill: TetGen produced no tetrahedra in the fluid region [" + where + "]");
        std::size_t missing = 0;
        std::string firstMissing;
        std::vector<std::array<double, 3>> missingAt;
        std::vector<double> missingSize;
        for (const auto& tr : tris) {
            auto it = faceUse.find(triKey(tr[0], tr[1], tr[2]));
            if (it == faceUse.end() || it->second != 1) {
                const Vec3 c = (pts[tr[0]] + pts[tr[1]] + pts[tr[2]]) / 3.0;
                if (!missing) firstMissing = formatPoint(c);
                ++missing;
                missingAt.push_back({c.x(), c.y(), c.z()});
                missingSize.push_back(2 * std::max({(pts[tr[1]] - pts[tr[0]]).norm(), (pts[tr[2]] - pts[tr[1]]).norm(),
                                                    (pts[tr[0]] - pts[tr[2]]).norm()}));
            }
        }
        if (missing) {
            MeshingError e("core fill: " + std::to_string(missing) +
                           " core surface triangles are not exactly one tet face (TetGen -Y not honoured), first at " +
                           firstMissing + (where.empty() ? "" : " [" + where + "]"));
            e.at = std::move(missingAt), e.radius = std::move(missingSize);
            throw e;
        }

        // --- slivers TetGen leaves against the kept surface (core/Slivers.h) ---------------------------
        tetPts.resize(out.numberofpoints);
        for (int v = 0; v < out.numberofpoints; ++v)
            tetPts[v] = Vec3(out.pointlist[3 * v], out.pointlist[3 * v + 1], out.pointlist[3 * v + 2]);
        // TetGen's neighbours (across the face opposite each corner), renumbered to the kept tets.
        std::vector<std::array<std::int32_t, 4>> nbs(options.removeSlivers ? kept.size() : 0);
        for (std::size_t k = 0; k < nbs.size(); ++k) {
            const int t = keptFrom[k][0];
            const int order[4] = {0, 1, keptFrom[k][1], keptFrom[k][2]};
            for (int j = 0; j < 4; ++j) {
                const int u = out.neighborlist[4 * t + order[j]];
                nbs[k][j] = u >= 0 && u < out.numberoftetrahedra ? keptIndex[u] : -1;
            }
        }
        out = TetOutput{};
        release(side, keptFrom, keptIndex);
        SliverReport sr;
        if (options.removeSlivers) {
            Stopwatch sliverWatch;
            // The greedy removal ends differently with and without edge-ball cavities (each is better
            // on some meshes): run both, keep the mesh whose worst tet is better.
            std::vector<Vec3> ballPts = tetPts;
            std::vector<std::array<std::int32_t, 4>> ballTets = kept;
            SliverOptions rings;
            rings.edgeBalls = false;
            sr = removeSlivers(tetPts, kept, rings, &nbs);
            const SliverReport balls = removeSlivers(ballPts, ballTets, SliverOptions{}, &nbs);
            if (balls.worstAfter < sr.worstAfter || (balls.worstAfter == sr.worstAfter && balls.badAfter < sr.badAfter)) {
                tetPts.swap(ballPts);
                kept.swap(ballTets);
                sr = balls;
            }
            logInfo("core fill: sliver removal: tets past aspect ratio 100 or face skewness 2: " +
                    std::to_string(sr.badBefore) + " → " + std::to_string(sr.badAfter) + " (worst " +
                    std::to_string(sr.worstBefore) + " → " + std::to_string(sr.worstAfter) + " × target), " +
                    std::to_string(sr.addedPoints) + " points added, worst aspect ratio " + std::to_string(sr.worstAspect) +
                    ", worst skewness " + std::to_string(sr.worstSkewness) + " (" + std::to_string(sr.skewBoundaryFaces.size()) +
                    " boundary faces past 2)" +
                    (sr.hopeless ? ", " + std::to_string(sr.hopeless) + " not tried (on sliver boundary triangles)" : std::string()) +
                    " (" + std::to_string(sliverWatch.seconds()) + " s)");
        }
        return sr;
    };
    std::vector<Vec3> tetPts;
    std::vector<std::array<std::int32_t, 4>> kept;
    SliverReport sliverReport = fluidTets(out, tetPts, kept);
    // A worst tet near checkMesh's bounds after sliver removal (face skewness 4, or half its aspect
    // ratio 1000; a boundary face past the target, whose real skewness depends on the cell behind):
    // the greedy removal ends differently on a different tetrahedralization, so the unseeded one gets
    // its chance too (hinge.stl outside: aspect ratio 1376 with the seeds, "Mesh OK" without). Not for
    // tets merely past the targets: a layer top of stretched triangles (a structured wing grid) keeps
    // tets of aspect ratio ~300 whatever the core does, and the second run doubled its cost. Not when
    // bad tets are everywhere (a surface of slivers such as NACA0012's: no core helps, and the run
    // costs minutes).
    const bool fewBad = sliverReport.badAfter <= std::max<std::size_t>(500, kept.size() / 200);
    const bool nearBounds = sliverReport.worstSkewness > 4 || sliverReport.worstAspect > 500 ||
                            !sliverReport.skewBoundaryFaces.empty();
    if (seededOut && !split && sliverReport.worstAfter > 2.0 && nearBounds && fewBad) {
        logInfo("core fill: the seeded core keeps a tet at " + std::to_string(sliverReport.worstAfter) +
                " × the sliver target; trying the core without seeds");
        Stopwatch again;
        TetOutput plain = runTetgen(switches, plainPlc(), bg);
        plain.bind();
        if (tetgenSeconds) *tetgenSeconds += again.seconds();
        if (plain.status == 0 && movedInputPoint(plain) < 0) {
            std::vector<Vec3> pts2;
            std::vector<std::array<std::int32_t, 4>> kept2;
            const SliverReport r2 = fluidTets(plain, pts2, kept2);
            if (r2.worstAfter < sliverReport.worstAfter) {
                logInfo("core fill: kept the core without seeds (worst " + std::to_string(r2.worstAfter) + " × target)");
                tetPts.swap(pts2);
                kept.swap(kept2);
                sliverReport = r2;
            }
        }
    }
    for (std::size_t i = numBodyPoints; i < pts.size(); ++i) {
        tetgenToMesh.push_back(static_cast<std::int32_t>(mesh.points.size()));
        mesh.points.push_back(pts[i]);
    }
    std::vector<std::int32_t> steinerId(tetPts.size(), -1);
    auto meshId = [&](std::int32_t v) -> std::int32_t {
        if (v < numPlcPoints) return tetgenToMesh[v];
        if (steinerId[v] < 0) {
            steinerId[v] = static_cast<std::int32_t>(mesh.points.size());
            mesh.points.push_back(tetPts[v]);
        }
        return steinerId[v];
    };
    // Reserved: growing by doubling could leave the mesh's arrays at twice their size (issue #7).
    mesh.points.reserve(mesh.points.size() + tetPts.size() - numPlcPoints);
    mesh.cellType.reserve(mesh.cellType.size() + kept.size());
    mesh.cellOffset.reserve(mesh.cellOffset.size() + kept.size());
    mesh.cellNodes.reserve(mesh.cellNodes.size() + 4 * kept.size());
    mesh.cellRegion.reserve(mesh.cellRegion.size() + kept.size());
    mesh.cellPatch.reserve(mesh.cellPatch.size() + kept.size());
    const std::size_t firstTet = mesh.numCells();
    for (const auto& t : kept) {
        const std::int32_t m[4] = {meshId(t[0]), meshId(t[1]), meshId(t[2]), meshId(t[3])};
        mesh.addCell(CellType::Tet, m, kCoreRegion, -1);
    }
    std::vector<std::array<std::int32_t, 4>> skewFaces;
    for (const auto& f : sliverReport.skewBoundaryFaces)
        skewFaces.push_back({meshId(f[0]), meshId(f[1]), meshId(f[2]), meshId(f[3])});
    resolveBoundarySkewness(mesh, firstTet, skewFaces, sliverReport);
    report->slivers = sliverReport;

    if (external) {
        for (std::size_t f = numBodyTris; f < tris.size(); ++f) {
            mesh.boundaryFaces.push_back({tetgenToMesh[tris[f][0]], tetgenToMesh[tris[f][1]], tetgenToMesh[tris[f][2]], -1});
            mesh.boundaryPatch.push_back(farfieldPatch);
        }
    }
    if (options.verbose)
        logInfo("core fill: " + std::to_string(kept.size()) + " tets, " + std::to_string(tetPts.size() - pts.size()) +
                " Steiner points, max size " + std::to_string(maxSize));
    return mesh;
}

} // namespace eiko
