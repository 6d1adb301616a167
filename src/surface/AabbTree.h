// eikomesh — a median-split axis-aligned bounding-box tree over primitives given by their boxes, shared
// by the self-intersection broad phase (tree against itself) and point-in-surface ray queries.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "surface/Surface.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace eiko {

struct AabbBox {
    Vec3 lo, hi;
    bool overlaps(const AabbBox& o) const
    {
        return lo.x() <= o.hi.x() && o.lo.x() <= hi.x() && lo.y() <= o.hi.y() && o.lo.y() <= hi.y() &&
               lo.z() <= o.hi.z() && o.lo.z() <= hi.z();
    }
};

/// Leaves hold at most kLeafSize primitives, as the range [begin, end) of `order` (primitive ids).
class AabbTree {
public:
    struct Node {
        AabbBox box;
        std::int32_t left = -1, right = -1; ///< children, or -1 for a leaf
        std::int32_t begin = 0, end = 0;    ///< leaf range in order
    };
    static constexpr int kLeafSize = 4;

    AabbTree() = default;
    /// Builds over boxes[i] (one per primitive), splitting at the median of the box centres along
    /// the widest extent of the centres.
    explicit AabbTree(std::vector<AabbBox> boxes) : boxes_(std::move(boxes))
    {
        if (boxes_.empty()) return;
        std::vector<Vec3> centres(boxes_.size());
        order.resize(boxes_.size());
        for (std::size_t i = 0; i < boxes_.size(); ++i)
            centres[i] = 0.5 * (boxes_[i].lo + boxes_[i].hi), order[i] = static_cast<std::int32_t>(i);
        nodes.reserve(2 * boxes_.size() / kLeafSize + 2);
        build(0, static_cast<std::int32_t>(boxes_.size()), centres);
    }

    const AabbBox& box(std::int32_t primitive) const { return boxes_[primitive]; }

    /// Calls fn(primitive) for every primitive whose box contains x; stops early when fn returns true
    /// (and then returns true).
    template <class Fn>
    bool anyContaining(const Vec3& x, const Fn& fn) const
    {
        return visit([&](const AabbBox& b) { return (x.array() >= b.lo.array()).all() && (x.array() <= b.hi.array()).all(); },
                     fn);
    }

    /// Calls fn(primitive) for every primitive whose box overlaps `q`; stops early when fn returns true
    /// (and then returns true).
    template <class Fn>
    bool anyOverlapping(const AabbBox& q, const Fn& fn) const
    {
        return visit([&](const AabbBox& b) { return b.overlaps(q); }, fn);
    }

    std::vector<Node> nodes; ///< nodes[0] is the root (when not empty)
    std::vector<std::int32_t> order;

private:
    /// fn(primitive) for every primitive whose box passes `hit`, descending only into nodes whose box
    /// passes it; stops early when fn returns true.
    template <class Hit, class Fn>
    bool visit(const Hit& hit, const Fn& fn) const
    {
        if (nodes.empty()) return false;
        std::int32_t stack[128];
        int top = 0;
        stack[top++] = 0;
        while (top) {
            const Node& n = nodes[stack[--top]];
            if (!hit(n.box)) continue;
            if (n.left < 0) {
                for (std::int32_t i = n.begin; i < n.end; ++i)
                    if (hit(boxes_[order[i]]) && fn(order[i])) return true;
                continue;
            }
            if (top + 2 > 128) return false; // cannot happen for a median split
            stack[top++] = n.left, stack[top++] = n.right;
        }
        return false;
    }

    std::int32_t build(std::int32_t b, std::int32_t e, const std::vector<Vec3>& centres)
    {
        Node n;
        n.box = boxes_[order[b]];
        Vec3 clo = centres[order[b]], chi = clo;
        for (std::int32_t i = b; i < e; ++i) {
            const AabbBox& t = boxes_[order[i]];
            n.box.lo = n.box.lo.cwiseMin(t.lo);
            n.box.hi = n.box.hi.cwiseMax(t.hi);
            clo = clo.cwiseMin(centres[order[i]]);
            chi = chi.cwiseMax(centres[order[i]]);
        }
        const auto id = static_cast<std::int32_t>(nodes.size());
        nodes.push_back(n);
        if (e - b <= kLeafSize) {
            nodes[id].begin = b;
            nodes[id].end = e;
            return id;
        }
        int axis = 0;
        (chi - clo).maxCoeff(&axis);
        const std::int32_t mid = b + (e - b) / 2;
        std::nth_element(order.begin() + b, order.begin() + mid, order.begin() + e,
                         [&](std::int32_t x, std::int32_t y) { return centres[x][axis] < centres[y][axis]; });
        const std::int32_t l = build(b, mid, centres);
        const std::int32_t r = build(mid, e, centres);
        nodes[id].left = l;
        nodes[id].right = r;
        return id;
    }

    std::vector<AabbBox> boxes_;
};

} // namespace eiko
