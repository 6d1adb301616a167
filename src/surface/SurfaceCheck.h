// eikomesh — input checks on a boundary surface (watertight, manifold, oriented, outward,
// self-intersections) with counts and first locations, and the fixes the CLI offers.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "io/SurfaceIO.h" // ReadOptions (header only: prepareSurface lives in eiko_io)
#include "surface/Surface.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace eiko {

/// One kind of defect found by checkSurface.
/// A triangle whose longest edge exceeds this many times its altitude is reported as a sliver.
constexpr double kSliverAspect = 1000;

struct SurfaceProblem {
    std::string kind;        ///< e.g. "open-edges", "non-manifold-edges", "self-intersections"
    std::size_t count = 0;
    std::vector<std::string> where; ///< first few locations: "face 12 at (x, y, z)"
    bool fatal = true;       ///< cannot be meshed as it is
    std::string hint;        ///< e.g. "rerun with --fix-orientation"
    std::string message() const; ///< one sentence with the count, e.g. "12 open (boundary) edges: ..."
};

/// Everything checkSurface measured.
struct SurfaceReport {
    std::size_t triangles = 0, quads = 0, vertices = 0, shells = 0, featureEdges = 0;
    bool closed = false, manifold = false, oriented = false, outward = false;
    std::size_t selfIntersections = 0, degenerateFaces = 0, duplicateFaces = 0;
    double volume = 0, area = 0, suggestedVoxel = 0;
    double medianEdge = 0; ///< median length of the surface's edges (each edge once)
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    struct Patch { std::string name; std::size_t faces; double area; };
    std::vector<Patch> patches;
    std::vector<SurfaceProblem> problems;
    bool remeshed = false; ///< prepareSurface remeshed the surface (PrepareOptions::remesh / remeshSlivers)
    bool remeshedAround = false; ///< prepareSurface remeshed the faces around its slivers only (remeshSlivers)
    bool remeshKept = false; ///< prepareSurface tried to remesh it, and every try failed: the surface is as it was
    bool meshable() const; ///< no fatal problem
    nlohmann::json toJson() const; ///< keys include triangles, vertices, patches, closed, manifold, oriented, outward, self_intersections, volume, problems
    std::string text() const; ///< human-readable multi-line report
};

struct CheckOptions { bool selfIntersections = true; double featureAngle = 30.0; };

/// `text` with every byte that is not part of a valid UTF-8 sequence (or is a control character)
/// replaced by '?', so names from files can go into JSON and terminals.
std::string printableUtf8(const std::string& text);

/// Check a surface: counts, bbox, patches, topology verdicts, self-intersections, volume.
SurfaceReport checkSurface(const Surface& surface, const CheckOptions& options = {});

/// Make orientation consistent per shell (BFS over edges) and outward (positive volume per shell). Returns
/// number of faces flipped. Throws InputError if the surface is not an orientable manifold.
std::size_t fixOrientation(Surface& surface);

/// Per face, its shell (0, 1, ... in order of first face): faces joined through shared points. `count`
/// receives the number of shells.
std::vector<std::int32_t> faceShells(const Surface& surface, std::size_t* count = nullptr);

/// Per face, how many other shells enclose its shell: 0 outermost, 1 a cavity in a body, 2 a body in a
/// cavity, ... (shells by shared points, nesting by the generalised winding number of one point per shell;
/// with more than 64 shells every shell counts as outermost, as for the orientation check).
std::vector<int> faceNestingDepth(const Surface& surface);

/// Split patches along feature edges (dihedral angle > degrees) into connected sub-patches, names
/// "<patch>_<k>" (or "patch_<k>" when the file had none). Returns the new number of patches.
std::size_t splitPatchesByFeatureAngle(Surface& surface, double degrees);

struct PrepareOptions {
    ReadOptions read;
    bool fixOrientation = false;   ///< --fix-orientation: fix inconsistent or inside-out orientation
    double featureAngle = -1;      ///< >0: split into patches by feature angle when the file has <= 1 patch
    bool checkSelfIntersections = true;
    bool flipCaps = true;          ///< flip the long edge of flat cap triangles (surface/Caps.h)
    bool splitQuads = false;       ///< quads as two triangles each (surface/Polygon.h splitQuads; the CLI's default)
    double defeature = 0;          ///< >0: collapse edges shorter than this (surface/Defeature.h)
    double remesh = -1;            ///< <0 off, 0 auto length, >0 target edge length (surface/Remesh.h)
    /// With remesh < 0: remesh at the auto length anyway when the surface has sliver triangles (kSliverAspect),
    /// since no cell on them can pass checkMesh's aspect-ratio bound.
    bool remeshSlivers = false;
    /// With remesh >= 0: remesh only the faces within remeshAroundRadius[i] of remeshAround[i] and two rings
    /// around them (with the sliver region, if any) — where a mesh had cells checkMesh would fail. Still all
    /// of it where remeshIsotropic takes all (a CAD tessellation's fans), or when no face is that near.
    std::vector<Vec3> remeshAround;
    std::vector<double> remeshAroundRadius;
};

/// T-junctions closed as eikomesh reads a surface (surface/TJunctions.h, at 10 x the weld tolerance of `read`):
/// when `report`, a check of `surface`, has open edges; said in the log, and `report` checked again with `check`
/// when a face was split. Implemented in src/io/SurfacePrepare.cpp.
void closeTJunctionsAsRead(Surface& surface, const std::string& path, const ReadOptions& read, SurfaceReport& report,
                           const CheckOptions& check);

/// readSurface + checkSurface (+ fixes when asked); throws InputError(path, report summary with counts and
/// first locations + hints) when the result is not meshable. Logs warnings (several shells) via logWarning.
/// Implemented in src/io/SurfacePrepare.cpp: link eiko_io to use it.
Surface prepareSurface(const std::string& path, const PrepareOptions& options, SurfaceReport* report = nullptr);

} // namespace eiko
