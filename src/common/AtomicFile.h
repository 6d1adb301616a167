// eikomesh — write-to-temp-then-rename, so an output file is never left half written.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <fstream>
#include <functional>
#include <string>

namespace eiko {

/// Calls write(stream) on a temporary file beside `path`, then renames it onto `path`. If write
/// throws or the stream fails, the temporary is removed, `path` is untouched, and the exception
/// (or a std::runtime_error naming the file) propagates.
void writeFileAtomically(const std::string& path, const std::function<void(std::ofstream&)>& write,
                         bool binary = false);

/// Same for a directory tree (e.g. an OpenFOAM case's constant/polyMesh): fill(tmpDir) populates a
/// fresh temporary directory, which then replaces `dir` (an existing `dir` is removed only after
/// the new one is complete).
void writeDirectoryAtomically(const std::string& dir,
                              const std::function<void(const std::string& tmpDir)>& fill);

} // namespace eiko
