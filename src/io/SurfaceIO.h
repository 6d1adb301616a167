// eikomesh — reading and writing boundary surfaces: STL (ascii/binary), OBJ, OFF, PLY.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <string>

namespace eiko {

struct ReadOptions {
    double weldTolerance = 1e-7; ///< weld points closer than this × bbox diagonal (0: identical only, < 0: no welding)
};

/// Read STL (ascii/binary; binary detected by size even when the header starts with "solid"; each ascii
/// `solid NAME` block = a patch), OBJ (g/o groups = patches), OFF, PLY, by extension (case-insensitive).
/// Welds coincident vertices. Throws InputError(path, problem) for unreadable/empty/truncated/NaN files.
Surface readSurface(const std::string& path, const ReadOptions& options = {});

/// Write .stl (ascii, one solid per patch), .obj (g per patch) or .off, atomically.
void writeSurface(const Surface& surface, const std::string& path);

} // namespace eiko
