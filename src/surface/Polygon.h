// eikomesh — one polygon of a surface file as the faces a Surface stores: triangles, and quads that are
// convex in their own plane.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Ear clipping (G. H. Meisters, "Polygons have ears", Amer. Math. Monthly 82, 1975; the reflex-vertex
// test of D. Eberly, "Triangulation by ear clipping", Geometric Tools 2002) in the plane of the
// polygon's Newell normal, with exact 2D orientations (surface/Predicates.h). Why not a fan: the fan of
// a non-convex polygon folds over itself (libcgal-demo's double-torus-example.off: a pentagon with a
// reflex corner gave a triangle turned over inside it, coplanar with its neighbours, which no check
// sees and on which no prism is valid), and a hexahedron over a non-convex quad has a negative
// Jacobian at its reflex corner however thin the layer.
#pragma once

#include "surface/Surface.h"

#include <cstdint>
#include <vector>

namespace eiko {

/// Appends to `out` the faces of polygon `poly` (ids into `points`, in the file's order, which sets the
/// orientation): a triangle as it is; a quad as it is when every corner turns the way of its Newell
/// normal, else the two triangles on the diagonal from its reflex corner; five or more corners by ear
/// clipping. A polygon without a usable plane (zero Newell normal) or without an ear left (collinear,
/// self-overlapping) is finished as a fan: the surface checks report what it is.
void appendPolygonFaces(const std::vector<Vec3>& points, const std::vector<std::int32_t>& poly, std::vector<Surface::Face>& out);

/// Every quad of `surface` as two triangles on its shorter diagonal (the better-shaped pair; for a planar
/// quad the same surface), patches kept, points unchanged. Returns the number of quads split. Why: the
/// layers end by collapsing a node's column, which a hexahedron cannot take, so across sharp edges of a
/// quad surface they fold where a prism stack would end (9 of 10 quad-dominant gmsh surfaces of the CAD
/// sweep failed in the layers or the core as quads, all were meshed at the first try split; another made
/// hexahedra 1.6e-7 thick whose face pyramids checkMesh found inverted). The CLI splits by default.
std::size_t splitQuads(Surface& surface);

} // namespace eiko
