// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

namespace eiko::cli {

void registerQuality(CLI::App& app)
{
    addCommand(app, "quality", "(not built yet)", []() -> int {
        throw MeshingError("the 'quality' command is not built yet");
    });
}

} // namespace eiko::cli
