// eikomesh — running TetGen 1.5 (H. Si, ACM TOMS 41(2), 2015) through tetgenio in memory, in child
// processes, and telling the fluid tets of its output.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "core/SizeField.h"

#include <tetgen.h>

#include <sys/types.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace eiko {

/// Readable reason for TetGen's integer exit codes (tetgen.h, terminatetetgen()).
std::string tetgenReason(int code);

struct TetOutput;
/// tetgenReason for a run's outcome: also a crash (signal) or the time limit (setTetgenTimeLimit).
std::string tetgenReason(const TetOutput& run);

/// TetGen's exit codes for intersecting, coincident or nearly coplanar facets (3, 4, 5, 10): what its
/// coplanarity tolerance (-T) can cause on sliver triangles, so worth one retry with -T1e-15.
inline bool tetgenToleranceFailure(int code) { return code == 3 || code == 4 || code == 5 || code == 10; }

/// TetGen's -q test on one tetrahedron: true when its radius-edge ratio (circumradius / shortest edge)
/// exceeds `radiusEdge` or one of its dihedral angles is below `minDihedralDeg` (0: no angle test).
/// A degenerate (flat) tetrahedron fails.
bool failsQuality(const REAL* a, const REAL* b, const REAL* c, const REAL* d, double radiusEdge, double minDihedralDeg);

/// A TetGen switch string with its quality switch -q<r>/<d> taken out of TetGen's hands: `switches`
/// has q<r>/<d> replaced by a bound TetGen never acts on, and the bounds are here, for startTetgen's
/// own test (see there). `present` is false (and `switches` unchanged) without a q.
struct QualitySwitch {
    std::string switches;
    double radiusEdge = 0, minDihedral = 0;
    bool present = false;
};
QualitySwitch takeQualitySwitch(const std::string& switches);
/// The quality switch takeQualitySwitch puts in: q10^300/0 (TetGen reads no exponent).
std::string unreachableQuality();

/// What the core needs from TetGen's output, owned (so that it can come back from a child process).
struct TetOutput {
    int status = 0; ///< 0 ok; > 0 TetGen's error code; < 0 killed by signal -status
    double seconds = 0; ///< wall time of the run (startTetgen to finishTetgen)
    /// The quality refinement stopped at its bound (TetgenRun.cpp, tetUnsuitable): bad tets were left unsplit,
    /// for the core's sliver removal.
    bool qualityBounded = false;
    /// The run was killed at its time limit (setTetgenTimeLimit) or stopped by its watchdog (`stalled`);
    /// status is then −SIGKILL.
    bool timedOut = false;
    /// Stopped by the child's watchdog (setTetgenStallSeconds): the refinement had made no progress for a
    /// while (timedOut is set too).
    bool stalled = false;
    /// The last line the run's child wrote to its stderr (TetGen's failed assertion, say), for tetgenReason.
    std::string message;
    std::vector<REAL> points;
    std::vector<int> tets, trifaces, neighbors;
    std::vector<REAL> attributes;
    int numAttributes = 0;
    int numberofpoints = 0, numberoftetrahedra = 0, numberoftrifaces = 0, numberoftetrahedronattributes = 0;
    const REAL* pointlist = nullptr;
    const int* tetrahedronlist = nullptr;
    const int* trifacelist = nullptr;
    const int* neighborlist = nullptr;
    const REAL* tetrahedronattributelist = nullptr;
    void bind()
    {
        numberofpoints = static_cast<int>(points.size() / 3);
        numberoftetrahedra = static_cast<int>(tets.size() / 4);
        numberoftrifaces = static_cast<int>(trifaces.size() / 3);
        numberoftetrahedronattributes = numAttributes;
        pointlist = points.data();
        tetrahedronlist = tets.data();
        trifacelist = trifaces.data();
        neighborlist = neighbors.size() == tets.size() ? neighbors.data() : nullptr;
        tetrahedronattributelist = attributes.empty() ? nullptr : attributes.data();
    }
};

/// A TetGen run in a forked child process (startTetgen), collected by finishTetgen: TetGen 1.5
/// reports errors by `throw int` after freeing its pools, and some error paths then crash in its
/// destructor (a double free), which must not take eikomesh down. Two jobs can run at once (the core
/// by subdomains). Without fork() the run happens in startTetgen, in process.
struct TetgenJob {
    pid_t pid = -1;
    int fd = -1;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
    bool killed = false; ///< killed at the deadline
    int errFd = -1;       ///< the child's stderr (a temporary file), read by finishTetgen
    TetOutput done; ///< the in-process result when fork() was unavailable
};

/// Starts tetrahedralize(switches, in) (with the background mesh `bg` for -m, see tetrahedralizeWith in
/// TetgenRun.cpp) in a child process; `in` may be freed once this returns.
///
/// -q is applied through TetGen's `tetunsuitable` callback, with TetGen's own test switched off
/// (takeQualitySwitch): the same radius-edge and dihedral test, except that a tetrahedron with a face on
/// a facet of the PLC, or with all four corners on the PLC, is never split for quality. Under -Y such a
/// tetrahedron's circumcentre encroaches upon a kept face, so TetGen can only reject it, at the cost of a
/// large Bowyer-Watson cavity each time it is queued again: on a 117 k-triangle piece of homer L5 with
/// thin wall triangles that was 104 of TetGen's 110 s; with the callback the piece refines in ~2 s to as
/// many Steiner points and the same quality histograms (benchmarks/scale_NOTES.md). Declining every
/// tetrahedron with three PLC corners as well is faster still but leaves needles at the wall that the
/// sliver removal cannot mend (homer L4: 5 cells past checkMesh's aspect ratio 1000). Declined
/// tetrahedra still go when a neighbour's split retriangulates them, and -a still splits any.
/// EIKO_TETGEN_Q=tetgen in the environment keeps TetGen's own test (to compare the two).
///
/// With the environment variable EIKO_TETGEN_DUMP=DIR every input is also saved as DIR/run<N>.node/.poly (N counts the runs of the
/// process; TetGen reports each save on stdout), so that one run can be repeated with the tetgen program:
/// `tetgen -<switches> DIR/run<N>.poly`.
TetgenJob startTetgen(const std::string& switches, tetgenio& in, const BackgroundPoints* bg = nullptr);
/// Waits for the job and reads its output back (status < 0: the child died of signal −status), killing the
/// child at its deadline.
TetOutput finishTetgen(TetgenJob& job);

/// The wall-time limit of each TetGen run started from now on: `seconds` > 0 a fixed limit, 0 (the default)
/// max(600 s, 1 ms per input point), < 0 none. A liveness guard, not a speed target: TetGen 1.5.0 can
/// walk a cycle of tetrahedra for good when it locates a point in a non-convex mesh (tetgen.cxx locate(),
/// "designed for convex triangulations"), and the core's next fallback can only run once that child is
/// killed. A killed run fails like a crash (status −SIGKILL, TetOutput::timedOut).
void setTetgenTimeLimit(double seconds);
/// The watchdog inside each child (unless the time limit is < 0: none) catches such a cycle long before the
/// time limit: once TetGen's quality refinement has begun (its first `tetunsuitable` call; many follow
/// every second while it refines), a refinement that makes no call for max(`seconds`, the CPU time of the
/// run until its last call) of the child's CPU time ends the child, as a time-out would (stalled). CPU
/// time, not wall time, so that a loaded machine does not stop a run that is only slow; the second bound
/// leaves the phases after the refinement (sliver optimisation, output: no calls) as long as the run had
/// taken until then. Default 20 s; runs without -q (no callback) are not watched.
void setTetgenStallSeconds(double seconds);
double tetgenStallSeconds();
/// The limit a run with `numPoints` input points gets (infinite when none).
std::chrono::steady_clock::duration tetgenTimeLimit(std::size_t numPoints);
/// startTetgen + finishTetgen.
TetOutput runTetgen(const std::string& switches, tetgenio& in, const BackgroundPoints* bg = nullptr);

/// runTetgen on `in` with every point moved first by a deterministic offset of at most `eps` per
/// coordinate, a hash of the point's coordinates (so that a point of both `in` and `bg` moves alike),
/// and the first `keep` points (the PLC's, which -Y keeps) put back afterwards. TetGen 1.5's Delaunay
/// aborts on some point sets with exact symmetries (insphere_s: assertion `oriB != 0`: a cube's layer
/// top centred in a box, four points on one diagonal and cospherical quintuples), which its symbolic
/// perturbation does not resolve; the offset breaks them. The result is refused (status 2) when TetGen
/// moved a kept point or when putting them back flattens or turns over a tetrahedron.
TetOutput runTetgenJittered(const std::string& switches, tetgenio& in, const BackgroundPoints* bg, double eps,
                            int keep);
/// Up to `jobs` TetGen children at once over tasks 0..tasks-1 (the core by subdomains): take(p) waits,
/// starting the next tasks as children finish (the pieces' times differ 20-fold), so the caller can
/// consume the outputs in task order while the pool stays full. `prepare(p, in)` fills TetGen's input
/// for task p, or returns false for a task with nothing to run (take() then gives an empty status-0
/// output). The destructor waits for children still running.
class TetgenPool {
public:
    TetgenPool(int tasks, int jobs, std::string switches, std::function<bool(int, tetgenio&)> prepare);
    ~TetgenPool();
    TetgenPool(const TetgenPool&) = delete;
    TetgenPool& operator=(const TetgenPool&) = delete;
    TetOutput take(int task);

private:
    void launch();
    struct Slot {
        int task;
        TetgenJob job;
    };
    std::vector<Slot> slots_;
    std::vector<TetOutput> done_;
    std::vector<char> isDone_;
    int next_ = 0, jobs_;
    std::string switches_;
    std::function<bool(int, tetgenio&)> prepare_;
};

using Tri = std::array<std::int32_t, 3>;

/// Sets the facets of `in` to the triangles `tris` (one polygon each, ids into in's points).
void setTriangleFacets(tetgenio& in, const std::vector<Tri>& tris);

/// The fluid side of a TetGen output: 1 for the tets in the fluid, −1 behind a PLC face. Every PLC
/// triangle (points < numPlcPoints) is oriented out of the fluid (core faces, pyramid sides, far
/// field, subdomain interfaces), so the tet behind it is fluid and the one in front is not; fluid
/// spreads across every non-PLC face. This needs no hole or region point, so it holds for thin and
/// nested bodies alike. Throws MeshingError where the fluid leaks through the PLC.
std::vector<std::int8_t> fluidSide(const TetOutput& out, const std::vector<Tri>& tris, int numPlcPoints,
                                   const std::string& where);

} // namespace eiko
