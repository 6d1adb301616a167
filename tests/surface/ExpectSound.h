// The surface-repair tests' common verdict: a closed, manifold, outward surface that does not cut itself.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/SurfaceCheck.h"

#include <gtest/gtest.h>

namespace eiko::test {

inline void expectSound(const Surface& s)
{
    const SurfaceReport r = checkSurface(s, CheckOptions{true, 30.0});
    EXPECT_TRUE(r.closed);
    EXPECT_TRUE(r.manifold);
    EXPECT_TRUE(r.oriented);
    EXPECT_TRUE(r.outward);
    EXPECT_EQ(r.selfIntersections, 0u);
    EXPECT_EQ(r.degenerateFaces, 0u);
    EXPECT_EQ(r.duplicateFaces, 0u);
}

} // namespace eiko::test
