// eikomesh — proximity refinement across thin gaps of the fluid (see ThinGaps.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/ThinGaps.h"

#include "common/Keys.h"
#include "surface/ClosestPoints.h"
#include "surface/Refine.h"
#include "surface/SelfIntersection.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace eiko {

bool facingThroughFluid(const Surface& s, std::size_t f, std::size_t g, double fluidSign)
{
    const Vec3 cf = s.faceCentroid(f), cg = s.faceCentroid(g);
    return fluidSign * s.faceAreaVector(f).dot(cg - cf) > 0 && fluidSign * s.faceAreaVector(g).dot(cf - cg) > 0;
}

ThinGapRefinement refineAcrossThinGaps(Surface& s, bool fluidOutside, double ratio, double maxFaces, double minLength,
                                       int maxRounds, double limitRatio)
{
    limitRatio = std::max(limitRatio, ratio);
    ThinGapRefinement r;
    r.facesBefore = r.facesAfter = s.numFaces();
    if (!(ratio > 0)) return r;
    const double sigma = fluidOutside ? 1.0 : -1.0;
    for (int round = 0; round < maxRounds; ++round) {
        const std::size_t n = s.numFaces();
        std::vector<double> clearance(n, 0.0);
        for (std::size_t f = 0; f < n; ++f)
            if (!Surface::isQuad(s.faces[f])) clearance[f] = s.faceLongestEdge(f) / ratio;
        const SelfIntersections si = findSelfIntersections(s, {}, clearance);
        std::vector<std::pair<std::int32_t, std::int32_t>> edges;
        std::unordered_set<std::uint64_t> marked;
        std::size_t pairs = 0;
        for (const auto& [f, g] : si.near) {
            const Surface::Face &F = s.faces[std::size_t(f)], &G = s.faces[std::size_t(g)];
            if (Surface::isQuad(F) || Surface::isQuad(G)) continue;
            if (!facingThroughFluid(s, std::size_t(f), std::size_t(g), sigma)) continue;
            const double gap = faceDistance(s, std::size_t(f), std::size_t(g));
            const double target = std::max(ratio * gap, minLength);
            // A gap no number of rounds left can bring within limitRatio is a contact, not a gap (cheese.off's
            // holes come within 1.4e-7 of the surface: ten rounds made 7 times the faces and TetGen crashed on
            // them); one they can bring within it but not within the ratio gets every round left.
            const double longestF = s.faceLongestEdge(std::size_t(f)), longestG = s.faceLongestEdge(std::size_t(g));
            const double reach = std::ldexp(1.0, maxRounds - round);
            if (std::max(longestF, longestG) > std::max(limitRatio * gap, minLength) * reach) continue;
            ++pairs;
            r.narrowest = std::min(r.narrowest, gap);
            const std::pair<const Surface::Face*, double> sides[2] = {{&F, longestF}, {&G, longestG}};
            for (const auto& [Q, longest] : sides) {
                if (!(longest > target)) continue;
                for (int k = 0; k < 3; ++k) {
                    const std::int32_t a = (*Q)[k], b = (*Q)[(k + 1) % 3];
                    // The longest edge always, the others where they pass the target too: a red split keeps
                    // the shape, and an edge no longer than the target adds nothing.
                    const double l = (s.points[a] - s.points[b]).norm();
                    if ((l >= longest || l > target) && marked.insert(edgeKey(a, b)).second) edges.emplace_back(a, b);
                }
            }
        }
        if (round == 0) r.pairs = pairs;
        if (edges.empty()) break;
        // Closure by longest-edge propagation (M.-C. Rivara, "Mesh refinement processes based on the
        // generalized bisection of simplices", SIAM J. Numer. Anal. 21, 1984): a triangle with a split edge
        // has its longest one split too, so no green triangle halves a short edge. Without it the ring around
        // the refined faces was halved across its short edges round after round (two cubes 0.01 apart: 32 : 1).
        {
            std::unordered_map<std::uint64_t, std::vector<std::int32_t>> facesOf;
            for (std::size_t f = 0; f < n; ++f) {
                const Surface::Face& F = s.faces[f];
                if (Surface::isQuad(F)) continue;
                for (int k = 0; k < 3; ++k) facesOf[edgeKey(F[k], F[(k + 1) % 3])].push_back(static_cast<std::int32_t>(f));
            }
            for (std::size_t i = 0; i < edges.size(); ++i) {
                const auto it = facesOf.find(edgeKey(edges[i].first, edges[i].second));
                if (it == facesOf.end()) continue;
                for (const std::int32_t f : it->second) {
                    const Surface::Face& F = s.faces[std::size_t(f)];
                    int kl = 0;
                    double l2 = -1;
                    for (int k = 0; k < 3; ++k) {
                        const double e2 = (s.points[F[(k + 1) % 3]] - s.points[F[k]]).squaredNorm();
                        if (e2 > l2) l2 = e2, kl = k;
                    }
                    const std::int32_t a = F[kl], b = F[(kl + 1) % 3];
                    if (marked.insert(edgeKey(a, b)).second) edges.emplace_back(a, b);
                }
            }
        }
        if (static_cast<double>(n + 2 * edges.size()) > maxFaces) { // a split edge adds a triangle each side
            r.budgetHit = true;
            break;
        }
        r.edgesSplit += splitEdgesAtMidpoints(s, edges);
        ++r.rounds;
    }
    r.facesAfter = s.numFaces();
    return r;
}

} // namespace eiko
