// eikomesh — dense fast sweeping baseline (Zhao 2005, §2: Godunov update, 2³ Gauss–Seidel
// orderings) on the bounding box; see DenseFastSweeping.h.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "field/DenseFastSweeping.h"
#include "field/NarrowBand.h"
#include "field/SparseFastSweeping.h"

#include "common/Log.h"

#include <cmath>
#include <stdexcept>

namespace eiko {

namespace {
struct Box { std::array<int, 3> lo, dims; };

/// Index box of the surface ± (band/h + margin + 1), plus a one-voxel far border.
Box denseBox(const Surface& s, const FieldOptions& o)
{
    Vec3 lo, hi;
    s.bounds(lo, hi);
    const Vec3 lattice = field::latticeOrigin(s, o.voxel);
    lo -= lattice, hi -= lattice;
    const int pad = int(std::ceil(o.band / o.voxel + kBandMarginVoxels)) + 2;
    Box b;
    for (int a = 0; a < 3; ++a) {
        const double l = std::floor(lo[a] / o.voxel) - pad, h = std::ceil(hi[a] / o.voxel) + pad;
        if (!(h - l < 2e9)) throw std::invalid_argument("dense grid too large");
        b.lo[a] = int(l);
        b.dims[a] = int(h - l) + 1;
    }
    return b;
}
} // namespace

double denseBytesEstimate(const Surface& surface, const FieldOptions& o)
{
    if (!(o.voxel > 0) || !(o.band > 0)) return 0;
    const Box b = denseBox(surface, o);
    return double(b.dims[0]) * b.dims[1] * b.dims[2] * (4.0 + 1.0 / 8.0);
}

DenseField computeDenseDistanceField(const Surface& surface, const FieldOptions& o)
{
    if (!(o.voxel > 0.0) || !(o.band > 0.0)) throw std::invalid_argument("voxel and band must be > 0");
    field::initOpenVdb();
    DenseField out;
    out.voxel = o.voxel;
    Stopwatch sw;
    float exW, inW;
    field::exactBandWidths(o, exW, inW);
    out.lattice = field::latticeOrigin(surface, o.voxel);
    auto grid = field::initialBand(surface, o.voxel, exW, inW, out.lattice);
    const Box b = denseBox(surface, o);
    out.origin = b.lo;
    out.dims = b.dims;
    const std::size_t nx = std::size_t(b.dims[0]), ny = std::size_t(b.dims[1]), nz = std::size_t(b.dims[2]);
    const std::size_t n = nx * ny * nz;
    out.phi.assign(n, field::kFarValue);
    std::vector<std::uint64_t> frozen((n + 63) / 64, 0);
    out.bytes = n * sizeof(float) + frozen.size() * 8;
    auto inBox = [&](const openvdb::Coord& c) {
        return c.x() >= b.lo[0] && c.y() >= b.lo[1] && c.z() >= b.lo[2] && c.x() < b.lo[0] + b.dims[0] &&
               c.y() < b.lo[1] + b.dims[1] && c.z() < b.lo[2] + b.dims[2];
    };
    auto index = [&](int i, int j, int k) {
        return (std::size_t(i - b.lo[0]) * ny + std::size_t(j - b.lo[1])) * nz + std::size_t(k - b.lo[2]);
    };
    // Signs of the flood-filled inactive tiles and voxels, then the frozen thin band.
    const openvdb::CoordBBox arrayBox(openvdb::Coord(b.lo[0], b.lo[1], b.lo[2]),
                                      openvdb::Coord(b.lo[0] + b.dims[0] - 1, b.lo[1] + b.dims[1] - 1,
                                                     b.lo[2] + b.dims[2] - 1));
    for (auto it = grid->tree().cbeginValueOff(); it; ++it) {
        if (*it >= 0) continue;
        openvdb::CoordBBox bb;
        it.getBoundingBox(bb);
        bb.intersect(arrayBox);
        if (bb.empty()) continue;
        for (int i = bb.min().x(); i <= bb.max().x(); ++i)
            for (int j = bb.min().y(); j <= bb.max().y(); ++j)
                for (int k = bb.min().z(); k <= bb.max().z(); ++k) out.phi[index(i, j, k)] = -field::kFarValue;
    }
    for (auto it = grid->tree().cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        if (!it.isVoxelValue() || !inBox(c)) continue;
        const std::size_t id = index(c.x(), c.y(), c.z());
        out.phi[id] = *it;
        frozen[id >> 6] |= std::uint64_t(1) << (id & 63);
    }
    grid.reset();
    out.initSeconds = sw.seconds();
    sw.reset();

    // Sweeps over the interior (the outermost voxel layer stays far: the border condition).
    static const int kOrder[8][3] = {{1, 1, 1},  {-1, -1, -1}, {-1, 1, 1},  {1, -1, -1},
                                     {1, -1, 1}, {-1, 1, -1},  {1, 1, -1},  {-1, -1, 1}};
    float* P = out.phi.data();
    const std::size_t sx = ny * nz, sy = nz;
    const Side side = o.side;
    std::size_t updates = 0;
    for (int it = 0; it < o.maxIterations; ++it) {
        float cycleChange = 0;
        for (int s = 0; s < 8; ++s) {
            const int* d = kOrder[s];
            for (std::size_t ii = 1; ii + 1 < nx; ++ii) {
                const std::size_t i = d[0] > 0 ? ii : nx - 1 - ii;
                for (std::size_t jj = 1; jj + 1 < ny; ++jj) {
                    const std::size_t j = d[1] > 0 ? jj : ny - 1 - jj;
                    for (std::size_t kk = 1; kk + 1 < nz; ++kk) {
                        const std::size_t k = d[2] > 0 ? kk : nz - 1 - kk;
                        const std::size_t id = i * sx + j * sy + k;
                        if ((frozen[id >> 6] >> (id & 63)) & 1u) continue;
                        const float v = P[id];
                        if (side == Side::Out ? v < 0 : (side == Side::In ? v > 0 : false)) continue;
                        ++updates;
                        const float a = std::min(std::fabs(P[id - sx]), std::fabs(P[id + sx]));
                        const float bb = std::min(std::fabs(P[id - sy]), std::fabs(P[id + sy]));
                        const float c = std::min(std::fabs(P[id - 1]), std::fabs(P[id + 1]));
                        const float u = field::godunovUpdate(a, bb, c);
                        const float old = std::fabs(v);
                        if (u < old) {
                            cycleChange = std::max(cycleChange, old - u);
                            P[id] = std::copysign(u, v);
                        }
                    }
                }
            }
            ++out.sweeps;
        }
        out.iterations = it + 1;
        out.lastChange = cycleChange;
        if (cycleChange < o.tolerance) break;
    }
    out.voxelUpdates = updates;
    out.solveSeconds = sw.seconds();
    return out;
}

} // namespace eiko
