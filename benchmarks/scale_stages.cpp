// SPDX-License-Identifier: AGPL-3.0-or-later
// eikomesh — scale_stages: the first stages of `eikomesh mesh` (surface -> field -> layers, optionally
// the TetGen core) with the same defaults as `eikomesh mesh` (src/pipeline/MeshPipeline.cpp), measuring per stage the wall time, the
// CPU time of the process (all threads; on a loaded machine this is the figure that scales), the
// stage's own peak RSS (VmHWM reset between stages through /proc/self/clear_refs) and the RSS after
// it. The core runs TetGen in a forked child: its CPU and peak come from RUSAGE_CHILDREN. Used by
// benchmarks/scale.py (issue #7) to get slopes of the field and layer stages up to 10 M triangles
// without waiting for the core.
//
// usage: scale_stages SURFACE [--layers N] [--threads T] [--core MAXSIZE [--no-size-metric]] [--no-self-intersections]
// Prints one JSON object on stdout.
#include "common/Log.h"
#include "core/Core.h"
#include "field/DistanceField.h"
#include "layers/Layers.h"
#include "surface/SurfaceCheck.h"

#include "ProcStatus.h"

#include <nlohmann/json.hpp>

#include <sys/resource.h>

#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using eiko::bench::statusBytes;

/// Peak RSS (bytes) of the largest reaped child (TetGen's fork), 0 before any.
std::size_t childPeakBytes()
{
    rusage u{};
    getrusage(RUSAGE_CHILDREN, &u);
    return static_cast<std::size_t>(u.ru_maxrss) * 1024;
}

/// CPU seconds (user + system) of this process (who = RUSAGE_SELF) or of its reaped children.
double cpuSeconds(int who)
{
    rusage u{};
    getrusage(who, &u);
    return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 2) {
        std::cerr << "usage: scale_stages SURFACE [--layers N] [--threads T] [--core MAXSIZE [--no-size-metric]] [--no-self-intersections]\n";
        return 2;
    }
    const std::string path = argv[1];
    int layers = 3, threads = 0;
    double coreMaxSize = 0;
    bool selfIntersections = true, sizeMetric = true;
    for (int i = 2; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--layers" && i + 1 < argc) layers = std::stoi(argv[++i]);
        else if (a == "--threads" && i + 1 < argc) threads = std::stoi(argv[++i]);
        else if (a == "--core" && i + 1 < argc) coreMaxSize = std::stod(argv[++i]);
        else if (a == "--no-self-intersections") selfIntersections = false;
        else if (a == "--no-size-metric") sizeMetric = false; // CoreOptions::sizeMetric: TetGen -q/-a only
        else {
            std::cerr << "scale_stages: unknown option " << a << "\n";
            return 2;
        }
    }
    eiko::setQuiet(true);
    nlohmann::json j;
    j["file"] = path;
    j["threads"] = threads;
    auto stage = [&](const char* name, auto&& f) {
        std::ofstream("/proc/self/clear_refs") << "5"; // VmHWM := VmRSS, so the peak is this stage's
        const double c0 = cpuSeconds(RUSAGE_SELF), k0 = cpuSeconds(RUSAGE_CHILDREN);
        eiko::Stopwatch sw;
        f();
        j["stages"][name] = {{"seconds", sw.seconds()},
                             {"cpu", cpuSeconds(RUSAGE_SELF) - c0},
                             {"child_cpu", cpuSeconds(RUSAGE_CHILDREN) - k0},
                             {"peak", statusBytes("VmHWM")},
                             {"child_peak", childPeakBytes()},
                             {"rss_after", statusBytes("VmRSS")}};
        // Progress on stderr as each stage ends: a run stopped by a memory cap or a deadline still tells.
        std::cerr << "scale_stages: " << name << " " << j["stages"][name].dump() << std::endl;
    };
    try {
        eiko::PrepareOptions prep;
        prep.checkSelfIntersections = selfIntersections;
        eiko::SurfaceReport srep;
        eiko::Surface surface;
        stage("surface", [&] { surface = eiko::prepareSurface(path, prep, &srep); });
        j["triangles"] = surface.numTriangles();
        j["points"] = surface.points.size();

        eiko::LayerOptions lo;
        lo.layers = layers;
        lo.firstHeight = 5e-4 * surface.diagonal(); // cmd_mesh's default
        lo.side = eiko::Side::In;
        lo.threads = threads;
        const std::vector<double> d = eiko::layerDistances(lo);
        double voxel = srep.suggestedVoxel > 0 ? srep.suggestedVoxel : surface.diagonal() / 256;
        eiko::FieldOptions fo;
        fo.voxel = voxel;
        fo.band = d.back() + 3 * voxel;
        fo.side = lo.side;
        fo.threads = threads;
        eiko::DistanceField field;
        stage("field", [&] { field = eiko::computeDistanceField(surface, fo); });
        const eiko::FieldStats& fs = field.stats();
        j["field"] = {{"voxel", voxel},           {"band", fo.band},
                      {"active_voxels", fs.activeVoxels}, {"leaf_nodes", fs.leafNodes},
                      {"memory_bytes", fs.memoryBytes},   {"iterations", fs.iterations},
                      {"init_s", fs.initSeconds},       {"extend_s", fs.extendSeconds},
                      {"solve_s", fs.solveSeconds}};
        eiko::LayerStack stack;
        stage("layers", [&] { stack = eiko::growLayers(surface, field, lo); });
        j["layer_cells"] = stack.cells.numCells();
        j["wall_faces_full_thickness"] = stack.wallFacesFullThickness;
        if (coreMaxSize > 0) {
            eiko::CoreOptions co;
            co.maxSize = coreMaxSize;
            co.sizeMetric = sizeMetric;
            eiko::HybridMesh mesh;
            stage("core", [&] { mesh = eiko::buildHybridMesh(surface, stack, co); });
            j["cells"] = mesh.numCells();
            j["tets"] = mesh.count(eiko::CellType::Tet);
        }
    } catch (const std::exception& e) {
        j["error"] = e.what();
    }
    std::cout << j.dump(1) << std::endl;
    return j.contains("error") ? 1 : 0;
}
