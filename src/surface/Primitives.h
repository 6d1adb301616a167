// eikomesh — analytic primitive surfaces: the farfield sphere of the core stage, and the fixtures of
// tests and benchmarks (one implementation for all of them).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <string>

namespace eiko {

/// Sphere of radius `radius` about `centre`: an icosahedron whose faces are split into four at the edge
/// midpoints `levels` times, the new points projected onto the sphere (20·4^levels triangles), outward.
/// One patch named `patch`. The first face's first edge shrinks by about half per level, so callers that
/// need an edge length can read it off faces[0].
Surface icosphere(int levels, double radius = 1.0, const Vec3& centre = Vec3::Zero(),
                  const std::string& patch = "wall");

/// The cube [0, a]³ with n×n squares per side, outward: quads, or with `triangles` each square split
/// along its first diagonal. One patch "wall", or with `sixPatches` one per side (xmin, xmax, ...).
Surface cubeSurface(int n, double a = 1.0, bool sixPatches = false, bool triangles = false);

/// `s` and a copy of it moved by `shift` as one surface (two bodies a gap apart), patches kept.
Surface withShiftedCopy(const Surface& s, const Vec3& shift);

/// A CAD export's cylinder of radius r and height h along z from the origin: n facets, each one triangle
/// pair spanning the height, and caps fanned from their centres (valence n there), outward, one patch
/// "wall". Slivers of aspect ~ n h / (2 pi r) on the sides: the remesher's and the checks' worst case.
Surface facetedCylinder(int n, double r = 0.1, double h = 1.0);

} // namespace eiko
