// eikomesh — the error kinds every stage throws, mapped by the CLI to its exit codes.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace eiko {

/// Exit codes of the `eikomesh` CLI.
enum ExitCode : int { kExitOk = 0, kExitBadInput = 1, kExitUsage = 2, kExitMeshingFailed = 3 };

/// The input (a file, or the geometry in it) cannot be used. what() names the file and problem.
struct InputError : std::runtime_error {
    InputError(const std::string& file, const std::string& problem)
        : std::runtime_error(file.empty() ? problem : file + ": " + problem), file(file) {}
    std::string file;
};

/// The options contradict each other or ask for what cannot be (exit 2, as the CLI's own parse
/// errors). what() starts with the option: "--farfield: a farfield needs external flow (--side out)".
struct UsageError : std::invalid_argument {
    UsageError(const std::string& option, const std::string& problem) : std::invalid_argument(option + ": " + problem) {}
};

/// A pipeline stage could not produce a valid result (exit 3). what() says where.
struct MeshingError : std::runtime_error {
    using std::runtime_error::runtime_error;
    /// Where it failed, when a stage knows (points, and how far around each): the surface there is what
    /// the repairs of pipeline/ remesh first.
    std::vector<std::array<double, 3>> at;
    std::vector<double> radius;
};

/// What the options ask for cannot fit this machine (a core of 10^10 tetrahedra): no repair of the
/// surface changes that, so the CLI does not retry; it exits as for a usage error (2).
struct ResourceError : MeshingError {
    using MeshingError::MeshingError;
};

} // namespace eiko
