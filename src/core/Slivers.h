// eikomesh — removal of flat tetrahedra from a tet mesh whose boundary must not change.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Vertex insertion into a cavity (B. M. Klingner & J. R. Shewchuk, "Aggressive Tetrahedral Mesh
// Improvement", Proc. 16th International Meshing Roundtable, 2007, §3 "vertex insertion"): a bad
// tetrahedron and its face neighbours form a cavity; one new interior point p, placed to maximise
// the worst quality of the star, replaces the cavity by the tets joining p to the cavity's boundary
// triangles. The cavity only grows across interior faces, so boundary triangles (prism tops, walls,
// far field) are kept exactly: this is what TetGen cannot do with -Y, where a sliver resting on two
// boundary triangles (a crease of the layer top) or next to one keeps its place because the
// circumcentre TetGen would insert encroaches on a boundary face it may not split.
#pragma once

#include "surface/Surface.h"

#include <array>
#include <cstdint>
#include <vector>

namespace eiko {

/// A tet is bad when its checkMesh aspect ratio or the checkMesh skewness of one of its faces passes
/// a target well inside checkMesh's own limits (1000 and 4); its badness is the worst of the two
/// ratios to their targets.
struct SliverOptions {
    double aspectTarget = 100;
    double skewnessTarget = 2;
    /// A cavity is replaced only if its badness falls by this factor at least.
    double minGain = 1.2;
    /// Passes over the bad tets (a replaced cavity can leave a neighbour bad).
    int passes = 3;
    /// Also try the ball of tets around each edge of a bad tet as its cavity. Greedy, worst first:
    /// on some meshes this ends better, on others worse (see buildHybridMesh, which runs both).
    bool edgeBalls = true;
};

struct SliverReport {
    std::size_t tried = 0;     ///< bad tets a cavity was built for
    std::size_t improved = 0;  ///< cavities replaced (one point added each)
    std::size_t addedPoints = 0;
    double worstBefore = 0, worstAfter = 0; ///< worst badness
    std::size_t badBefore = 0, badAfter = 0; ///< tets with badness > 1
    /// bad tets not tried: on a boundary triangle whose longest edge exceeds 100 × aspectTarget × its
    /// altitude (kept face for face, so no star can make the tet better)
    std::size_t hopeless = 0;
    /// After removal: the worst checkMesh face skewness (it fails a mesh past 4) over the faces between
    /// two tets, the centre of that face and its shortest edge.
    double worstSkewness = 0;
    Vec3 worstSkewnessAt = Vec3::Zero();
    double worstSkewnessEdge = 0;
    /// After removal: the worst checkMesh aspect ratio over the tets (it fails a mesh past 1000).
    double worstAspect = 0;
    /// Faces with no tet behind them whose skewness, taken as checkMesh takes a boundary face's (the
    /// offset of the tet centre's projection), passes skewnessTarget: the face's three points, then
    /// the tet's fourth. What stands behind (a wall, a prism top) is the caller's to know; with them
    /// resolved, the worst skewness is exact wherever it passes the target.
    std::vector<std::array<std::int32_t, 4>> skewBoundaryFaces;
};

/// Improves `tets` (positively oriented, indices into `points`) in place by vertex insertion into
/// the cavities of bad tets (worst first); new points are appended to `points`. A cavity is the bad
/// tet grown by up to three rings of face neighbours; the one whose best star is least bad wins.
/// The boundary of the mesh (faces of exactly one tet) is unchanged face for face, and every tet
/// stays positively oriented; the set of tets may be reordered.
/// `neighbours` (optional, e.g. TetGen's -n list): per tet, the tet across the face opposite vertex i,
/// −1 on the boundary; built from the faces when not given.
SliverReport removeSlivers(std::vector<Vec3>& points, std::vector<std::array<std::int32_t, 4>>& tets,
                           const SliverOptions& options = {},
                           const std::vector<std::array<std::int32_t, 4>>* neighbours = nullptr);

} // namespace eiko
