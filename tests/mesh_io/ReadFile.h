// The whole of a (small) test file as a string, for the mesh_io tests that edit written files.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace eiko::test {

/// The file's bytes; empty when it cannot be read.
inline std::string readFile(const std::filesystem::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace eiko::test
