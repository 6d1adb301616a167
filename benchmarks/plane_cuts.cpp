// SPDX-License-Identifier: AGPL-3.0-or-later
// eikomesh — plane_cuts: how well core/PlaneCuts.h cuts real surfaces (issue #7), without TetGen. The
// surface itself is the core's PLC (as with --layers 0), the size field the core's (sources at every
// point with its mean edge length, growth 1.3, cap 0.75 x max size); for each input it prints the pieces
// made against those asked for, the cut positions refused and why, the caps' size and the time.
//
// usage: plane_cuts SURFACE... [--faces N] [--max-size-frac F]
//   --faces N: triangles per piece (default 100000, CoreOptions::subdomainFaces; pieces = triangles / N)
//   --max-size-frac F: the core's max size as a fraction of the bounding-box diagonal (default 0.05)
#include "common/Log.h"
#include "core/PlaneCuts.h"
#include "io/SurfaceIO.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

using namespace eiko;

int main(int argc, char** argv)
{
    std::vector<std::string> inputs;
    std::size_t faces = 100000;
    double frac = 0.05;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--faces") && i + 1 < argc) faces = std::stoul(argv[++i]);
        else if (!std::strcmp(argv[i], "--max-size-frac") && i + 1 < argc) frac = std::stod(argv[++i]);
        else inputs.emplace_back(argv[i]);
    }
    if (inputs.empty() || faces == 0) {
        std::fprintf(stderr, "usage: %s SURFACE... [--faces N] [--max-size-frac F]\n", argv[0]);
        return 2;
    }
    setQuiet(true);
    std::printf("| input | triangles | pieces asked | pieces | refused positions (why) | left uncut | cap triangles | cut s |\n");
    std::printf("|---|---:|---:|---:|---|---:|---:|---:|\n");
    for (const std::string& path : inputs) {
        Surface s;
        try {
            s = readSurface(path);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%s\n", e.what());
            return 1;
        }
        std::vector<Tri> tris;
        for (const auto& f : s.faces)
            if (!Surface::isQuad(f)) tris.push_back({f[0], f[1], f[2]});
        std::vector<double> size(s.points.size(), 0.0), count(s.points.size(), 0.0);
        for (const Tri& t : tris)
            for (int k = 0; k < 3; ++k) {
                const double l = (s.points[t[k]] - s.points[t[(k + 1) % 3]]).norm();
                size[t[k]] += l, count[t[k]] += 1, size[t[(k + 1) % 3]] += l, count[t[(k + 1) % 3]] += 1;
            }
        for (std::size_t i = 0; i < size.size(); ++i) size[i] /= std::max(1.0, count[i]);
        Vec3 lo, hi;
        s.bounds(lo, hi);
        const GradedSizeField field(s.points, size, 1.3, 0.75 * frac * (hi - lo).norm());
        const int parts = static_cast<int>((tris.size() + faces - 1) / faces);
        const auto t0 = std::chrono::steady_clock::now();
        const PlcPieces pieces = cutPlc(s.points, tris, parts, field);
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::string why;
        for (const auto& [reason, n] : pieces.refusals) why += (why.empty() ? "" : "; ") + std::to_string(n) + " " + reason;
        std::printf("| %s | %zu | %d | %zu | %d (%s) | %d | %zu | %.1f |\n", path.substr(path.find_last_of('/') + 1).c_str(),
                    tris.size(), parts, pieces.tris.size(), pieces.refusedCuts, why.c_str(), pieces.uncut,
                    pieces.caps.size(), secs);
        std::fflush(stdout);
    }
    return 0;
}
