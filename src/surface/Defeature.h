// eikomesh — defeaturing: edges shorter than the mesh should resolve, removed by edge collapse.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Botsch & Kobbelt, "A robust procedure to eliminate degenerate faces from triangle meshes" (VMV 2001):
// a needle (one tiny edge) is removed by collapsing that edge, a cap by an edge flip (surface/Caps.h).
// CAD exports carry chamfers and steps far below any size a CFD mesh resolves (lever.stl: a 0.0025
// step on a 190-long part; cheese.off: 1.3e-4 bevels on 0.016 edges); every cell on such an edge is a
// needle whatever the layers and the core do (checkMesh aspect ratios 2265 and 3539). Opt-in, since it
// changes the input: `eikomesh mesh --defeature LENGTH`, and the mesh boundary then matches the
// defeatured surface (which `--write-surface` can save for `eikomesh check --surface`), not the input.
//
// Each collapse, shortest edge first, must keep the surface a closed oriented 2-manifold (the link
// condition: the common neighbours of the two ends are exactly the two opposite vertices; Dey, Edelsbrunner
// et al., "Topology preserving edge contraction", 1999) and turn no remaining face's normal by more than
// maxTurn. The merged point goes where the more constrained end is (a corner of three or more feature
// edges over a crease point over a smooth one; feature = dihedral above featureAngle or a patch border),
// to the midpoint between equals, so sharp edges and corners stay where they were.
#pragma once

#include "surface/Surface.h"

#include <cstddef>

namespace eiko {

struct DefeatureReport {
    std::size_t split = 0;     ///< edges split at the foot of a short altitude (strip slivers)
    std::size_t collapsed = 0; ///< edges collapsed
    std::size_t refused = 0;   ///< short edges left: topology, a fold, or a quad next to them
    double maxMove = 0;        ///< largest distance of a point of either surface from the other (vertex Hausdorff)
    std::size_t undoneRounds = 0; ///< 1 when the last round was undone because it made the surface self-intersect
};

/// Collapses every edge of the closed manifold surface shorter than minLength that can be collapsed
/// as above (faces next to a quad are left alone). A strip sliver (a corner closer than minLength to the
/// opposite edge, as across a narrow bevel) first gets that edge split at the altitude's foot, so the
/// corner-to-foot edge collapses too (Botsch & Kobbelt's cap case, by split and collapse). Up to four
/// split-and-collapse rounds; a round after which a surface that did not cut itself does is undone. Points and faces are renumbered; patches are kept.
///
/// keepFeatures: collapse only what a feature-constrained remesher would (surface/Remesh.h uses it
/// before CGAL on sliver surfaces): no strip splits, corners never merge nor move, an edge joining two
/// feature points only when it is a feature edge itself, a crease point merged onto the other end.
DefeatureReport collapseShortEdges(Surface& surface, double minLength, double featureAngle = 30.0,
                                   double maxTurn = 60.0, bool keepFeatures = false);

} // namespace eiko
