// eikomesh — the layers stage: eikonal normals, RK4 marching, collision-safe thickness, stitching.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Wang & Murgie, "Hybrid Mesh Generation for Viscous Flow Simulation", IMR 2006, §3 steps 2–4:
// every surface node is advected along n = ∇φ/|∇φ| (x_t = F n, F = 1) by classical RK4 and its
// position recorded at each layer distance d_k; prisms are stitched layer by layer. The paper stops
// at 3 layers to avoid the zero-volume prisms of converging paths (its Fig. 11); here converging
// paths are detected and the local total thickness is limited (all layers scaled, count kept)
// until every prism is valid at all six corners and the core surface does not self-intersect.
#pragma once

#include "field/DistanceField.h"
#include "layers/LayerStack.h"
#include "surface/Surface.h"

#include <functional>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace eiko {

struct LayerOptions {
    int layers = 0;            ///< N (0 = no layers: the stack is just the surface, core = surface)
    double firstHeight = 0;    ///< h1
    double growth = 1.2;       ///< r (geometric: d_k = h1 (r^k - 1)/(r - 1))
    /// T; with two of (N, h1, r) derives the third (see layerDistances): T, N, h1 -> r;
    /// T, N (h1 = 0) -> h1 from r; T, h1 (N = 0) -> N rounded, then r re-solved so d_N = T.
    double thickness = 0;
    Side side = Side::In;      ///< In: fluid inside the surface (march along -∇φ); Out: outside (+∇φ)
    std::vector<std::string> noLayers; ///< patch names that get no layers (e.g. inlet, outlet)
    /// Smoothness of the total thickness t over the surface (a Lipschitz rule, not a per-edge ratio):
    /// for every wall edge (i, j), t_j ≤ max(maxThicknessRatio · t_i, t_i + maxThicknessSlope · |x_i − x_j|).
    /// The ratio term keeps the change between neighbours gradual where t is large compared to the
    /// edges; the slope term lets a thin spot recover to the full thickness T within a distance of
    /// about T / slope, whatever the edge count (a pure per-edge ratio needs log(1/α)/log(r) hops,
    /// 30–50 on fine meshes). slope = 0 gives the pure ratio rule.
    double maxThicknessRatio = 1.3;
    double maxThicknessSlope = 0.5;    ///< see maxThicknessRatio (thickness per unit surface length)
    int threads = 0;

    // Additions (not in the first interface draft):
    /// Longest RK4 step (world units). 0 = auto: voxel/4 for a DistanceField, T/20 for a sampler.
    /// The step is also at most half of each layer gap, so h1 ≪ voxel is resolved.
    double stepLength = 0;
    /// Collision margin: where a path meets the medial axis at arc length s (|∇φ| drops or the
    /// path turns), the local total thickness is limited to gapFraction · s.
    double gapFraction = 0.5;
    /// A prism corner is accepted when its lateral edge is at least this far from tangent to the
    /// base (cos of the tilt, relative to the base face's own corner angle): 0 < minCornerQuality.
    double minCornerQuality = 0.01;
    /// > 0: internal faces between layer cells (the side quads shared by neighbouring columns, the
    /// triangles between consecutive layers) should have OpenFOAM's face skewness (checkMesh's
    /// "highly skew faces", limit 4) at most this; the nodes of offending cells are shrunk like
    /// those of invalid cells, but skewness alone never shrinks a node below skewFloor · T and
    /// never fails (for cells much thinner than the wall faces the skewness does not depend on
    /// the thickness: at a concave edge of fluid angle θ between similar triangles it tends to
    /// 2.5 cot(θ/2), > 4 below θ ≈ 64°). 0 = not in the loop (always reported in the LayerStack).
    double maxSkewness = 0;
    double skewFloor = 0.25;
    int maxIterations = 80;    ///< shrink–re-stitch–re-check rounds before giving up
    double minThicknessRatio = 1e-6; ///< below this share of T a node that is still invalid fails
    /// Where no valid prism fan exists (the node's faces see no common direction: a fold of the
    /// surface) the wall faces around that node get no layers (reported as LayerStack::droppedFaces
    /// and in the coverage; the rim slides on them like on a no-layer patch) instead of failing.
    /// false: throw MeshingError there.
    bool dropInvalid = false;
    /// > 0: also drop the faces around nodes whose prisms are still invalid at dropRatio · T
    /// (experimental: dropping can cascade; 0 = shrink down to minThicknessRatio, then fail).
    double dropRatio = 0;

    /// Layer termination ("stair-stepping"): a collapsed wall node keeps no layer points, its
    /// lateral edges vanish and the prisms around it become pyramids (one collapsed corner),
    /// tetrahedra (two) or nothing (three: that wall face bounds the core directly).
    /// Nodes on a wall edge where the fluid-side face normals turn by more than collapseAngle
    /// (degrees; 0 = never) collapse up front: between thin prisms on either side of such an edge
    /// OpenFOAM's face skewness tends to 2.5 |cot(θ/2)| (θ = fluid angle = 180° ∓ turn), above
    /// checkMesh's 4 for turns over ~116° — acute fluid wedges below 64°, knife edges above 296°.
    double collapseAngle = 110;
    /// A node the limiter would shrink below collapseRatio · T (a collision, an invalid prism it
    /// cannot fix otherwise) collapses instead; so does a node whose faces see no common direction
    /// (a surface fold). Nodes on quad faces never collapse (they shrink, or fail as before).
    /// 0 = never: shrink down to minThicknessRatio, then fail.
    double collapseRatio = 0.1;
    /// A limited node whose thinnest layer would be thinner than L / collapseAspect (L = the longest
    /// edge of its wall faces) collapses too, unless the unlimited first layer was already that thin:
    /// such flat cells fail checkMesh's aspect ratio (1000; the pyramids and tetrahedra next to
    /// collapsed nodes reach about L / h). 0 = off.
    double collapseAspect = 500;
    /// Once the stack is valid, layer faces whose OpenFOAM skewness still exceeds this (checkMesh's
    /// bound is 4) are fixed: first the thick side of each is thinned towards its thinnest node (a
    /// thickness mismatch across the face: an inner 90° edge under layers as thick as its triangles),
    /// then, where that is not enough, their nodes collapse, which removes those faces (a concave
    /// edge whose step moves on from one round to the next ends whole). 0 = off.
    double collapseSkewness = 3.5;
    /// Once the stack is valid, the nodes of side quads failing checkMesh -allGeometry's face tets (a twisted
    /// quad next to a sliver prism: quality/CellGeometry.h, foamFaceTetsOk) are thinned by this factor per
    /// round (a few rounds), never below skewFloor · T. 0 = off.
    double faceTetsCut = 0.85;
    /// Shrunk nodes keep the first height h1 (their growth ratio is re-solved so that d_N = αT;
    /// uniform layers of αT/N once αT < N h1) instead of scaling every layer by α: the wall
    /// resolution (y+) and the first cells' aspect ratio survive moderate limiting.
    bool keepFirstHeight = true;
};

/// Requested layer distances d_1..d_N from the options; throws std::invalid_argument when inconsistent.
std::vector<double> layerDistances(const LayerOptions& options);

/// First layer height for a surface without one from y+: 5e-4 of the layered walls' bounding-box diagonal,
/// and for internal flow (side In) at most 1e-2 of the fluid's hydraulic diameter 4V/A (enclosed volume
/// over the whole surface's area: a pipe 200 diameters long would otherwise get layers of a tenth of its
/// radius each; a domain less slender than 20 : 1 keeps the diagonal's); no thinner than 1/500 of the walls' longest edge (OpenFOAM's checkMesh fails cells whose
/// aspect ratio, ~ edge / 2 h, exceeds 1000). The walls are the faces not on a `noLayers` patch (a wing's,
/// not those of a wind tunnel around it without layers); all faces when every patch is listed.
double defaultFirstHeight(const Surface& surface, const std::vector<std::string>& noLayers, Side side = Side::Out);

/// Samples φ and ∇φ at a point; false when outside the solved band. Must be thread-safe.
using FieldSampler = std::function<bool(const Vec3& p, double& phi, Vec3& grad)>;

/// The layers stage: normals, RK4 marching, thickness limiting, stitching. Throws MeshingError (with
/// coordinates and patch) when a valid stack cannot be made; never returns invalid cells. Throws
/// InputError for an unknown no-layer patch name or a degenerate wall face, std::invalid_argument
/// for inconsistent options.
LayerStack growLayers(const Surface& surface, const FieldSampler& field, const LayerOptions& options);

/// The same with the automatic RK4 step (used when options.stepLength is 0) given; growLayers
/// passes 0 (T/20), the DistanceField overload a quarter voxel.
LayerStack growLayersWithStep(const Surface& surface, const FieldSampler& field, const LayerOptions& options,
                              double autoStep);

/// Convenience: samples a solved DistanceField (src/field/DistanceField.h, trySample); the default
/// RK4 step is a quarter voxel.
LayerStack growLayers(const Surface& surface, const DistanceField& field, const LayerOptions& options);

/// Where the surface is too coarse for the layers: wall edges longer than lengthFactor · T (T = the total
/// thickness) along which the reached thickness (stack.nodeThicknessRatio) differs by more than `drop` of T
/// between the two ends. A wall triangle larger than the layers are thick tilts its whole layer top when one
/// corner is held down (a thin gap, a layer end); the thickness rule (LayerOptions::maxThicknessSlope)
/// lets it recover within about 2 T, so edges split to below 2 T keep the thin spot local. For
/// surface/Refine.h's splitEdgesAtMidpoints, then growLayers again on the same distance field.
std::vector<std::pair<std::int32_t, std::int32_t>> edgesWhereLayersThin(const Surface& surface, const LayerStack& stack,
                                                                        double totalThickness, double lengthFactor = 2,
                                                                        double drop = 0.25);

struct LayerRefinement {
    std::size_t edgesSplit = 0, facesBefore = 0, facesAfter = 0;
    int rounds = 0;
    double reachedBefore = 0, fullBefore = 0; ///< the stack's thicknessReached, wallFacesFullThickness before
};

/// Where the layers reach under `below` of their thickness on a surface too coarse for them: the edges of
/// edgesWhereLayersThin (over 4 T, a drop of T/2) split at their midpoints (surface/Refine.h: the geometry
/// stays exactly the input's) and the layers grown again on the same field, while a round raises the
/// thickness reached by `minGain` (and adds no skew face), at most `maxRounds` rounds. `surface` and `stack`
/// are replaced by the last accepted round's; a round whose layers fail is dropped.
LayerRefinement refineWhereLayersThin(Surface& surface, LayerStack& stack, const DistanceField& field,
                                      const LayerOptions& options, double below = 0.9, double minGain = 0.01,
                                      int maxRounds = 3);

/// Normals and RK4 marching alone (no limiting against invalid cells, no stitching): what the
/// throughput benchmark times. positions[k * wallNodes.size() + w] = layer k+1 of wall node w at
/// the requested distances, or at the collision-limited ones where a path met a medial axis.
struct MarchResult {
    std::vector<std::int32_t> wallNodes;
    std::vector<Vec3> positions;
    std::vector<double> thicknessRatio; ///< per wall node, after collision detection
};
MarchResult marchLayers(const Surface& surface, const FieldSampler& field, const LayerOptions& options,
                        double autoStep = 0.0);

/// A HybridMesh of the layer cells alone (points, cells, wall + no-layer side boundary faces, and the
/// core surface as a boundary patch "core" appended to the patch names), for writing or checking the
/// layers before the core is filled.
HybridMesh layerMesh(const LayerStack& stack, const std::vector<std::string>& patchNames);

} // namespace eiko
