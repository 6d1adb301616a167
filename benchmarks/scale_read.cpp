// SPDX-License-Identifier: AGPL-3.0-or-later
// eikomesh — scale_read: memory and time of the surface stage split into its phases (issue #7):
// raw read (no weld), weld, checkSurface without and with self-intersections. For each phase it
// prints the resident set after the phase and the phase's own peak (VmHWM, reset between phases by
// writing 5 to /proc/self/clear_refs), so "the file is not copied twice" is a number: a binary STL
// of F triangles is 84 + 50 F bytes, the unwelded Surface is 3 F points × 24 B + F × (16 + 4) B.
//
// usage: scale_read SURFACE [--no-self-intersections]   (prints one JSON object on stdout)
#include "common/Log.h"
#include "io/SurfaceIO.h"
#include "surface/SurfaceCheck.h"
#include "surface/Weld.h"

#include "ProcStatus.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

namespace {

using eiko::bench::resetPeak;
using eiko::bench::statusBytes;

/// Bytes held by the Surface's arrays (capacity, not size: what the allocator really holds).
std::size_t surfaceBytes(const eiko::Surface& s)
{
    return s.points.capacity() * sizeof(s.points[0]) + s.faces.capacity() * sizeof(s.faces[0]) +
           s.facePatch.capacity() * sizeof(s.facePatch[0]);
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 2) {
        std::cerr << "usage: scale_read SURFACE [--no-self-intersections]\n";
        return 2;
    }
    const std::string path = argv[1];
    const bool si = !(argc > 2 && std::string(argv[2]) == "--no-self-intersections");
    nlohmann::json j;
    j["file"] = path;
    j["file_bytes"] = std::filesystem::file_size(path);
    j["rss_start"] = statusBytes("VmRSS");
    auto phase = [&](const char* name, auto&& f) {
        resetPeak();
        eiko::Stopwatch sw;
        f();
        j["phases"][name] = {{"seconds", sw.seconds()}, {"rss_after", statusBytes("VmRSS")}, {"peak", statusBytes("VmHWM")}};
    };
    try {
        eiko::Surface s;
        eiko::ReadOptions raw;
        raw.weldTolerance = -1;
        phase("read", [&] { s = eiko::readSurface(path, raw); });
        j["raw_points"] = s.points.size();
        j["raw_surface_bytes"] = surfaceBytes(s);
        std::size_t removed = 0;
        phase("weld", [&] { removed = eiko::weldPoints(s, eiko::ReadOptions{}.weldTolerance * s.diagonal()); });
        j["welded_points"] = s.points.size();
        j["removed_points"] = removed;
        j["surface_bytes"] = surfaceBytes(s);
        j["faces"] = s.faces.size();
        eiko::SurfaceReport r;
        phase("check", [&] { r = eiko::checkSurface(s, eiko::CheckOptions{false, 30.0}); });
        if (si) phase("check_self_intersections", [&] { r = eiko::checkSurface(s, eiko::CheckOptions{true, 30.0}); });
        j["meshable"] = r.meshable();
        j["self_intersections"] = r.selfIntersections;
    } catch (const std::exception& e) {
        j["error"] = e.what();
    }
    std::cout << j.dump(1) << std::endl;
    return j.contains("error") ? 1 : 0;
}
