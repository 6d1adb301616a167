// eikomesh — the io stage's one whole-file reader (for formats parsed from memory).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <string>

namespace eiko {

/// The whole file as one string, read straight into it (one copy in memory). Throws InputError(path).
/// Defined in src/io/MeshIO.cpp.
std::string readWholeFile(const std::string& path);

} // namespace eiko
