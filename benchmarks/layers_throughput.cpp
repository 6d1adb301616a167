// eikomesh benchmark driver — throughput of normals + RK4 marching (marchLayers: no limiting, no
// stitching) in node-layers per second, 1 vs 2 threads, on icospheres of growing size sampled from
// the real distance field (same voxel for all sizes), and on sample models when given.
// Usage: layers_throughput [model ...]
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "../tests/layers/Fixtures.h"

#include "common/Log.h"
#include "field/DistanceField.h"
#include "io/SurfaceIO.h"
#include "layers/Layers.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

using namespace eiko;

namespace {

void run(const std::string& name, const Surface& s, double voxel, double h1)
{
    LayerOptions o;
    o.layers = 10;
    o.growth = 1.2;
    o.firstHeight = h1;
    o.side = Side::In;
    const double T = layerDistances(o).back();
    FieldOptions fo;
    fo.voxel = voxel;
    fo.band = T + 4 * voxel;
    fo.side = Side::In;
    const DistanceField f = computeDistanceField(s, fo);
    FieldSampler fs = [&f](const Vec3& p, double& phi, Vec3& g) { return f.trySample(p, phi, g); };
    double t[3] = {0, 0, 0};
    for (int th : {1, 2}) {
        o.threads = th;
        double best = 1e300;
        for (int rep = 0; rep < 3; ++rep) {
            Stopwatch sw;
            const MarchResult r = marchLayers(s, fs, o, 0.25 * voxel);
            best = std::min(best, sw.seconds());
            if (r.wallNodes.size() != s.numPoints()) std::fprintf(stderr, "unexpected wall node count\n");
        }
        t[th] = best;
    }
    const double nl = double(s.numPoints()) * o.layers;
    std::printf("| %s | %zu | %.3f | %.3g | %.3f | %.3g | %.2f |\n", name.c_str(), s.numPoints(), t[1], nl / t[1],
                t[2], nl / t[2], t[1] / t[2]);
    std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv)
{
    setQuiet(true);
    std::printf("| input | nodes | 1 thread s | node-layers/s | 2 threads s | node-layers/s | speed-up |\n");
    std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
    for (int lv : {3, 4, 5, 6}) {
        const Surface s = eiko::test::icosphere(1.0, lv);
        run("icosphere L" + std::to_string(lv), s, 0.01, 0.001);
    }
    for (int i = 1; i < argc; ++i) {
        std::string p = argv[i];
        if (!std::filesystem::exists(p)) p = std::string(EIKO_SHARED_DATA) + "/" + p;
        try {
            const Surface s = readSurface(p);
            run(argv[i], s, s.diagonal() / 200, s.diagonal() / 1000);
        } catch (const std::exception& e) {
            std::printf("| %s | FAILED: %s |\n", argv[i], e.what());
        }
    }
    return 0;
}
