// eikomesh — the field stage: thin exact band, Euclidean band extension, our sparse fast sweeping
// (SparseFastSweeping.h, Zhao 2005), trilinear sampling of φ and ∇φ (Wang & Murgie 2006 §3 step 2),
// and .vdb output.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "field/DistanceField.h"
#include "field/FieldGrid.h"
#include "field/NarrowBand.h"
#include "field/SparseFastSweeping.h"

#include "common/Error.h"
#include "common/Log.h"

#include <openvdb/io/File.h>
#include <openvdb/tools/ValueTransformer.h>

#include <tbb/task_arena.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace eiko {

Side parseSide(const std::string& s)
{
    if (s == "in") return Side::In;
    if (s == "out") return Side::Out;
    if (s == "both") return Side::Both;
    throw std::invalid_argument("side must be in, out or both (got '" + s + "')");
}

const char* sideName(Side s)
{
    switch (s) {
    case Side::In: return "in";
    case Side::Out: return "out";
    default: return "both";
    }
}

struct DistanceField::Impl {
    openvdb::FloatGrid::Ptr grid; ///< φ/h, identity transform (index = (world − origin) / h)
    double h = 0, band = 0;
    Vec3 origin = Vec3::Zero();
    Side side = Side::Both;
    FieldStats stats;
};

DistanceField::DistanceField() = default;
DistanceField::~DistanceField() = default;

double DistanceField::voxelSize() const { return impl ? impl->h : 0.0; }
double DistanceField::band() const { return impl ? impl->band : 0.0; }
Side DistanceField::side() const { return impl ? impl->side : Side::Both; }
Vec3 DistanceField::latticeOrigin() const { return impl ? impl->origin : Vec3::Zero(); }
const FieldStats& DistanceField::stats() const
{
    static const FieldStats none;
    return impl ? impl->stats : none;
}

namespace {

using ConstAcc = openvdb::tree::ValueAccessor<const openvdb::FloatTree, false>;

/// Trilinear φ (world units) and optionally the trilinearly interpolated central-difference
/// gradient at world point p. False when a stencil voxel is inactive or p is off the index range.
bool sample(const DistanceField::Impl& I, const Vec3& p, double& phi, Vec3* grad)
{
    const Vec3 x = (p - I.origin) / I.h;
    if (!x.allFinite() || x.cwiseAbs().maxCoeff() > double(1 << 29)) return false;
    const int i0 = int(std::floor(x.x())), j0 = int(std::floor(x.y())), k0 = int(std::floor(x.z()));
    const double fx = x.x() - i0, fy = x.y() - j0, fz = x.z() - k0;
    ConstAcc acc(I.grid->tree());
    if (!grad) {
        double c[2][2][2];
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                for (int d = 0; d < 2; ++d) {
                    float v;
                    if (!acc.probeValue(openvdb::Coord(i0 + a, j0 + b, k0 + d), v)) return false;
                    c[a][b][d] = v;
                }
        const double c00 = c[0][0][0] + fz * (c[0][0][1] - c[0][0][0]);
        const double c01 = c[0][1][0] + fz * (c[0][1][1] - c[0][1][0]);
        const double c10 = c[1][0][0] + fz * (c[1][0][1] - c[1][0][0]);
        const double c11 = c[1][1][0] + fz * (c[1][1][1] - c[1][1][0]);
        const double c0 = c00 + fy * (c01 - c00), c1 = c10 + fy * (c11 - c10);
        phi = (c0 + fx * (c1 - c0)) * I.h;
        return true;
    }
    // 4×4×4 block around the cell (offset −1); the 8 block corners are not needed.
    double v[4][4][4];
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b)
            for (int d = 0; d < 4; ++d) {
                const int edges = (a == 0 || a == 3) + (b == 0 || b == 3) + (d == 0 || d == 3);
                if (edges > 1) continue;
                float val;
                if (!acc.probeValue(openvdb::Coord(i0 - 1 + a, j0 - 1 + b, k0 - 1 + d), val)) return false;
                v[a][b][d] = val;
            }
    const double w[2][3] = {{1 - fx, 1 - fy, 1 - fz}, {fx, fy, fz}};
    double ph = 0;
    Vec3 g = Vec3::Zero();
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            for (int d = 0; d < 2; ++d) {
                const double wt = w[a][0] * w[b][1] * w[d][2];
                const int A = a + 1, B = b + 1, D = d + 1;
                ph += wt * v[A][B][D];
                g += wt * 0.5 * Vec3(v[A + 1][B][D] - v[A - 1][B][D], v[A][B + 1][D] - v[A][B - 1][D],
                                     v[A][B][D + 1] - v[A][B][D - 1]);
            }
    phi = ph * I.h;
    *grad = g; // voxel-unit φ over voxel-unit x: the world gradient is the same number
    return true;
}

[[noreturn]] void throwOutside(const Vec3& p, const DistanceField::Impl* I)
{
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "point (%.6g, %.6g, %.6g) is outside the distance field's band (|phi| <= %.6g, side %s)",
                  p.x(), p.y(), p.z(), I ? I->band : 0.0, I ? sideName(I->side) : "none");
    throw OutsideBand(buf);
}

} // namespace

double DistanceField::phi(const Vec3& p) const
{
    double ph;
    if (!impl || !sample(*impl, p, ph, nullptr)) throwOutside(p, impl.get());
    return ph;
}

Vec3 DistanceField::gradient(const Vec3& p) const
{
    double ph;
    Vec3 g;
    if (!impl || !sample(*impl, p, ph, &g)) throwOutside(p, impl.get());
    return g;
}

bool DistanceField::trySample(const Vec3& p, double& phi, Vec3& grad) const
{
    return impl && sample(*impl, p, phi, &grad);
}

void DistanceField::forEachActiveVoxel(const std::function<void(int, int, int, double)>& f) const
{
    if (!impl) return;
    for (auto it = impl->grid->tree().cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        if (it.isVoxelValue()) f(c.x(), c.y(), c.z(), double(*it) * impl->h);
    }
}

void DistanceField::writeVdb(const std::string& path) const
{
    if (!impl) throw std::runtime_error("writeVdb: empty distance field");
    field::initOpenVdb();
    openvdb::FloatGrid::Ptr out = impl->grid->deepCopy();
    const float h = float(impl->h);
    openvdb::tools::foreach(out->beginValueAll(), [h](const openvdb::FloatGrid::ValueAllIter& it) {
        it.setValue(*it * h);
    });
    out->tree().root().setBackground(float(impl->stats.cutoff) * h, /*updateChildNodes=*/false);
    openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(impl->h);
    xform->postTranslate(openvdb::Vec3d(impl->origin.x(), impl->origin.y(), impl->origin.z()));
    out->setTransform(xform);
    out->setGridClass(openvdb::GRID_LEVEL_SET);
    out->setName("phi");
    out->insertMeta("eikomesh_band", openvdb::DoubleMetadata(impl->band));
    out->insertMeta("eikomesh_side", openvdb::StringMetadata(sideName(impl->side)));
    out->insertMeta("eikomesh_sweeps", openvdb::Int32Metadata(impl->stats.sweeps));
    const std::string tmp = path + ".tmp" + std::to_string(::getpid());
    try {
        openvdb::io::File file(tmp);
        file.write(openvdb::GridCPtrVec{out});
        file.close();
        std::filesystem::rename(tmp, path);
    } catch (const std::exception& e) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw std::runtime_error("cannot write " + path + ": " + e.what());
    }
}

double usefulBandDepth(const Surface& surface, Side side, double T)
{
    if (side != Side::In || surface.points.empty()) return T;
    Vec3 lo, hi;
    surface.bounds(lo, hi);
    return std::min(T, 0.5 * (hi - lo).minCoeff());
}

double estimateActiveVoxels(const Surface& surface, const FieldOptions& o)
{
    if (!(o.voxel > 0) || !(o.band > 0)) return 0;
    return field::estimateBandVoxels(surface, o.voxel, o.band, o.side);
}

DistanceField computeDistanceField(const Surface& surface, const FieldOptions& o)
{
    if (!(o.voxel > 0.0) || !std::isfinite(o.voxel))
        throw std::invalid_argument("voxel size must be a positive number");
    if (!(o.band > 0.0) || !std::isfinite(o.band)) throw std::invalid_argument("band must be a positive number");
    if (!(o.tolerance > 0.0)) throw std::invalid_argument("tolerance must be > 0");
    if (o.maxIterations < 1) throw std::invalid_argument("maxIterations must be >= 1");
    if (surface.faces.empty()) throw std::invalid_argument("the surface has no faces");
    {
        // Refused before allocating: OpenVDB's voxelizer cannot unwind from running out of memory (a tree
        // destructor throws again and the process aborts), and the kernel kills it first without a limit.
        // ~5 B a voxel at rest, ~12 B while the band is built and solved (measured).
        const double voxels = estimateActiveVoxels(surface, o);
        std::ostringstream what;
        what << (surface.source.empty() ? std::string() : surface.source + ": ") << "distance field: voxel " << o.voxel
             << " (--voxel) with a band of " << o.band << ", about " << voxels << " active voxels while solving,";
        requireMemory(voxels * 12.0, what.str(), "use a larger voxel or a thinner band (fewer, thinner layers)");
    }
    field::initOpenVdb();

    auto impl = std::make_shared<DistanceField::Impl>();
    impl->h = o.voxel;
    impl->origin = field::latticeOrigin(surface, o.voxel);
    impl->band = o.band;
    impl->side = o.side;
    FieldStats& st = impl->stats;
    const float cut = float(o.band / o.voxel + kBandMarginVoxels);
    st.cutoff = cut;

    tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
    arena.execute([&] {
        Stopwatch sw;
        float exW, inW;
        field::exactBandWidths(o, exW, inW);
        impl->grid = field::initialBand(surface, o.voxel, exW, inW, impl->origin);
        st.initSeconds = sw.seconds();
        sw.reset();
        field::BandLayout layout = field::extendBand(*impl->grid, cut, o.side);
        st.sweptLeaves = impl->grid->tree().leafCount();
        st.extendSeconds = sw.seconds();
        sw.reset();
        {
            field::SparseFastSweeper<openvdb::FloatTree> sweeper(impl->grid->tree(), std::move(layout.leaves),
                                                               std::move(layout.update));
            const field::SweepStats ss = sweeper.run(float(o.tolerance), o.maxIterations);
            st.sweeps = ss.sweeps;
            st.iterations = ss.iterations;
            st.lastChange = ss.lastChange;
            st.voxelUpdates = ss.voxelUpdates;
        }
        field::pruneBand(*impl->grid, cut, o.side);
        st.solveSeconds = sw.seconds();
    });
    if (st.lastChange > o.tolerance)
        logWarning("distance field: sweeping stopped after " + std::to_string(st.iterations) +
                   " cycles with max change " + std::to_string(st.lastChange) + " voxels > tolerance");
    st.activeVoxels = impl->grid->activeVoxelCount();
    if (st.activeVoxels == 0)
        throw MeshingError("distance field: no voxel near the surface '" + surface.source + "' (voxel " +
                           std::to_string(o.voxel) + " too large for a model of diagonal " +
                           std::to_string(surface.diagonal()) + "?)");
    st.leafNodes = impl->grid->tree().leafCount();
    st.memoryBytes = impl->grid->memUsage();
    DistanceField f;
    f.impl = impl;
    return f;
}

namespace field {
openvdb::FloatGrid::ConstPtr gridOf(const DistanceField& f) { return f.impl ? f.impl->grid : nullptr; }
} // namespace field

} // namespace eiko
