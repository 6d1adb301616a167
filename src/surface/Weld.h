// eikomesh — merging coincident points of a surface (STL stores every triangle's corners apart).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <cstddef>

namespace eiko {

/// Merges points closer than `tolerance` (absolute; 0 = identical coordinates only) into the
/// lowest-numbered point of their cluster, remaps the faces, and drops points no face references.
/// Faces the merge collapses to a segment or a point (zero area: an STL's needle whose corners are one
/// point, a UV sphere's pole triangles) are dropped, their count in `dropped`; a quad that loses one
/// corner becomes a triangle. A cluster of points that are not identical collapses a face only where the
/// surface stays a manifold around it (one fan of faces, one each way across every edge); elsewhere it
/// merges identical points only, so a trailing edge thinner than the tolerance keeps its two sides.
/// O(n log n) by sorting points into cells a few tolerances wide. Returns the number of points removed.
std::size_t weldPoints(Surface& surface, double tolerance, std::size_t* dropped = nullptr);

} // namespace eiko
