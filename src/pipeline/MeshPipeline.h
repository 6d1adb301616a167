// eikomesh — the whole pipeline as one function: surface -> distance field -> prism layers -> TetGen
// core -> hybrid mesh -> quality (Wang & Murgie, IMR 2006, §3 steps 1–6), with the surface repairs a
// mesh that OpenFOAM's checkMesh would fail gets before it is returned (the repair ladder).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// `eikomesh mesh` (tools/cmd_mesh.cpp) parses its options into a MeshJob, calls meshSurface and writes
// what it returns; a program linking the library does the same:
//
//     eiko::MeshJob job;
//     job.surface = "data/ball_valve.stl";
//     job.noLayers = {"inlet", "outlet"};
//     eiko::MeshResult r = eiko::meshSurface(job);
//     eiko::writeMesh(r.mesh, "valve.vtu", "", r.cellData);   // io/MeshIO.h
//
// Every stage logs its progress on stderr (common/Log.h; setQuiet(true) silences it).
#pragma once

#include "core/Core.h"
#include "field/DistanceField.h"
#include "mesh/HybridMesh.h"
#include "quality/FoamCriteria.h"
#include "quality/Quality.h"

#include <string>
#include <utility>
#include <vector>

namespace eiko {

/// What to mesh and how: the options of `eikomesh mesh` (its --help says each), as plain data.
struct MeshJob {
    std::string surface;        ///< closed surface: .stl .obj .off .ply
    std::string writeSurfaceTo; ///< if set, the surface as meshed (after every repair) is written here too
    Side side = Side::In;       ///< In: the fluid inside the surface; Out: external flow (needs a farfield)
    FarfieldOptions farfield;   ///< kind None for internal flow
    std::vector<std::string> noLayers; ///< patches without layers (a name unique up to case is that patch)
    // Layers (layers/Layers.h, LayerOptions): two of N, h1, r with the thickness T, or N, h1, r.
    int layers = 5;
    double firstHeight = 0; ///< 0: from the layered walls (5e-4 of their diagonal, see defaultFirstHeight)
    double growth = 1.2, thickness = 0;
    double collapseAngle = 110, collapseRatio = 0.1, collapseSkewness = 3.5;
    double faceTetsCut = 0.85; ///< LayerOptions::faceTetsCut (0: layer quads failing -allGeometry's face tets stay)
    bool scaleLayers = false; ///< where the thickness is limited, scale every layer (not keep h1)
    bool keepQuads = false;   ///< hexahedral layers over a surface's quads (split into triangles otherwise)
    // Surface preparation (io/SurfaceIO.h, PrepareOptions).
    bool fixOrientation = false, checkSelfIntersections = true;
    double featureAngle = -1; ///< >= 0: split a surface without patches at edges sharper than this
    double defeature = 0;     ///< > 0: collapse edges shorter than this (and no repair ladder)
    /// "needed": remesh around slivers, and repair a mesh checkMesh would fail (the ladder); "auto" or a
    /// length: remesh the whole surface first, no ladder; "off": the surface as it is, no ladder.
    std::string remesh = "needed";
    // Field and core.
    double voxel = 0, maxSize = 0; ///< 0: from the surface
    bool seedCore = true, verboseCore = false;
    std::size_t subdomainFaces = CoreOptions{}.subdomainFaces;
    double tetgenTimeLimit = CoreOptions{}.tetgenTimeLimit;
    int threads = 0; ///< 0: all cores
};

/// What meshSurface made: the mesh, its cell data and the figures of its summary.
struct MeshResult {
    HybridMesh mesh;
    /// Per cell: "layer" (region: 1..N, 0 core), "NES", "aspect_ratio", "volume" — what the writers take.
    std::vector<std::pair<std::string, std::vector<double>>> cellData;
    QualityReport quality; ///< the paper's Tables 1–4
    // The surface as meshed.
    std::size_t triangles = 0, quads = 0;
    std::vector<std::string> patches;
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero(); ///< its bounding box
    // Layers.
    int layers = 0;
    std::vector<double> distances; ///< requested heights d_k of the layer tops
    double wallFacesAllLayers = 0, wallFacesFullThickness = 0, thicknessReached = 0, minThicknessRatio = 0;
    int collapsedNodes = 0; ///< wall nodes where the layers end
    Side side = Side::In;
    double voxel = 0;
    FieldStats field;
    // Validity and checkMesh's bounds (quality/FoamCriteria.h).
    std::size_t invalidCells = 0; ///< always 0: a mesh with one is never returned
    std::size_t needles = 0;      ///< cells past checkMesh's aspect ratio 1000
    bool foamCriteriaDone = false; ///< false on meshes too large for its face index
    FoamCriteria foam;
    /// Seconds per stage, in order (attempts the repairs discarded first, as one entry).
    std::vector<std::pair<std::string, double>> timings;
};

/// The whole pipeline on `job.surface`. With the defaults (`remesh` "needed", no `defeature`) a mesh with
/// cells checkMesh would fail (past aspect ratio 1000, a face past skewness 4, an inverted face pyramid) is
/// made again from the surface repaired — remeshed, then with its tiny features collapsed, and from the
/// surface as it is when it was remeshed for its slivers — and the last attempt is returned whatever it
/// holds; each step is logged with what it changed. Never returns a cell with a non-positive Jacobian.
/// Throws InputError (the file or the geometry in it), UsageError (contradictory options), ResourceError
/// (more than the machine's memory), MeshingError (a stage failed on every attempt).
MeshResult meshSurface(const MeshJob& job);

} // namespace eiko
