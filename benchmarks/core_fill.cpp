// core_fill: mesh a closed surface with 0 prism layers (TetGen core only), check it, write it; prints
// the time per stage and TetGen's share. Used by the integration tests (tests/integration/) and as
// the core stage's timing benchmark.
//   core_fill SURFACE OUT [--farfield box|sphere] [--padding P] [--max-size H] [--format F] [--json]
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
        const LayerStack layers = noLayers(s, external);
        double tTetgen = 0;
        const HybridMesh m = buildHybridMesh(s, layers, co, &tTetgen);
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
