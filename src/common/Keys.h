// eikomesh — hash keys of mesh edges and triangles by their point ids, independent of orientation.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

namespace eiko {

/// The edge {a, b} as one integer, the same for (a, b) and (b, a).
inline std::uint64_t edgeKey(std::int32_t a, std::int32_t b)
{
    if (a > b) std::swap(a, b);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

/// A triangle by its sorted point ids: the same for every orientation and rotation.
struct TriKey {
    std::array<std::int32_t, 3> v;
    bool operator==(const TriKey& o) const { return v == o.v; }
};
struct TriKeyHash { // FNV-1a over the three ids
    std::size_t operator()(const TriKey& k) const
    {
        std::uint64_t h = 1469598103934665603ull;
        for (auto x : k.v) h = (h ^ static_cast<std::uint32_t>(x)) * 1099511628211ull;
        return static_cast<std::size_t>(h);
    }
};
inline TriKey triKey(std::int32_t a, std::int32_t b, std::int32_t c)
{
    TriKey k{{a, b, c}};
    std::sort(k.v.begin(), k.v.end());
    return k;
}

/// A triangle or quad by its sorted point ids (-1 after a triangle's three): the same for every
/// orientation and rotation.
using FaceKey = std::array<std::int32_t, 4>;
struct FaceKeyHash { // FNV-1a over the four ids
    std::size_t operator()(const FaceKey& k) const
    {
        std::uint64_t h = 1469598103934665603ull;
        for (auto x : k) h = (h ^ static_cast<std::uint32_t>(x)) * 1099511628211ull;
        return static_cast<std::size_t>(h);
    }
};
/// The key of face v[0..n), n = 3 or 4.
inline FaceKey faceKey(const std::int32_t* v, int n)
{
    FaceKey k{-1, -1, -1, -1};
    for (int i = 0; i < n && i < 4; ++i) k[i] = v[i];
    // insertion sort of the first n (std::sort trips GCC's -Warray-bounds here)
    for (int i = 1; i < n && i < 4; ++i)
        for (int j = i; j > 0 && k[j - 1] > k[j]; --j) std::swap(k[j - 1], k[j]);
    return k;
}

} // namespace eiko
