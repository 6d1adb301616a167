// eikomesh CLI — `eikomesh quality MESH [--json]`: the paper's Tables 1–4 for a mesh file.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

#include "quality/Quality.h"

#if __has_include("io/MeshIO.h")
#include "io/MeshIO.h"
#define EIKO_HAVE_MESH_READER 1
#endif

#include <memory>

namespace eiko::cli {

void registerQuality(CLI::App& app)
{
    auto path = std::make_shared<std::string>();
    auto json = std::make_shared<bool>(false);
    CLI::App* cmd = addCommand(app, "quality",
                               "Cell quality of a mesh: NES, prism aspect ratio, volumes (Wang & Murgie Tables 1-4)",
                               [path, json]() -> int {
#ifdef EIKO_HAVE_MESH_READER
        const HybridMesh mesh = readMesh(*path);
        const std::vector<CellQuality> q = cellQuality(mesh);
        const QualityReport r = summarizeQuality(mesh, q);
        if (*json) printJson(r.toJson());
        else std::cout << r.tables();
        return kExitOk;
#else
        throw MeshingError("the mesh reader (io/MeshIO.h) is not built yet");
#endif
    });
    cmd->add_option("mesh", *path, "mesh file (.vtu, .msh, .su2)")->required();
    cmd->add_flag("--json", *json, "print a JSON summary on stdout instead of the tables");
}

} // namespace eiko::cli
