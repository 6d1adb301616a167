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
    std::size_t collapsed = 0; ///< edges collapsed
    std::size_t refused = 0;   ///< short edges left: topology, a fold, or a quad next to them
    double maxMove = 0;        ///< largest distance a point moved
};

/// Collapses every edge of the closed manifold surface shorter than minLength that can be collapsed
/// as above (faces next to a quad are left alone). Points and faces are renumbered; patches are kept.
DefeatureReport collapseShortEdges(Surface& surface, double minLength, double featureAngle = 30.0,
                                   double maxTurn = 60.0);

} // namespace eiko
