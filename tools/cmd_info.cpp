// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

namespace eiko::cli {

void registerInfo(CLI::App& app)
{
    addCommand(app, "info", "(not built yet)", []() -> int {
        throw MeshingError("the 'info' command is not built yet");
    });
}

} // namespace eiko::cli
