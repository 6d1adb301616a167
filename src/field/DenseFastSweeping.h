// eikomesh — the dense baseline: Zhao's fast sweeping on a full 3-D array over the bounding box
// (Zhao, Math. Comp. 74 (2005), the setting the paper used), same thin-band initialisation and the
// same update as the sparse solver. For the dense-vs-sparse benchmark and as a cross-check.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "field/DistanceField.h"

#include <array>
#include <cstddef>
#include <vector>

namespace eiko {

/// A dense φ array in voxel units. Voxel (i, j, k) of the array sits at index coordinates
/// origin + (i, j, k), i.e. at world lattice + (origin + (i, j, k))·voxel: the sparse field's
/// index coordinates (the same lattice origin, DistanceField::latticeOrigin()).
struct DenseField {
    std::array<int, 3> origin{0, 0, 0};
    Vec3 lattice = Vec3::Zero();
    std::array<int, 3> dims{0, 0, 0};
    std::vector<float> phi;        ///< φ/h, x-major: ((i·ny) + j)·nz + k; ±far where not reached
    double voxel = 0;
    int iterations = 0, sweeps = 0;
    double lastChange = 0;         ///< max |Δφ| (voxels) of the last cycle
    double initSeconds = 0, solveSeconds = 0;
    std::size_t voxelUpdates = 0;
    std::size_t bytes = 0;         ///< array + frozen-flag memory

    float at(int i, int j, int k) const
    {
        return phi[(std::size_t(i - origin[0]) * dims[1] + std::size_t(j - origin[1])) * dims[2] +
                   std::size_t(k - origin[2])];
    }
    bool contains(int i, int j, int k) const
    {
        return i >= origin[0] && j >= origin[1] && k >= origin[2] && i < origin[0] + dims[0] &&
               j < origin[1] + dims[1] && k < origin[2] + dims[2];
    }
};

/// Bytes the dense solve needs for these options (array over bbox ± (band/h + margin)).
double denseBytesEstimate(const Surface& surface, const FieldOptions& options);

/// Dense serial fast sweeping (options.threads ignored: Zhao's serial Gauss–Seidel), on the
/// requested side(s), to options.tolerance. Throws std::invalid_argument on bad options.
DenseField computeDenseDistanceField(const Surface& surface, const FieldOptions& options);

} // namespace eiko
