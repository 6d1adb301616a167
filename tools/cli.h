// eikomesh CLI — shared plumbing for the sub-command files tools/cmd_*.cpp. The CLI stays thin:
// each command parses options, calls the library stages, prints the summary.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "common/Error.h"
#include "common/Log.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <iostream>
#include <string>

namespace eiko::cli {

/// Global flags shared by every command.
struct Globals {
    bool quiet = false;
};
Globals& globals();

/// Adds a sub-command; `run` returns the exit code. Exceptions are mapped by main():
/// InputError -> 1, CLI parse errors -> 2, MeshingError -> 3, anything else -> 3.
CLI::App* addCommand(CLI::App& app, const std::string& name, const std::string& description,
                     std::function<int()> run);

/// Prints a JSON summary on stdout (the `--json` contract: stdout carries nothing else).
inline void printJson(const nlohmann::json& j) { std::cout << j.dump(2) << std::endl; }

// One registration function per command file.
void registerInfo(CLI::App& app);     // tools/cmd_info.cpp
void registerDistance(CLI::App& app); // tools/cmd_distance.cpp
void registerMesh(CLI::App& app);     // tools/cmd_mesh.cpp
void registerQuality(CLI::App& app);  // tools/cmd_quality.cpp
void registerCheck(CLI::App& app);    // tools/cmd_check.cpp

} // namespace eiko::cli
