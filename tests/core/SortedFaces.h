// eikomesh tests — faces as sets of sorted node lists, to compare boundaries whatever the orientation
// and the starting node.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <set>
#include <vector>

inline std::set<std::array<std::int32_t, 4>> sortedFaces(const std::vector<eiko::Surface::Face>& faces)
{
    std::set<std::array<std::int32_t, 4>> s;
    for (auto f : faces) {
        std::sort(f.begin(), f.begin() + eiko::Surface::arity(f));
        s.insert(f);
    }
    return s;
}
