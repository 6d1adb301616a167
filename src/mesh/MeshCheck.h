// eikomesh — validity checks of a hybrid volume mesh (what `eikomesh check` reports).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"
#include "surface/Surface.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace eiko {

struct MeshCheckOptions {
    const Surface* surface = nullptr; ///< when set: the boundary (minus "farfield") must equal it
    double volumeTolerance = 1e-6;    ///< relative tolerance of the volume balance
    bool external = false;            ///< set automatically if a "farfield" patch exists
};

/// One failed (or passed, count 0) check: how many offenders and where the first few are.
struct MeshCheckItem {
    std::string name;
    std::size_t count = 0;
    std::vector<std::string> where; ///< first few, e.g. "cell 12 (prism) at (x, y, z)"
};

struct MeshCheckReport {
    std::size_t points = 0, cells = 0, boundaryFaces = 0;
    std::size_t tets = 0, pyramids = 0, prisms = 0, hexes = 0;
    bool external = false;
    /// Interior cell faces seen by two cells in the same orientation.
    MeshCheckItem misorientedFaces{"misoriented-interior-faces", 0, {}};
    /// Faces shared by three or more cells (duplicated / overlapping cells).
    MeshCheckItem overSharedFaces{"faces-shared-by-3+-cells", 0, {}};
    /// Cell faces with one cell and no boundary face on them (hanging / non-conforming faces, holes).
    MeshCheckItem unmatchedCellFaces{"cell-faces-without-neighbour-or-boundary", 0, {}};
    /// Boundary faces that are no cell's face, or whose normal points into the domain.
    MeshCheckItem badBoundaryFaces{"bad-boundary-faces", 0, {}};
    /// Cells with a non-positive Jacobian at some corner (inverted, degenerate).
    MeshCheckItem negativeJacobian{"non-positive-jacobian-cells", 0, {}};
    /// Edges of the boundary not shared by exactly two boundary faces in opposite directions.
    MeshCheckItem openBoundaryEdges{"open-boundary-edges", 0, {}};
    /// With a surface: surface faces missing from the boundary + boundary faces not on it.
    MeshCheckItem surfaceMismatch{"boundary-differs-from-surface", 0, {}};
    /// Cells with an out-of-range node index or a bad node count.
    MeshCheckItem badCells{"invalid-cells", 0, {}};
    double cellVolume = 0;      ///< sum of cell volumes
    double expectedVolume = 0;  ///< enclosed by the boundary (internal) / farfield minus body (external)
    double volumeError = 0;     ///< |cellVolume - expectedVolume| / |expectedVolume|
    double volumeTolerance = 0;
    bool volumeChecked = false;
    double minCellVolume = 0;

    bool ok() const;
    nlohmann::json toJson() const;
    /// One line per check; the last one the verdict ("Mesh OK" / "Mesh has errors") unless !verdict.
    std::string text(bool verdict = true) const;
    std::vector<const MeshCheckItem*> items() const;
};

/// Checks conformity (each interior face shared by exactly two cells in opposite orientation, none
/// by three), positive Jacobian at every corner, closed boundary, boundary == surface (optional),
/// and the volume balance: Σ cell volumes equals the volume enclosed by the boundary faces (for
/// an external flow: inside the far field minus the body) — with options.surface, the expected
/// volume uses the input surface's enclosed volume instead of the mesh's own wall faces.
MeshCheckReport checkMesh(const HybridMesh& mesh, const MeshCheckOptions& options = {});

/// Outward faces of a cell kind (HybridMesh convention): nFaces, and for face i its node count
/// and local node ids, right-hand normal pointing OUT of the cell.
struct CellFaceTable {
    int numFaces;
    int faceSize[6];
    int node[6][4];
};
const CellFaceTable& cellFaces(CellType t);

/// Volume of cell c (divergence theorem over its faces, quads split at their centroid).
double cellVolume(const HybridMesh& mesh, std::size_t c);

} // namespace eiko
