// eikomesh — layer distances d_1..d_N of a geometric growth law.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// d_k = h1 (r^k − 1)/(r − 1) (k h1 for r = 1): the usual boundary-layer spacing; the paper's
// "offset distances" of §3 step 3. With a total thickness T = d_N the third of (N, h1, r) follows.
#include "layers/Layers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace eiko {

namespace {

/// Total thickness of N layers: h1 (r^N − 1)/(r − 1).
double totalThickness(double h1, double r, int n)
{
    if (std::abs(r - 1.0) < 1e-12) return h1 * n;
    return h1 * (std::pow(r, n) - 1.0) / (r - 1.0);
}

/// The growth r with totalThickness(h1, r, n) = T (monotone in r: bisection on a log scale).
double solveGrowth(double h1, int n, double T)
{
    double lo = 1e-6, hi = 1e3;
    if (totalThickness(h1, hi, n) < T || totalThickness(h1, lo, n) > T)
        throw std::invalid_argument("layers: no growth ratio in [1e-6, 1000] gives thickness " +
                                    std::to_string(T) + " with " + std::to_string(n) +
                                    " layers of first height " + std::to_string(h1));
    for (int it = 0; it < 200; ++it) {
        const double mid = std::sqrt(lo * hi);
        (totalThickness(h1, mid, n) < T ? lo : hi) = mid;
    }
    return std::sqrt(lo * hi);
}

} // namespace

std::vector<double> layerDistances(const LayerOptions& o)
{
    auto bad = [](const std::string& m) { throw std::invalid_argument("layers: " + m); };
    if (o.layers < 0 || o.layers > 100000) bad("--layers must be in 0..100000");
    if (!std::isfinite(o.firstHeight) || o.firstHeight < 0) bad("--first-height must be finite and >= 0");
    if (!std::isfinite(o.thickness) || o.thickness < 0) bad("--thickness must be finite and >= 0");
    if (!std::isfinite(o.growth) || o.growth <= 0) bad("--growth must be finite and > 0");
    int n = o.layers;
    double h1 = o.firstHeight, r = o.growth;
    const double T = o.thickness;
    if (T > 0) {
        if (n > 0 && h1 > 0) {
            if (h1 > T * (1 + 1e-12)) bad("--first-height exceeds --thickness");
            if (n == 1) {
                if (std::abs(h1 - T) > 1e-9 * T) bad("one layer: --first-height must equal --thickness");
            } else {
                r = solveGrowth(h1, n, T); // T, N, h1 given: the growth follows
            }
        } else if (n > 0) {
            h1 = T / totalThickness(1.0, r, n);
        } else if (h1 > 0) {
            if (h1 > T * (1 + 1e-12)) bad("--first-height exceeds --thickness");
            const double nf = std::abs(r - 1.0) < 1e-12 ? T / h1 : std::log1p(T * (r - 1.0) / h1) / std::log(r);
            if (!std::isfinite(nf) || nf > 100000) bad("--thickness / --first-height need too many layers");
            n = std::max(1, static_cast<int>(std::lround(nf)));
            if (n == 1) h1 = T;
            else r = solveGrowth(h1, n, T);
        } else {
            bad("--thickness needs --layers or --first-height");
        }
    } else if (n > 0 && !(h1 > 0)) {
        bad("--layers needs --first-height > 0 (or --thickness)");
    }
    std::vector<double> d(static_cast<std::size_t>(n));
    double s = 0, h = h1;
    for (int k = 0; k < n; ++k) {
        s += h;
        h *= r;
        d[k] = s;
    }
    if (T > 0 && n > 0) d.back() = T; // exact by construction up to rounding
    for (int k = 0; k < n; ++k)
        if (!(d[k] > (k ? d[k - 1] : 0.0)) || !std::isfinite(d[k])) bad("layer distances are not increasing");
    return d;
}

double defaultFirstHeight(const Surface& surface, const std::vector<std::string>& noLayers, Side side)
{
    std::vector<char> layered(surface.patchNames.size(), 1);
    for (std::size_t p = 0; p < surface.patchNames.size(); ++p)
        layered[p] = std::find(noLayers.begin(), noLayers.end(), surface.patchNames[p]) == noLayers.end();
    auto onWall = [&](std::size_t f) {
        const std::size_t p = f < surface.facePatch.size() ? static_cast<std::size_t>(surface.facePatch[f]) : 0;
        return p >= layered.size() || layered[p];
    };
    bool anyWall = false;
    for (std::size_t f = 0; f < surface.numFaces() && !anyWall; ++f) anyWall = onWall(f);
    double longest = 0;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::size_t f = 0; f < surface.numFaces(); ++f) {
        if (anyWall && !onWall(f)) continue;
        const Surface::Face& q = surface.faces[f];
        const int n = Surface::arity(q);
        for (int i = 0; i < n; ++i) {
            longest = std::max(longest, (surface.points[q[i]] - surface.points[q[(i + 1) % n]]).norm());
            lo = lo.cwiseMin(surface.points[q[i]]), hi = hi.cwiseMax(surface.points[q[i]]);
        }
    }
    if (!surface.numFaces()) return 0.0;
    double h = 5e-4 * (hi - lo).norm();
    if (side == Side::In) {
        double area = 0;
        for (std::size_t f = 0; f < surface.numFaces(); ++f) area += surface.faceArea(f);
        const double hydraulicDiameter = 4 * std::abs(surface.signedVolume()) / area;
        if (hydraulicDiameter > 0) h = std::min(h, 1e-2 * hydraulicDiameter);
    }
    return std::max(h, longest / 500);
}

} // namespace eiko
