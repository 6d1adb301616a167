// core/TetgenRun.h: -q applied by the tetunsuitable callback (TetGen's own test off) keeps TetGen's
// quality where it can be reached and the boundary face for face.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/TetgenRun.h"

#include "SortedFaces.h"
#include "TetChecks.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <vector>

#include <csignal>
#include <sys/wait.h>
#include <unistd.h>

using namespace eiko;

namespace {

/// The unit cube's boundary on a grid of div[a] cells along axis a, each face's rectangles split into two
/// triangles: with div = {48, 8, 8} four faces are thin triangles (radius-edge ratio ~ 3), a wall TetGen
/// cannot refine next to under -Y.
void thinCube(const std::array<int, 3>& div, std::vector<Vec3>& pts, std::vector<Tri>& tris)
{
    std::map<std::array<int, 3>, int> id; // grid index -> point, shared by the faces
    auto point = [&](const std::array<int, 3>& g) {
        auto [it, fresh] = id.emplace(g, static_cast<int>(pts.size()));
        if (fresh) pts.emplace_back(double(g[0]) / div[0], double(g[1]) / div[1], double(g[2]) / div[2]);
        return it->second;
    };
    for (int axis = 0; axis < 3; ++axis) {
        const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i < div[ua]; ++i)
                for (int j = 0; j < div[va]; ++j) {
                    auto at = [&](int di, int dj) {
                        std::array<int, 3> g;
                        g[axis] = side * div[axis];
                        g[ua] = i + di;
                        g[va] = j + dj;
                        return point(g);
                    };
                    const int a = at(0, 0), b = at(1, 0), c = at(1, 1), d = at(0, 1);
                    // Outward: (u, v, axis) is right-handed, so side 1 keeps the order, side 0 flips it.
                    if (side == 1) tris.push_back({a, b, c}), tris.push_back({a, c, d});
                    else tris.push_back({a, c, b}), tris.push_back({a, d, c});
                }
    }
}

/// Tets with fewer than three corners on the PLC that fail -q1.5/10: the ones the refinement must fix.
int badOffWall(const TetOutput& out, int numPlc)
{
    int bad = 0;
    for (int t = 0; t < out.numberoftetrahedra; ++t) {
        const int* v = out.tetrahedronlist + 4 * t;
        int onPlc = 0;
        for (int i = 0; i < 4; ++i) onPlc += v[i] < numPlc;
        if (onPlc < 3 && failsQuality(out.pointlist + 3 * v[0], out.pointlist + 3 * v[1], out.pointlist + 3 * v[2],
                                      out.pointlist + 3 * v[3], 1.5, 10))
            ++bad;
    }
    return bad;
}

} // namespace

TEST(TetgenQuality, FailsQualityIsTetgensTest)
{
    const REAL o[3] = {0, 0, 0}, x[3] = {1, 0, 0}, y[3] = {0, 1, 0}, z[3] = {0, 0, 1};
    // The corner tet: circumradius sqrt(3)/2 over shortest edge 1, dihedrals 54.7 and 90 degrees.
    EXPECT_FALSE(failsQuality(o, x, y, z, 1.5, 10));
    EXPECT_TRUE(failsQuality(o, x, y, z, 0.8, 0));   // 0.866 > 0.8
    EXPECT_FALSE(failsQuality(o, x, y, z, 0.9, 54)); // every dihedral >= 54.7
    EXPECT_TRUE(failsQuality(o, x, y, z, 0.9, 55));
    // A sliver: a unit square's corners lifted alternately by 0.01 (good radius-edge, dihedrals ~0).
    const REAL a[3] = {0, 0, 0}, b[3] = {1, 0, 0.01}, c[3] = {1, 1, 0}, d[3] = {0, 1, 0.01};
    EXPECT_FALSE(failsQuality(a, b, c, d, 1.5, 0));
    EXPECT_TRUE(failsQuality(a, b, c, d, 1.5, 10));
    EXPECT_TRUE(failsQuality(a, b, c, a, 100, 0)); // degenerate
}

TEST(TetgenQuality, TakeQualitySwitchParsesTetgensSyntax)
{
    QualitySwitch q = takeQualitySwitch("pYq1.5/10a2.49501e-05nQ");
    EXPECT_TRUE(q.present);
    EXPECT_DOUBLE_EQ(q.radiusEdge, 1.5);
    EXPECT_DOUBLE_EQ(q.minDihedral, 10);
    EXPECT_EQ(q.switches, "pY" + unreachableQuality() + "a2.49501e-05nQ");
    EXPECT_EQ(unreachableQuality().size(), 304u);
    q = takeQualitySwitch("pYq1.2a0.1");
    EXPECT_DOUBLE_EQ(q.radiusEdge, 1.2);
    EXPECT_DOUBLE_EQ(q.minDihedral, 0);
    EXPECT_EQ(q.switches, "pY" + unreachableQuality() + "a0.1");
    q = takeQualitySwitch("pYqnQ"); // bare -q: TetGen's defaults
    EXPECT_DOUBLE_EQ(q.radiusEdge, 2.0);
    EXPECT_EQ(q.switches, "pY" + unreachableQuality() + "nQ");
    q = takeQualitySwitch("pYa0.1nQ");
    EXPECT_FALSE(q.present);
    EXPECT_EQ(q.switches, "pYa0.1nQ");
}

TEST(TetgenQuality, CallbackRefinesAsTetgenDoesAwayFromTheWall)
{
    std::vector<Vec3> pts;
    std::vector<Tri> tris;
    thinCube({48, 8, 8}, pts, tris);
    const int numPlc = static_cast<int>(pts.size());
    const char* sw = "pYq1.5/10a0.0002nQ";
    const TetOutput ours = tetrahedralizePlc(pts, tris, sw);
    ::setenv("EIKO_TETGEN_Q", "tetgen", 1);
    const TetOutput theirs = tetrahedralizePlc(pts, tris, sw);
    ::unsetenv("EIKO_TETGEN_Q");
    ASSERT_EQ(ours.status, 0);
    ASSERT_EQ(theirs.status, 0);
    // The refinement ran (the volume bound alone needs ~2,000 tets of the cube's 6 at most).
    EXPECT_GT(ours.numberofpoints, numPlc + 100);
    // The boundary is the thin triangles, face for face (-Y), and the tets fill the cube.
    const TetWalk walk = walkTets(ours);
    std::set<std::array<std::int32_t, 3>> boundary;
    onceUsedFaces(walk, boundary);
    EXPECT_EQ(boundary, sortedTriangles(tris));
    EXPECT_NEAR(walk.volume, 1.0, 1e-9);
    // Where refinement can fix a tet, it has: no larger share of bad tets off the wall than TetGen's own -q leaves.
    const int badOurs = badOffWall(ours, numPlc), badTheirs = badOffWall(theirs, numPlc);
    EXPECT_LE(double(badOurs) / ours.numberoftetrahedra, 1.1 * badTheirs / theirs.numberoftetrahedra + 0.001)
        << "callback: " << badOurs << " bad of " << ours.numberoftetrahedra << "; TetGen: " << badTheirs << " of "
        << theirs.numberoftetrahedra;
    // And about as many Steiner points: the same refinement, not a coarser one.
    const int addedOurs = ours.numberofpoints - numPlc, addedTheirs = theirs.numberofpoints - numPlc;
    EXPECT_GT(addedOurs, addedTheirs * 7 / 10) << addedOurs << " against " << addedTheirs;
    std::cout << "callback: " << ours.seconds << " s, " << addedOurs << " Steiner points, " << badOurs << " bad tets off the wall; TetGen's -q: "
              << addedTheirs << ", " << badTheirs << "\n";
}

TEST(TetgenQuality, RefinementStopsAtItsBoundAndSaysSo)
{
    std::vector<Vec3> pts;
    std::vector<Tri> tris;
    thinCube({48, 8, 8}, pts, tris);
    // A run that ends under the bound does not report it.
    const TetOutput met = tetrahedralizePlc(pts, tris, "pYq1.5/10a0.0002nQ");
    ASSERT_EQ(met.status, 0);
    EXPECT_FALSE(met.qualityBounded);
    // A minimum dihedral angle of 40 degrees no refinement reaches: the tets keep failing it, and the run stops
    // at the bound (20,000 bad tets for this small input) with a valid mesh of the cube.
    const TetOutput bounded = tetrahedralizePlc(pts, tris, "pYq1.2/40a0.0002nQ");
    ASSERT_EQ(bounded.status, 0);
    EXPECT_TRUE(bounded.qualityBounded);
    const TetWalk walk = walkTets(bounded);
    std::set<std::array<std::int32_t, 3>> boundary;
    onceUsedFaces(walk, boundary);
    EXPECT_EQ(boundary, sortedTriangles(tris));
    EXPECT_NEAR(walk.volume, 1.0, 1e-9);
}

TEST(TetgenRun, ARunPastItsTimeLimitIsKilledAndSaysSo)
{
    using namespace std::chrono;
    EXPECT_EQ(tetgenTimeLimit(1000), duration_cast<steady_clock::duration>(seconds(600)));
    EXPECT_EQ(tetgenTimeLimit(10000000), duration_cast<steady_clock::duration>(seconds(10000)));
    setTetgenTimeLimit(-1);
    EXPECT_EQ(tetgenTimeLimit(1000), steady_clock::duration::max());
    // A refinement to ~2 M tets (seconds) under a 0.2 s limit: killed, promptly, and said so.
    std::vector<Vec3> pts;
    std::vector<Tri> tris;
    thinCube({8, 8, 8}, pts, tris);
    setTetgenTimeLimit(0.2);
    const TetOutput killed = tetrahedralizePlc(pts, tris, "pYa0.0000005nQ");
    setTetgenTimeLimit(0);
    EXPECT_TRUE(killed.timedOut);
    EXPECT_LT(killed.status, 0);
    EXPECT_EQ(killed.numberoftetrahedra, 0);
    EXPECT_LT(killed.seconds, 10.0);
    EXPECT_NE(tetgenReason(killed).find("time limit"), std::string::npos) << tetgenReason(killed);
    // Under the default limit the same input runs to its end.
    const TetOutput whole = tetrahedralizePlc(pts, tris, "pYa0.0005nQ");
    EXPECT_EQ(whole.status, 0);
    EXPECT_FALSE(whole.timedOut);
}

TEST(TetgenRun, ARefinementThatStallsIsStoppedByItsWatchdog)
{
    // EIKO_TETGEN_STALL_AFTER makes the quality callback spin at its 200th call, as TetGen does when its
    // point location walks a cycle: the child's watchdog ends it after the stall limit of CPU time (here
    // 0.5 s), long before the time limit (600 s), and the reason says what happened.
    std::vector<Vec3> pts;
    std::vector<Tri> tris;
    thinCube({8, 8, 8}, pts, tris);
    const std::string sw = "pYq1.4/0a0.0005nQ";
    ::setenv("EIKO_TETGEN_STALL_AFTER", "200", 1);
    setTetgenStallSeconds(0.5);
    const TetOutput stalled = tetrahedralizePlc(pts, tris, sw);
    ::unsetenv("EIKO_TETGEN_STALL_AFTER");
    EXPECT_TRUE(stalled.stalled);
    EXPECT_TRUE(stalled.timedOut);
    EXPECT_LT(stalled.status, 0);
    EXPECT_EQ(stalled.numberoftetrahedra, 0);
    EXPECT_LT(stalled.seconds, 60.0);
    EXPECT_NE(tetgenReason(stalled).find("no progress"), std::string::npos) << tetgenReason(stalled);
    std::cout << "reason: " << tetgenReason(stalled) << "\n";
    // The same refinement, not stalled, under the same short limit: its pauses are far shorter.
    const TetOutput whole = tetrahedralizePlc(pts, tris, sw);
    setTetgenStallSeconds(20);
    EXPECT_EQ(whole.status, 0) << tetgenReason(whole);
    EXPECT_FALSE(whole.stalled);
    EXPECT_GT(whole.numberoftetrahedra, 1000);
    // Without a time limit (< 0) there is no watchdog either: the spinning child is still there 3 s later.
    tetgenio in;
    fillPlc(in, pts, tris);
    ::setenv("EIKO_TETGEN_STALL_AFTER", "200", 1);
    setTetgenStallSeconds(0.5);
    setTetgenTimeLimit(-1);
    TetgenJob job = startTetgen(sw, in);
    ::unsetenv("EIKO_TETGEN_STALL_AFTER");
    setTetgenTimeLimit(0);
    ASSERT_GT(job.pid, 0);
    ::sleep(3);
    int wstatus = 0;
    EXPECT_EQ(::waitpid(job.pid, &wstatus, WNOHANG), 0) << "the unwatched child ended";
    ::kill(job.pid, SIGKILL);
    const TetOutput killed = finishTetgen(job);
    setTetgenStallSeconds(20);
    EXPECT_FALSE(killed.stalled);
}
