// eikomesh benchmark — dense versus sparse distance fields (issue #3). One process; for each case
// and resolution it runs
//   (a) dense Zhao fast sweeping over the bounding box (skipped, with the reason, when too big),
//   (b) our sparse TBB fast sweeping, 1 and 2 threads,
//   (c) openvdb::tools::dilateSdf on the same initial band to the same width (OpenVDB's peer),
//   (d) openvdb::tools::meshToLevelSet with the wide band directly (exact, the reference),
// and prints a table (and --csv FILE) of time, transient peak memory (VmHWM reset through
// /proc/self/clear_refs), memory at rest, active voxels, bytes per active voxel, Godunov updates
// per second, error against the exact distance (analytic for sphere and torus, (d) for models)
// and coverage of the requested band. Plot with benchmarks/plot_field.py.
//
//   field_dense_vs_sparse [--quick] [--csv out.csv] [--band 20] [--sizes 128,256,512,1024]
//                         [--dense-max-gib 1] [--exact-max-n 512] [--no-2048]
//                         [--models bunny00.off,fandisk.off] [--others-max-n 512]
//                         [--case sphere] [--only-ours]
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "field/DenseFastSweeping.h"
#include "field/DistanceField.h"
#include "field/FieldGrid.h"
#include "field/NarrowBand.h"
#include "io/SurfaceIO.h"

#include "common/Log.h"

#include "../tests/field/Shapes.h"

#include <openvdb/tools/FastSweeping.h>
#include <openvdb/tools/MeshToVolume.h>

#include <tbb/task_arena.h>

#include <malloc.h>
#include <sys/resource.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace eiko;

namespace {
void noteAlloc(std::size_t n);
extern std::atomic<std::int64_t> gLive;
} // namespace

void* operator new(std::size_t n)
{
    void* p = std::malloc(n ? n : 1);
    if (!p) throw std::bad_alloc();
    noteAlloc(malloc_usable_size(p));
    return p;
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept
{
    void* p = std::malloc(n ? n : 1);
    if (p) noteAlloc(malloc_usable_size(p));
    return p;
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a)
{
    void* p = nullptr;
    if (posix_memalign(&p, std::max(sizeof(void*), std::size_t(a)), n ? n : 1)) throw std::bad_alloc();
    noteAlloc(malloc_usable_size(p));
    return p;
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
void operator delete(void* p) noexcept
{
    if (!p) return;
    gLive.fetch_sub(std::int64_t(malloc_usable_size(p)), std::memory_order_relaxed);
    std::free(p);
}
void operator delete[](void* p) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t) noexcept { operator delete(p); }
void operator delete(void* p, std::align_val_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::align_val_t) noexcept { operator delete(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { operator delete(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { operator delete(p); }

namespace {

std::size_t readStatusKb(const char* key)
{
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind(key, 0) == 0) return std::size_t(std::stoull(line.substr(std::strlen(key)))) * 1024;
    return 0;
}

// Transient peak per method by tracking heap allocations (operator new/delete below): glibc keeps
// freed pages resident, so VmHWM after a clear_refs reset under-reports once memory was reused.
std::atomic<std::int64_t> gLive{0}, gPeak{0};
void noteAlloc(std::size_t n)
{
    const std::int64_t now = gLive.fetch_add(std::int64_t(n), std::memory_order_relaxed) + std::int64_t(n);
    std::int64_t p = gPeak.load(std::memory_order_relaxed);
    while (now > p && !gPeak.compare_exchange_weak(p, now, std::memory_order_relaxed)) {}
}
double gCpu0 = 0;
double cpuNow()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
/// Starts a peak (and CPU time) measurement: returns the live heap bytes now.
std::size_t resetPeak()
{
    gCpu0 = cpuNow();
    const std::int64_t live = gLive.load();
    gPeak.store(live);
    return std::size_t(live);
}
/// Peak live heap bytes since resetPeak, above the live bytes then.
double cpuSince() { return cpuNow() - gCpu0; }
std::size_t peakSince(std::size_t base)
{
    const std::int64_t p = gPeak.load();
    return p > std::int64_t(base) ? std::size_t(p - std::int64_t(base)) : 0;
}

struct Row {
    std::string model, method;
    int N = 0, threads = 0;
    double voxel = 0, bandVox = 0;
    double seconds = 0, totalSeconds = 0; ///< seconds: extend+solve (dense: solve); total incl. init
    double cpuSeconds = 0;                ///< process CPU time of the whole method (the machine is shared)
    std::size_t active = 0, restBytes = 0, peakBytes = 0;
    double updatesPerSec = 0, maxErr = NAN, meanErr = NAN, coverage = NAN;
    int iterations = 0;
    std::string note;
};

struct Case {
    std::string name;
    Surface surface;
    std::function<double(const Vec3&)> exact; ///< analytic signed distance, or empty
};

using Grid = openvdb::FloatGrid;

/// Error (voxels) of a voxel-unit grid against the exact distance over its active voxels on the
/// solved side (|exact| ≤ cut).
void gridError(const Grid& g, double h, const std::function<double(const openvdb::Coord&)>& exactVox, Row& r)
{
    double mx = 0, sum = 0;
    std::size_t n = 0;
    for (auto it = g.tree().cbeginValueOn(); it; ++it) {
        if (!it.isVoxelValue()) continue;
        const double e = exactVox(it.getCoord());
        if (std::isnan(e)) continue;
        const double d = std::fabs(double(*it) - e);
        mx = std::max(mx, d);
        sum += d;
        ++n;
    }
    (void)h;
    r.maxErr = mx;
    r.meanErr = n ? sum / double(n) : NAN;
}

/// Fraction of sample points (index space) whose 8 trilinear stencil voxels are active.
double coverage(const Grid& g, const std::vector<openvdb::Vec3d>& pts)
{
    if (pts.empty()) return NAN;
    openvdb::tree::ValueAccessor<const openvdb::FloatTree, false> acc(g.tree());
    std::size_t in = 0;
    for (const auto& p : pts) {
        const openvdb::Coord c(int(std::floor(p.x())), int(std::floor(p.y())), int(std::floor(p.z())));
        bool ok = true;
        for (int a = 0; a < 2 && ok; ++a)
            for (int b = 0; b < 2 && ok; ++b)
                for (int d = 0; d < 2 && ok; ++d) ok = acc.isValueOn(c.offsetBy(a, b, d));
        in += ok;
    }
    return double(in) / double(pts.size());
}

std::string fmtBytes(double b)
{
    char s[32];
    if (b >= 1024.0 * 1024 * 1024) std::snprintf(s, sizeof s, "%.2f GiB", b / (1024.0 * 1024 * 1024));
    else std::snprintf(s, sizeof s, "%.1f MiB", b / (1024.0 * 1024));
    return s;
}

void printRow(const Row& r)
{
    std::printf("%-10s %5d %-14s %2d %8.2f %8.2f %7.2f %11zu %10s %10s %6.2f %8.1f %7.3f %7.3f %7.4f %3d %s\n", r.model.c_str(), r.N,
                r.method.c_str(), r.threads, r.seconds, r.totalSeconds, r.cpuSeconds, r.active, fmtBytes(double(r.restBytes)).c_str(),
                fmtBytes(double(r.peakBytes)).c_str(), r.active ? double(r.restBytes) / double(r.active) : 0.0,
                r.updatesPerSec / 1e6, r.maxErr, r.meanErr, r.coverage, r.iterations, r.note.c_str());
    std::fflush(stdout);
}

std::vector<int> parseInts(const std::string& s)
{
    std::vector<int> v;
    std::stringstream ss(s);
    std::string t;
    while (std::getline(ss, t, ',')) v.push_back(std::stoi(t));
    return v;
}
std::vector<std::string> parseList(const std::string& s)
{
    std::vector<std::string> v;
    std::stringstream ss(s);
    std::string t;
    while (std::getline(ss, t, ','))
        if (!t.empty()) v.push_back(t);
    return v;
}

} // namespace

int main(int argc, char** argv)
{
    bool quick = false, big = true, onlyOurs = false;
    std::string onlyCase;
    std::string csvPath = "field_dense_vs_sparse.csv";
    double bandVox = 20, denseMaxGiB = 1.0;
    int exactMaxN = 512, othersMaxN = 512;
    std::vector<int> sizes = {128, 256, 512, 1024};
    std::vector<std::string> models = {"bunny00.off", "fandisk.off"};
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto next = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
        if (a == "--quick") quick = true;
        else if (a == "--csv") csvPath = next();
        else if (a == "--band") bandVox = std::stod(next());
        else if (a == "--sizes") sizes = parseInts(next());
        else if (a == "--dense-max-gib") denseMaxGiB = std::stod(next());
        else if (a == "--no-2048") big = false;
        else if (a == "--exact-max-n") exactMaxN = std::stoi(next());
        else if (a == "--others-max-n") othersMaxN = std::stoi(next());
        else if (a == "--only-ours") onlyOurs = true; // time-limited runs: ours on 2 threads only
        else if (a == "--case") onlyCase = next();
        else if (a == "--models") models = parseList(next());
        else {
            std::fprintf(stderr, "usage: %s [--quick] [--csv FILE] [--band VOXELS] [--sizes 128,256,...] "
                                 "[--dense-max-gib G] [--exact-max-n N] [--no-2048] [--models a.off,b.stl]\n", argv[0]);
            return 2;
        }
    }
    if (quick) {
        if (sizes.size() == 4 && sizes[3] == 1024) sizes = {64, 128};
        big = false;
        models = {"fandisk.off"};
        bandVox = 12;
    }
    setQuiet(true);
    field::initOpenVdb();

    // Machine.
    {
        std::ifstream cpu("/proc/cpuinfo");
        std::string line, model;
        while (std::getline(cpu, line))
            if (line.rfind("model name", 0) == 0) { model = line.substr(line.find(':') + 2); break; }
        std::ifstream mem("/proc/meminfo");
        std::string key;
        double kb = 0;
        mem >> key >> kb;
        std::printf("# machine: %s, %d hardware threads, %.1f GiB RAM; OpenVDB %s\n", model.c_str(),
                    tbb::this_task_arena::max_concurrency(), kb / 1048576.0, OPENVDB_LIBRARY_VERSION_STRING);
    }

    std::vector<Case> cases;
    {
        Case s{"sphere", test::icosphere(1.0, quick ? 5 : 7), [](const Vec3& p) { return p.norm() - 1.0; }};
        cases.push_back(std::move(s));
        const int nu = quick ? 256 : 768, nv = quick ? 96 : 384;
        Case t{"torus", test::torus(1.0, 0.4, nu, nv), [](const Vec3& p) { return test::torusDistance(p, 1.0, 0.4); }};
        cases.push_back(std::move(t));
        for (const auto& m : models) {
            const std::string path = std::string(EIKO_SHARED_DATA) + "/" + m;
            if (!std::filesystem::exists(path)) {
                std::printf("# skipping model %s: not found (../shared/data is absent)\n", path.c_str());
                continue;
            }
            Case c{std::filesystem::path(m).stem().string(), readSurface(path), {}};
            cases.push_back(std::move(c));
        }
    }
    for (const auto& c : cases)
        std::printf("# case %s: %zu faces\n", c.name.c_str(), c.surface.numFaces());
    std::printf("# band: %.0f voxels outside (side out) + %.0f margin; tolerance 1e-4 voxel; dense skipped above %.1f GiB\n",
                bandVox, kBandMarginVoxels, denseMaxGiB);
    std::printf("%-10s %5s %-14s %2s %8s %8s %7s %11s %10s %10s %6s %8s %7s %7s %7s %3s %s\n", "model", "N", "method", "th",
                "solve_s", "total_s", "cpu_s", "active", "at_rest", "peak", "B/vox", "Mupd/s", "maxErr", "meanErr", "cover", "it",
                "note");

    std::vector<Row> rows;
    auto runCase = [&](const Case& c, int N, double W, bool onlyOurs) {
        Vec3 lo, hi;
        c.surface.bounds(lo, hi);
        const double h = (hi - lo).maxCoeff() / N;
        // Index space as the field stage has it: (world − lattice origin) / h (field/NarrowBand.h).
        const Vec3 org = field::latticeOrigin(c.surface, h);
        FieldOptions o;
        o.voxel = h;
        o.band = W * h;
        o.side = Side::Out;
        const float cut = float(W + kBandMarginVoxels);
        std::vector<openvdb::Vec3d> samples; // index-space points at distance ≤ W outside
        std::function<double(const openvdb::Coord&)> exactVox;
        Grid::Ptr reference;

        auto base = [&](const std::string& method, int threads) {
            Row r;
            r.model = c.name;
            r.N = N;
            r.method = method;
            r.threads = threads;
            r.voxel = h;
            r.bandVox = W;
            return r;
        };
        // (d) exact wide band (also the reference for models).
        auto runExact = [&]() {
            Row r = base("meshToLevelSet", 2);
            std::vector<openvdb::Vec3s> pts;
            for (const auto& p : c.surface.points) {
                const Vec3 q = (p - org) / h;
                pts.emplace_back(float(q.x()), float(q.y()), float(q.z()));
            }
            std::vector<openvdb::Vec4I> polys;
            for (const auto& f : c.surface.faces)
                polys.emplace_back(f[0], f[1], f[2], f[3] >= 0 ? openvdb::Index32(f[3]) : openvdb::util::INVALID_IDX);
            openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec4I> mesh(pts, polys);
            auto xf = openvdb::math::Transform::createLinearTransform(1.0);
            const std::size_t b0 = resetPeak();
            Stopwatch sw;
            tbb::task_arena arena(2);
            arena.execute([&] { reference = openvdb::tools::meshToVolume<Grid>(mesh, *xf, cut, 3.0f); });
            r.seconds = r.totalSeconds = sw.seconds();
            r.peakBytes = peakSince(b0);
            r.cpuSeconds = cpuSince();
            r.active = reference->activeVoxelCount();
            r.restBytes = reference->memUsage();
            r.iterations = 0;
            return r;
        };
        Row exactRow;
        bool haveExactRow = false;
        if (!c.exact) {
            exactRow = runExact();
            haveExactRow = true;
            auto ref = reference;
            exactVox = [ref](const openvdb::Coord& ijk) {
                float v;
                openvdb::tree::ValueAccessor<const openvdb::FloatTree, false> acc(ref->tree());
                return acc.probeValue(ijk, v) ? double(v) : NAN;
            };
        } else {
            exactVox = [&c, h, org](const openvdb::Coord& ijk) { return c.exact(org + Vec3(ijk.x(), ijk.y(), ijk.z()) * h) / h; };
        }
        // Samples for coverage: points at distance (0, W] outside.
        {
            std::mt19937 rng(11);
            std::uniform_real_distribution<double> U(0, 1);
            const Vec3 blo = (lo - org) / h - Vec3::Constant(W + 2), bhi = (hi - org) / h + Vec3::Constant(W + 2);
            int tries = 0;
            while (samples.size() < 20000 && tries < 4000000) {
                ++tries;
                const openvdb::Vec3d p(blo.x() + U(rng) * (bhi.x() - blo.x()), blo.y() + U(rng) * (bhi.y() - blo.y()),
                                       blo.z() + U(rng) * (bhi.z() - blo.z()));
                const double d = exactVox(openvdb::Coord(int(std::lround(p.x())), int(std::lround(p.y())), int(std::lround(p.z()))));
                // Models: the reference is a band itself: use only points safely inside it.
                if (!std::isnan(d) && d > 0.0 && d <= W) {
                    if (!c.exact) {
                        // Exact distance at the point by trilinear of the reference.
                        samples.push_back(p);
                    } else {
                        const double e = c.exact(org + Vec3(p.x(), p.y(), p.z()) * h) / h;
                        if (e > 0 && e <= W) samples.push_back(p);
                    }
                }
            }
        }

        // (b) ours, 2 then 1 threads.
        DistanceField ours2;
        for (int th : {2, 1}) {
            if (onlyOurs && th == 1) continue;
            Row r = base("sparse(ours)", th);
            o.threads = th;
            const std::size_t b0 = resetPeak();
            DistanceField f = computeDistanceField(c.surface, o);
            r.peakBytes = peakSince(b0);
            r.cpuSeconds = cpuSince();
            const FieldStats& s = f.stats();
            r.seconds = s.extendSeconds + s.solveSeconds;
            r.totalSeconds = s.initSeconds + r.seconds;
            r.active = s.activeVoxels;
            r.restBytes = s.memoryBytes;
            r.updatesPerSec = double(s.voxelUpdates) / std::max(1e-9, s.solveSeconds);
            r.iterations = s.iterations;
            r.note = std::to_string(s.sweeps) + " sweeps";
            const auto g = field::gridOf(f);
            gridError(*g, h, exactVox, r);
            r.coverage = coverage(*g, samples);
            printRow(r);
            rows.push_back(r);
            if (th == 2) ours2 = f;
        }
        if (onlyOurs) return;
        if (N < 512) { // Equal work with dilateSdf's default: one cycle of 8 sweeps.
            Row r = base("sparse 1 cycle", 2);
            FieldOptions o1 = o;
            o1.threads = 2;
            o1.maxIterations = 1;
            const std::size_t b0 = resetPeak();
            DistanceField f = computeDistanceField(c.surface, o1);
            r.peakBytes = peakSince(b0);
            r.cpuSeconds = cpuSince();
            const FieldStats& s = f.stats();
            r.seconds = s.extendSeconds + s.solveSeconds;
            r.totalSeconds = s.initSeconds + r.seconds;
            r.active = s.activeVoxels;
            r.restBytes = s.memoryBytes;
            r.updatesPerSec = double(s.voxelUpdates) / std::max(1e-9, s.solveSeconds);
            r.iterations = s.iterations;
            r.note = "maxIterations 1 (not converged)";
            gridError(*field::gridOf(f), h, exactVox, r);
            r.coverage = coverage(*field::gridOf(f), samples);
            printRow(r);
            rows.push_back(r);
        }

        // (c) dilateSdf on the same initial band, same width; 2 threads.
        {
            float exW, inW;
            field::exactBandWidths(o, exW, inW);
            Grid::Ptr init = field::initialBand(c.surface, h, exW, inW, org);
            Row r = base("dilateSdf", 2);
            const std::size_t b0 = resetPeak();
            Stopwatch sw;
            Grid::Ptr out;
            tbb::task_arena arena(2);
            arena.execute([&] {
                out = openvdb::tools::dilateSdf(*init, int(cut - 3.0f), openvdb::tools::NN_FACE, 1,
                                                openvdb::tools::FastSweepingDomain::SWEEP_GREATER_THAN_ISOVALUE);
            });
            r.seconds = sw.seconds();
            r.peakBytes = peakSince(b0);
            r.cpuSeconds = cpuSince();
            r.active = out->activeVoxelCount();
            r.restBytes = out->memUsage();
            r.updatesPerSec = 8.0 * double(r.active) / std::max(1e-9, r.seconds);
            r.iterations = 1;
            gridError(*out, h, exactVox, r);
            // Ours (converged) on exactly dilateSdf's voxels, for a like-for-like error.
            {
                const auto g = field::gridOf(ours2);
                openvdb::tree::ValueAccessor<const openvdb::FloatTree, false> acc(g->tree());
                double mx = 0, sum = 0;
                std::size_t n = 0;
                for (auto it = out->tree().cbeginValueOn(); it; ++it) {
                    float v;
                    if (!it.isVoxelValue() || !acc.probeValue(it.getCoord(), v)) continue;
                    const double e = exactVox(it.getCoord());
                    if (std::isnan(e)) continue;
                    mx = std::max(mx, std::fabs(v - e));
                    sum += std::fabs(v - e);
                    ++n;
                }
                char buf[160];
                std::snprintf(buf, sizeof buf, "NN_FACE, 1 iteration; ours on these voxels: max %.3f mean %.3f", mx,
                              n ? sum / double(n) : NAN);
                r.note = buf;
            }
            r.coverage = coverage(*out, samples);
            printRow(r);
            rows.push_back(r);
        }
        ours2 = DistanceField();
        // (d)
        if (!haveExactRow && N > exactMaxN) {
            Row r = base("meshToLevelSet", 2);
            r.note = "skipped: N > --exact-max-n (time budget)";
            printRow(r);
            rows.push_back(r);
        } else if (!haveExactRow) {
            exactRow = runExact();
            gridError(*reference, h, exactVox, exactRow);
        } else {
            exactRow.maxErr = exactRow.meanErr = 0;
        }
        if (reference) {
            exactRow.coverage = coverage(*reference, samples);
            reference.reset();
            printRow(exactRow);
            rows.push_back(exactRow);
        }

        // (a) dense.
        {
            Row r = base("dense", 1);
            const double need = denseBytesEstimate(c.surface, o);
            if (need > denseMaxGiB * 1073741824.0) {
                r.note = "skipped: needs " + fmtBytes(need) + " > --dense-max-gib";
                r.restBytes = std::size_t(need);
            } else {
                const std::size_t b0 = resetPeak();
                DenseField d = computeDenseDistanceField(c.surface, o);
                r.peakBytes = peakSince(b0);
            r.cpuSeconds = cpuSince();
                r.seconds = d.solveSeconds;
                r.totalSeconds = d.initSeconds + d.solveSeconds;
                r.restBytes = d.bytes;
                r.active = std::size_t(d.dims[0]) * d.dims[1] * d.dims[2];
                r.updatesPerSec = double(d.voxelUpdates) / std::max(1e-9, d.solveSeconds);
                r.iterations = d.iterations;
                // Error over the voxels the sparse band holds (|φ| ≤ cut).
                double mx = 0, sum = 0;
                std::size_t n = 0;
                for (int i = d.origin[0]; i < d.origin[0] + d.dims[0]; ++i)
                    for (int j = d.origin[1]; j < d.origin[1] + d.dims[1]; ++j)
                        for (int k = d.origin[2]; k < d.origin[2] + d.dims[2]; ++k) {
                            const float v = d.at(i, j, k);
                            if (v < -3.0f || v > cut) continue;
                            const double e = exactVox(openvdb::Coord(i, j, k));
                            if (std::isnan(e)) continue;
                            mx = std::max(mx, std::fabs(v - e));
                            sum += std::fabs(v - e);
                            ++n;
                        }
                r.maxErr = mx;
                r.meanErr = n ? sum / double(n) : NAN;
                r.coverage = 1.0;
                r.note = std::to_string(d.sweeps) + " sweeps";
            }
            printRow(r);
            rows.push_back(r);
        }
    };

    auto writeCsv = [&]() {
        std::ofstream csv(csvPath);
        csv << "model,N,method,threads,voxel,band_voxels,solve_seconds,total_seconds,cpu_seconds,active_voxels,rest_bytes,"
               "peak_bytes,bytes_per_voxel,updates_per_second,max_err_voxels,mean_err_voxels,coverage,iterations,note\n";
        for (const Row& r : rows)
            csv << r.model << ',' << r.N << ',' << r.method << ',' << r.threads << ',' << r.voxel << ',' << r.bandVox
                << ',' << r.seconds << ',' << r.totalSeconds << ',' << r.cpuSeconds << ',' << r.active << ','
                << r.restBytes << ',' << r.peakBytes << ',' << (r.active ? double(r.restBytes) / double(r.active) : 0.0)
                << ',' << r.updatesPerSec << ',' << r.maxErr << ',' << r.meanErr << ',' << r.coverage << ','
                << r.iterations << ",\"" << r.note << "\"\n";
    };
    for (const Case& c : cases)
        for (int N : sizes)
            if ((onlyCase.empty() || c.name == onlyCase) && (c.name == "sphere" || N <= othersMaxN)) {
                runCase(c, N, bandVox, onlyOurs);
                writeCsv();
            }
    if (big) {
        runCase(cases[0], 2048, 16, true);
        writeCsv();
    }

    // Ratios from this run.
    std::printf("\n# ratios (same run)\n");
    std::printf("%-10s %5s %12s %12s %12s %12s %10s %10s %10s %10s\n", "model", "N", "upd/s:dil", "band/s:dil",
                "1cyc/s:dil", "2t/1t", "dense/sp", "peak/rest", "B/vox", "cov(dil)");
    for (const Row& r : rows) {
        if (r.method != "sparse(ours)" || r.threads != 2) continue;
        const Row *one = nullptr, *dil = nullptr, *den = nullptr, *cyc = nullptr;
        for (const Row& q : rows)
            if (q.model == r.model && q.N == r.N) {
                if (q.method == "sparse(ours)" && q.threads == 1) one = &q;
                if (q.method == "dilateSdf") dil = &q;
                if (q.method == "dense") den = &q;
                if (q.method == "sparse 1 cycle") cyc = &q;
            }
        auto bandRate = [](const Row* q) { return q ? double(q->active) / q->seconds : NAN; };
        std::printf("%-10s %5d %12.2f %12.2f %12.2f %12.2f %10.1f %10.2f %10.2f %10.4f\n", r.model.c_str(), r.N,
                    dil ? r.updatesPerSec / dil->updatesPerSec : NAN, dil ? bandRate(&r) / bandRate(dil) : NAN,
                    dil && cyc ? bandRate(cyc) / bandRate(dil) : NAN, one ? one->seconds / r.seconds : NAN,
                    den ? double(den->restBytes) / double(r.restBytes) : NAN, double(r.peakBytes) / double(r.restBytes),
                    double(r.restBytes) / double(r.active), dil ? dil->coverage : NAN);
    }
    std::printf("# upd/s:dil  Godunov updates per second, ours (2 threads) / dilateSdf (2 threads; 8 sweeps x its voxels)\n"
                "# band/s:dil band voxels per second of extend+solve, ours converged to 1e-4 / dilateSdf (1 iteration)\n"
                "# 1cyc/s:dil the same with ours stopped after one cycle (equal work)\n"
                "# dense/sp   dense array bytes / sparse grid bytes at rest; peak/rest: our transient heap peak / at-rest grid\n");

    std::printf("# wrote %s\n", csvPath.c_str());
    return 0;
}
