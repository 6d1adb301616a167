// eikomesh — LayerStack: the prism layers grown from a Surface, and the surface that closes the core.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"
#include "surface/Surface.h"

#include <cstdint>
#include <vector>

namespace eiko {

/// Output of the layers stage (Wang & Murgie 2006 §3 steps 2–4).
///
/// `points` begins with the input surface's points, same ids (those on no-layer patches may have
/// been slid along their patch); layer nodes follow (none for collapsed nodes, where the layers
/// end). `cells` are wedges (from triangles) and hexes (from quads) in HybridMesh node order —
/// pyramids and tetrahedra next to collapsed nodes — region = layer index 1..N, patch = base face's patch.
///
/// `core` is the closed surface that bounds what is left to fill: the top of the last layer on the
/// layered patches plus the (adjusted) no-layer patches, compact (only the points it uses);
/// core.points[i] == points[corePointId[i]], so a core mesher that keeps the surface nodes
/// (TetGen -Y) shares node numbering with the layers through corePointId.
/// Orientation of core faces: right-hand normal pointing out of the FLUID core region (for an
/// internal flow that is outward of the shrunken surface; for external flow it points into the
/// offset body, i.e. the faces are reversed relative to the input surface).
struct LayerStack {
    std::vector<Vec3> points;
    HybridMesh cells;                 ///< prism/hex cells; its `points` is left empty (use above)
    Surface core;
    std::vector<std::int32_t> corePointId; ///< core point -> index into `points`
    std::vector<std::uint8_t> coreFaceIsBoundary; ///< 1 where a core face lies on a no-layer patch

    // Domain-boundary faces produced by the layers: the wall (base faces, oriented out of the
    // fluid) and prism side faces lying on no-layer patches; with patch ids of the input surface.
    std::vector<Surface::Face> boundaryFaces;
    std::vector<std::int32_t> boundaryPatch;

    int numLayers = 0;
    std::vector<double> layerDistance; ///< requested d_k, k = 1..N (index 0 = first layer)

    // Coverage, as snappyHexMesh reports it.
    double wallFacesFullThickness = 0; ///< share of wall faces whose nodes all reached 100% of T
    double wallFacesAllLayers = 0;     ///< share of wall faces carrying all N layers (tapered where they end)
    double thicknessReached = 0;       ///< area-weighted mean of reached/requested total thickness
    double minThicknessRatio = 0;      ///< worst node

    // Added by the layers stage:
    /// Per input point: reached / requested total thickness for nodes that grow layers, -1 else.
    std::vector<double> nodeThicknessRatio;
    int limitedNodes = 0;              ///< wall nodes whose thickness was limited (< 100% of T)
    int iterations = 0;                ///< shrink / re-check rounds the limiter needed
    std::size_t droppedFaces = 0;      ///< wall faces left without layers (no valid prism possible)
    int collapsedNodes = 0;            ///< wall nodes where the layers end (LayerOptions::collapseAngle/Ratio)
    /// OpenFOAM face skewness (checkMesh's "highly skew faces") of the internal faces between
    /// layer cells: the worst value and how many exceed checkMesh's bound 4.
    double worstSkewness = 0;
    std::size_t skewFaces = 0;
};

} // namespace eiko
