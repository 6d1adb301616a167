// eikomesh — the core refined by subdomains (issue #7).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// TetGen's quality refinement costs more per point where kept walls face each other across a gap,
// and more as the mesh grows (benchmarks/scale_NOTES.md), and one run over a 10 M-triangle core does not
// fit in memory: a large core is meshed in pieces, each by its own TetGen run with its interfaces kept
// (-Y), two at a time, so that the pieces conform. The pieces are cut from the PLC by planes
// (core/PlaneCuts.h, refineByPlaneCuts) or, as the fallback, taken from one unrefined tetrahedralization
// of the whole (core/Partition.h, refineBySubdomains).
#pragma once

#include "core/PlaneCuts.h"
#include "core/TetgenRun.h"
#include "surface/Surface.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace eiko {

/// Interface faces worse than this (circumradius / shortest edge; the seed lattice's faces: 0.61; 1.0 left
/// more bad tets on homer L3, 160 against 106 after sliver removal) are
/// moved off the interface: TetGen cannot refine next to them.
constexpr double kInterfaceRadiusEdge = 2.0;

/// Tets (corner ids into points) and their face neighbours (across the face opposite each corner, −1:
/// none), as the subdomain refinement passes them on.
struct TetSet {
    std::vector<Vec3> points;
    std::vector<std::array<std::int32_t, 4>> tets, nbs;
};

/// The tets of `out` with side[t] == 1 (all when side is empty) as a TetSet.
TetSet toTetSet(const TetOutput& out, const std::vector<std::int8_t>& side);

/// The inverse: a TetOutput (status 0) with the set's points, tets and neighbours.
TetOutput fromTetSet(const TetSet& set);

/// Refines the pieces p of `set` with refine[p] (part[t] = piece of tet t, 0..parts-1) by TetGen with
/// `switches`, each piece's boundary triangles (PLC faces and interfaces with the other pieces) kept
/// (-Y), `jobs` at a time; the other pieces are copied as they are. `all` receives the union (points
/// 0.. = set's, then each piece's Steiner points; neighbours across the pieces joined). Returns 0, or
/// TetGen's status for the first piece that failed.
int refinePieces(const TetSet& set, const std::vector<std::int32_t>& part, int parts, const std::vector<char>& refine,
                 const std::string& switches, int jobs, const std::string& where, bool verbose, TetOutput& all);

/// Issue #7, the core by subdomains: TetGen's refinement costs more per point as the mesh grows and
/// most where kept walls face each other across a gap (benchmarks/scale_NOTES.md), so a large core
/// is refined in `parts` pieces. `whole` is the unrefined tetrahedralization of the whole PLC `tris`
/// (-pY, the seeds inserted); its fluid tets are split by partitionTets (core/Partition.h) and each
/// piece refined by refinePieces, the pieces' interfaces kept, so they conform. Those interfaces are
/// the unrefined run's faces, which TetGen may not split: the tets left bad next to them (checkMesh
/// aspect ratio over 100, a corner on an interface) are refined once more, three rings of neighbours
/// around each as one piece that no interface crosses. Returns the union as one TetOutput, or a
/// non-zero status when a piece failed.
TetOutput refineBySubdomains(const TetOutput& whole, const std::vector<Tri>& tris, int numPlcPoints,
                             const std::string& switches, int parts, int jobs, const std::string& where,
                             bool verbose);

/// The tets of `all` past checkMesh's aspect ratio 100 with a corner where onInterface[] is set, three
/// rings of neighbours around each, refined once more as one piece (no interface crosses it): the
/// interfaces' faces were kept by both sides' runs, which leaves bad tets next to some of them. Returns
/// the result, or `all` when there is nothing to do or that run fails.
TetOutput refineAroundInterfaces(TetOutput all, const std::vector<char>& onInterface, const std::string& switches,
                                 int jobs, const std::string& where, bool verbose);

/// Issue #7, the core by plane cuts (core/PlaneCuts.h): each piece of `pieces` (closed, facing out of
/// itself) meshed by its own TetGen run with `switches` (-Y keeps the caps both sides share), `jobs` at a
/// time, with the seeds that lie in it (clear of the cut planes by 0.7 of their size); the union, then
/// refineAroundInterfaces around the caps. No tetrahedralization of the whole is ever held. Points of
/// the result: pieces.points, then the seeds and Steiner points the pieces use. `numPlcTris`: the
/// triangles of the uncut PLC (the faces the union must leave open). status ≠ 0 when a piece failed.
TetOutput refineByPlaneCuts(const PlcPieces& pieces, std::size_t numPlcTris, const std::vector<Vec3>& seeds,
                            const std::vector<double>& seedSize, const std::string& switches, int jobs,
                            const std::string& where, bool verbose);

} // namespace eiko
