// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

namespace eiko::cli {

void registerDistance(CLI::App& app)
{
    addCommand(app, "distance", "(not built yet)", []() -> int {
        throw MeshingError("the 'distance' command is not built yet");
    });
}

} // namespace eiko::cli
