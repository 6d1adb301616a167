// eikomesh — sparse fast sweeping on an OpenVDB tree, parallel with TBB (internal to src/field).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Solves |∇φ| = 1 in voxel units (h = 1) by Zhao's fast sweeping method (H. Zhao, "A fast sweeping
// method for Eikonal equations", Math. Comp. 74 (2005) 603–627): the Godunov upwind update
// (eq. 2.3–2.4) applied Gauss–Seidel in the 2³ alternating orderings, iterated to a tolerance.
//
// Sparse and parallel: the unknowns live in 8³ leaf nodes. For the ordering s = (sx, sy, sz), the
// leaves are visited by leaf hyperplanes sx·i + sy·j + sz·k = const (i, j, k: leaf coordinates),
// the block analogue of Detrixhe, Gibou & Min, J. Comput. Phys. 237 (2013) 46–55. Face-adjacent
// leaves lie on adjacent hyperplanes, so the leaves of one hyperplane are independent (run in
// parallel without locks) and every voxel sees its upwind neighbours already updated in this
// sweep: the result is exactly that of a serial Gauss–Seidel sweep, independent of thread count.
// Inside a leaf the sweep runs on a 10³ local copy (leaf + one-voxel face halo read from the six
// face neighbours), so the hot loop is branch-free dense-array code with no ValueAccessor.
//
// A leaf is re-swept only when it or one of its face neighbours changed by more than the
// tolerance during the previous 8 sweeps; when no leaf changed for 8 consecutive sweeps (one full
// cycle), the iteration has converged.
//
// This header includes OpenVDB: include it only from src/field/*.cpp and benchmarks.
#pragma once

#include <openvdb/openvdb.h>
#include <openvdb/tree/ValueAccessor.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace eiko::field {

/// Value standing for "not reached yet" (voxel units): far above any band, far below float max so
/// the Godunov algebra on it cannot overflow.
constexpr float kFarValue = 1e10f;

/// Godunov upwind solution of the discrete Eikonal equation at one voxel (Zhao 2005, eq. 2.4,
/// h = 1): given the smaller neighbour magnitude along each axis a, b, c, returns the largest
/// root u of Σ max(u − a_i, 0)² = 1.
inline float godunovUpdate(float a, float b, float c)
{
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    float u = a + 1.0f;
    if (u <= b) return u;
    const float d = a - b; // |d| < 1 here
    u = 0.5f * (a + b + std::sqrt(2.0f - d * d));
    if (u <= c) return u;
    const float s = a + b + c;
    const float q = s * s - 3.0f * (a * a + b * b + c * c - 1.0f);
    return (s + std::sqrt(std::max(q, 0.0f))) * (1.0f / 3.0f);
}

/// What a sweep run did.
struct SweepStats {
    int sweeps = 0;            ///< single-ordering sweeps performed
    int iterations = 0;        ///< full 8-ordering cycles (sweeps / 8, rounded up)
    double lastChange = 0;     ///< max |Δφ| (voxels) over the last 8 sweeps
    std::size_t leafSweeps = 0;///< leaf visits (each updates up to 512 voxels)
    std::size_t voxelUpdates = 0; ///< Godunov updates evaluated
};

/// Sparse fast-sweeping solver over the leaves of @a tree (TreeT: a float tree with 8³ leaves).
/// @param leaves  leaves holding unknowns; any other leaf of the tree is read as boundary only.
/// @param update  per leaf of @a leaves, the voxels to solve; all others are frozen boundary values.
/// Values are signed distances in voxel units; the sign of each unknown is kept (it must already be
/// right, e.g. ±kFarValue), its magnitude is lowered to the Eikonal solution. Missing face
/// neighbours read as kFarValue.
template <typename TreeT>
class SparseFastSweeper {
public:
    using LeafT = typename TreeT::LeafNodeType;
    using MaskT = typename LeafT::NodeMaskType;
    static_assert(LeafT::DIM == 8, "leaf-block sweeping assumes 8^3 leaves");

    SparseFastSweeper(TreeT& tree, std::vector<LeafT*> leaves, std::vector<MaskT> update)
        : mLeaves(std::move(leaves)), mUpdate(std::move(update))
    {
        const std::size_t n = mLeaves.size();
        mNeighbours.resize(n);
        mUpdateCount.resize(n);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const auto& r) {
            openvdb::tree::ValueAccessor<const TreeT, false> acc(tree);
            for (std::size_t i = r.begin(); i < r.end(); ++i) {
                const openvdb::Coord o = mLeaves[i]->origin();
                for (int a = 0; a < 3; ++a) {
                    openvdb::Coord lo = o, hi = o;
                    lo[a] -= 8;
                    hi[a] += 8;
                    mNeighbours[i][2 * a] = acc.probeConstLeaf(lo);
                    mNeighbours[i][2 * a + 1] = acc.probeConstLeaf(hi);
                }
                mUpdateCount[i] = mUpdate[i].countOn();
            }
        });
        // Index of each leaf among mLeaves, for the skip test on neighbours (-1: boundary leaf).
        mNeighbourIndex.assign(n, {-1, -1, -1, -1, -1, -1});
        {
            std::vector<std::pair<const LeafT*, std::int32_t>> sorted(n);
            for (std::size_t i = 0; i < n; ++i) sorted[i] = {mLeaves[i], std::int32_t(i)};
            std::sort(sorted.begin(), sorted.end());
            tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) {
                for (int f = 0; f < 6; ++f) {
                    const LeafT* nb = mNeighbours[i][f];
                    if (!nb) continue;
                    auto it = std::lower_bound(sorted.begin(), sorted.end(),
                                               std::make_pair(nb, std::int32_t(-1)));
                    if (it != sorted.end() && it->first == nb) mNeighbourIndex[i][f] = it->second;
                }
            });
        }
        // Leaf hyperplanes for the four base orderings (1, ±1, ±1); the opposite orderings visit
        // the same hyperplanes in reverse.
        for (int b = 0; b < 4; ++b) {
            const int by = (b & 1) ? -1 : 1, bz = (b & 2) ? -1 : 1;
            std::vector<int> key(n);
            int kmin = 0, kmax = -1;
            for (std::size_t i = 0; i < n; ++i) {
                const openvdb::Coord o = mLeaves[i]->origin();
                key[i] = (o.x() >> 3) + by * (o.y() >> 3) + bz * (o.z() >> 3);
                if (i == 0 || key[i] < kmin) kmin = key[i];
                if (i == 0 || key[i] > kmax) kmax = key[i];
            }
            std::vector<std::size_t> start(std::size_t(kmax - kmin + 2), 0);
            for (std::size_t i = 0; i < n; ++i) ++start[std::size_t(key[i] - kmin + 1)];
            for (std::size_t p = 1; p < start.size(); ++p) start[p] += start[p - 1];
            std::vector<std::uint32_t> order(n);
            std::vector<std::size_t> fill(start.begin(), start.end() - 1);
            for (std::size_t i = 0; i < n; ++i) order[fill[std::size_t(key[i] - kmin)]++] = std::uint32_t(i);
            mOrder[b] = std::move(order);
            mPlaneStart[b] = std::move(start);
        }
    }

    /// Sweep until no voxel changed by more than @a tolerance (voxels) during a full cycle of the 8
    /// orderings, or @a maxIterations cycles were done.
    SweepStats run(float tolerance, int maxIterations)
    {
        SweepStats st;
        const std::size_t n = mLeaves.size();
        if (n == 0) return st;
        std::vector<int> lastChanged(n, 0);
        std::vector<float> change(n, 0.0f);
        std::vector<float> sweepChange;
        int lastAny = 0;
        // Zhao's orderings; consecutive sweeps reverse one or more axes.
        static const int kOrder[8][3] = {{1, 1, 1},  {-1, -1, -1}, {-1, 1, 1},  {1, -1, -1},
                                         {1, -1, 1}, {-1, 1, -1},  {1, 1, -1},  {-1, -1, 1}};
        for (int s = 1; s <= 8 * maxIterations; ++s) {
            const int* o = kOrder[(s - 1) % 8];
            std::fill(change.begin(), change.end(), 0.0f);
            std::size_t visits = sweepOnce(o[0], o[1], o[2], s, lastChanged, change, tolerance, st);
            st.leafSweeps += visits;
            const float mx = tbb::parallel_reduce(
                tbb::blocked_range<std::size_t>(0, n, 1024), 0.0f,
                [&](const auto& r, float m) {
                    for (std::size_t i = r.begin(); i < r.end(); ++i) m = std::max(m, change[i]);
                    return m;
                },
                [](float a, float b) { return std::max(a, b); });
            sweepChange.push_back(mx);
            st.sweeps = s;
            if (mx > tolerance) lastAny = s;
            if (s - lastAny >= 8) break;
        }
        st.iterations = (st.sweeps + 7) / 8;
        float last = 0;
        for (std::size_t k = sweepChange.size() >= 8 ? sweepChange.size() - 8 : 0; k < sweepChange.size(); ++k)
            last = std::max(last, sweepChange[k]);
        st.lastChange = last;
        return st;
    }

    std::size_t numLeaves() const { return mLeaves.size(); }

private:
    std::size_t sweepOnce(int sx, int sy, int sz, int s, std::vector<int>& lastChanged,
                          std::vector<float>& change, float tol, SweepStats& st)
    {
        // Base ordering b = (1, by, bz) equals s or −s.
        const bool forward = sx > 0;
        const int by = forward ? sy : -sy, bz = forward ? sz : -sz;
        const int b = (by < 0 ? 1 : 0) | (bz < 0 ? 2 : 0);
        const auto& order = mOrder[b];
        const auto& start = mPlaneStart[b];
        const std::size_t planes = start.size() - 1;
        std::size_t visits = 0, updates = 0;
        for (std::size_t q = 0; q < planes; ++q) {
            const std::size_t p = forward ? q : planes - 1 - q;
            const std::size_t lo = start[p], hi = start[p + 1];
            auto body = [&](std::size_t k) -> std::size_t {
                const std::uint32_t i = order[k];
                int recent = lastChanged[i];
                for (int f = 0; f < 6; ++f)
                    if (mNeighbourIndex[i][f] >= 0) recent = std::max(recent, lastChanged[std::size_t(mNeighbourIndex[i][f])]);
                if (recent < s - 8) return 0;
                const float c = sweepLeaf(i, sx, sy, sz);
                change[i] = c;
                if (c > tol) lastChanged[i] = s;
                return 1;
            };
            if (hi - lo < 4) {
                for (std::size_t k = lo; k < hi; ++k)
                    if (body(k)) { ++visits; updates += mUpdateCount[order[k]]; }
            } else {
                using Pair = std::pair<std::size_t, std::size_t>;
                const Pair r = tbb::parallel_reduce(
                    tbb::blocked_range<std::size_t>(lo, hi, 2), Pair(0, 0),
                    [&](const tbb::blocked_range<std::size_t>& rr, Pair acc) {
                        for (std::size_t k = rr.begin(); k < rr.end(); ++k)
                            if (body(k)) { ++acc.first; acc.second += mUpdateCount[order[k]]; }
                        return acc;
                    },
                    [](Pair a, Pair c) { return Pair(a.first + c.first, a.second + c.second); });
                visits += r.first;
                updates += r.second;
            }
        }
        st.voxelUpdates += updates;
        return visits;
    }

    float sweepLeaf(std::uint32_t i, int sx, int sy, int sz)
    {
        // Dispatch to a loop with compile-time directions.
        const int code = (sx < 0 ? 1 : 0) | (sy < 0 ? 2 : 0) | (sz < 0 ? 4 : 0);
        switch (code) {
        case 0: return sweepLeafT<1, 1, 1>(i);
        case 1: return sweepLeafT<-1, 1, 1>(i);
        case 2: return sweepLeafT<1, -1, 1>(i);
        case 3: return sweepLeafT<-1, -1, 1>(i);
        case 4: return sweepLeafT<1, 1, -1>(i);
        case 5: return sweepLeafT<-1, 1, -1>(i);
        case 6: return sweepLeafT<1, -1, -1>(i);
        default: return sweepLeafT<-1, -1, -1>(i);
        }
    }

    /// One Gauss–Seidel sweep of leaf i in ordering (SX, SY, SZ); returns the max decrease.
    template <int SX, int SY, int SZ>
    float sweepLeafT(std::uint32_t i)
    {
        float L[10][10][10];
        float* buf = mLeaves[i]->buffer().data();
        for (int x = 0; x < 8; ++x)
            for (int y = 0; y < 8; ++y)
                for (int z = 0; z < 8; ++z) L[x + 1][y + 1][z + 1] = std::fabs(buf[(x << 6) | (y << 3) | z]);
        const auto& nb = mNeighbours[i];
        // Face halos: -x, +x, -y, +y, -z, +z.
        for (int u = 0; u < 8; ++u)
            for (int v = 0; v < 8; ++v) {
                L[0][u + 1][v + 1] = nb[0] ? std::fabs(nb[0]->buffer().data()[(7 << 6) | (u << 3) | v]) : kFarValue;
                L[9][u + 1][v + 1] = nb[1] ? std::fabs(nb[1]->buffer().data()[(0 << 6) | (u << 3) | v]) : kFarValue;
                L[u + 1][0][v + 1] = nb[2] ? std::fabs(nb[2]->buffer().data()[(u << 6) | (7 << 3) | v]) : kFarValue;
                L[u + 1][9][v + 1] = nb[3] ? std::fabs(nb[3]->buffer().data()[(u << 6) | (0 << 3) | v]) : kFarValue;
                L[u + 1][v + 1][0] = nb[4] ? std::fabs(nb[4]->buffer().data()[(u << 6) | (v << 3) | 7]) : kFarValue;
                L[u + 1][v + 1][9] = nb[5] ? std::fabs(nb[5]->buffer().data()[(u << 6) | (v << 3) | 0]) : kFarValue;
            }
        const MaskT& m = mUpdate[i];
        std::uint64_t words[8];
        for (int w = 0; w < 8; ++w) words[w] = m.template getWord<std::uint64_t>(openvdb::Index(w));
        float change = 0.0f;
        for (int xi = 0; xi < 8; ++xi) {
            const int x = SX > 0 ? xi : 7 - xi;
            for (int yi = 0; yi < 8; ++yi) {
                const int y = SY > 0 ? yi : 7 - yi;
                // The 8 z-voxels of row (x, y) are one byte of the 512-bit mask.
                const unsigned row = unsigned(words[x] >> (y << 3)) & 0xffu;
                if (!row) continue;
                for (int zi = 0; zi < 8; ++zi) {
                    const int z = SZ > 0 ? zi : 7 - zi;
                    if (!((row >> z) & 1u)) continue;
                    const float a = std::min(L[x][y + 1][z + 1], L[x + 2][y + 1][z + 1]);
                    const float b = std::min(L[x + 1][y][z + 1], L[x + 1][y + 2][z + 1]);
                    const float c = std::min(L[x + 1][y + 1][z], L[x + 1][y + 1][z + 2]);
                    const float unew = godunovUpdate(a, b, c);
                    float& old = L[x + 1][y + 1][z + 1];
                    if (unew < old) {
                        change = std::max(change, old - unew);
                        old = unew;
                    }
                }
            }
        }
        for (int x = 0; x < 8; ++x)
            for (int y = 0; y < 8; ++y) {
                const unsigned row = unsigned(words[x] >> (y << 3)) & 0xffu;
                if (!row) continue;
                for (int z = 0; z < 8; ++z)
                    if ((row >> z) & 1u) {
                        float& v = buf[(x << 6) | (y << 3) | z];
                        v = std::copysign(L[x + 1][y + 1][z + 1], v);
                    }
            }
        return change;
    }

    std::vector<LeafT*> mLeaves;
    std::vector<MaskT> mUpdate;
    std::vector<std::array<const LeafT*, 6>> mNeighbours;
    std::vector<std::array<std::int32_t, 6>> mNeighbourIndex;
    std::vector<std::uint32_t> mUpdateCount;
    std::array<std::vector<std::uint32_t>, 4> mOrder;
    std::array<std::vector<std::size_t>, 4> mPlaneStart;
};

} // namespace eiko::field
