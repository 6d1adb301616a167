// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

namespace eiko::cli {

void registerCheck(CLI::App& app)
{
    addCommand(app, "check", "(not built yet)", []() -> int {
        throw MeshingError("the 'check' command is not built yet");
    });
}

} // namespace eiko::cli
