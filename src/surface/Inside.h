// eikomesh — point-in-closed-surface by ray parity with exact predicates.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Jordan–Brouwer: a segment from x to a point outside the surface's box crosses a closed surface an
// odd number of times iff x is enclosed (nested and multiply connected surfaces alike; orientation is
// not used). Each crossing is decided with Shewchuk's orient3d (surface/Predicates.h), so a segment
// that grazes an edge or a vertex is detected exactly and replaced by one in another direction rather
// than counted twice or not at all.
#pragma once

#include "surface/AabbTree.h"

#include <array>
#include <cstdint>
#include <vector>

namespace eiko {

class InsideTest {
public:
    /// The closed triangle surface (points, triangles); both are copied into the test's own tree.
    InsideTest(std::vector<Vec3> points, const std::vector<std::array<std::int32_t, 3>>& triangles);

    /// true iff x is enclosed by the surface (an odd number of crossings). A point on the surface is
    /// reported as inside. Thread-safe.
    bool operator()(const Vec3& x) const;

private:
    std::vector<Vec3> pts_;
    std::vector<std::array<std::int32_t, 3>> tris_;
    AabbTree tree_;
    Vec3 centre_ = Vec3::Zero();
    double reach_ = 0; ///< a segment this long from inside the box ends outside it
};

} // namespace eiko
