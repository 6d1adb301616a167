// eikomesh — the tetrahedral core (TetGen) and the assembly of the one hybrid mesh.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Wang & Murgie (IMR 2006) §3 step 5: the closed surface left by the last prism layer (plus the
// patches that got no layers, plus an optional far field) bounds the core, which is filled with
// Delaunay tetrahedra by TetGen (Si, ACM TOMS 41(2), 2015) keeping that surface exactly (-Y), so
// every prism top triangle is one tetrahedron face and the mesh is conforming.
#pragma once

#include "core/Slivers.h"
#include "layers/LayerStack.h"
#include "mesh/HybridMesh.h"
#include "surface/Surface.h"

#include <string>

namespace eiko {

/// The outer boundary closing an external-flow domain.
struct FarfieldOptions {
    enum class Kind { None, Box, Sphere } kind = Kind::None; ///< None: internal flow
    /// Box: the body's bounding box grown by padding × (body bbox diagonal) on every side.
    /// Sphere: centred on the bbox centre, radius (0.5 + padding) × (body bbox diagonal).
    double padding = 5.0;
    /// Edge length of the far-field triangles; 0 = the core's maxSize.
    double size = 0;
};

/// "box" | "sphere" | "none"; throws std::invalid_argument otherwise.
FarfieldOptions::Kind parseFarfieldKind(const std::string& s);

struct CoreOptions {
    double maxSize = 0;        ///< max tet edge length in the core; 0 = derived from the surface
    double radiusEdge = 1.5;   ///< TetGen -q radius-edge bound; 0: no -q (no Steiner refinement)
    double minDihedral = 10;   ///< TetGen -q dihedral bound (degrees)
    double growthRate = 1.3;   ///< size grows from the top layer's local edge length to maxSize (≥ 1.05)
    FarfieldOptions farfield;
    /// TetGen -m with a background mesh: the graded size field h(x) = min(maxSize, min over core-surface
    /// points s of h_s + (growthRate − 1)·|x − s|), h_s = mean edge length at s (core/SizeField.h).
    /// false: quality + maxSize volume bound only.
    bool sizeMetric = true;
    /// Remove the flat tets TetGen leaves against the kept surface by vertex insertion (core/Slivers.h).
    bool removeSlivers = true;
    /// With sizeMetric: a body-centred cubic lattice of interior points at the graded size (core/
    /// SizeField.h seedPoints()) is inserted before TetGen's refinement (-i), which then only repairs;
    /// its own cost per Steiner point grows with the mesh (issue #7).
    bool seedInterior = true;
    /// With sizeMetric: hand TetGen the graded sizes too (-m over the background mesh). false: the seeds
    /// alone carry the sizes and TetGen refines for quality and the volume bound only (issue #7: its
    /// refinement phase, not the point count, is the superlinear part).
    bool tetgenMetric = true;
    /// false: TetGen only tetrahedralises (-pY: the PLC points and the seeds, no refinement), the seeds
    /// carry the sizes and sliver removal the quality. Its refinement phase grows about quadratically with
    /// the core at a fixed number of added points (issue #7).
    bool tetgenRefine = true;
    /// Issue #7: a core surface of more than 4 × subdomainFaces triangles is refined by subdomains of
    /// about subdomainFaces (core/Subdomains.h): one unrefined TetGen run over the whole, then each piece
    /// refined on its own with its interfaces kept, two at a time. Measured (benchmarks/scale_NOTES.md):
    /// 1.5× slower than one run at 157 k triangles, 1.35× faster at 631 k, and 2.5 M completes where one
    /// run did not. 0: always in one run.
    std::size_t subdomainFaces = 100000;
    /// With sizeMetric: the subdomains are cut from the PLC by planes (core/PlaneCuts.h), so that no
    /// tetrahedralization of the whole is ever held (at 10 M triangles it would not fit in 24 GiB); if
    /// that fails, from one unrefined run over the whole as above. false: always the latter.
    bool planeCuts = true;
    bool verbose = false;      ///< TetGen's own output on stdout (else -Q)
    /// Wall-time limit of each TetGen run, seconds: 0 max(600, 1 ms per input point), < 0 none
    /// (core/TetgenRun.h, setTetgenTimeLimit: a run that never ends is killed and the next way tried).
    double tetgenTimeLimit = 0;
};

/// What the core fill measured, for the caller's summary and repairs.
struct CoreReport {
    double tetgenSeconds = 0; ///< wall time inside tetrahedralize()
    SliverReport slivers;     ///< the sliver removal kept (worst badness, worst face skewness and where)
};

/// A LayerStack with no layers: the core is `surface` itself (reversed for external flow, so that
/// its faces point out of the fluid), every core face is a domain boundary. For meshing with
/// --layers 0 and for tests.
LayerStack noLayers(const Surface& surface, bool external);

/// Fill the core bounded by layers.core (+ farfield) with TetGen through tetgenio in memory, -p -Y
/// (no Steiner points on the surface: every prism top triangle is exactly one tet face), quality and
/// size bounds, and assemble ONE conforming HybridMesh: layer cells + tets, shared node numbering,
/// boundary faces with patch names (walls, no-layer patches, "farfield"), regions (layer k / core).
/// Quad faces of the core surface (tops of hex layers) get a pyramid each, whose four triangles
/// face TetGen. Sizing: TetGen -m over a background mesh (Delaunay of the core-surface points and
/// an adaptive octree) carrying the graded field, capped at 0.75 maxSize (TetGen bounds circumradii
/// by it, so tet edges stay within ~1.5 maxSize), with a volume bound from maxSize; the background
/// is built in TetGen's child process too. External flow: the far field is added and
/// only tets in the fluid region (TetGen -A region point next to the far field) are kept.
/// TetGen failures are caught and rethrown as MeshingError with where (exit 3).
/// `report` (optional) receives the time inside TetGen and the sliver removal's outcome.
HybridMesh buildHybridMesh(const Surface& surface, const LayerStack& layers, const CoreOptions& options,
                           CoreReport* report = nullptr);
/// The same, taking the layer stack's cells and points instead of copying them (at 10 M surface
/// triangles they are GBs): `layers` is left without them.
HybridMesh buildHybridMesh(const Surface& surface, LayerStack&& layers, const CoreOptions& options,
                           CoreReport* report = nullptr);

} // namespace eiko
