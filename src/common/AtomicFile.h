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

/// Throws InputError(path, why) unless `path` can be written by the functions above: its directory
/// exists and is writable and `path` is not a directory (a file), or the nearest existing ancestor is
/// a writable directory and `path` is not a file (`directory`: created as needed). Lets a command
/// refuse an output it could never write before it spends minutes meshing.
void requireWritable(const std::string& path, bool directory);

} // namespace eiko
