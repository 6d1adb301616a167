// eikomesh — running TetGen (see TetgenRun.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/TetgenRun.h"

#include "common/Error.h"
#include "common/Keys.h"
#include "surface/Predicates.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <unordered_map>

#include <poll.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

namespace eiko {

std::string tetgenReason(int code)
{
    switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error";
    case 3: return "the core surface (layer top + un-layered patches) intersects itself";
    case 4: return "a very small input feature size was detected (faces closer than TetGen's tolerance)";
    case 5: return "two nearly coincident input facets";
    case 10: return "an input error (degenerate or duplicated facets)";
    default: return "TetGen error code " + std::to_string(code);
    }
}

std::string tetgenReason(const TetOutput& run)
{
    if (run.stalled) {
        std::ostringstream m;
        m << "stopped after " << run.seconds << " s: its refinement made no progress for " << tetgenStallSeconds()
          << " s of CPU time or more (a cycle in TetGen's point location; see --tetgen-time-limit)";
        return m.str();
    }
    if (run.timedOut) {
        std::ostringstream m;
        m << "killed at its time limit (--tetgen-time-limit) after " << run.seconds << " s";
        return m.str();
    }
    if (run.status < 0)
        return "crashed, signal " + std::to_string(-run.status) + (run.message.empty() ? "" : ": " + run.message);
    return tetgenReason(run.status);
}

namespace {
/// The circumcentre of tet p minus p[3] (solving 2 (p_i - p_3) . x = |p_i - p_3|^2); false when flat.
bool circumcentreOffset(const Vec3 (&p)[4], Vec3& x)
{
    Eigen::Matrix3d m;
    Eigen::Vector3d rhs;
    for (int i = 0; i < 3; ++i) {
        const Vec3 e = p[i] - p[3];
        m.row(i) = e.transpose();
        rhs[i] = 0.5 * e.squaredNorm();
    }
    const Eigen::PartialPivLU<Eigen::Matrix3d> lu(m);
    if (!(std::abs(lu.determinant()) > 1e-300)) return false;
    x = lu.solve(rhs);
    return x.allFinite();
}
Vec3 toVec(const REAL* a) { return Vec3(a[0], a[1], a[2]); }
/// failsQuality on p; `centre` (optional) receives the circumcentre, and stays NaN for a flat tet.
bool failsQualityAt(const Vec3 (&p)[4], double radiusEdge, double minDihedralDeg, Vec3* centre)
{
    double shortest = std::numeric_limits<double>::max();
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j) shortest = std::min(shortest, (p[i] - p[j]).norm());
    Vec3 offset;
    if (centre) centre->setConstant(std::numeric_limits<double>::quiet_NaN());
    if (!circumcentreOffset(p, offset)) return true;
    if (centre) *centre = p[3] + offset;
    if (shortest <= 0) return true;
    if (radiusEdge > 0 && offset.norm() > radiusEdge * shortest) return true;
    if (minDihedralDeg <= 0) return false;
    // Unit normals of the faces opposite each corner, pointing away from it; the dihedral angle at the
    // edge shared by faces i and j is pi minus the angle between their normals.
    Vec3 n[4];
    for (int i = 0; i < 4; ++i) {
        const Vec3& u = p[(i + 1) % 4];
        const Vec3 nn = (p[(i + 2) % 4] - u).cross(p[(i + 3) % 4] - u);
        const double len = nn.norm();
        if (!(len > 0)) return true;
        n[i] = (nn.dot(p[i] - u) > 0 ? -nn : nn) / len;
    }
    const double cosMin = std::cos(minDihedralDeg * M_PI / 180.0);
    for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
            if (-n[i].dot(n[j]) > cosMin) return true;
    return false;
}
} // namespace

bool failsQuality(const REAL* a, const REAL* b, const REAL* c, const REAL* d, double radiusEdge, double minDihedralDeg)
{
    const Vec3 p[4] = {toVec(a), toVec(b), toVec(c), toVec(d)};
    return failsQualityAt(p, radiusEdge, minDihedralDeg, nullptr);
}

std::string unreachableQuality() { return "q1" + std::string(300, '0') + "/0"; }

QualitySwitch takeQualitySwitch(const std::string& switches)
{
    QualitySwitch q{switches, 2.0, 0.0, false}; // TetGen 1.5's defaults for a bare -q
    const std::size_t at = switches.find('q');
    if (at == std::string::npos) return q;
    auto number = [&](std::size_t& i, double& value) {
        const std::size_t from = i;
        while (i < switches.size() && (std::isdigit(static_cast<unsigned char>(switches[i])) || switches[i] == '.' ||
                                       ((switches[i] == 'e' || switches[i] == 'E') && i > from) ||
                                       ((switches[i] == '-' || switches[i] == '+') && i > from &&
                                        (switches[i - 1] == 'e' || switches[i - 1] == 'E'))))
            ++i;
        if (i > from) value = std::strtod(switches.substr(from, i - from).c_str(), nullptr);
    };
    std::size_t end = at + 1;
    number(end, q.radiusEdge);
    if (end < switches.size() && switches[end] == '/') number(++end, q.minDihedral);
    q.present = true;
    // A ratio TetGen cannot reach and no angle: its own test never splits, the callback decides. TetGen 1.5.0
    // goes on to its own test when the callback declines (checktet4split), so the ratio must be out of reach
    // of caps too: 10^6 was not, a cap of flange.stl (scaled, from outside) had 10^14 and was split at a
    // circumcentre 10^11 away. TetGen reads digits only here, no exponent.
    q.switches = switches.substr(0, at) + unreachableQuality() + switches.substr(end);
    return q;
}

namespace {

struct ArrayHash { // FNV-1a over the coordinates' bits: TetGen's points are exact copies of ours
    std::size_t operator()(const std::array<REAL, 3>& p) const
    {
        std::uint64_t h = 1469598103934665603ull;
        for (REAL x : p) {
            std::uint64_t u;
            std::memcpy(&u, &x, sizeof u);
            h = (h ^ u) * 1099511628211ull;
        }
        return static_cast<std::size_t>(h);
    }
};

/// What the tetunsuitable callback needs: the PLC's points by coordinates and, per point, the facets it
/// is a vertex of (CSR). One TetGen run per thread at a time (the children are forked).
struct QualityContext {
    std::unordered_map<std::array<REAL, 3>, std::int32_t, ArrayHash> plcPoint;
    std::vector<std::int32_t> facetStart{0}, facetOf;
    double radiusEdge = 0, minDihedral = 0;
    /// Tets found bad so far, and the most that are split: see tetUnsuitable.
    mutable long bad = 0;
    long maxBad = 0;
    /// The input points' box, grown by a hundredth of its diagonal: the domain lies inside it.
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::max()), hi = -lo;

    explicit QualityContext(const tetgenio& in)
    {
        for (int i = 0; i < in.numberofpoints; ++i) {
            lo = lo.cwiseMin(toVec(in.pointlist + 3 * i));
            hi = hi.cwiseMax(toVec(in.pointlist + 3 * i));
        }
        const Vec3 margin = Vec3::Constant(0.01 * (hi - lo).norm());
        lo -= margin, hi += margin;
        std::vector<std::pair<std::int32_t, std::int32_t>> incidence; // (point, facet)
        for (int f = 0; f < in.numberoffacets; ++f)
            for (int g = 0; g < in.facetlist[f].numberofpolygons; ++g) {
                const tetgenio::polygon& pl = in.facetlist[f].polygonlist[g];
                for (int k = 0; k < pl.numberofvertices; ++k) {
                    const REAL* p = in.pointlist + 3 * (pl.vertexlist[k] - in.firstnumber);
                    const auto id = static_cast<std::int32_t>(plcPoint.size());
                    incidence.emplace_back(plcPoint.emplace(std::array<REAL, 3>{p[0], p[1], p[2]}, id).first->second, f);
                }
            }
        std::sort(incidence.begin(), incidence.end());
        incidence.erase(std::unique(incidence.begin(), incidence.end()), incidence.end());
        facetStart.assign(plcPoint.size() + 1, 0);
        for (const auto& [v, f] : incidence) ++facetStart[v + 1];
        for (std::size_t v = 0; v < plcPoint.size(); ++v) facetStart[v + 1] += facetStart[v];
        facetOf.reserve(incidence.size());
        for (const auto& [v, f] : incidence) facetOf.push_back(f);
    }
    std::int32_t id(const REAL* p) const
    {
        auto it = plcPoint.find({p[0], p[1], p[2]});
        return it == plcPoint.end() ? -1 : it->second;
    }
    /// Whether PLC points a, b, c are corners of one facet (a face on a kept facet, under -Y).
    bool onOneFacet(std::int32_t a, std::int32_t b, std::int32_t c) const
    {
        auto has = [&](std::int32_t v, std::int32_t f) {
            return std::binary_search(facetOf.begin() + facetStart[v], facetOf.begin() + facetStart[v + 1], f);
        };
        for (std::int32_t i = facetStart[a]; i < facetStart[a + 1]; ++i)
            if (has(b, facetOf[i]) && has(c, facetOf[i])) return true;
        return false;
    }
};
thread_local const QualityContext* tQuality = nullptr;

/// The child's watchdog over TetGen's refinement (see setTetgenStallSeconds in TetgenRun.h): tetUnsuitable
/// counts its calls, many a second while TetGen refines; a SIGPROF every quarter second of the child's CPU
/// time looks at the count. Once the refinement has begun (a first call), a count that stays still for
/// max(the stall limit, the CPU time up to its last change) ends the child: TetGen is walking a cycle.
/// The second bound leaves room for the phases after the refinement (sliver optimisation, output), which
/// make no calls (homer.off twice subdivided, 158 k triangles, one run: 15.0 s of CPU time until the last
/// call, 0.5 s after it).
std::atomic<long> gCallbackCalls{0};
constexpr long kTicksPerSecond = 4;
constexpr int kStalledExit = 86; ///< the child's exit status when its watchdog stopped it
long gTicks = 0, gSeenCalls = 0, gBusyTicks = 0, gMaxIdleTicks = 0, gStallTicks = 20 * kTicksPerSecond;
/// EIKO_TETGEN_STALL_AFTER=N (for the tests): the callback spins for good at its N-th call, as TetGen
/// does when its walk cycles.
long gSpinAfter = 0;
static_assert(std::atomic<long>::is_always_lock_free, "read in a signal handler");

void onCpuTick(int)
{
    ++gTicks;
    const long calls = gCallbackCalls.load(std::memory_order_relaxed);
    if (calls != gSeenCalls) {
        gSeenCalls = calls, gBusyTicks = gTicks;
        return;
    }
    if (calls == 0) return; // not refining yet
    const long idle = gTicks - gBusyTicks;
    gMaxIdleTicks = std::max(gMaxIdleTicks, idle);
    if (idle > std::max(gStallTicks, gBusyTicks)) ::_exit(kStalledExit);
}

/// Starts (on) or stops the watchdog in the child.
void cpuWatchdog(bool on)
{
    if (on) {
        gCallbackCalls = 0, gTicks = gSeenCalls = gBusyTicks = gMaxIdleTicks = 0;
        const char* spin = std::getenv("EIKO_TETGEN_STALL_AFTER");
        gSpinAfter = spin ? std::atol(spin) : 0;
        struct sigaction sa {};
        sa.sa_handler = onCpuTick;
        sigemptyset(&sa.sa_mask);
        sa.sa_flags = SA_RESTART;
        ::sigaction(SIGPROF, &sa, nullptr);
    }
    const long us = on ? 1000000 / kTicksPerSecond : 0;
    const itimerval it{{0, us}, {0, us}};
    ::setitimer(ITIMER_PROF, &it, nullptr);
}

/// -q's test, except for a tet with a face on a kept facet or all four corners on the PLC (see startTetgen
/// in TetgenRun.h).
bool tetUnsuitable(REAL* a, REAL* b, REAL* c, REAL* d, REAL*, REAL)
{
    if (gCallbackCalls.fetch_add(1, std::memory_order_relaxed) + 1 == gSpinAfter)
        for (volatile long spin = 0;; ++spin) {
        }
    const QualityContext& q = *tQuality;
    const Vec3 corner[4] = {toVec(a), toVec(b), toVec(c), toVec(d)};
    Vec3 centre;
    if (!failsQualityAt(corner, q.radiusEdge, q.minDihedral, &centre)) return false;
    // A bound on the refinement, which need not terminate near small input angles and can crawl: a NACA 0011
    // wing meshed from inside (49,660 triangles, the core a thin wedge at its trailing edge) found 80-150 bad
    // tets a second, about 10 ms each against bunny00's 10,218 in under 10 s, and was not done in 10 minutes.
    // Past as many bad tets as half the input points (at least 20,000: the public models find at most 10,218,
    // and at most 1.1 per input point, couplingdown's 2,194 of 1,996) none is split any more, and the core's
    // own sliver removal takes the rest (core/Slivers.h): the wing in 6.6 minutes, checkMesh "Mesh OK".
    if (++q.bad > q.maxBad) return false;
    // A tet whose circumcentre lies outside the domain's box (a cap: four nearly coplanar corners) cannot be
    // split there, and TetGen 1.5 must first locate that point, by a walk meant for convex meshes: flange.stl
    // scaled 0.84 x 0.92 x 0.38 from outside put one 1e11 away from a 0.1-sized body, and the walk cycled
    // through the same 1,410 tets for 15 minutes (under -m, locating it in the background mesh aborted:
    // scoutpoint, `ori4 != 0`). Declined like the others, for the sliver removal.
    if (!centre.allFinite() || (centre.array() < q.lo.array()).any() || (centre.array() > q.hi.array()).any())
        return false;
    const REAL* p[4] = {a, b, c, d};
    std::int32_t id[4];
    int onPlc = 0;
    for (int i = 0; i < 4; ++i) onPlc += (id[i] = q.id(p[i])) >= 0;
    if (onPlc < 3) return true;
    if (onPlc == 4) return false; // spans between kept faces: its circumcentre encroaches upon one
    for (int skip = 0; skip < 4; ++skip) {
        std::int32_t t[3];
        int k = 0;
        for (int i = 0; i < 4; ++i)
            if (i != skip) t[k++] = id[i];
        if (t[0] >= 0 && t[1] >= 0 && t[2] >= 0 && q.onOneFacet(t[0], t[1], t[2])) return false;
    }
    return true;
}

void copyOut(const tetgenio& o, TetOutput& r)
{
    r.points.assign(o.pointlist, o.pointlist + 3 * static_cast<std::size_t>(o.numberofpoints));
    if (o.tetrahedronlist)
        r.tets.assign(o.tetrahedronlist, o.tetrahedronlist + 4 * static_cast<std::size_t>(o.numberoftetrahedra));
    if (o.neighborlist)
        r.neighbors.assign(o.neighborlist, o.neighborlist + 4 * static_cast<std::size_t>(o.numberoftetrahedra));
    if (o.trifacelist) r.trifaces.assign(o.trifacelist, o.trifacelist + 3 * static_cast<std::size_t>(o.numberoftrifaces));
    r.numAttributes = o.numberoftetrahedronattributes;
    if (o.tetrahedronattributelist && r.numAttributes > 0)
        r.attributes.assign(o.tetrahedronattributelist,
                            o.tetrahedronattributelist + static_cast<std::size_t>(o.numberoftetrahedra) * r.numAttributes);
}

template <class T> bool writeAll(int fd, const T* data, std::size_t n)
{
    const char* p = reinterpret_cast<const char*>(data);
    std::size_t left = n * sizeof(T);
    while (left) {
        const ssize_t w = ::write(fd, p, left);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) return false;
        p += w, left -= static_cast<std::size_t>(w);
    }
    return true;
}
template <class T> bool readAll(int fd, T* data, std::size_t n)
{
    char* p = reinterpret_cast<char*>(data);
    std::size_t left = n * sizeof(T);
    while (left) {
        const ssize_t r = ::read(fd, p, left);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return false;
        p += r, left -= static_cast<std::size_t>(r);
    }
    return true;
}

/// tetrahedralize(switches, in, out), with a background mesh for -m when `bg` is given: the
/// Delaunay tetrahedralization of bg's points (TetGen without -p), carrying bg's sizes as its
/// pointmtrlist. TetGen then locates every point of the mesh in it (the PLC points are vertices of
/// it, so they get their own size exactly) and interpolates linearly inside its tetrahedra, for the
/// input points and for every Steiner point it inserts (tetgen.cxx: interpolatemeshsize(),
/// insertpoint() with assignmeshsize). Throws int like TetGen.
void tetrahedralizeWith(std::string& switches, tetgenio& in, tetgenio& out, const BackgroundPoints* bg, bool& bounded)
{
    bounded = false;
    const char* own = std::getenv("EIKO_TETGEN_Q");
    QualitySwitch qs = takeQualitySwitch(switches);
    std::unique_ptr<QualityContext> context;
    if (qs.present && !(own && std::string(own) == "tetgen")) {
        context = std::make_unique<QualityContext>(in);
        context->radiusEdge = qs.radiusEdge;
        context->minDihedral = qs.minDihedral;
        context->maxBad = std::max<long>(20000, in.numberofpoints / 2);
        switches = qs.switches;
        in.tetunsuitable = tetUnsuitable;
        tQuality = context.get();
    }
    struct Reset {
        tetgenio& in;
        ~Reset() { in.tetunsuitable = nullptr, tQuality = nullptr; }
    } reset{in};
    if (!bg) {
        tetrahedralize(&switches[0], &in, &out);
        bounded = context && context->bad > context->maxBad;
        return;
    }
    const std::size_t n = bg->points.size();
    tetgenio bgMesh;
    {
        tetgenio bgIn; // freed before the main run
        bgIn.firstnumber = 0;
        bgIn.numberofpoints = static_cast<int>(n);
        bgIn.pointlist = new REAL[3 * n];
        for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) bgIn.pointlist[3 * i + k] = bg->points[i][k];
        char delaunay[] = "Q";
        tetrahedralize(delaunay, &bgIn, &bgMesh);
    }
    if (bgMesh.numberofpoints != static_cast<int>(n) || bgMesh.numberoftetrahedra <= 0) throw 2;
    // Only the tets are needed; hull faces would become subfaces of the background mesh.
    delete[] bgMesh.trifacelist;
    bgMesh.trifacelist = nullptr;
    delete[] bgMesh.trifacemarkerlist;
    bgMesh.trifacemarkerlist = nullptr;
    bgMesh.numberoftrifaces = 0;
    bgMesh.numberofpointmtrs = 1;
    bgMesh.pointmtrlist = new REAL[n];
    for (std::size_t i = 0; i < n; ++i) bgMesh.pointmtrlist[i] = bg->size[i];
    tetrahedralize(&switches[0], &in, &out, nullptr, &bgMesh);
    bounded = context && context->bad > context->maxBad;
}

} // namespace

namespace {
double gTimeLimit = 0;
}

void setTetgenTimeLimit(double seconds) { gTimeLimit = seconds; }

void setTetgenStallSeconds(double seconds)
{
    gStallTicks = std::max(1L, std::lround(std::min(1e9, seconds) * kTicksPerSecond));
}
double tetgenStallSeconds() { return double(gStallTicks) / kTicksPerSecond; }

std::chrono::steady_clock::duration tetgenTimeLimit(std::size_t numPoints)
{
    if (gTimeLimit < 0) return std::chrono::steady_clock::duration::max();
    // At most ~30 years: a larger limit would overflow the clock's duration.
    const double s = std::min(1e9, gTimeLimit > 0 ? gTimeLimit : std::max(600.0, 1e-3 * static_cast<double>(numPoints)));
    return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

TetgenJob startTetgen(const std::string& switches, tetgenio& in, const BackgroundPoints* bg)
{
    if (const char* dir = std::getenv("EIKO_TETGEN_DUMP"); dir && *dir) {
        // TetGen's save_* fopen() without checking: a directory that is not there would crash it.
        std::error_code ec;
        if (!std::filesystem::is_directory(dir, ec) || ::access(dir, W_OK) != 0) {
            static bool warned = false;
            if (!warned) std::cerr << "eikomesh: EIKO_TETGEN_DUMP=" << dir << " is not a writable directory: nothing saved" << std::endl;
            warned = true;
        } else {
            static int run = 0;
            std::string base = std::string(dir) + "/run" + std::to_string(run++);
            in.save_nodes(&base[0]);
            in.save_poly(&base[0]);
            std::cerr << "eikomesh: TetGen input -" << switches << " saved as " << base << ".poly" << std::endl;
        }
    }
    TetgenJob job;
    std::string sw = switches;
    // The child's stderr goes to a file of its own (unlinked): an assertion TetGen aborts on becomes the
    // run's `message` rather than a line on the user's terminal.
    job.errFd = [] {
        FILE* f = std::tmpfile();
        if (!f) return -1;
        const int fd = ::dup(::fileno(f));
        std::fclose(f);
        return fd;
    }();
    int fds[2];
    std::cout.flush();
    std::fflush(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::pipe(fds) == 0 ? ::fork() : -1;
    if (pid < 0) {
        if (job.errFd >= 0) ::close(job.errFd), job.errFd = -1;
        tetgenio out;
        try {
            tetrahedralizeWith(sw, in, out, bg, job.done.qualityBounded);
            copyOut(out, job.done);
        } catch (int code) {
            job.done.status = code > 0 ? code : 2;
        }
        job.done.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
        return job;
    }
    if (pid == 0) { // child: never returns
#ifdef __linux__
        // A parent killed (a timeout, ^C) must not leave its TetGen children running for minutes.
        ::prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (::getppid() != parent) ::_exit(1);
#endif
        ::close(fds[0]);
        const int userErr = ::dup(STDERR_FILENO); // for EIKO_TETGEN_WATCHDOG's figures
        if (job.errFd >= 0) ::dup2(job.errFd, STDERR_FILENO);
        // TetGen's assertions abort the child, which the parent expects and retries: no core file of the
        // child's memory (hundreds of MB) left in the user's directory where core dumps are on.
        const rlimit noCore{0, 0};
        ::setrlimit(RLIMIT_CORE, &noCore);
        std::setvbuf(stdout, nullptr, _IOLBF, 0); // TetGen's -V report survives an abort
        TetOutput r;
        std::int64_t head[7] = {0, 0, 0, 0, 0, 0, 0};
        tetgenio out;
        const bool watched = gTimeLimit >= 0;
        if (watched) cpuWatchdog(true);
        try {
            tetrahedralizeWith(sw, in, out, bg, r.qualityBounded);
            if (watched) cpuWatchdog(false);
            copyOut(out, r);
        } catch (int code) {
            head[0] = code > 0 ? code : 2;
        } catch (...) {
            head[0] = 1;
        }
        if (watched) cpuWatchdog(false);
        if (const char* stats = std::getenv("EIKO_TETGEN_WATCHDOG"); stats && *stats)
            ::dprintf(userErr, "eikomesh: TetGen watchdog: %.2f s CPU, refinement calls until %.2f s, longest pause %.2f s, tail %.2f s\n",
                         double(gTicks) / kTicksPerSecond, double(gBusyTicks) / kTicksPerSecond,
                         double(gMaxIdleTicks) / kTicksPerSecond, double(gTicks - gBusyTicks) / kTicksPerSecond);
        head[1] = static_cast<std::int64_t>(r.points.size());
        head[2] = static_cast<std::int64_t>(r.tets.size());
        head[3] = static_cast<std::int64_t>(r.trifaces.size());
        head[4] = r.numAttributes;
        head[5] = static_cast<std::int64_t>(r.neighbors.size());
        head[6] = r.qualityBounded;
        bool ok = writeAll(fds[1], head, 7) && writeAll(fds[1], r.neighbors.data(), r.neighbors.size()) && writeAll(fds[1], r.points.data(), r.points.size()) &&
                  writeAll(fds[1], r.tets.data(), r.tets.size()) && writeAll(fds[1], r.trifaces.data(), r.trifaces.size()) &&
                  writeAll(fds[1], r.attributes.data(), r.attributes.size());
        std::fflush(nullptr);
        ::_exit(ok ? 0 : 1);
    }
    ::close(fds[1]);
    job.pid = pid;
    job.fd = fds[0];
    if (const auto limit = tetgenTimeLimit(static_cast<std::size_t>(std::max(0, in.numberofpoints)));
        limit != std::chrono::steady_clock::duration::max())
        job.deadline = job.start + limit;
    return job;
}

TetOutput finishTetgen(TetgenJob& job)
{
    TetOutput r;
    if (job.pid < 0) {
        r = std::move(job.done);
        r.bind();
        return r;
    }
    // The child writes only at its end: wait for that or the deadline.
    for (;;) {
        const auto now = std::chrono::steady_clock::now();
        if (now >= job.deadline) {
            ::kill(job.pid, SIGKILL);
            job.killed = true;
            break;
        }
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(job.deadline - now).count();
        pollfd p{job.fd, POLLIN, 0};
        const int n = ::poll(&p, 1, static_cast<int>(std::min<long long>(left + 1, 1 << 30)));
        if (n > 0) break;
        if (n < 0 && errno != EINTR) break;
    }
    std::int64_t head[7];
    bool ok = !job.killed && readAll(job.fd, head, 7);
    if (ok) {
        r.status = static_cast<int>(head[0]);
        r.qualityBounded = head[6] != 0;
        r.points.resize(static_cast<std::size_t>(head[1]));
        r.tets.resize(static_cast<std::size_t>(head[2]));
        r.trifaces.resize(static_cast<std::size_t>(head[3]));
        r.numAttributes = static_cast<int>(head[4]);
        r.attributes.resize(r.tets.size() / 4 * static_cast<std::size_t>(std::max(0, r.numAttributes)));
        r.neighbors.resize(static_cast<std::size_t>(head[5]));
        ok = readAll(job.fd, r.neighbors.data(), r.neighbors.size()) && readAll(job.fd, r.points.data(), r.points.size()) && readAll(job.fd, r.tets.data(), r.tets.size()) &&
             readAll(job.fd, r.trifaces.data(), r.trifaces.size()) &&
             readAll(job.fd, r.attributes.data(), r.attributes.size());
    }
    ::close(job.fd);
    int wstatus = 0;
    while (::waitpid(job.pid, &wstatus, 0) < 0 && errno == EINTR) {
    }
    job.pid = -1;
    std::string message;
    if (job.errFd >= 0) {
        // The last line the child wrote there, without the program's name and TetGen's build path.
        char buf[1024];
        const off_t end = ::lseek(job.errFd, 0, SEEK_END);
        const off_t from = std::max<off_t>(0, end - off_t(sizeof buf));
        const ssize_t n = end > 0 ? ::pread(job.errFd, buf, std::size_t(end - from), from) : 0;
        if (n > 0) {
            std::string text(buf, std::size_t(n));
            while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
            message = text.substr(text.find_last_of('\n') == std::string::npos ? 0 : text.find_last_of('\n') + 1);
            if (const auto at = message.find("tetgen.cxx:"); at != std::string::npos) message = message.substr(at);
        }
        ::close(job.errFd);
        job.errFd = -1;
    }
    const bool stalled = !ok && WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == kStalledExit;
    if (WIFSIGNALED(wstatus) || job.killed || stalled) {
        r = TetOutput{};
        r.status = job.killed || stalled ? -SIGKILL : -WTERMSIG(wstatus);
        r.timedOut = job.killed || stalled;
        r.stalled = stalled;
    } else if (!ok) {
        r = TetOutput{};
        r.status = 2;
    }
    r.message = std::move(message);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
    r.bind();
    return r;
}

TetgenPool::TetgenPool(int tasks, int jobs, std::string switches, std::function<bool(int, tetgenio&)> prepare)
    : done_(tasks), isDone_(tasks, 0), jobs_(std::max(1, jobs)), switches_(std::move(switches)), prepare_(std::move(prepare))
{
    launch();
}

TetgenPool::~TetgenPool()
{
    for (Slot& sl : slots_) finishTetgen(sl.job);
}

void TetgenPool::launch()
{
    while (static_cast<int>(slots_.size()) < jobs_ && next_ < static_cast<int>(done_.size())) {
        const int p = next_++;
        tetgenio in;
        if (!prepare_(p, in)) {
            isDone_[p] = 1; // nothing to mesh: an empty output
            continue;
        }
        slots_.push_back({p, startTetgen(switches_, in)}); // the child has its copy: `in` can go
    }
}

TetOutput TetgenPool::take(int task)
{
    while (!isDone_[task]) {
        // The slot whose child is done (it writes only at the end).
        std::size_t k = 0;
        std::vector<pollfd> fds(slots_.size());
        bool inProcess = false;
        for (std::size_t i = 0; i < slots_.size() && !inProcess; ++i) {
            if (slots_[i].job.pid < 0) k = i, inProcess = true; // ran in process
            fds[i] = {slots_[i].job.fd, POLLIN, 0};
        }
        if (!inProcess) {
            // The first child to finish, or to reach its deadline (finishTetgen kills it).
            auto first = std::chrono::steady_clock::time_point::max();
            for (std::size_t i = 0; i < slots_.size(); ++i)
                if (slots_[i].job.deadline < first) first = slots_[i].job.deadline, k = i;
            int wait = -1;
            if (first != std::chrono::steady_clock::time_point::max())
                wait = static_cast<int>(std::clamp<long long>(
                    std::chrono::duration_cast<std::chrono::milliseconds>(first - std::chrono::steady_clock::now()).count() + 1,
                    0, 1 << 30));
            int n;
            while ((n = ::poll(fds.data(), fds.size(), wait)) < 0 && errno == EINTR) {
            }
            for (std::size_t i = 0; i < fds.size() && n > 0; ++i)
                if (fds[i].revents) {
                    k = i;
                    break;
                }
        }
        Slot sl = std::move(slots_[k]);
        slots_.erase(slots_.begin() + static_cast<std::ptrdiff_t>(k));
        done_[sl.task] = finishTetgen(sl.job);
        isDone_[sl.task] = 1;
        launch();
    }
    TetOutput r = std::move(done_[task]);
    r.bind();
    return r;
}

TetOutput runTetgen(const std::string& switches, tetgenio& in, const BackgroundPoints* bg)
{
    TetgenJob job = startTetgen(switches, in, bg);
    return finishTetgen(job);
}

namespace {
/// A reproducible offset in [-eps, eps] for coordinate k of p (splitmix64 of its bit patterns).
double jitterOf(const REAL* p, int k, double eps)
{
    std::uint64_t h = 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(k + 1);
    for (int i = 0; i < 3; ++i) {
        std::uint64_t bits;
        std::memcpy(&bits, p + i, sizeof bits);
        h ^= bits + 0x9E3779B97F4A7C15ull + (h << 6) + (h >> 2);
        h ^= h >> 30, h *= 0xBF58476D1CE4E5B9ull, h ^= h >> 27, h *= 0x94D049BB133111EBull, h ^= h >> 31;
    }
    return eps * (static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0);
}

void jitter(REAL* xyz, std::size_t n, double eps)
{
    for (std::size_t i = 0; i < n; ++i) {
        REAL* p = xyz + 3 * i;
        const REAL o[3] = {p[0], p[1], p[2]};
        for (int k = 0; k < 3; ++k) p[k] = o[k] + jitterOf(o, k, eps);
    }
}

/// Exact orientation sign of tetrahedron v (Shewchuk's orient3d): the check below compares signs, so
/// a floating determinant rounding to the wrong side near flat tetrahedra would let a flipped one through.
int orientation(const REAL* xyz, const int* v)
{
    auto at = [xyz](int i) { return Vec3(xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]); };
    return orient3d(at(v[0]), at(v[1]), at(v[2]), at(v[3]));
}
} // namespace

TetOutput runTetgenJittered(const std::string& switches, tetgenio& in, const BackgroundPoints* bg, double eps,
                            int keep)
{
    const std::vector<REAL> original(in.pointlist, in.pointlist + 3 * static_cast<std::size_t>(in.numberofpoints));
    jitter(in.pointlist, static_cast<std::size_t>(in.numberofpoints), eps);
    const std::vector<REAL> jittered(in.pointlist, in.pointlist + original.size());
    BackgroundPoints moved;
    if (bg) {
        moved = *bg;
        static_assert(sizeof(Vec3) == 3 * sizeof(REAL), "the points are read as one array of coordinates");
        if (!moved.points.empty()) jitter(moved.points[0].data(), moved.points.size(), eps);
    }
    TetOutput out = runTetgen(switches, in, bg ? &moved : nullptr);
    std::copy(original.begin(), original.end(), in.pointlist);
    if (out.status != 0) return out;
    out.bind();
    auto refuse = [&out] {
        out = TetOutput();
        out.status = 2;
        return std::move(out);
    };
    const std::size_t kept = 3 * static_cast<std::size_t>(std::max(keep, 0));
    if (kept > out.points.size() || kept > original.size()) return refuse();
    for (std::size_t i = 0; i < kept; ++i)
        if (out.points[i] != jittered[i]) return refuse();
    std::vector<std::int8_t> sign(out.numberoftetrahedra);
    for (int t = 0; t < out.numberoftetrahedra; ++t)
        sign[t] = static_cast<std::int8_t>(orientation(out.pointlist, out.tetrahedronlist + 4 * t));
    std::copy_n(original.begin(), kept, out.points.begin());
    for (int t = 0; t < out.numberoftetrahedra; ++t)
        if (sign[t] == 0 || orientation(out.pointlist, out.tetrahedronlist + 4 * t) != sign[t]) return refuse();
    return out;
}

std::vector<std::int8_t> fluidSide(const TetOutput& out, const std::vector<Tri>& tris, int numPlcPoints,
                                   const std::string& where)
{
    std::unordered_map<TriKey, int, TriKeyHash> plcFace; // -> index into tris
    plcFace.reserve(tris.size());
    for (std::size_t f = 0; f < tris.size(); ++f) plcFace.emplace(triKey(tris[f][0], tris[f][1], tris[f][2]), static_cast<int>(f));
    auto tetPoint = [&](int v) { return Vec3(out.pointlist[3 * v], out.pointlist[3 * v + 1], out.pointlist[3 * v + 2]); };
    auto plcFaceOf = [&](const int* v, int opposite) -> int {
        int a[3], k = 0;
        for (int i = 0; i < 4; ++i)
            if (i != opposite) a[k++] = v[i];
        if (a[0] >= numPlcPoints || a[1] >= numPlcPoints || a[2] >= numPlcPoints) return -1;
        auto it = plcFace.find(triKey(a[0], a[1], a[2]));
        return it == plcFace.end() ? -1 : it->second;
    };
    if (!out.neighborlist) throw MeshingError("core fill: TetGen returned no tet neighbours");
    std::vector<std::int8_t> side(out.numberoftetrahedra, 0);
    std::vector<int> stack;
    for (int t = 0; t < out.numberoftetrahedra; ++t) {
        const int* v = out.tetrahedronlist + 4 * t;
        for (int i = 0; i < 4; ++i) {
            const int f = plcFaceOf(v, i);
            if (f < 0) continue;
            const Vec3 a = tetPoint(tris[f][0]);
            const Vec3 nrm = (tetPoint(tris[f][1]) - a).cross(tetPoint(tris[f][2]) - a);
            const bool fluid = (tetPoint(v[i]) - a).dot(nrm) < 0;
            if (fluid && side[t] == 0) stack.push_back(t);
            if (fluid) side[t] = 1;
            else if (side[t] == 0) side[t] = -1;
        }
    }
    while (!stack.empty()) {
        const int t = stack.back();
        stack.pop_back();
        const int* v = out.tetrahedronlist + 4 * t;
        for (int i = 0; i < 4; ++i) {
            const int u = out.neighborlist[4 * t + i];
            if (u < 0 || u >= out.numberoftetrahedra || plcFaceOf(v, i) >= 0) continue;
            if (side[u] == -1) {
                const int* w = out.tetrahedronlist + 4 * u;
                throw MeshingError("core fill: the fluid region leaks through the core surface (not closed, or "
                                   "inconsistently oriented) near " +
                                   formatPoint(0.25 * (tetPoint(w[0]) + tetPoint(w[1]) + tetPoint(w[2]) + tetPoint(w[3]))) +
                                   (where.empty() ? "" : " [" + where + "]"));
            }
            if (side[u] == 0) {
                side[u] = 1;
                stack.push_back(u);
            }
        }
    }
    return side;
}


void setTriangleFacets(tetgenio& in, const std::vector<Tri>& tris)
{
    in.numberoffacets = static_cast<int>(tris.size());
    in.facetlist = new tetgenio::facet[tris.size()];
    for (std::size_t f = 0; f < tris.size(); ++f) {
        tetgenio::facet& F = in.facetlist[f];
        tetgenio::init(&F);
        F.numberofpolygons = 1;
        F.polygonlist = new tetgenio::polygon[1];
        tetgenio::init(&F.polygonlist[0]);
        F.polygonlist[0].numberofvertices = 3;
        F.polygonlist[0].vertexlist = new int[3]{tris[f][0], tris[f][1], tris[f][2]};
    }
}

} // namespace eiko
