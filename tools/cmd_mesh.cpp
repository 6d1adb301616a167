// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

namespace eiko::cli {

void registerMesh(CLI::App& app)
{
    addCommand(app, "mesh", "(not built yet)", []() -> int {
        throw MeshingError("the 'mesh' command is not built yet");
    });
}

} // namespace eiko::cli
