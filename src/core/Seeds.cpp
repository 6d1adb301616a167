// eikomesh — interior seed points for the core (see Seeds.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "core/Seeds.h"

#include "surface/AabbTree.h"
#include "surface/Inside.h"

#include <algorithm>
#include <cmath>

namespace eiko {
namespace {

/// Balls through each triangle's corners bulging out of the fluid (see Seeds.h).
class ProtectingBalls {
public:
    ProtectingBalls(const std::vector<Vec3>& pts, const std::vector<std::array<std::int32_t, 3>>& tris)
        : centre_(tris.size()), radius2_(tris.size())
    {
        std::vector<AabbBox> box(tris.size());
        for (std::size_t t = 0; t < tris.size(); ++t) {
            const Vec3 &a = pts[tris[t][0]], &b = pts[tris[t][1]], &c = pts[tris[t][2]];
            const Vec3 u = b - a, v = c - a, n = u.cross(v);
            const double n2 = n.squaredNorm();
            // circumcentre of the triangle: a + ((|u|² v − |v|² u) × n) / (2 |n|²)
            const Vec3 cc = n2 > 0 ? Vec3(a + (u.squaredNorm() * v - v.squaredNorm() * u).cross(n) / (2 * n2))
                                   : Vec3((a + b + c) / 3);
            const double r2 = std::max({(a - cc).squaredNorm(), (b - cc).squaredNorm(), (c - cc).squaredNorm()});
            centre_[t] = n2 > 0 ? Vec3(cc + std::sqrt(r2 / n2) * n) : cc; // n faces out of the fluid
            radius2_[t] = 2 * r2;
            const double R = std::sqrt(radius2_[t]);
            box[t] = {centre_[t] - Vec3::Constant(R), centre_[t] + Vec3::Constant(R)};
        }
        tree_ = AabbTree(std::move(box));
    }
    bool contains(const Vec3& x) const
    {
        return tree_.anyContaining(x, [&](std::int32_t t) { return (x - centre_[t]).squaredNorm() <= radius2_[t]; });
    }

private:
    std::vector<Vec3> centre_;
    std::vector<double> radius2_;
    AabbTree tree_;
};

} // namespace

CoreSeeds coreSeeds(const std::vector<Vec3>& pts, const std::vector<std::array<std::int32_t, 3>>& tris,
                    const GradedSizeField& field, const Vec3& lo, const Vec3& hi)
{
    CoreSeeds out;
    if (pts.empty() || tris.empty()) return out;
    const InsideTest inside(pts, tris);
    const ProtectingBalls balls(pts, tris);
    auto admissible = [&](const Vec3& x) { return !balls.contains(x) && inside(x); };

    const std::vector<Vec3> lattice = seedPoints(field, lo, hi, admissible);
    for (const Vec3& x : lattice) out.points.push_back(x), out.size.push_back(field(x));
    return out;
}

} // namespace eiko
