// eikomesh — graded size field (gradient-limited point sources) and its background mesh points.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/SizeField.h"


#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace eiko {

namespace {
constexpr int kLeafSize = 8;

double boxDistance(const Vec3& x, const Vec3& lo, const Vec3& hi)
{
    return (x.cwiseMax(lo).cwiseMin(hi) - x).norm();
}

constexpr int kMaxDepth = 20; // 2^20 cells per axis: far below any size the field asks for

struct Leaf {
    std::uint32_t i, j, k, edge; ///< lowest corner and edge, in finest-level units
};

/// Leaves of the octree over the cube at `origin` with edge `rootEdge`, a cell being split while
/// split(centre, edge) holds. Level by level, serially on purpose: the core forks TetGen's child
/// right after this, and a fork while TBB workers are still winding down (releasing memory) can
/// leave the child with a held allocator lock (seen under ASan: the child waits forever).
template <class SplitFn>
std::vector<Leaf> octreeLeaves(const Vec3& origin, double rootEdge, const SplitFn& split)
{
    struct Cell {
        std::uint32_t i, j, k;
    };
    std::vector<Cell> level{{0, 0, 0}}, next;
    std::vector<Leaf> leaves;
    for (int depth = 0; !level.empty(); ++depth) {
        const double c = rootEdge / double(1u << depth);
        next.clear();
        for (const Cell& C : level) {
            const Vec3 x = origin + c * Vec3(C.i + 0.5, C.j + 0.5, C.k + 0.5);
            if (depth >= kMaxDepth || !split(x, c)) {
                const std::uint32_t s = 1u << (kMaxDepth - depth);
                leaves.push_back({C.i * s, C.j * s, C.k * s, s});
                continue;
            }
            for (std::uint32_t d = 0; d < 8; ++d)
                next.push_back({2 * C.i + (d & 1), 2 * C.j + ((d >> 1) & 1), 2 * C.k + ((d >> 2) & 1)});
        }
        level.swap(next);
    }
    return leaves;
}

std::uint64_t latticeKey(std::uint64_t i, std::uint64_t j, std::uint64_t k) { return (i << 42) | (j << 21) | k; }

/// The corners of the leaves, shared between cells, as sorted unique 63-bit keys (21 bits per axis).
std::vector<std::uint64_t> cornerKeys(const std::vector<Leaf>& leaves)
{
    std::vector<std::uint64_t> keys;
    keys.reserve(leaves.size() * 2);
    for (const Leaf& C : leaves) {
        const std::uint32_t s = C.edge;
        for (std::uint32_t d = 0; d < 8; ++d)
            keys.push_back(latticeKey(C.i + (d & 1) * s, C.j + ((d >> 1) & 1) * s, C.k + ((d >> 2) & 1) * s));
    }
    std::sort(keys.begin(), keys.end());
    keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
    return keys;
}

/// The lattice point of `key`, moved by a deterministic pseudo-random offset of at most `amplitude`
/// per axis: lattice points are co-spherical in bulk, and the jitter keeps TetGen's Delaunay and point
/// location off the exact-arithmetic paths of its predicates.
Vec3 latticePoint(std::uint64_t key, const Vec3& origin, double unit, double amplitude)
{
    const std::uint64_t mask = (1u << 21) - 1;
    Vec3 x = origin + unit * Vec3(double(key >> 42), double((key >> 21) & mask), double(key & mask));
    std::uint64_t r = key * 0x9E3779B97F4A7C15ull;
    for (int a = 0; a < 3; ++a) {
        r ^= r >> 29, r *= 0xBF58476D1CE4E5B9ull, r ^= r >> 32;
        x[a] += amplitude * (double(r >> 11) / double(1ull << 53) * 2.0 - 1.0);
    }
    return x;
}
} // namespace

GradedSizeField::GradedSizeField(std::vector<Vec3> sources, std::vector<double> sourceSize, double growth,
                                 double maxSize)
    : pts_(std::move(sources)), size_(std::move(sourceSize)), rate_(std::max(growth, 1.05) - 1.0), maxSize_(maxSize)
{
    if (pts_.size() != size_.size()) throw std::invalid_argument("GradedSizeField: one size per source");
    if (pts_.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw std::invalid_argument("GradedSizeField: too many sources");
    order_.resize(pts_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<std::int32_t>(i);
    minSize_ = maxSize_;
    for (double h : size_) minSize_ = std::min(minSize_, h);
    nodes_.reserve(2 * pts_.size() / kLeafSize + 2);
    if (!pts_.empty()) build(0, static_cast<std::int32_t>(pts_.size()), 0);
}

std::int32_t GradedSizeField::build(std::int32_t begin, std::int32_t end, int depth)
{
    Node n;
    n.lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    n.hi = -n.lo;
    n.minSize = std::numeric_limits<double>::infinity();
    for (std::int32_t i = begin; i < end; ++i) {
        n.lo = n.lo.cwiseMin(pts_[order_[i]]);
        n.hi = n.hi.cwiseMax(pts_[order_[i]]);
        n.minSize = std::min(n.minSize, size_[order_[i]]);
    }
    n.begin = begin, n.end = end;
    const auto id = static_cast<std::int32_t>(nodes_.size());
    nodes_.push_back(n);
    if (end - begin <= kLeafSize || depth > 60) return id;
    int axis = 0; // split the widest extent at the median
    (n.hi - n.lo).maxCoeff(&axis);
    const std::int32_t mid = begin + (end - begin) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](std::int32_t a, std::int32_t b) { return pts_[a][axis] < pts_[b][axis]; });
    const std::int32_t l = build(begin, mid, depth + 1);
    const std::int32_t r = build(mid, end, depth + 1);
    nodes_[id].left = l, nodes_[id].right = r;
    return id;
}

template <class NodeBound, class Score>
double GradedSizeField::search(double best, std::int64_t* arg, const NodeBound& bound, const Score& score) const
{
    std::int64_t found = -1;
    if (!nodes_.empty()) {
        std::int32_t stack[128];
        int top = 0;
        stack[top++] = 0;
        while (top) {
            const Node& n = nodes_[stack[--top]];
            if (bound(n) >= best) continue;
            if (n.left < 0) {
                for (std::int32_t i = n.begin; i < n.end; ++i) {
                    const double v = score(order_[i]);
                    if (v < best) best = v, found = order_[i];
                }
                continue;
            }
            // nearer child last, so that it is searched first and tightens `best`
            if (top + 2 > 128) throw std::logic_error("GradedSizeField: k-d tree too deep");
            if (bound(nodes_[n.left]) < bound(nodes_[n.right])) stack[top++] = n.right, stack[top++] = n.left;
            else stack[top++] = n.left, stack[top++] = n.right;
        }
    }
    if (arg) *arg = found;
    return best;
}

double GradedSizeField::operator()(const Vec3& x, std::int64_t* argmin, double cap) const
{
    return search(
        std::max(cap, maxSize_), argmin, [&](const Node& n) { return n.minSize + rate_ * boxDistance(x, n.lo, n.hi); },
        [&](std::int32_t s) { return size_[s] + rate_ * (x - pts_[s]).norm(); });
}

double GradedSizeField::nearestSource(const Vec3& x, std::int64_t* index, std::int64_t exclude) const
{
    return search(
        std::numeric_limits<double>::infinity(), index, [&](const Node& n) { return boxDistance(x, n.lo, n.hi); },
        [&](std::int32_t s) { return s == exclude ? std::numeric_limits<double>::infinity() : (x - pts_[s]).norm(); });
}

BackgroundPoints backgroundPoints(const GradedSizeField& field, const Vec3& lo0, const Vec3& hi0, double cellFactor)
{
    BackgroundPoints bg;
    const auto& src = field.sources();
    bg.numSources = src.size();
    bg.points = src;
    bg.size = field.sourceSize();

    // Root cube: the box grown by 5 % (so that no PLC point lies on the background mesh's hull).
    const Vec3 ext = hi0 - lo0;
    const double edge0 = std::max(ext.maxCoeff(), 1e-300);
    const Vec3 centre = 0.5 * (lo0 + hi0);
    const double rootEdge = 1.1 * edge0;
    const Vec3 origin = centre - Vec3::Constant(0.5 * rootEdge);
    const double slope = field.rate() * std::sqrt(3.0) / 2.0; // h varies by ≤ this × cell edge from the centre
    const double hmax = field.maxSize();

    const std::vector<Leaf> leaves = octreeLeaves(origin, rootEdge, [&](const Vec3& x, double c) {
        if (c > 4 * hmax) return true;
        // uncapped field ≥ maxSize all over the cell: h is the constant maxSize there
        const bool constant = field(x, nullptr, hmax + slope * c) - slope * c >= hmax;
        if (constant) return false;
        // next to the wall (within two sizes of the source that sets h) twice as fine: there
        // the sources' own sizes can differ from the field by orders of magnitude (long CAD
        // triangles beside small ones) and the octree bounds how far that reaches
        std::int64_t s = -1;
        const double hx = field(x, &s);
        const bool wall = s >= 0 && (x - field.sources()[s]).norm() < 2 * field.sourceSize()[s];
        return c > (wall ? 0.5 : 1.0) * cellFactor * hx;
    });
    const std::vector<std::uint64_t> keys = cornerKeys(leaves);
    const double unit = rootEdge / double(1u << kMaxDepth);
    for (const std::uint64_t K : keys) {
        const Vec3 x0 = latticePoint(K, origin, unit, 0.0);
        const Vec3 x = latticePoint(K, origin, unit, 0.02 * field(x0));
        std::int64_t s = -1;
        const double h = field(x, &s);
        // a corner next to the source that sets its size adds nothing but a sliver
        if (s < 0 || (x - src[s]).norm() >= 0.5 * field.sourceSize()[s]) bg.points.push_back(x), bg.size.push_back(h);
    }
    // A far hull: TetGen looks up the size of every point it tries to insert, including circumcentres
    // of slivers far outside the domain, and a point outside the background mesh costs a search
    // through all of its tets (tetgen.cxx scoutpoint()).
    for (int d = 0; d < 8; ++d) {
        const Vec3 corner8((d & 1) ? 1.0 : -1.0, (d & 2) ? 1.0 : -1.0, (d & 4) ? 1.0 : -1.0);
        bg.points.push_back(centre + 100.0 * edge0 * corner8);
        bg.size.push_back(hmax);
    }
    return bg;
}

} // namespace eiko

namespace eiko {

std::vector<Vec3> seedPoints(const GradedSizeField& field, const Vec3& lo, const Vec3& hi,
                             const std::function<bool(const Vec3&)>& inside, double spacing, double clearance)
{
    std::vector<Vec3> seeds;
    if (!(spacing > 0) || !((hi - lo).array() > 0).all()) return seeds;
    const double rootEdge = 1.0001 * (hi - lo).maxCoeff();
    const Vec3 origin = 0.5 * (lo + hi) - Vec3::Constant(0.5 * rootEdge);
    const std::vector<Leaf> leaves =
        octreeLeaves(origin, rootEdge, [&](const Vec3& x, double c) { return c > spacing * field(x); });
    const double unit = rootEdge / double(1u << kMaxDepth);
    auto consider = [&](std::uint64_t K) {
        const Vec3 x0 = latticePoint(K, origin, unit, 0.0);
        if ((x0.array() <= lo.array()).any() || (x0.array() >= hi.array()).any()) return;
        const Vec3 x = latticePoint(K, origin, unit, 0.01 * field(x0));
        if (field.nearestSource(x) < clearance * field(x)) return;
        if (inside(x)) seeds.push_back(x);
    };
    for (const std::uint64_t K : cornerKeys(leaves)) consider(K);
    for (const Leaf& C : leaves) // body centres (a leaf at the finest level has none on the lattice)
        if (C.edge >= 2) consider(latticeKey(C.i + C.edge / 2, C.j + C.edge / 2, C.k + C.edge / 2));
    return seeds;
}

} // namespace eiko
