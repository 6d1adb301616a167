// eikomesh — interior points handed to TetGen with the core's PLC, so that its Delaunay refinement
// only repairs instead of placing every core point itself.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Why: TetGen 1.5's refinement costs more per Steiner point as the mesh grows (homer, 3 layers,
// max-size 5 %: 108 µs per point for 0.1 M points, 645 µs for 0.45 M; issue #7), while the points
// it is given up front are inserted in Hilbert order in its initial Delaunay tetrahedralization at
// a few µs each. The seeds are the lattice of seedPoints() at the graded size h(x) of
// core/SizeField.h (body-centred cubic where h is uniform), clear of the wall by 0.7 h.
// (A wall layer as well, each PLC point moved into the fluid by 0.8 h_p, was tried on homer L2: TetGen
// then added 22 % fewer Steiner points but the mesh had 14 % more tets and more bad ones; dropped.)
// A seed is kept only inside the domain (exact ray parity, surface/Inside.h) and outside the ball
// through each PLC triangle's corners that bulges out of the fluid (centre the circumradius r behind
// the triangle, radius r√2): with that ball empty every PLC triangle stays Delaunay, as without seeds,
// and TetGen's boundary recovery under -Y needs no Steiner points on it.
#pragma once

#include "core/SizeField.h"

#include <array>
#include <cstdint>
#include <vector>

namespace eiko {

struct CoreSeeds {
    std::vector<Vec3> points;
    std::vector<double> size; ///< h at each point
};

/// `pts`, `tris`: the closed PLC, every triangle facing out of the fluid; `field`: the graded size
/// field over the PLC's points; [lo, hi]: the PLC's box.
CoreSeeds coreSeeds(const std::vector<Vec3>& pts, const std::vector<std::array<std::int32_t, 3>>& tris,
                    const GradedSizeField& field, const Vec3& lo, const Vec3& hi);

} // namespace eiko
