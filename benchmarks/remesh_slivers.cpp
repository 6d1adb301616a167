// SPDX-License-Identifier: AGPL-3.0-or-later
// eikomesh — remesh_slivers: the default repair of a surface of slivers (surface/Remesh.h) with its short
// edges collapsed first against CGAL's isotropic remeshing alone, on CAD-export cylinders of n facets
// (surface/Primitives.h facetedCylinder: 1-long facets, fanned caps), same input, same run. Prints a
// Markdown table: time of each, their ratio, faces out, and how far each result is from the input.
//
// usage: remesh_slivers [N...]   (default 250 500 1000 2000; CGAL alone grows ~n^3: 2000 takes ~20 s)
#include "common/Log.h"
#include "surface/Primitives.h"
#include "surface/Remesh.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

using namespace eiko;

namespace {
struct Run {
    double seconds;
    RemeshReport report;
};

Run timed(int n, bool collapseFirst)
{
    Surface s = facetedCylinder(n);
    RemeshOptions o;
    o.collapseFirst = collapseFirst;
    const auto t0 = std::chrono::steady_clock::now();
    const RemeshReport r = remeshIsotropic(s, o);
    return {std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), r};
}
} // namespace

int main(int argc, char** argv)
{
    std::vector<int> ns;
    for (int i = 1; i < argc; ++i) ns.push_back(std::stoi(argv[i]));
    if (ns.empty()) ns = {250, 500, 1000, 2000};
    setQuiet(true);
    std::printf("| facets n | input faces | worst aspect in | CGAL alone s | collapsed first s | speed-up | faces out (alone / first) "
                "| farthest point (alone / first) |\n|---:|---:|---:|---:|---:|---:|---|---|\n");
    for (int n : ns) {
        const Run first = timed(n, true), alone = timed(n, false);
        std::printf("| %d | %zu | %.0f | %.2f | %.2f | %.1f | %zu / %zu | %.2e / %.2e |\n", n, alone.report.facesBefore,
                    alone.report.worstAspectBefore, alone.seconds, first.seconds, alone.seconds / first.seconds,
                    alone.report.facesAfter, first.report.facesAfter, alone.report.maxDistance, first.report.maxDistance);
        std::fflush(stdout);
    }
    return 0;
}
