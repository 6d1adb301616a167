// eikomesh — T-junctions closed: a point lying on the open edge of a neighbouring face, which has not been
// split there (CSG and STL exporters that refine one side of an edge only).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Such a surface is closed as a shape and open as a mesh: the edge a-b of one face faces the two edges
// a-v, v-b of the faces across it, so all three are boundary edges and the check refuses the surface as not
// watertight. Splitting the face at v (a fan from its opposite corner) makes the edges match, with the
// points and the geometry exactly the input's: the repair of mesh cleaners' "T-vertex removal" (e.g.
// MeshLab's "Remove T-Vertices by Edge Flip/Split", admesh's edge stitching).
#pragma once

#include "surface/Surface.h"

#include <cstddef>

namespace eiko {

struct TJunctionRepair {
    std::size_t points = 0; ///< points found on an open edge they were not a corner of
    std::size_t faces = 0;  ///< triangles split at them
};

/// Splits every triangle with an open (boundary) edge a-b at the end points of other open edges lying on
/// a-b: within `tolerance` of the segment, strictly between a and b. Quads are left as they are. A split face's
/// first piece takes its place, the others (with its patch) go to the end of the face list; no point is
/// added or moved. Repeats until no open edge has such a point (a face with T-junctions on two edges is
/// split once per edge).
TJunctionRepair closeTJunctions(Surface& surface, double tolerance);

} // namespace eiko
