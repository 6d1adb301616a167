// core/PlaneCuts.h + refineByPlaneCuts (core/Subdomains.h): the PLC cut by planes gives closed,
// consistently oriented pieces that share their caps, and their TetGen runs conform across them.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/PlaneCuts.h"
#include "core/Subdomains.h"
#include "surface/Primitives.h"

#include "TetChecks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace eiko;

namespace {

struct Plc {
    std::vector<Vec3> pts;
    std::vector<Tri> tris;
};

Plc plcOf(const Surface& s, bool reversed = false, Plc into = {})
{
    const auto base = static_cast<std::int32_t>(into.pts.size());
    into.pts.insert(into.pts.end(), s.points.begin(), s.points.end());
    for (const auto& f : s.faces) {
        if (reversed) into.tris.push_back({base + f[0], base + f[2], base + f[1]});
        else into.tris.push_back({base + f[0], base + f[1], base + f[2]});
    }
    return into;
}

/// Sources at every PLC point with its mean edge length, as the core's size field.
GradedSizeField fieldOf(const Plc& p, double maxSize)
{
    std::vector<double> size(p.pts.size(), 0.0), count(p.pts.size(), 0.0);
    for (const Tri& t : p.tris)
        for (int k = 0; k < 3; ++k) {
            const double l = (p.pts[t[k]] - p.pts[t[(k + 1) % 3]]).norm();
            size[t[k]] += l, count[t[k]] += 1;
        }
    for (std::size_t i = 0; i < size.size(); ++i) size[i] /= std::max(1.0, count[i]);
    return GradedSizeField(p.pts, size, 1.3, maxSize);
}

double signedVolume(const std::vector<Vec3>& P, const std::vector<Tri>& tris)
{
    double v = 0;
    for (const Tri& t : tris) v += P[t[0]].dot(P[t[1]].cross(P[t[2]])) / 6;
    return v;
}

/// Each piece is closed and consistently oriented (every directed edge's twin once), the PLC's
/// triangles are in exactly one piece, the cap triangles in two, once each way; the pieces' volumes
/// add up to the PLC's.
void expectValidPieces(const Plc& plc, const PlcPieces& pieces)
{
    std::map<std::array<std::int32_t, 3>, int> uses; // sorted triangle -> pieces using it
    double volume = 0;
    for (std::size_t p = 0; p < pieces.tris.size(); ++p) {
        std::map<std::pair<std::int32_t, std::int32_t>, int> directed;
        for (const Tri& t : pieces.tris[p]) {
            for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
            std::array<std::int32_t, 3> s = t;
            std::sort(s.begin(), s.end());
            ++uses[s];
        }
        for (const auto& [e, n] : directed) {
            EXPECT_EQ(n, 1) << "piece " << p << " edge " << e.first << "-" << e.second;
            auto it = directed.find({e.second, e.first});
            EXPECT_TRUE(it != directed.end() && it->second == 1) << "piece " << p << " open at " << e.first << "-" << e.second;
        }
        const double v = signedVolume(pieces.points, pieces.tris[p]);
        EXPECT_GT(v, 0) << "piece " << p;
        volume += v;
    }
    for (const Tri& t : plc.tris) {
        std::array<std::int32_t, 3> s = t;
        std::sort(s.begin(), s.end());
        EXPECT_EQ(uses[s], 1);
        uses.erase(s);
    }
    for (const auto& [t, n] : uses) EXPECT_EQ(n, 2); // the caps
    EXPECT_EQ(uses.size(), pieces.caps.size());
    EXPECT_NEAR(volume, signedVolume(plc.pts, plc.tris), 1e-9 * std::abs(signedVolume(plc.pts, plc.tris)));
}

} // namespace

TEST(PlaneCuts, SphereIntoFourClosedPieces)
{
    const Plc plc = plcOf(icosphere(4)); // 5120 triangles
    const PlcPieces pieces = cutPlc(plc.pts, plc.tris, 4, fieldOf(plc, 0.3));
    EXPECT_EQ(pieces.tris.size(), 4u) << pieces.refusedCuts << " refused";
    EXPECT_GT(pieces.caps.size(), 0u);
    EXPECT_GT(pieces.points.size(), plc.pts.size()); // the caps have interior points
    EXPECT_EQ(pieces.capSize.size(), pieces.points.size() - plc.pts.size());
    expectValidPieces(plc, pieces);
    // Every piece is reached by pieceOf, and a point on a cut plane by none.
    std::set<std::int32_t> reached;
    for (const Tri& t : plc.tris) reached.insert(pieces.pieceOf((plc.pts[t[0]] + plc.pts[t[1]] + plc.pts[t[2]]) / 3 * 0.9, 0));
    EXPECT_EQ(reached.size(), 4u);
    Vec3 onPlane = Vec3::Zero();
    onPlane[pieces.tree[0].axis] = pieces.tree[0].offset;
    EXPECT_EQ(pieces.pieceOf(onPlane, 1e-3), -1);
}

TEST(PlaneCuts, SectionsWithHolesAndSeveralLoops)
{
    // A box with two spherical cavities (an external-flow domain): the sections are the box's square
    // with one or two holes, and the cavities' own loops nest inside the box's.
    Surface box = cubeSurface(10, 4.0, false, true);
    for (auto& p : box.points) p -= Vec3(2, 2, 2);
    Plc plc = plcOf(box);
    plc = plcOf(icosphere(3, 0.6, Vec3(-0.8, 0.1, 0.05)), true, plc);
    plc = plcOf(icosphere(3, 0.6, Vec3(0.9, -0.05, 0.1)), true, plc);
    const PlcPieces pieces = cutPlc(plc.pts, plc.tris, 4, fieldOf(plc, 0.8));
    EXPECT_GE(pieces.tris.size(), 3u) << pieces.refusedCuts << " refused";
    expectValidPieces(plc, pieces);
}

TEST(PlaneCuts, PiecesMeshedOnTheirOwnConform)
{
    const Plc plc = plcOf(icosphere(3)); // 1280 triangles
    const GradedSizeField field = fieldOf(plc, 0.3);
    const PlcPieces pieces = cutPlc(plc.pts, plc.tris, 3, field);
    ASSERT_EQ(pieces.tris.size(), 3u) << pieces.refusedCuts << " refused";
    const TetOutput all = refineByPlaneCuts(pieces, plc.tris.size(), {}, {}, "pYq1.5/10a0.002nQ", 2, "sphere", false);
    ASSERT_EQ(all.status, 0);
    // Every face is shared by exactly two tets seen across each other's neighbour slots, or lies on the
    // sphere, once: the pieces conform on the caps and keep the surface.
    const TetWalk walk = walkTets(all);
    std::set<std::array<std::int32_t, 3>> boundary;
    onceUsedFaces(walk, boundary);
    EXPECT_EQ(boundary, sortedTriangles(plc.tris));
    const double volume = walk.volume;
    EXPECT_NEAR(volume, signedVolume(plc.pts, plc.tris), 1e-9 * signedVolume(plc.pts, plc.tris));
}

namespace {

/// The closed, outward surface of the box [lo, hi] as a structured grid of n[0] x n[1] x n[2] cells per
/// axis, each quad split in two: its side walls are made of edges exactly parallel to the axes.
Plc gridBox(const Vec3& lo, const Vec3& hi, const std::array<int, 3>& n, Plc into = {}, double jitter = 0)
{
    std::map<std::array<int, 3>, std::int32_t> id;
    auto point = [&](std::array<int, 3> g) {
        auto it = id.find(g);
        if (it != id.end()) return it->second;
        Vec3 x;
        for (int k = 0; k < 3; ++k) x[k] = g[k] == n[k] ? hi[k] : lo[k] + (hi[k] - lo[k]) * g[k] / n[k];
        // Heights moved per vertical grid line (edges stay vertical, rows no longer level).
        if (jitter > 0 && g[2] > 0 && g[2] < n[2])
            x[2] += jitter * (hi[2] - lo[2]) / n[2] * std::sin(1.7 * g[0] + 2.9 * g[1] + 0.37 * g[2]);
        into.pts.push_back(x);
        return id[g] = static_cast<std::int32_t>(into.pts.size() - 1);
    };
    for (int d = 0; d < 3; ++d) {
        const int e1 = (d + 1) % 3, e2 = (d + 2) % 3; // (e1, e2, d) right-handed
        for (int side = 0; side < 2; ++side)
            for (int i = 0; i < n[e1]; ++i)
                for (int j = 0; j < n[e2]; ++j) {
                    std::array<std::int32_t, 4> q;
                    const int di[4] = {0, 1, 1, 0}, dj[4] = {0, 0, 1, 1};
                    for (int k = 0; k < 4; ++k) {
                        std::array<int, 3> g;
                        g[d] = side ? n[d] : 0, g[e1] = i + di[k], g[e2] = j + dj[k];
                        q[k] = point(g);
                    }
                    if (side) {
                        into.tris.push_back({q[0], q[1], q[2]});
                        into.tris.push_back({q[0], q[2], q[3]});
                    } else {
                        into.tris.push_back({q[0], q[2], q[1]});
                        into.tris.push_back({q[0], q[3], q[2]});
                    }
                }
    }
    return into;
}

} // namespace

TEST(PlaneCuts, WallsOfAxisParallelEdgesAreCutAcross)
{
    // Two tall columns whose side walls are grids of vertical edges at different heights (as CAD boxes
    // and homer's feet): no height is a grid line of both, so the cut across the longest axis (z)
    // crosses vertical edges, whose two ends project to one point. The cap is then triangulated in a
    // sheared projection instead of refused (an axis-parallel projection refuses the first position).
    Plc plc = gridBox(Vec3(0, 0, 0), Vec3(1, 1, 4), {3, 3, 10}, {}, 0.3);
    plc = gridBox(Vec3(2, 0, 0), Vec3(3, 1, 4), {3, 3, 13}, plc, 0.3);
    const PlcPieces pieces = cutPlc(plc.pts, plc.tris, 2, fieldOf(plc, 0.5));
    ASSERT_EQ(pieces.tris.size(), 2u) << pieces.refusedCuts << " refused";
    EXPECT_EQ(pieces.tree[0].axis, 2);
    EXPECT_EQ(pieces.refusals.count("two loop points project to one"), 0u);
    expectValidPieces(plc, pieces);
}
