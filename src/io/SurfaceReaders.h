// eikomesh — the per-format surface parsers behind readSurface (internal to eiko_io). Each returns the
// faces as stored (not welded, unreferenced points kept) and throws InputError(path, problem with line
// or byte position) on unreadable, truncated or malformed input, including non-finite coordinates.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <string>

namespace eiko::detail {

/// Name of the single patch of a file that defines none.
inline const char* const kDefaultPatch = "wall";

Surface readStl(const std::string& path); ///< ascii (solid blocks = patches) or binary, by size
Surface readObj(const std::string& path); ///< v / f / g / o lines; polygons fan-triangulated beyond quads
Surface readOff(const std::string& path); ///< [C][N][ST]OFF ascii
Surface readPly(const std::string& path); ///< ascii, binary_little_endian, binary_big_endian

} // namespace eiko::detail
