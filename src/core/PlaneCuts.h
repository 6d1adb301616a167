// eikomesh — the core's PLC cut into closed pieces by planes, so that a large core is meshed by
// subdomains without one tetrahedralization of the whole (issue #7: at 10 M surface triangles that
// one would hold ~64 M tets).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Recursive coordinate bisection (Berger & Bokhari, IEEE Trans. Comput. 36(5), 1987) of the PLC's
// triangles. A cut follows the surface's own edges (each triangle goes to the side of its centroid),
// so no PLC triangle is split and every layer top stays one tet face; the loops of edges between the
// two sides are closed by a cap: the 2D constrained Delaunay triangulation (CGAL) of the loops
// projected onto the plane plus the centres of a quadtree at the graded size h, with the loop
// vertices lifted back to where they are. Both sides keep that cap (TetGen -Y), so their tets meet
// face to face: the separators are meshed first, as in the Delaunay decoupling of Linardakis &
// Chrisochoides (SIAM J. Sci. Comput. 27(4), 2006), here in 3D. A cap that would fold, cross the
// surface or itself, or split a loop edge is refused and the cut tried at other positions; a piece
// no position cuts stays whole.
#pragma once

#include "core/SizeField.h"
#include "core/TetgenRun.h"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace eiko {

struct PlcPieces {
    /// The PLC's points (same ids), then the caps' interior points.
    std::vector<Vec3> points;
    std::vector<double> capSize; ///< h at points[numPlcPoints + i]
    /// Per piece: its triangles (ids into points), each facing out of the piece.
    std::vector<std::vector<Tri>> tris;
    std::vector<Tri> caps; ///< every cap triangle once (facing the second side)
    /// The bisection: leaves (axis −1) carry a piece id.
    struct Node {
        int axis = -1;
        double offset = 0;
        std::int32_t left = -1, right = -1, piece = -1;
    };
    std::vector<Node> tree;
    int refusedCuts = 0; ///< cut positions tried and refused
    int uncut = 0;       ///< pieces left bigger because no position cut them
    std::map<std::string, int> refusals; ///< why cuts were refused: count per reason
    /// The piece of x by the cut planes, −1 if x lies within `clearance` of a plane on its way there.
    std::int32_t pieceOf(const Vec3& x, double clearance) const;
};

/// Cuts the closed PLC (`pts`, `tris`, every triangle facing out of the fluid) into about `parts` closed
/// pieces of similar triangle counts. `field` gives the caps' point spacing h and their clearance from
/// the PLC's points (0.7 h, as the seeds'); its sources must be `pts`.
PlcPieces cutPlc(const std::vector<Vec3>& pts, const std::vector<Tri>& tris, int parts, const GradedSizeField& field);

} // namespace eiko
