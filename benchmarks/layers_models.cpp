// eikomesh benchmark driver — the layers stage on every watertight sample model (issue #4 "done when"):
// 10 layers, growth 1.2, h1 = diagonal/1000, voxel = diagonal/200, band = T + 4 voxels. Prints one
// row per model and side: invalid cells (corner Jacobians counted independently of the stage),
// core self-intersections, coverage, thickness reached, limited nodes, nodes where the layers end, times.
// Usage: layers_models [--side in|out|both] [--layers N] [model ...]   (default: all, side in)
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Log.h"
#include "field/DistanceField.h"
#include "io/SurfaceIO.h"
#include "layers/Layers.h"
#include "quality/CellGeometry.h"
#include "surface/SelfIntersection.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

using namespace eiko;

int main(int argc, char** argv)
{
    std::vector<std::string> models;
    std::vector<Side> sides = {Side::In};
    int layers = 10;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--side" && i + 1 < argc) {
            const std::string v = argv[++i];
            sides = v == "both" ? std::vector<Side>{Side::In, Side::Out} : std::vector<Side>{parseSide(v)};
        } else if (a == "--layers" && i + 1 < argc) {
            layers = std::stoi(argv[++i]);
        } else {
            models.push_back(a);
        }
    }
    const std::string dir = EIKO_SHARED_DATA;
    if (models.empty()) {
        if (!std::filesystem::exists(dir)) {
            std::fprintf(stderr, "no sample data at %s\n", dir.c_str());
            return 1;
        }
        for (const auto& e : std::filesystem::directory_iterator(dir)) {
            const std::string ext = e.path().extension().string();
            if (e.is_regular_file() && (ext == ".stl" || ext == ".off" || ext == ".obj"))
                models.push_back(e.path().filename().string());
        }
        std::sort(models.begin(), models.end());
    }
    setQuiet(std::getenv("EIKO_LAYERS_DEBUG") == nullptr);
    std::printf("| model | side | nodes | cells | invalid cells | core self-int. | full-thickness faces | thickness reached | limited nodes | layers end at | rounds | skew>4 faces | worst skew | field s | layers s |\n");
    std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const std::string& m : models) {
        const std::string path = std::filesystem::exists(m) ? m : dir + "/" + m;
        for (Side side : sides) {
            try {
                const Surface s = readSurface(path);
                const double diag = s.diagonal();
                LayerOptions o;
                o.layers = layers;
                o.growth = 1.2;
                o.firstHeight = diag / 1000;
                o.side = side;
                const double T = layerDistances(o).back();
                FieldOptions fo;
                fo.voxel = diag / 200;
                fo.band = T + 4 * fo.voxel;
                fo.side = side;
                Stopwatch sw;
                const DistanceField f = computeDistanceField(s, fo);
                const double tField = sw.seconds();
                sw.reset();
                const LayerStack st = growLayers(s, f, o);
                const double tLayers = sw.seconds();
                std::size_t invalid = 0;
                for (std::size_t c = 0; c < st.cells.numCells(); ++c) {
                    const std::int32_t* n = st.cells.cell(c);
                    auto pt = [&](int i) -> const Vec3& { return st.points[n[i]]; };
                    double det[8], sc[8];
                    const int nc = cornerJacobians(st.cells.cellType[c], pt, det, sc);
                    bool ok = true;
                    for (int k = 0; k < nc; ++k) ok = ok && det[k] > 0;
                    invalid += !ok;
                }
                const std::size_t si = findSelfIntersections(st.core).pairs.size();
                std::printf("| %s | %s | %zu | %zu | %zu | %zu | %.1f%% | %.1f%% | %d | %d | %d | %zu | %.2f | %.2f | %.2f |\n",
                            m.c_str(), sideName(side), s.numPoints(), st.cells.numCells(), invalid, si,
                            100 * st.wallFacesFullThickness, 100 * st.thicknessReached, st.limitedNodes,
                            st.collapsedNodes, st.iterations, st.skewFaces, st.worstSkewness, tField, tLayers);
            } catch (const std::exception& e) {
                std::string msg = e.what();
                std::replace(msg.begin(), msg.end(), '|', '/');
                std::printf("| %s | %s | FAILED: %s |\n", m.c_str(), sideName(side), msg.c_str());
            }
            std::fflush(stdout);
        }
    }
    return 0;
}
