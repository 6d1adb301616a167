// eikomesh — merging coincident points of a surface (STL stores every triangle's corners apart).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <cstddef>

namespace eiko {

/// Merges points closer than `tolerance` (absolute; 0 = identical coordinates only) into the
/// lowest-numbered point of their cluster, remaps the faces, and drops points no face references.
/// O(n log n) by sorting points into cells a few tolerances wide. Returns the number of points removed.
std::size_t weldPoints(Surface& surface, double tolerance);

} // namespace eiko
