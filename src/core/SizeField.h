// eikomesh — the core's graded size field and the background mesh points that carry it to TetGen.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Grading rule: gradient limiting |∇h| ≤ g − 1 (Persson, "Mesh size functions for implicit
// geometries and PDE-based gradient limiting", Eng. with Computers 22, 2006), whose solution for
// point sources is the closed form
//     h(x) = min(maxSize, min over sources s of (h_s + (g − 1)·|x − s|)),
// the largest (g − 1)-Lipschitz field with h ≤ h_s at every source and h ≤ maxSize. TetGen 1.5
// (Si, ACM TOMS 41(2), 2015; user manual, switch -m with a background mesh .b.node/.b.ele/.b.mtr,
// in the library tetrahedralize()'s `bgmin`) interpolates sizes linearly over the tetrahedra of a
// background mesh, so the field is sampled at the points of one (see backgroundPoints()).
#pragma once

#include "surface/Surface.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace eiko {

/// h(x) above, evaluated exactly by branch and bound over a k-d tree of the sources (each node keeps
/// the smallest h_s below it, so a node is skipped when min h + (g − 1)·dist(x, box) ≥ best).
class GradedSizeField {
public:
    /// growth is clamped to ≥ 1.05: at g → 1 the field is the global minimum and the pruning fails.
    GradedSizeField(std::vector<Vec3> sources, std::vector<double> sourceSize, double growth, double maxSize);

    /// h(x); `argmin` (optional) receives the index of the source that attains it, -1 if the cap
    /// does. `cap` > maxSize evaluates the field capped there instead (for the octree's tests).
    double operator()(const Vec3& x, std::int64_t* argmin = nullptr, double cap = 0) const;

    /// Distance from x to the nearest source other than `exclude`; `index` (optional) receives it.
    double nearestSource(const Vec3& x, std::int64_t* index = nullptr, std::int64_t exclude = -1) const;

    double rate() const { return rate_; }
    double maxSize() const { return maxSize_; }
    double minSize() const { return minSize_; }
    const std::vector<Vec3>& sources() const { return pts_; }
    const std::vector<double>& sourceSize() const { return size_; }

private:
    struct Node {
        Vec3 lo, hi;
        double minSize;
        std::int32_t begin, end; ///< range in order_ (leaf) ...
        std::int32_t left = -1, right = -1;
    };
    std::int32_t build(std::int32_t begin, std::int32_t end, int depth);
    /// Branch and bound over the k-d tree: the least score(source) below `best`, skipping nodes whose
    /// bound(node) (a lower bound of every score below it) is no better; `arg` receives the source.
    template <class NodeBound, class Score>
    double search(double best, std::int64_t* arg, const NodeBound& bound, const Score& score) const;

    std::vector<Vec3> pts_;
    std::vector<double> size_;
    std::vector<std::int32_t> order_;
    std::vector<Node> nodes_;
    double rate_, maxSize_, minSize_ = 0;
};

/// The points of a background mesh for the field, with their sizes: every source with its own h_s
/// (not h(s) ≤ h_s: the -Y surface is kept as it is, and next to a long or sliver triangle no tet
/// can be smaller than its circumcircle, so a smaller size there only makes TetGen try, and fail,
/// to refine; that stays as before the field) plus the corners of an adaptive octree over the box
/// [lo, hi] (grown by 5 %) with h at each, jittered by ≤ 2 % of h. A cell is split while its edge
/// exceeds cellFactor × h(centre) (half that within two sizes of the wall), unless h = maxSize over
/// all of it (then only while it exceeds 4 maxSize). An octree rather than a uniform lattice: its nodes follow h (a few h
/// apart where the size grades, including gaps narrower than a coarse lattice would resolve; a few
/// maxSize apart where h is constant), so TetGen's linear interpolation represents the grading —
/// exactly along the rays from a source, where h is linear — with a small fraction of the mesh's
/// points. Corners closer than half a source size to the source that sets their size are left out
/// (it already carries the value; they would only add slivers).
struct BackgroundPoints {
    std::vector<Vec3> points;
    std::vector<double> size;
    std::size_t numSources = 0; ///< points[0 .. numSources) are the sources, in order
};
BackgroundPoints backgroundPoints(const GradedSizeField& field, const Vec3& lo, const Vec3& hi,
                                  double cellFactor = 4.0);

/// Interior points at the field's density (the lattice of core/Seeds.h, which says why). The points are the corners and centres of an adaptive octree over [lo, hi] whose
/// leaves are split while their edge exceeds `spacing` × h(centre): where h is uniform that is the
/// body-centred cubic lattice, whose Delaunay tetrahedra are all one well-shaped tetrahedron (dihedral
/// angles 60° and 90°; Labelle & Shewchuk, "Isosurface stuffing", SIGGRAPH 2007, use the same lattice),
/// nearest-neighbour distance 0.87 × edge. Kept: points `inside(x)` (the domain) at least
/// clearance × h(x) from every source (a point next to the kept surface makes a flat tet against it).
/// Jittered by ≤ 1 % of h, deterministically, so that no five points are co-spherical.
std::vector<Vec3> seedPoints(const GradedSizeField& field, const Vec3& lo, const Vec3& hi,
                             const std::function<bool(const Vec3&)>& inside, double spacing = 1.6,
                             double clearance = 0.7);

} // namespace eiko
