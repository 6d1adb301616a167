// A scratch directory per test file and process, removed when the tests end (the mesh_io tests write
// meshes and cases there).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace eiko::test {

/// Removes every directory scratchDir() made, once the tests have run.
struct ScratchCleanUp : ::testing::Environment {
    std::vector<std::filesystem::path> dirs;
    void TearDown() override
    {
        std::error_code ec;
        for (const auto& d : dirs) std::filesystem::remove_all(d, ec);
    }
};

/// Registered before main runs the tests (an inline variable: one per program).
inline ScratchCleanUp* const kScratchCleanUp =
    static_cast<ScratchCleanUp*>(::testing::AddGlobalTestEnvironment(new ScratchCleanUp));

/// <temp>/eiko_<name>_<pid>, created when missing.
inline std::filesystem::path scratchDir(const std::string& name)
{
    const std::filesystem::path d = std::filesystem::temp_directory_path() / ("eiko_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    auto& dirs = kScratchCleanUp->dirs;
    if (std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
    return d;
}

} // namespace eiko::test
