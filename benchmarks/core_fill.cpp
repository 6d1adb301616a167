// core_fill: mesh a closed surface with 0 prism layers (TetGen core only), check it, write it; prints
// the time per stage and TetGen's share. Used by the integration tests (tests/integration/) and as
// the core stage's timing benchmark.
//   core_fill SURFACE OUT [--farfield box|sphere] [--padding P] [--max-size H] [--format F] [--json]
//             [--no-metric] [--growth G] [--verbose] [--extrude d1,d2,...]
//             [--radius-edge R] [--min-dihedral D] [--no-seeds] [--no-tetgen-metric] [--no-tetgen-refine]
//             [--subdomain-faces N]   (CoreOptions::subdomainFaces; 0: one TetGen run)
//             [--no-plane-cuts]       (CoreOptions::planeCuts = false: subdomains of one unrefined run)
// --growth: the core size field's growth rate (CoreOptions::growthRate); --verbose: TetGen's own output.
// --extrude: hand-made prism layers at the given distances along the area-weighted vertex normals
// (valid for smooth convex bodies only, e.g. a sphere): prisms + tets without the layers stage, for
// testing writers and checkers independently of it.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Error.h"
#include "common/Log.h"
#include "core/Core.h"
#include "io/MeshIO.h"
#include "io/SurfaceIO.h"
#include "mesh/MeshCheck.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

using namespace eiko;

namespace {

/// Prism/hex layers by straight extrusion along vertex normals, into the fluid (see the header).
LayerStack extrude(const Surface& s, const std::vector<double>& d, bool external)
{
    LayerStack L;
    const std::size_t n = s.numPoints();
    std::vector<Vec3> normal(n, Vec3::Zero());
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        for (int k = 0; k < Surface::arity(s.faces[f]); ++k) normal[s.faces[f][k]] += s.faceAreaVector(f);
    for (auto& v : normal) v = (external ? 1.0 : -1.0) * v.normalized();
    L.points = s.points;
    for (double dk : d)
        for (std::size_t i = 0; i < n; ++i) L.points.push_back(s.points[i] + dk * normal[i]);
    L.numLayers = static_cast<int>(d.size());
    L.layerDistance = d;
    const auto N = static_cast<std::int32_t>(n);
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const auto& F = s.faces[f];
        const int m = Surface::arity(F);
        std::int32_t base[4];
        for (int k = 0; k < m; ++k) base[k] = F[external ? k : m - 1 - k]; // base normal into the cell
        for (int l = 0; l < L.numLayers; ++l) {
            std::int32_t c[8];
            for (int k = 0; k < m; ++k) c[k] = base[k] + l * N, c[k + m] = base[k] + (l + 1) * N;
            L.cells.addCell(m == 3 ? CellType::Wedge : CellType::Hex, c, static_cast<Region>(l + 1), s.facePatch[f]);
        }
        Surface::Face w = F, top = F;
        if (external) std::reverse(w.begin(), w.begin() + m), std::reverse(top.begin(), top.begin() + m);
        L.boundaryFaces.push_back(w); // out of the fluid
        L.boundaryPatch.push_back(s.facePatch[f]);
        L.core.faces.push_back(top);
        L.core.facePatch.push_back(s.facePatch[f]);
    }
    L.core.patchNames = s.patchNames;
    for (std::size_t i = 0; i < n; ++i) {
        L.core.points.push_back(L.points[L.numLayers * n + i]);
        L.corePointId.push_back(static_cast<std::int32_t>(L.numLayers * n + i));
    }
    L.coreFaceIsBoundary.assign(s.numFaces(), 0);
    return L;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s SURFACE OUT [--farfield box|sphere] [--padding P] [--max-size H] "
                             "[--format F] [--json]\n", argv[0]);
        return kExitUsage;
    }
    std::string surfacePath = argv[1], out = argv[2], format;
    CoreOptions co;
    bool json = false;
    std::vector<double> extrusion;
    try {
        for (int i = 3; i < argc; ++i) {
            const std::string a = argv[i];
            auto next = [&]() -> std::string {
                if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
                return argv[++i];
            };
            if (a == "--farfield") co.farfield.kind = parseFarfieldKind(next());
            else if (a == "--padding") co.farfield.padding = std::stod(next());
            else if (a == "--max-size") co.maxSize = std::stod(next());
            else if (a == "--format") format = next();
            else if (a == "--json") json = true;
            else if (a == "--no-metric") co.sizeMetric = false;
            else if (a == "--growth") co.growthRate = std::stod(next());
            else if (a == "--radius-edge") co.radiusEdge = std::stod(next());
            else if (a == "--min-dihedral") co.minDihedral = std::stod(next());
            else if (a == "--no-seeds") co.seedInterior = false;
            else if (a == "--no-tetgen-metric") co.tetgenMetric = false;
            else if (a == "--subdomain-faces") co.subdomainFaces = std::stoul(next());
            else if (a == "--no-tetgen-refine") co.tetgenRefine = false;
            else if (a == "--no-plane-cuts") co.planeCuts = false;
            else if (a == "--verbose") co.verbose = true;
            else if (a == "--extrude") {
                std::string list = next();
                for (std::size_t p = 0; p < list.size();) {
                    std::size_t q = list.find(',', p);
                    if (q == std::string::npos) q = list.size();
                    extrusion.push_back(std::stod(list.substr(p, q - p)));
                    p = q + 1;
                }
            }
            else throw std::invalid_argument("unknown option " + a);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "core_fill: %s\n", e.what());
        return kExitUsage;
    }
    try {
        Stopwatch total, sw;
        const Surface s = readSurface(surfacePath);
        const double tRead = sw.seconds();
        sw.reset();
        const bool external = co.farfield.kind != FarfieldOptions::Kind::None;
        const LayerStack layers = extrusion.empty() ? noLayers(s, external) : extrude(s, extrusion, external);
        CoreReport cr;
        const HybridMesh m = buildHybridMesh(s, layers, co, &cr);
        const double tTetgen = cr.tetgenSeconds;
        const double tCore = sw.seconds();
        sw.reset();
        MeshCheckOptions mo;
        mo.surface = &s;
        const MeshCheckReport r = checkMesh(m, mo);
        const double tCheck = sw.seconds();
        sw.reset();
        writeMesh(m, out, format);
        const double tWrite = sw.seconds();
        const double tTotal = total.seconds();
        if (json) {
            nlohmann::json j = {{"surface", surfacePath},
                                {"triangles", s.numTriangles()},
                                {"cells", m.numCells()},
                                {"tets", m.count(CellType::Tet)},
                                {"pyramids", m.count(CellType::Pyramid)},
                                {"prisms", m.count(CellType::Wedge)},
                                {"hexes", m.count(CellType::Hex)},
                                {"boundary_faces", m.boundaryFaces.size()},
                                {"points", m.numPoints()},
                                {"check_ok", r.ok()},
                                {"timings", {{"read", tRead}, {"core", tCore}, {"tetgen", tTetgen}, {"check", tCheck},
                                             {"write", tWrite}, {"total", tTotal}}},
                                {"tetgen_share", tTetgen / tTotal}};
            std::cout << j.dump(2) << std::endl;
        } else {
            std::printf("%s: %zu triangles -> %zu cells (%zu tets), %zu points; check %s\n", surfacePath.c_str(),
                        s.numTriangles(), m.numCells(), m.count(CellType::Tet), m.numPoints(), r.ok() ? "OK" : "FAILED");
            std::printf("time: read %.3f s, core %.3f s (TetGen %.3f s), check %.3f s, write %.3f s, total %.3f s; "
                        "TetGen share %.0f%%\n", tRead, tCore, tTetgen, tCheck, tWrite, tTotal, 100 * tTetgen / tTotal);
            if (!r.ok()) std::cout << r.text();
        }
        return r.ok() ? kExitOk : kExitMeshingFailed;
    } catch (const InputError& e) {
        std::fprintf(stderr, "core_fill: error: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "core_fill: meshing failed: %s\n", e.what());
        return kExitMeshingFailed;
    }
}
