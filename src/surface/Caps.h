// eikomesh — flat "cap" triangles removed by flipping their long edge (an exact repair for a
// triangle whose third vertex lies on its longest edge).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// A cap (a, b, m) with m on — or within a hair of — segment ab has no area and no normal: the prism
// on it is flat and OpenFOAM finds its faces inside out, whatever the layers do. STL exports make
// them where a vertex was inserted on one side of an edge only (a T-junction closed by a sliver).
// The cure is the edge flip of ab with the neighbour (b, a, c): the two triangles become (b, m, c)
// and (m, a, c), which split the neighbour at m. The points are the input's and the surface moves
// by at most the cap's height (the distance of m from ab), which is below 1/maxRatio of |ab|.
#pragma once

#include "surface/Surface.h"

#include <cstddef>

namespace eiko {

/// Flips the long edge of every cap triangle (longest edge over its altitude above maxRatio, the
/// third vertex's foot inside the edge away from its ends) of a closed manifold surface, where the
/// flip makes two triangles better than the cap and no duplicate edge. Returns the flips made.
/// Needles (one tiny edge, its apex's angle far from 180 degrees) are left alone: flipping cannot help them.
std::size_t flipFlatCaps(Surface& surface, double maxRatio = 1e4);

} // namespace eiko
