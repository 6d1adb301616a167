// eikomesh — exact geometric predicates on double coordinates: a floating-point filter with
// Shewchuk's error bounds, falling back to exact expansion arithmetic (J. R. Shewchuk, "Adaptive
// Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates", DCG 18, 1997).
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

namespace eiko {

/// Sign (-1, 0, +1) of det[a-d; b-d; c-d]: +1 when d lies below the plane through a, b, c
/// (a, b, c counter-clockwise seen from above). Exact for all finite inputs.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

/// Sign of the 2D orientation of (a, b, c) projected by dropping coordinate `drop` (0, 1 or 2):
/// +1 counter-clockwise, 0 collinear. Exact.
int orient2d(const Vec3& a, const Vec3& b, const Vec3& c, int drop);

/// True when a, b, c are exactly collinear (all three coordinate projections are degenerate).
bool collinear(const Vec3& a, const Vec3& b, const Vec3& c);

} // namespace eiko
