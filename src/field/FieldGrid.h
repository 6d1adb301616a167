// eikomesh — access to the OpenVDB grid behind a DistanceField (internal: src/field, tests,
// benchmarks; includes OpenVDB).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "field/DistanceField.h"

#include <openvdb/openvdb.h>

namespace eiko::field {

/// The solved grid: values φ/h (voxel units), identity transform (index = world / h), active
/// voxels = the band; null for an empty field.
openvdb::FloatGrid::ConstPtr gridOf(const DistanceField& f);

} // namespace eiko::field
