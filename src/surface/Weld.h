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

/// Drops every face that repeats an earlier one with the same points in the same turning order (an
/// export that wrote a facet twice): the copy adds no area, and with it every edge of the face has one
/// face too many. A copy turned the other way (a sheet of two faces back to back) is not the same face
/// and stays, for the check to report. Returns the number of faces dropped.
std::size_t dropRepeatedFaces(Surface& surface);

} // namespace eiko
