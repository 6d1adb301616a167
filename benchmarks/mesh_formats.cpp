// SPDX-License-Identifier: AGPL-3.0-or-later
// eikomesh — mesh_formats: the writers and readers on one mesh, same run (issue #7, "writing a 100 M-cell
// mesh does not build the whole file in memory first"). Per format: bytes on disk, write seconds, the
// write's own peak resident set above what the mesh already holds (VmHWM, reset before each write by
// writing 5 to /proc/self/clear_refs, after malloc_trim), read-back seconds and whether the read-back has the same cells.
// Ratios are against the ascii VTU, the same mesh on the same machine in the same process.
//
// usage: mesh_formats MESH [--formats vtu,vtu-ascii,msh,msh2,su2,foam,cgns] [--out DIR]
//   MESH: any mesh eikomesh reads (a .vtu from `eikomesh mesh`, say). Prints a table, then JSON.
#include "common/Log.h"
#include "io/MeshIO.h"

#include "ProcStatus.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <malloc.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using eiko::bench::resetPeak;
using eiko::bench::statusBytes;

std::uintmax_t bytesOnDisk(const fs::path& p)
{
    if (!fs::is_directory(p)) return fs::file_size(p);
    std::uintmax_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) n += e.file_size();
    return n;
}

std::vector<std::string> split(const std::string& s)
{
    std::vector<std::string> v;
    std::stringstream in(s);
    for (std::string w; std::getline(in, w, ',');)
        if (!w.empty()) v.push_back(w);
    return v;
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 2) {
        std::cerr << "usage: mesh_formats MESH [--formats vtu,vtu-ascii,...] [--out DIR]\n";
        return 2;
    }
    const std::string input = argv[1];
    std::vector<std::string> formats = {"vtu-ascii", "vtu", "msh", "msh2", "su2", "foam", "cgns"};
    fs::path out = fs::temp_directory_path() / "eiko_mesh_formats";
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string k = argv[i];
        if (k == "--formats") formats = split(argv[i + 1]);
        else if (k == "--out") out = argv[i + 1];
        else {
            std::cerr << "mesh_formats: unknown option " << k << "\n";
            return 2;
        }
    }
    eiko::setQuiet(true);
    nlohmann::ordered_json j;
    try {
        eiko::Stopwatch sw;
        const eiko::HybridMesh mesh = eiko::readMesh(input);
        j["input"] = {{"file", input}, {"read_seconds", sw.seconds()}, {"cells", mesh.numCells()}, {"points", mesh.numPoints()}};
        // one full-precision cell field, as `eikomesh mesh` writes NES and aspect ratio
        // (built once: a braced {{"field", field}} at the call would copy it twice inside the measured peak)
        std::vector<std::pair<std::string, std::vector<double>>> cellData(1);
        cellData[0].first = "field";
        std::vector<double>& field = cellData[0].second;
        field.resize(mesh.numCells());
        for (std::size_t c = 0; c < field.size(); ++c) field[c] = static_cast<double>(mesh.cellType[c] == eiko::CellType::Tet) + 1.0 / (3.0 + c % 1000);
        fs::create_directories(out);
        for (const std::string& f : formats) {
            const std::string ext = f == "foam" ? "" : f == "vtu-ascii" ? ".vtu" : f == "msh2" ? ".msh" : "." + f;
            const fs::path p = out / ("mesh_" + f + ext);
            fs::remove_all(p);
            nlohmann::ordered_json r;
            try {
                malloc_trim(0); // what the previous format's read-back freed leaves the resident set
                const std::size_t rss = statusBytes("VmRSS");
                resetPeak();
                sw.reset();
                eiko::writeMesh(mesh, p.string(), f, cellData);
                r["write_seconds"] = sw.seconds();
                r["write_peak_above_mesh"] = static_cast<double>(statusBytes("VmHWM")) - static_cast<double>(rss);
                r["bytes"] = bytesOnDisk(p);
                sw.reset();
                const eiko::HybridMesh back = eiko::readMesh(p.string());
                r["read_seconds"] = sw.seconds();
                r["same_cells"] = back.numCells() == mesh.numCells() && back.numPoints() == mesh.numPoints() &&
                                  back.cellNodes.size() == mesh.cellNodes.size();
            } catch (const std::exception& e) {
                r["error"] = e.what();
            }
            fs::remove_all(p);
            j["formats"][f] = r;
        }
    } catch (const std::exception& e) {
        std::cerr << "mesh_formats: " << e.what() << "\n";
        return 1;
    }
    const auto& F = j["formats"];
    const bool haveRef = F.contains("vtu-ascii") && !F["vtu-ascii"].contains("error");
    std::printf("%s: %zu cells, %zu points (read in %.2f s)\n", input.c_str(), j["input"]["cells"].get<std::size_t>(),
                j["input"]["points"].get<std::size_t>(), j["input"]["read_seconds"].get<double>());
    std::printf("%-10s %12s %9s %12s %9s %6s %s\n", "format", "MB", "write s", "write +MiB", "read s", "same", "ratio to vtu-ascii (bytes, write, read)");
    for (const auto& [f, r] : F.items()) {
        if (r.contains("error")) {
            std::printf("%-10s error: %s\n", f.c_str(), r["error"].get<std::string>().c_str());
            continue;
        }
        std::printf("%-10s %12.1f %9.2f %12.1f %9.2f %6s", f.c_str(), r["bytes"].get<double>() / 1e6, r["write_seconds"].get<double>(),
                    r["write_peak_above_mesh"].get<double>() / 1048576.0, r["read_seconds"].get<double>(),
                    r["same_cells"].get<bool>() ? "yes" : "NO");
        if (haveRef) {
            const auto& a = F["vtu-ascii"];
            std::printf("  %.2f %.2f %.2f", r["bytes"].get<double>() / a["bytes"].get<double>(),
                        r["write_seconds"].get<double>() / a["write_seconds"].get<double>(),
                        r["read_seconds"].get<double>() / a["read_seconds"].get<double>());
        }
        std::printf("\n");
    }
    std::cout << j.dump(1) << std::endl;
    return 0;
}
