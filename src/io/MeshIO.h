// eikomesh — volume mesh writers and readers: VTK XML (.vtu), Gmsh MSH 4.1 / 2.2, SU2, OpenFOAM polyMesh, CGNS.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <string>
#include <utility>
#include <vector>

namespace eiko {

/// Format name for a path: "vtu", "vtu-ascii" (by format only), "msh" (4.1), "msh2" (2.2, by format only), "su2", "foam" (no
/// extension, or ending in /polyMesh). Throws InputError for an unknown extension.
std::string meshFormatFor(const std::string& path, const std::string& format = "");

/// Format by extension or `format`: "vtu" (VTK XML, ParaView; raw appended binary, VTK's own layout, about a
/// third of the ascii size), "vtu-ascii" (the same document with ascii arrays), "msh" (Gmsh 4.1), "msh2" (Gmsh 2.2), "su2",
/// "foam" (an OpenFOAM case directory: writes <dir>/constant/polyMesh/{points,faces,owner,neighbour,boundary}
/// and a minimal <dir>/system/controlDict when there is none — a path with no extension or ending in
/// /polyMesh means foam). Atomic (temp + rename). cellData: named per-cell fields written where the
/// format supports it (vtu: layer, NES, aspect ratio); the vtu always carries "region" and "patch".
/// Gmsh: one physical surface per patch, one physical volume per region ("core", "layer1", ...).
/// OpenFOAM: patch type wall, or patch for inlet/outlet/farfield-like names.
void writeMesh(const HybridMesh& mesh, const std::string& path, const std::string& format = "",
               const std::vector<std::pair<std::string, std::vector<double>>>& cellData = {});

/// Read back a mesh eikomesh wrote (.vtu raw appended or ascii, .msh 4.1/2.2, .su2, an ascii OpenFOAM polyMesh, .cgns when
/// built with CGNS). Throws InputError.
HybridMesh readMesh(const std::string& path);

/// An ascii OpenFOAM polyMesh (`path`: a case directory or its constant/polyMesh): points, faces, owner,
/// neighbour, boundary; cells rebuilt as tetrahedra, pyramids, prisms, hexahedra (others: InputError),
/// all in region 0; boundary faces with their patch names. Implemented in src/io/FoamReader.cpp.
HybridMesh readFoamCase(const std::string& path);

/// OpenFOAM polyMesh: `path` is a case directory (writes path/constant/polyMesh and, if missing, a
/// minimal path/system/controlDict) or a directory named polyMesh (written as it is). Faces: internal
/// ones first in upper-triangular order (by owner, then neighbour), owner < neighbour, normals from
/// owner to neighbour; then the boundary patches contiguously, normals out of the domain. Cell faces
/// on no boundary face of `mesh` go to a patch "defaultFaces" (with a warning). Atomic per directory.
void writeFoamCase(const HybridMesh& mesh, const std::string& path);

/// CGNS file (src/io/CgnsWriter.cpp; only when built with libcgns-dev, EIKO_HAVE_CGNS): one unstructured
/// zone, one section per cell kind, per patch a boundary section and a BC (wall/inflow/outflow/farfield by
/// name) at FaceCenter, a cell-centred "region" field. Atomic (temp + rename).
void writeCgns(const HybridMesh& mesh, const std::string& path);

/// A CGNS file with one base and one unstructured zone (src/io/CgnsReader.cpp; only with EIKO_HAVE_CGNS):
/// what writeCgns writes, and more generally CoordinateX/Y/Z, sections of TETRA_4, PYRA_5, PENTA_6, HEXA_8,
/// TRI_3, QUAD_4 or MIXED of them. Cells in element-number order with the cell-centred "region" field if
/// there is one (else core), cellPatch -1; boundary faces named by the BC that points at them as elements,
/// else by their section. Anything else is an InputError naming the file.
HybridMesh readCgns(const std::string& path);

/// OpenFOAM patch type for a patch name: "patch" for inlet/outlet/farfield-like names, else "wall".
std::string foamPatchType(const std::string& name);

} // namespace eiko
