// eikomesh — isotropic surface remeshing with sharp features kept, before the layers are grown.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Botsch & Kobbelt, "A remeshing approach to multiresolution modeling" (SGP 2004): split edges longer
// than 4/3 L, collapse edges shorter than 4/5 L, flip towards valence 6, tangential relaxation, project
// back onto the input; iterated. The implementation is CGAL's (Polygon_mesh_processing::
// isotropic_remeshing); this file decides what it must keep: feature edges (dihedral above featureAngle)
// and patch borders are constrained polylines (split and collapsed along themselves, their points slide
// along them), corners (one or three or more feature edges, or a crease turning by more than featureAngle)
// stay fixed, and the patch of every new face is the patch it was cut from.
//
// Why: a prism's aspect ratio is its triangle's length over min(its width, the first layer height), and
// a core tet on a boundary triangle inherits the triangle's shape, so a surface of slivers (NACA0012.obj:
// triangles 1 long and 3e-6 wide; cheese.off: 0.46-long bevel strips) gives cells no solver accepts
// however the layers and the core are built. Opt-in (`eikomesh mesh --remesh LENGTH|auto`): the mesh
// boundary is then the remeshed surface (on the input to within its projection, corners and creases
// where they were), not the input's triangles.
#pragma once

#include "surface/Surface.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace eiko {

struct RemeshOptions {
    double targetLength = 0;   ///< edge length L; 0 = autoRemeshLength(surface)
    double featureAngle = 30;  ///< dihedral (degrees) above which an edge is kept as a crease
    unsigned iterations = 5;   ///< split/collapse/flip/relax/project rounds
    bool collapseFirst = true; ///< on a surface of slivers, collapse the short edges before CGAL (false: CGAL alone)
    /// Faces to remesh (one flag per face; empty: every face). The others keep their triangles but where an
    /// edge they share with the region is split or collapsed; with the automatic length each connected part
    /// of the region at the median length of its border edges (so it meets its surroundings at their size).
    std::vector<std::uint8_t> region;
};

struct RemeshReport {
    std::size_t facesBefore = 0, facesAfter = 0;
    std::size_t featureEdges = 0, corners = 0; ///< constrained edges and fixed points of the input
    double targetLength = 0;   ///< the length used (halved after an attempt that self-intersected); per shell: the least
    bool perShell = false;     ///< automatic length on a surface of several shells: each shell at its own
    int attempts = 0;
    std::size_t preCollapsed = 0; ///< short edges collapsed before CGAL ran (a surface of slivers)
    std::size_t capFlips = 0;  ///< flat caps the remesher left, flipped away (surface/Caps.h)
    bool kept = false;         ///< every attempt made a clean surface cut itself: the input is left as it was
    double worstAspectBefore = 0, worstAspectAfter = 0; ///< longest edge / shortest altitude, worst face
    double maxDistance = 0;    ///< largest distance of a point of either surface from the other (vertex Hausdorff)
    Vec3 maxDistanceAt = Vec3::Zero(); ///< where
    double volumeChange = 0;   ///< (enclosed volume after - before) / before
    std::size_t regionFaces = 0, regions = 0; ///< with RemeshOptions::region: its faces and connected parts
};

/// Equal-area equilateral edge: sqrt(4 A / (√3 N)) for total area A and N faces, so the face count stays
/// about the same; at least diagonal / 1000.
double autoRemeshLength(const Surface& surface);

/// The faces within `rings` rings (faces sharing a point) of a face whose triangleAspect is over `aspect`:
/// where remeshing removes slivers, with the neighbours their long edges need to be cut against.
std::vector<std::uint8_t> sliverRegion(const Surface& surface, double aspect, int rings = 2);

/// The faces within radii[i] of points[i] (exact point-triangle distance), for any i, and `rings` rings of
/// neighbours: where a mesh's failing cells stand, to remesh there only (the repairs of pipeline/).
std::vector<std::uint8_t> regionAround(const Surface& surface, const std::vector<Vec3>& points,
                                       const std::vector<double>& radii, int rings = 2);

/// Remeshes the closed, oriented, manifold `surface` in place (quads are split into triangles first); with
/// the automatic length (targetLength 0) each shell at its own autoRemeshLength.
/// Patches and patch names are kept; points and faces are renumbered. A surface that did not cut itself
/// never comes back cutting itself nor with a flat face (aspect over kFlatAspect, once the remesher's flat
/// caps are flipped): such an attempt is redone at half the length, twice, and then the surface is left
/// unchanged (`kept`). With a region (RemeshOptions::region) only its faces are remeshed, if the surface is
/// well-shaped: all of it is where the region is over a quarter of it or over 4 % of its faces
/// are past 10 : 1 (a CAD or CSG tessellation). With the automatic length an attempt whose surface is further than 1 % of the
/// diagonal from the input is redone at half the length too (kept when no finer attempt is good). Throws InputError(surface.source)
/// when the remesher cannot run on it (not a valid polygon mesh).
RemeshReport remeshIsotropic(Surface& surface, const RemeshOptions& options = {});

/// Largest distance of a point of `from` from the surface `to` (exact point-triangle distances over a
/// CGAL AABB tree of `to`'s triangles); `where` receives that point. For how far a repair moved a surface.
double farthestPointDistance(const Surface& from, const Surface& to, Vec3* where = nullptr);

/// A face flatter than this (longest edge / shortest altitude) carries no prism: its corners' sines are
/// at the layers' floor of ~1e-12 (layers/Layers.cpp refuses it).
constexpr double kFlatAspect = 1e12;

/// Longest edge over shortest altitude of face f (a triangle; quads as their worst half); +inf if flat.
double triangleAspect(const Surface& surface, std::size_t f);

/// The largest triangleAspect over all faces (0 for no faces).
double worstTriangleAspect(const Surface& surface);

} // namespace eiko
