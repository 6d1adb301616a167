// eikomesh — the sparse narrow band: exact thin band (meshToVolume), Euclidean leaf activation,
// pruning to the requested distance. See NarrowBand.h.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "field/NarrowBand.h"
#include "field/SparseFastSweeping.h"
#include "surface/SurfaceCheck.h"

#include <openvdb/tools/ChangeBackground.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/Prune.h>
#include <openvdb/tools/SignedFloodFill.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace eiko::field {

void initOpenVdb()
{
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

namespace {
inline bool onSide(float v, Side side)
{
    return side == Side::Both || (side == Side::Out ? v > 0.0f : v < 0.0f);
}
} // namespace

void exactBandWidths(const FieldOptions& o, float& exterior, float& interior)
{
    const float cut = float(o.band / o.voxel + kBandMarginVoxels);
    const float w = std::max(3.0f, std::min(float(o.exactBand), cut + 1.0f));
    exterior = o.side == Side::In ? 3.0f : w;
    interior = o.side == Side::Out ? 3.0f : w;
}

namespace {

/// meshToVolume on the faces with depth[f] == level (all faces when depth is empty).
openvdb::FloatGrid::Ptr bandOfFaces(const std::vector<openvdb::Vec3s>& pts, const Surface& surface,
                                    const std::vector<int>& depth, int level, float exteriorWidth, float interiorWidth)
{
    std::vector<openvdb::Vec4I> polys;
    polys.reserve(depth.empty() ? surface.faces.size() : std::size_t(std::count(depth.begin(), depth.end(), level)));
    for (std::size_t f = 0; f < surface.faces.size(); ++f) {
        if (!depth.empty() && depth[f] != level) continue;
        const auto& F = surface.faces[f];
        polys.emplace_back(openvdb::Index32(F[0]), openvdb::Index32(F[1]), openvdb::Index32(F[2]),
                           Surface::isQuad(F) ? openvdb::Index32(F[3]) : openvdb::util::INVALID_IDX);
    }
    openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec4I> mesh(pts, polys);
    auto xform = openvdb::math::Transform::createLinearTransform(1.0);
    return openvdb::tools::meshToVolume<openvdb::FloatGrid>(mesh, *xform, exteriorWidth, interiorWidth);
}

} // namespace

Vec3 latticeOrigin(const Surface& surface, double voxel)
{
    if (surface.points.empty() || !(voxel > 0.0)) return Vec3::Zero();
    Vec3 lo, hi;
    surface.bounds(lo, hi);
    const Vec3 c = 0.5 * (lo + hi) / voxel;
    if (!c.allFinite()) return Vec3::Zero();
    return voxel * Vec3(std::round(c.x()), std::round(c.y()), std::round(c.z()));
}

openvdb::FloatGrid::Ptr initialBand(const Surface& surface, double voxel, float exteriorWidth,
                                    float interiorWidth, const Vec3& origin)
{
    if (surface.points.empty() || surface.faces.empty())
        throw std::invalid_argument("the surface has no faces");
    if (!(voxel > 0.0) || !std::isfinite(voxel)) throw std::invalid_argument("voxel size must be > 0");
    std::vector<openvdb::Vec3s> pts(surface.points.size());
    // Index coordinates must stay far from the int32 limit (leaf and dilation arithmetic).
    const double limit = double(1 << 28);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const Vec3 q = (surface.points[i] - origin) / voxel;
        if (!q.allFinite() || q.cwiseAbs().maxCoeff() > limit)
            throw std::invalid_argument("point " + std::to_string(i) + " is " +
                                        std::to_string(q.cwiseAbs().maxCoeff()) +
                                        " voxels from the grid's origin: voxel size too small for this model");
        pts[i] = openvdb::Vec3s(float(q.x()), float(q.y()), float(q.z()));
    }
    const std::vector<int> depth = faceNestingDepth(surface);
    const int levels = 1 + (depth.empty() ? 0 : *std::max_element(depth.begin(), depth.end()));
    if (levels == 1) {
        auto grid = bandOfFaces(pts, surface, {}, 0, exteriorWidth, interiorWidth);
        grid->setGridClass(openvdb::GRID_LEVEL_SET);
        return grid;
    }
    // Nested shells (a cavity in a body, a body in a cavity): meshToVolume's sign is topological (flood
    // fill from outside the mesh), so it takes a shell inside another for a self-intersection and removes
    // its band: the field would not see a cavity at all. One band per nesting depth instead (the shells of
    // one depth are disjoint and not nested), combined voxel by voxel: |φ| the least of the depths', φ < 0
    // where an odd number of shells enclose the voxel (inside the body, outside its cavities, ...).
    const float w = std::max(exteriorWidth, interiorWidth); // a depth's inside is the domain's outside at odd depths
    std::vector<openvdb::FloatGrid::Ptr> band(static_cast<std::size_t>(levels));
    for (int l = 0; l < levels; ++l) band[l] = bandOfFaces(pts, surface, depth, l, w, w);
    openvdb::FloatGrid::Ptr grid = band[0]->deepCopy();
    for (int l = 1; l < levels; ++l) grid->tree().topologyUnion(band[l]->tree());
    std::vector<FloatLeaf*> leaves;
    grid->tree().getNodes(leaves);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size()), [&](const tbb::blocked_range<std::size_t>& r) {
        std::vector<openvdb::FloatGrid::ConstAccessor> acc;
        for (const auto& b : band) acc.push_back(b->getConstAccessor());
        for (std::size_t i = r.begin(); i < r.end(); ++i)
            for (auto it = leaves[i]->beginValueOn(); it; ++it) {
                const openvdb::Coord c = it.getCoord();
                int enclosing = 0;
                float d = std::numeric_limits<float>::max();
                for (auto& a : acc) { // off the band a depth's value is ± its width, with its flood-filled sign
                    const float v = a.getValue(c);
                    enclosing += v < 0.0f;
                    d = std::min(d, std::fabs(v));
                }
                it.setValue(enclosing % 2 ? -d : d);
            }
    });
    grid->tree().root().setBackground(w, /*updateChildNodes=*/false);
    openvdb::tools::signedFloodFillWithValues(grid->tree(), w, -w);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    return grid;
}

BandLayout extendBand(openvdb::FloatGrid& grid, float cut, Side side)
{
    FloatTree& tree = grid.tree();
    std::vector<FloatLeaf*> bandLeaves;
    tree.getNodes(bandLeaves);

    // Seeds: per band leaf, the box of the voxels that bound the surface (|φ| < 0.9).
    struct Seed { openvdb::Coord lo, hi; };
    std::vector<Seed> seeds(bandLeaves.size());
    std::vector<char> hasSeed(bandLeaves.size(), 0);
    tbb::parallel_for(std::size_t(0), bandLeaves.size(), [&](std::size_t i) {
        openvdb::Coord lo(std::numeric_limits<int>::max()), hi(std::numeric_limits<int>::min());
        bool any = false;
        for (auto it = bandLeaves[i]->cbeginValueOn(); it; ++it)
            if (std::fabs(*it) < 0.9f) {
                const openvdb::Coord c = it.getCoord();
                lo.minComponent(c);
                hi.maxComponent(c);
                any = true;
            }
        seeds[i] = {lo, hi};
        hasSeed[i] = any;
    });
    BandLayout layout;
    const double reach = double(cut) + 0.8660254037844386; // √3/2: surface to nearest voxel centre
    const int R = int(std::ceil(reach / 8.0)) + 1;

    openvdb::Coord llo(std::numeric_limits<int>::max()), lhi(std::numeric_limits<int>::min());
    bool anySeed = false;
    for (std::size_t i = 0; i < seeds.size(); ++i)
        if (hasSeed[i]) {
            llo.minComponent(seeds[i].lo);
            lhi.maxComponent(seeds[i].hi);
            anySeed = true;
        }
    if (anySeed) {
        // Leaf coordinates of the candidate region.
        const openvdb::Coord L0((llo.x() >> 3) - R, (llo.y() >> 3) - R, (llo.z() >> 3) - R);
        const openvdb::Coord L1((lhi.x() >> 3) + R, (lhi.y() >> 3) + R, (lhi.z() >> 3) + R);
        const std::int64_t nx = L1.x() - L0.x() + 1, ny = L1.y() - L0.y() + 1, nz = L1.z() - L0.z() + 1;
        const std::int64_t cells = nx * ny * nz;
        if (cells > (std::int64_t(1) << 36))
            throw std::invalid_argument("the band's leaf bounding box has " + std::to_string(cells) +
                                        " leaves: voxel size too small for this model");
        std::vector<std::uint64_t> bits(std::size_t((cells + 63) / 64), 0);
        const double r2 = reach * reach;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, seeds.size(), 16), [&](const auto& r) {
            for (std::size_t s = r.begin(); s < r.end(); ++s) {
                if (!hasSeed[s]) continue;
                const Seed& sd = seeds[s];
                // Per-axis gap between leaf box [8l, 8l+7] and the seed box, squared.
                auto gap = [](int l, int lo, int hi) {
                    const int a = 8 * l, b = 8 * l + 7;
                    const int g = lo > b ? lo - b : (a > hi ? a - hi : 0);
                    return double(g) * double(g);
                };
                const int rr = int(std::ceil(reach));
                for (int lx = (sd.lo.x() - rr) >> 3; lx <= (sd.hi.x() + rr) >> 3; ++lx) {
                    const double gx = gap(lx, sd.lo.x(), sd.hi.x());
                    if (gx > r2) continue;
                    for (int ly = (sd.lo.y() - rr) >> 3; ly <= (sd.hi.y() + rr) >> 3; ++ly) {
                        const double gy = gx + gap(ly, sd.lo.y(), sd.hi.y());
                        if (gy > r2) continue;
                        for (int lz = (sd.lo.z() - rr) >> 3; lz <= (sd.hi.z() + rr) >> 3; ++lz) {
                            if (gy + gap(lz, sd.lo.z(), sd.hi.z()) > r2) continue;
                            const std::int64_t idx = (std::int64_t(lx - L0.x()) * ny + (ly - L0.y())) * nz + (lz - L0.z());
                            const std::uint64_t bit = std::uint64_t(1) << (idx & 63);
                            std::uint64_t& w = bits[std::size_t(idx >> 6)];
                            if (!(__atomic_load_n(&w, __ATOMIC_RELAXED) & bit))
                                __atomic_fetch_or(&w, bit, __ATOMIC_RELAXED);
                        }
                    }
                }
            }
        });
        // Allocate the marked leaves that are new and lie on the requested side (a leaf outside the
        // thin band does not meet the surface, so its flood-filled tile sign holds for all of it).
        openvdb::tree::ValueAccessor<FloatTree> acc(tree);
        for (std::size_t w = 0; w < bits.size(); ++w) {
            std::uint64_t word = bits[w];
            while (word) {
                const int b = __builtin_ctzll(word);
                word &= word - 1;
                const std::int64_t idx = std::int64_t(w) * 64 + b;
                const int lz = int(idx % nz), ly = int((idx / nz) % ny), lx = int(idx / (nz * ny));
                const openvdb::Coord o(8 * (lx + L0.x()), 8 * (ly + L0.y()), 8 * (lz + L0.z()));
                if (acc.probeConstLeaf(o)) continue;
                const float v = acc.getValue(o.offsetBy(4));
                if (!onSide(v, side)) continue;
                acc.touchLeaf(o);
                ++layout.leavesAdded;
            }
        }
    }

    // Unknowns: every voxel not in the thin band on the requested side starts "far".
    std::vector<FloatLeaf*> all;
    tree.getNodes(all);
    std::vector<LeafMask> update(all.size());
    tbb::parallel_for(std::size_t(0), all.size(), [&](std::size_t i) {
        FloatLeaf& leaf = *all[i];
        float* buf = leaf.buffer().data();
        const LeafMask& frozen = leaf.getValueMask();
        LeafMask m;
        for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
            if (frozen.isOn(n)) continue;
            buf[n] = std::copysign(kFarValue, buf[n]);
            if (onSide(buf[n], side)) m.setOn(n);
        }
        update[i] = m;
    });
    for (std::size_t i = 0; i < all.size(); ++i)
        if (!update[i].isOff()) {
            layout.leaves.push_back(all[i]);
            layout.update.push_back(update[i]);
        }
    return layout;
}

void pruneBand(openvdb::FloatGrid& grid, float cut, Side side)
{
    std::vector<FloatLeaf*> all;
    grid.tree().getNodes(all);
    tbb::parallel_for(std::size_t(0), all.size(), [&](std::size_t i) {
        FloatLeaf& leaf = *all[i];
        float* buf = leaf.buffer().data();
        for (openvdb::Index n = 0; n < FloatLeaf::SIZE; ++n) {
            if (leaf.isValueOn(n)) { // exact initial band: may reach one voxel past the cut
                if (std::fabs(buf[n]) > cut) leaf.setValueOff(n);
                continue;
            }
            if (onSide(buf[n], side) && std::fabs(buf[n]) <= cut) leaf.setValueOn(n);
            else buf[n] = std::copysign(cut, buf[n]);
        }
    });
    openvdb::tools::changeLevelSetBackground(grid.tree(), cut); // inactive values -> ±cut by sign
    openvdb::tools::pruneLevelSet(grid.tree());
}

double estimateBandVoxels(const Surface& surface, double voxel, double band, Side side)
{
    double area = 0;
    for (std::size_t f = 0; f < surface.numFaces(); ++f) area += surface.faceArea(f);
    const double b = band + 6.0 * voxel;
    // Outside, the band's volume is at most that of a sphere of the same area grown by b (Steiner:
    // A b + 4 pi R b^2 + 4/3 pi b^3), and at most the bounding box grown by b: a band deeper than the
    // body grows with its cube, not with the area. Inside, at most the enclosed volume.
    Vec3 lo, hi;
    surface.bounds(lo, hi);
    const Vec3 L = hi - lo;
    const double R = std::sqrt(area / (4.0 * M_PI));
    const double out = std::min(area * b + 4.0 * M_PI * R * b * b + 4.0 / 3.0 * M_PI * b * b * b,
                                (L.x() + 2 * b) * (L.y() + 2 * b) * (L.z() + 2 * b));
    const double in = std::min(area * b, std::fabs(surface.signedVolume()) + area * 6.0 * voxel);
    const double v = side == Side::Out ? out : side == Side::In ? in : out + in;
    return v / (voxel * voxel * voxel);
}

} // namespace eiko::field
