// eikomesh — the distance-field stage's public face: a narrow-band signed distance on a sparse grid.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Wang & Murgie (IMR 2006) §3 step 1: solve the offset distance equation |∇φ| = 1, φ = 0 on the
// surface, by fast sweeping (Zhao, Math. Comp. 74, 2005) — here on a sparse OpenVDB narrow band
// that reaches only as far as the layers need, so memory follows surface area, not volume.
//
// This header deliberately includes no OpenVDB header: later stages (layers, CLI) sample the field
// through it, and OpenVDB stays inside src/field/*.cpp.
#pragma once

#include "surface/Surface.h"

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace eiko {

/// Which side of the closed surface the field (and the fluid) extends to.
enum class Side { In, Out, Both };

Side parseSide(const std::string& s); ///< "in" | "out" | "both"; throws std::invalid_argument
const char* sideName(Side s);

struct FieldOptions {
    double voxel = 0.0;        ///< voxel edge length, world units (> 0)
    double band = 0.0;         ///< distance D to cover on the requested side(s), world units (> 0)
    Side side = Side::Both;
    int threads = 0;           ///< 0 = TBB default
    double tolerance = 1e-4;   ///< stop sweeping when max |Δφ| over a full sweep cycle < tolerance·voxel
    int maxIterations = 50;    ///< max full 8-ordering sweep cycles
    /// Added by the field stage: exact closest-triangle distance (openvdb meshToVolume) out to this
    /// many voxels on the requested side(s), fast sweeping beyond. 3 = thin band (fast); ≥
    /// band/voxel + kBandMarginVoxels = exact everywhere (the paper's future work: no first-order
    /// sweeping error, ~0.5–1 voxel less error at edges and corners; slower).
    double exactBand = 3.0;
};

/// What the solve did and cost, for `--json` summaries and benchmarks.
struct FieldStats {
    std::size_t activeVoxels = 0;
    std::size_t leafNodes = 0;
    std::size_t memoryBytes = 0;     ///< grid memory at rest (OpenVDB memUsage)
    double initSeconds = 0, extendSeconds = 0, solveSeconds = 0;
    int iterations = 0;              ///< full sweep cycles until converged
    double lastChange = 0;           ///< max |Δφ| of the last cycle, in voxels
    // Added by the field stage:
    int sweeps = 0;                  ///< single-ordering sweeps (8 per full cycle)
    std::size_t voxelUpdates = 0;    ///< Godunov updates evaluated by the sweeps
    std::size_t sweptLeaves = 0;     ///< 8³ leaves holding unknowns during the solve (transient)
    double cutoff = 0;               ///< |φ| (voxels) beyond which voxels were dropped: band/voxel + margin
};

/// Thrown when a point is sampled outside the solved band: the caller asked for more distance
/// than the field covers, which must never be silently answered with a background value.
struct OutsideBand : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// A solved signed distance φ (negative inside the closed surface, positive outside) on a sparse
/// grid. Cheap to copy (shared, immutable after construction).
class DistanceField {
public:
    DistanceField();
    ~DistanceField();

    double voxelSize() const;
    /// Largest |φ| guaranteed to be covered on the solved side(s).
    double band() const;
    Side side() const;
    const FieldStats& stats() const;

    /// φ at a world point by trilinear interpolation. Throws OutsideBand if any of the 8 stencil
    /// voxels is inactive.
    double phi(const Vec3& p) const;
    /// ∇φ at a world point: the gradient at the grid points (central differences) interpolated
    /// trilinearly, as step 2 of the paper needs. Throws OutsideBand.
    Vec3 gradient(const Vec3& p) const;
    /// Non-throwing variant: false when outside the band.
    bool trySample(const Vec3& p, double& phi, Vec3& grad) const;

    /// Write as a .vdb file (grid name "phi", class level set) atomically.
    void writeVdb(const std::string& path) const;

    /// World position of the voxel with index coordinates (0, 0, 0): a multiple of voxelSize() next
    /// to the surface's centre (field/NarrowBand.h latticeOrigin(): float index coordinates stay small).
    Vec3 latticeOrigin() const;

    /// Calls f(index coordinates i,j,k; φ in world units) for every active voxel, serially; the
    /// voxel's world position is latticeOrigin() + (i, j, k)·voxelSize(). For tests and diagnostics.
    void forEachActiveVoxel(const std::function<void(int, int, int, double)>& f) const;

    struct Impl;
    std::shared_ptr<const Impl> impl;
};

/// Voxels kept beyond the requested band: the gradient stencil at distance D reaches √3 + 1 voxels
/// further (trilinear cell corner, then the central difference).
constexpr double kBandMarginVoxels = 3.0;

/// Deepest band, in voxels, the CLI solves at the surface's own voxel: a layer stack thicker than this
/// (over 16-32 % of the diagonal at diag/400-diag/200) makes the band grow with the cube of its depth, so
/// the voxel is coarsened to thickness / kMaxBandDepth instead (unless --voxel is given).
constexpr double kMaxBandDepth = 64.0;

/// How deep a band for layers of total thickness T can hold anything: inside, no point is further from
/// the wall than half the bounding box's smallest side (the largest inscribed ball fits in the box), so
/// min(T, that); outside or on both sides, T.
double usefulBandDepth(const Surface& surface, Side side, double T);

/// Rough active-voxel count for these options (area·thickness/h³), to refuse absurd requests
/// before any work (the CLI's argument check).
double estimateActiveVoxels(const Surface& surface, const FieldOptions& options);

/// Rasterise, extend and solve: the whole field stage. Throws std::invalid_argument on bad
/// options (with the reason), std::runtime_error on failure.
DistanceField computeDistanceField(const Surface& surface, const FieldOptions& options);

} // namespace eiko
