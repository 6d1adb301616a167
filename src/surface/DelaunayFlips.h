// eikomesh — Delaunay edge flips inside the flat parts of a surface (its geometry kept).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Lawson's flip algorithm (C. L. Lawson, "Software for C1 surface interpolation", Mathematical Software
// III, 1977): an edge whose two opposite angles sum to more than 180 degrees is flipped, until none is left;
// in the plane the result is the Delaunay triangulation of the points, which maximises the smallest angle.
// Here only between two triangles of one patch that lie in one plane (their normals within `maxAngle`), so
// every point stays where it is, no crease moves and the surface does not change but by the flatness
// tolerance. A CAD export triangulates each planar face as a fan of long thin triangles and the midpoint
// splits (surface/Refine.h) keep their shapes; a prism is as skewed as its wall triangle (normalised
// equiangular skewness, the paper's Table 4), so on such faces the flips are what makes the layers good.
#pragma once

#include "surface/Surface.h"

#include <cstddef>

namespace eiko {

/// Flips, until none is left (or 20 flips per face), every triangle edge of `surface` shared by exactly two
/// triangles of one patch whose unit normals are within `maxAngle` radians and whose opposite angles sum to
/// more than 180 degrees, where the two new triangles keep the orientation (the quad is convex) and the new
/// edge is not an edge already. Quads and their edges are left alone. Returns the flips made.
std::size_t flipCoplanarToDelaunay(Surface& surface, double maxAngle = 1e-4);

} // namespace eiko
