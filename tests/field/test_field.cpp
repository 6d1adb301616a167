// Tests of the distance-field stage: accuracy against analytic distances (sphere, torus, box),
// band coverage, scale invariance, sparse = dense, thread-count independence, errors.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// Observed (Release, this suite's own printout; the bounds asserted below leave headroom):
// see tests/field/README.md for the table and the observed convergence order.
#include "field/DenseFastSweeping.h"
#include "field/DistanceField.h"
#include "common/Error.h"
#include "field/Shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using namespace eiko;
using eiko::test::box;
using eiko::test::icosphere;
using eiko::test::torus;

namespace {

using Exact = std::function<double(const Vec3&)>;
using ExactNormal = std::function<Vec3(const Vec3&)>;

struct Errors {
    double maxVox = 0, meanVox = 0;  ///< |φ − exact| / h over active voxels
    double maxOut = 0, maxIn = 0;    ///< the max outside (φ > 0) and inside
    std::size_t voxels = 0;
};

/// |φ − exact| over the active voxels with |exact| ≤ band + margin (in voxels).
Errors voxelErrors(const DistanceField& f, const Exact& exact)
{
    Errors e;
    const double h = f.voxelSize();
    double sum = 0;
    f.forEachActiveVoxel([&](int i, int j, int k, double phi) {
        const double d = std::fabs(phi - exact(f.latticeOrigin() + Vec3(i, j, k) * h)) / h;
        e.maxVox = std::max(e.maxVox, d);
        (phi > 0 ? e.maxOut : e.maxIn) = std::max(phi > 0 ? e.maxOut : e.maxIn, d);
        sum += d;
        ++e.voxels;
    });
    e.meanVox = e.voxels ? sum / double(e.voxels) : 0;
    return e;
}

/// Random points with exact distance in [lo, hi] found by rejection in the box [bmin, bmax].
std::vector<Vec3> pointsInShell(const Exact& exact, double lo, double hi, const Vec3& bmin, const Vec3& bmax,
                                std::size_t count, unsigned seed = 7)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0, 1);
    std::vector<Vec3> pts;
    while (pts.size() < count) {
        const Vec3 p(bmin.x() + U(rng) * (bmax.x() - bmin.x()), bmin.y() + U(rng) * (bmax.y() - bmin.y()),
                     bmin.z() + U(rng) * (bmax.z() - bmin.z()));
        const double d = exact(p);
        if (d >= lo && d <= hi) pts.push_back(p);
    }
    return pts;
}

struct AngleStats { double maxDeg = 0, meanDeg = 0; std::size_t outside = 0; };

AngleStats normalAngles(const DistanceField& f, const std::vector<Vec3>& pts, const ExactNormal& n)
{
    AngleStats a;
    double sum = 0;
    for (const Vec3& p : pts) {
        double phi;
        Vec3 g;
        if (!f.trySample(p, phi, g)) { ++a.outside; continue; }
        const double c = std::clamp(g.normalized().dot(n(p)), -1.0, 1.0);
        const double deg = std::acos(c) * 180.0 / M_PI;
        a.maxDeg = std::max(a.maxDeg, deg);
        sum += deg;
    }
    a.meanDeg = sum / double(pts.size());
    return a;
}

FieldOptions opts(double h, double band, Side side, int threads = 0)
{
    FieldOptions o;
    o.voxel = h;
    o.band = band;
    o.side = side;
    o.threads = threads;
    return o;
}

} // namespace

TEST(FieldShapes, OrientedOutward)
{
    EXPECT_GT(icosphere(1.0, 2).signedVolume(), 0);
    EXPECT_GT(torus(1.0, 0.4, 32, 16).signedVolume(), 0);
    EXPECT_GT(box(Vec3(1, 0.5, 0.25), 2).signedVolume(), 0);
    EXPECT_GT(box(Vec3(1, 0.5, 0.25), 2, true).signedVolume(), 0);
}

// Sphere R = 1 (icosphere, 20 480 triangles: chord error 1.5e-4 R), band D = 0.5 both sides,
// h = 0.1, 0.05, 0.025 (5, 10, 20 voxels of band). First-order sweeping over-estimates the distance
// by ~0.2·Σ ln((R_i + d)/(R_i + 3h)) voxels; the world-unit error must fall with h (order ≥ 0.7).
TEST(FieldAccuracy, SphereConvergence)
{
    const Surface s = icosphere(1.0, 5);
    const Exact exact = [](const Vec3& p) { return p.norm() - 1.0; };
    const ExactNormal normal = [](const Vec3& p) { return Vec3(p.normalized()); };
    const double D = 0.5;
    double prevWorld = 0;
    for (double h : {0.1, 0.05, 0.025}) {
        const DistanceField f = computeDistanceField(s, opts(h, D, Side::Both));
        const Errors e = voxelErrors(f, exact);
        const auto pts = pointsInShell(exact, -D, D, Vec3::Constant(-1.6), Vec3::Constant(1.6), 4000);
        // Normals: away from the centre (the medial point) where the gradient is undefined.
        std::vector<Vec3> far;
        for (const auto& p : pts)
            if (p.norm() > 0.6) far.push_back(p);
        const AngleStats a = normalAngles(f, far, normal);
        std::printf("sphere h=%.3f: voxels %zu, |phi-exact| max %.4f (out %.4f, in %.4f) mean %.4f voxels; normal angle max %.3f mean %.4f deg; iterations %d\n",
                    h, e.voxels, e.maxVox, e.maxOut, e.maxIn, e.meanVox, a.maxDeg, a.meanDeg, f.stats().iterations);
        EXPECT_LT(e.maxOut, 0.3) << "h=" << h;  // convex side: observed 0.19–0.23
        EXPECT_LT(e.maxIn, 0.7) << "h=" << h;   // concave side, characteristics converge: 0.44–0.58
        EXPECT_LT(e.meanVox, 0.1) << "h=" << h; // 0.06–0.086
        EXPECT_EQ(a.outside, 0u);
        EXPECT_LT(a.maxDeg, 5.0) << "h=" << h;  // 1.6–4.0
        EXPECT_LT(a.meanDeg, 0.3) << "h=" << h; // 0.15–0.22
        EXPECT_LE(f.stats().lastChange, 1e-4);
        const double world = e.meanVox * h;
        if (prevWorld > 0) {
            const double order = std::log2(prevWorld / world);
            std::printf("  observed order (mean world error) %.2f\n", order);
            EXPECT_GT(order, 0.6); // observed 0.69, 0.79: first order up to the log factor
        }
        prevWorld = world;
    }
}

// Torus R = 1, r = 0.4 (256 × 96, 49 152 triangles): a saddle-shaped inner region (negative
// Gaussian curvature) and the concave hole; band 0.3 outside, 0.2 inside (cannot exceed r).
TEST(FieldAccuracy, Torus)
{
    const Surface s = torus(1.0, 0.4, 256, 96);
    const Exact exact = [](const Vec3& p) { return eiko::test::torusDistance(p, 1.0, 0.4); };
    const ExactNormal normal = [](const Vec3& p) {
        const double rho = std::hypot(p.x(), p.y());
        const Vec3 c(p.x() / rho, p.y() / rho, 0.0);
        return Vec3((p - c).normalized());
    };
    for (double h : {0.05, 0.025}) {
        const DistanceField f = computeDistanceField(s, opts(h, 0.3, Side::Both));
        const Errors e = voxelErrors(f, exact);
        const auto pts = pointsInShell(exact, -0.25, 0.3, Vec3(-1.8, -1.8, -0.8), Vec3(1.8, 1.8, 0.8), 4000);
        const AngleStats a = normalAngles(f, pts, normal);
        std::printf("torus h=%.3f: voxels %zu, |phi-exact| max %.4f (out %.4f, in %.4f) mean %.4f voxels; normal angle max %.3f mean %.4f deg\n",
                    h, e.voxels, e.maxVox, e.maxOut, e.maxIn, e.meanVox, a.maxDeg, a.meanDeg);
        EXPECT_LT(e.maxOut, 0.45); // observed 0.28–0.33
        EXPECT_LT(e.maxIn, 0.8);   // 0.59–0.62
        EXPECT_LT(e.meanVox, 0.1); // 0.054–0.069
        EXPECT_EQ(a.outside, 0u);
        EXPECT_LT(a.maxDeg, 7.0);  // 3.3–5.2
        EXPECT_LT(a.meanDeg, 0.5); // 0.30–0.34
    }
}

// Nested shells, as a CAD solid with a cavity gives them: a ball R = 1 with a spherical cavity r = 0.5
// (inward) holding a ball r = 0.2 (outward). meshToVolume alone takes a shell inside another for a
// self-intersection and drops it (the field then saw no cavity: |φ − exact| ~ 10 voxels at it). Exact:
// the distance to the nearest sphere, negative where an odd number of spheres enclose the point.
TEST(FieldAccuracy, NestedShellsCavityAndBodyInIt)
{
    Surface s = icosphere(1.0, 5);
    for (const auto& [r, inward] : {std::pair{0.5, true}, std::pair{0.2, false}}) {
        Surface t = icosphere(r, 4);
        const auto base = static_cast<std::int32_t>(s.points.size());
        s.points.insert(s.points.end(), t.points.begin(), t.points.end());
        for (auto F : t.faces) {
            for (int k = 0; k < 3; ++k) F[k] += base;
            if (inward) std::swap(F[1], F[2]);
            s.faces.push_back(F);
            s.facePatch.push_back(0);
        }
    }
    const Exact exact = [](const Vec3& p) {
        const double r = p.norm();
        const double d = std::min({std::fabs(r - 1.0), std::fabs(r - 0.5), std::fabs(r - 0.2)});
        return ((r < 1.0) + (r < 0.5) + (r < 0.2)) % 2 ? -d : d;
    };
    const double h = 0.025;
    const DistanceField f = computeDistanceField(s, opts(h, 0.1, Side::Both));
    const Errors e = voxelErrors(f, exact);
    std::printf("nested spheres h=%.3f: voxels %zu, |phi-exact| max %.4f (out %.4f, in %.4f) mean %.4f voxels\n", h,
                e.voxels, e.maxVox, e.maxOut, e.maxIn, e.meanVox);
    EXPECT_LT(e.maxVox, 0.8);
    EXPECT_LT(e.meanVox, 0.1);
    for (const double r : {1.0, 0.5, 0.2}) { // each sphere is in the field: φ ≈ 0 on it, ∇φ radial, out of the domain
        double phi;
        Vec3 g;
        const Vec3 p = Vec3(0.48, 0.6, 0.64).normalized() * r;
        ASSERT_TRUE(f.trySample(p, phi, g)) << "r=" << r;
        EXPECT_LT(std::fabs(phi), 0.5 * h) << "r=" << r;
        const double sign = r == 0.5 ? -1.0 : 1.0; // outside the domain is +
        EXPECT_GT(sign * g.normalized().dot(p.normalized()), 0.99) << "r=" << r;
    }
}

// Box 2 × 1 × 0.5 with sharp convex edges and corners, outside band 0.4: the exact distance is
// cylindrical/spherical around edges and corners, where first-order sweeping errs most.
TEST(FieldAccuracy, BoxEdgesAndCorners)
{
    const Vec3 half(1.0, 0.5, 0.25), t(0.013, -0.021, 0.007); // off-lattice
    const Surface s = box(half, 8, false, t);
    const Exact exact = [&](const Vec3& p) { return eiko::test::boxDistance(p, half, t); };
    const ExactNormal normal = [&](const Vec3& p) {
        const Vec3 q = p - t, a = q.cwiseAbs() - half;
        Vec3 n = a.cwiseMax(0.0);
        for (int k = 0; k < 3; ++k) n[k] = std::copysign(n[k], q[k]);
        return Vec3(n.normalized());
    };
    for (double h : {0.05, 0.025}) {
        const DistanceField f = computeDistanceField(s, opts(h, 0.4, Side::Out));
        const Errors e = voxelErrors(f, exact);
        const auto pts = pointsInShell(exact, 2 * h, 0.4, -half - Vec3::Constant(0.5) + t, half + Vec3::Constant(0.5) + t, 4000);
        const AngleStats a = normalAngles(f, pts, normal);
        std::printf("box h=%.3f: voxels %zu, |phi-exact| max %.4f (out %.4f, in %.4f) mean %.4f voxels; normal angle max %.3f mean %.4f deg\n",
                    h, e.voxels, e.maxVox, e.maxOut, e.maxIn, e.meanVox, a.maxDeg, a.meanDeg);
        // Around edges and corners (principal radii 0) the first-order error grows like
        // 0.2·ln(d/3h) per zero radius: observed max 0.75 (h = 0.05), 1.03 (0.025) voxels.
        EXPECT_LT(e.maxVox, 0.1 + 0.45 * std::log(0.4 / h));
        EXPECT_LT(e.meanVox, 0.2);  // 0.10–0.14
        EXPECT_EQ(a.outside, 0u);
        EXPECT_LT(a.maxDeg, 10.0);  // 6.8–7.4
        EXPECT_LT(a.meanDeg, 2.5);  // 1.5–1.8
    }
}

// Higher order (the paper's future work), as "exact distances further out": the exact
// closest-triangle band over the whole requested width removes the sweeping error. On the box it
// must cut the mean normal angle and the max |φ − exact| several-fold.
TEST(FieldAccuracy, ExactBandImprovesNormals)
{
    const Vec3 half(1.0, 0.5, 0.25), t(0.013, -0.021, 0.007);
    const Surface s = box(half, 8, false, t);
    const Exact exact = [&](const Vec3& p) { return eiko::test::boxDistance(p, half, t); };
    const ExactNormal normal = [&](const Vec3& p) {
        const Vec3 q = p - t, a = q.cwiseAbs() - half;
        Vec3 n = a.cwiseMax(0.0);
        for (int k = 0; k < 3; ++k) n[k] = std::copysign(n[k], q[k]);
        return Vec3(n.normalized());
    };
    const double h = 0.025;
    FieldOptions o = opts(h, 0.4, Side::Out);
    const DistanceField swept = computeDistanceField(s, o);
    o.exactBand = 1e9;
    const DistanceField ex = computeDistanceField(s, o);
    const auto pts = pointsInShell(exact, 2 * h, 0.4, -half - Vec3::Constant(0.5) + t, half + Vec3::Constant(0.5) + t, 4000);
    const AngleStats a = normalAngles(swept, pts, normal), b = normalAngles(ex, pts, normal);
    const Errors ea = voxelErrors(swept, exact), eb = voxelErrors(ex, exact);
    std::printf("box h=%.3f: swept   max %.4f voxels, angle max %.3f mean %.4f deg (%.2f s)\n", h, ea.maxVox, a.maxDeg,
                a.meanDeg, swept.stats().initSeconds + swept.stats().extendSeconds + swept.stats().solveSeconds);
    std::printf("box h=%.3f: exact   max %.4f voxels, angle max %.3f mean %.4f deg (%.2f s)\n", h, eb.maxVox, b.maxDeg,
                b.meanDeg, ex.stats().initSeconds + ex.stats().extendSeconds + ex.stats().solveSeconds);
    EXPECT_EQ(b.outside, 0u);
    EXPECT_NEAR(double(ex.stats().activeVoxels), double(swept.stats().activeVoxels), 0.05 * double(swept.stats().activeVoxels)); // swept over-estimates: 2.2% fewer voxels <= cut
    // Observed: max error 1.03 -> 0.019 voxels, mean angle 1.51 -> 0.15 deg. The max angle (6.3 deg,
    // 2 voxels from an edge) is the central-difference gradient on a 2-voxel radius, not the field.
    EXPECT_LT(eb.maxVox, 0.05);
    EXPECT_LT(b.meanDeg, a.meanDeg / 4);
    EXPECT_LE(b.maxDeg, a.maxDeg);
}

// Every point within D on the requested side can be sampled (φ and ∇φ), and the band holds not
// more than 1.2× the voxels the stencils need (lattice points with −(√3+1)h ≤ φ ≤ D + (√3+1)h on
// the side, and the thin band): the Euclidean extension, not a diamond.
// A voxel whose band cannot fit in memory is refused before anything is allocated (OpenVDB's voxelizer
// aborts the process when it runs out), naming the option.
TEST(FieldBand, AVoxelBeyondMemoryIsRefusedUpFront)
{
    try {
        computeDistanceField(icosphere(1.0, 2), opts(1e-6, 0.1, Side::Both)); // ~10^18 voxels
        FAIL() << "no exception";
    } catch (const eiko::ResourceError& e) {
        EXPECT_NE(std::string(e.what()).find("--voxel"), std::string::npos) << e.what();
    }
}

TEST(FieldBand, TheEstimateHoldsForABandDeeperThanTheBody)
{
    // A unit sphere with a band 4 deep outside (40 voxels): the active voxels fill a shell of volume
    // 4/3 pi (5^3 - 1), about 26 times what area x depth says; the memory check must not be fooled.
    const Surface s = icosphere(1.0, 3);
    const FieldOptions o = opts(0.1, 4.0, Side::Out);
    const double estimate = estimateActiveVoxels(s, o);
    const double active = static_cast<double>(computeDistanceField(s, o).stats().activeVoxels);
    EXPECT_GT(estimate, 0.8 * active);
    EXPECT_LT(estimate, 3.0 * active);
    // thin bands are still area x depth, inside and outside
    for (Side side : {Side::In, Side::Out}) {
        const FieldOptions thin = opts(0.05, 0.2, side);
        const double e = estimateActiveVoxels(s, thin), a = static_cast<double>(computeDistanceField(s, thin).stats().activeVoxels);
        EXPECT_GT(e, 0.8 * a) << sideName(side);
        EXPECT_LT(e, 3.0 * a) << sideName(side);
    }
}

TEST(FieldBand, AnInsideBandDeeperThanTheBodyIsCutToWhatTheBodyHolds)
{
    // A box 1.4 x 0.9 x 0.6 holds no point further than 0.3 from its walls: inside, a band for 5 of
    // layers needs 0.3 (the CLI coarsens the voxel for that depth, not for 5); outside it needs 5.
    const Vec3 half(0.7, 0.45, 0.3);
    const Surface s = box(half, 2);
    EXPECT_NEAR(usefulBandDepth(s, Side::In, 5.0), 0.3, 1e-12);
    EXPECT_DOUBLE_EQ(usefulBandDepth(s, Side::In, 0.1), 0.1);
    EXPECT_DOUBLE_EQ(usefulBandDepth(s, Side::Out, 5.0), 5.0);
    EXPECT_DOUBLE_EQ(usefulBandDepth(s, Side::Both, 5.0), 5.0);
    // and that band holds every inside voxel: the field's deepest value is the box's inradius
    const FieldOptions o = opts(0.03, usefulBandDepth(s, Side::In, 5.0) + kBandMarginVoxels * 0.03, Side::In);
    double deepest = 0;
    computeDistanceField(s, o).forEachActiveVoxel([&](int, int, int, double phi) { deepest = std::max(deepest, -phi); });
    EXPECT_NEAR(deepest, 0.3, 0.03);
}

TEST(FieldBand, CoversRequestedDistanceEverywhere)
{
    struct Case { const char* name; Surface s; Exact exact; Side side; double D; Vec3 lo, hi; };
    const Vec3 half(0.7, 0.45, 0.3);
    std::vector<Case> cases;
    cases.push_back({"sphere-out", icosphere(1.0, 4), [](const Vec3& p) { return p.norm() - 1.0; }, Side::Out, 0.6,
                     Vec3::Constant(-1.8), Vec3::Constant(1.8)});
    cases.push_back({"torus-in", torus(1.0, 0.4, 128, 48), [](const Vec3& p) { return eiko::test::torusDistance(p, 1.0, 0.4); },
                     Side::In, 0.35, Vec3(-1.5, -1.5, -0.5), Vec3(1.5, 1.5, 0.5)});
    cases.push_back({"box-both", box(half, 4), [&](const Vec3& p) { return eiko::test::boxDistance(p, half); }, Side::Both, 0.25,
                     -half - Vec3::Constant(0.4), half + Vec3::Constant(0.4)});
    const double h = 0.025;
    for (const Case& c : cases) {
        const DistanceField f = computeDistanceField(c.s, opts(h, c.D, c.side));
        const double lo = c.side == Side::Out ? 0.0 : -c.D, hi = c.side == Side::In ? 0.0 : c.D;
        const auto pts = pointsInShell(c.exact, lo, hi, c.lo, c.hi, 20000);
        std::size_t missing = 0;
        for (const auto& p : pts) {
            double phi;
            Vec3 g;
            if (!f.trySample(p, phi, g)) ++missing;
        }
        // Needed lattice points.
        const double st = (std::sqrt(3.0) + 1.0) * h;
        const double nlo = c.side == Side::Out ? -st : -c.D - st, nhi = c.side == Side::In ? st : c.D + st;
        std::size_t needed = 0;
        const Vec3 blo = c.lo - Vec3::Constant(0.3), bhi = c.hi + Vec3::Constant(0.3);
        for (int i = int(std::floor(blo.x() / h)); i <= int(std::ceil(bhi.x() / h)); ++i)
            for (int j = int(std::floor(blo.y() / h)); j <= int(std::ceil(bhi.y() / h)); ++j)
                for (int k = int(std::floor(blo.z() / h)); k <= int(std::ceil(bhi.z() / h)); ++k) {
                    const double d = c.exact(Vec3(i, j, k) * h);
                    if (d >= nlo && d <= nhi) ++needed;
                }
        const double ratio = double(f.stats().activeVoxels) / double(needed);
        std::printf("%s: D=%.0f voxels, %zu points, %zu outside band; active %zu / needed %zu = %.3f\n", c.name,
                    c.D / h, pts.size(), missing, f.stats().activeVoxels, needed, ratio);
        EXPECT_EQ(missing, 0u) << c.name;
        EXPECT_LE(ratio, 1.2) << c.name;
        EXPECT_GE(ratio, 0.98) << c.name;
        // A point well beyond the band is an error the caller sees.
        const Vec3 farPoint = c.side == Side::In ? Vec3(0.0, 0, 0) : Vec3(c.hi.x() + 1.0, 0, 0);
        double phi;
        Vec3 g;
        EXPECT_FALSE(f.trySample(farPoint, phi, g)) << c.name;
        EXPECT_THROW(f.gradient(farPoint), OutsideBand);
        EXPECT_THROW(f.phi(farPoint), OutsideBand);
    }
}

// The same model in millimetres (×10⁻³) and ×10³: identical voxels and φ/h to 10⁻⁴ voxel.
TEST(FieldScale, ScaleInvariantInVoxelUnits)
{
    const Surface base = torus(1.0, 0.35, 64, 24);
    std::vector<std::vector<double>> vals;
    std::vector<std::size_t> counts;
    for (double scale : {1e-3, 1e3}) {
        Surface s = base;
        for (auto& p : s.points) p = (p + Vec3(0.31, -0.17, 0.05)) * scale;
        const DistanceField f = computeDistanceField(s, opts(0.05 * scale, 0.4 * scale, Side::Both));
        std::vector<double> v;
        f.forEachActiveVoxel([&](int, int, int, double phi) { v.push_back(phi / f.voxelSize()); });
        vals.push_back(v);
        counts.push_back(f.stats().activeVoxels);
        // Sampling also scales: φ/h and ∇φ at a corresponding point.
    }
    ASSERT_EQ(counts[0], counts[1]);
    ASSERT_EQ(vals[0].size(), vals[1].size());
    double worst = 0;
    for (std::size_t i = 0; i < vals[0].size(); ++i) worst = std::max(worst, std::fabs(vals[0][i] - vals[1][i]));
    std::printf("scale 1e-3 vs 1e3: %zu voxels, max |diff| %.3g voxels\n", counts[0], worst);
    EXPECT_LE(worst, 1e-4);
}

// A model far from the world origin (plant coordinates: 10⁸ voxels away, where float index
// coordinates resolve only 8 voxels) gets the field it gets at the origin: the same values voxel for
// voxel, the same φ and ∇φ at corresponding points.
TEST(FieldScale, TranslationInvariant)
{
    const Surface base = torus(1.0, 0.35, 64, 24);
    const double h = 0.01;
    const Vec3 far(1e6, -1e6, 5e5); // 1e8 voxels
    Surface moved = base;
    for (auto& p : moved.points) p += far;
    const DistanceField a = computeDistanceField(base, opts(h, 0.1, Side::Both));
    const DistanceField b = computeDistanceField(moved, opts(h, 0.1, Side::Both));
    EXPECT_NEAR((b.latticeOrigin() - a.latticeOrigin() - far).norm(), 0, 1e-6);
    std::vector<double> va, vb;
    a.forEachActiveVoxel([&](int, int, int, double p) { va.push_back(p); });
    b.forEachActiveVoxel([&](int, int, int, double p) { vb.push_back(p); });
    ASSERT_EQ(va.size(), vb.size());
    // A voxel on the very edge of the exact initial band can fall in (exact) or out (swept, over by
    // the first-order sweep's error, < 0.1 voxel) with the last bit of the input: a handful may differ.
    double worst = 0;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < va.size(); ++i) {
        worst = std::max(worst, std::fabs(va[i] - vb[i]) / h);
        differ += std::fabs(va[i] - vb[i]) > 1e-3 * h;
    }
    EXPECT_LE(worst, 0.1) << "voxels";
    EXPECT_LE(differ, va.size() / 2000) << "voxels differing by more than 1e-3 voxel";
    // φ and ∇φ at points of the band (world coordinates 10⁶ carry 10⁻¹⁰ in double).
    const Exact exact = [](const Vec3& p) {
        const double q = std::hypot(p.x(), p.y()) - 1.0;
        return std::hypot(q, p.z()) - 0.35;
    };
    double worstPhi = 0, worstGrad = 0;
    for (const Vec3& p : pointsInShell(exact, -0.08, 0.08, Vec3(-1.4, -1.4, -0.4), Vec3(1.4, 1.4, 0.4), 500)) {
        double pa, pb;
        Vec3 ga, gb;
        ASSERT_TRUE(a.trySample(p, pa, ga));
        ASSERT_TRUE(b.trySample(p + far, pb, gb));
        worstPhi = std::max(worstPhi, std::fabs(pa - pb) / h);
        worstGrad = std::max(worstGrad, (ga - gb).norm());
    }
    std::printf("torus at the origin vs 1e8 voxels away: %zu voxels, %zu differ by > 1e-3, max |diff| %.3g voxels; "
                "samples phi %.3g voxels, grad %.3g\n", va.size(), differ, worst, worstPhi, worstGrad);
    EXPECT_LE(worstPhi, 1e-3);
    EXPECT_LE(worstGrad, 1e-3);
}

// Sparse leaf-block sweeping equals Zhao's dense sweeping on the box (same initialisation).
TEST(FieldSparse, AgreesWithDense)
{
    for (Side side : {Side::Both, Side::Out, Side::In}) {
        const Surface s = side == Side::In ? torus(1.0, 0.4, 96, 32) : icosphere(1.0, 4);
        const FieldOptions o = opts(0.04, 0.3, side);
        const DistanceField f = computeDistanceField(s, o);
        const DenseField d = computeDenseDistanceField(s, o);
        double worst = 0;
        std::size_t n = 0, outside = 0;
        f.forEachActiveVoxel([&](int i, int j, int k, double phi) {
            if (!d.contains(i, j, k)) { ++outside; return; }
            worst = std::max(worst, std::fabs(phi / o.voxel - d.at(i, j, k)));
            ++n;
        });
        std::printf("sparse vs dense (%s): %zu voxels, max |diff| %.3g voxels; sparse %d cycles, dense %d\n",
                    sideName(side), n, worst, f.stats().iterations, d.iterations);
        EXPECT_EQ(outside, 0u);
        EXPECT_GT(n, 1000u);
        EXPECT_LE(worst, 2e-4);
    }
}

// Hyperplane-ordered leaf sweeps are a serial Gauss–Seidel order: 1 and 2 threads agree exactly.
TEST(FieldThreads, OneAndTwoThreadsAgree)
{
    const Surface s = torus(1.0, 0.4, 96, 32);
    const DistanceField a = computeDistanceField(s, opts(0.03, 0.3, Side::Both, 1));
    const DistanceField b = computeDistanceField(s, opts(0.03, 0.3, Side::Both, 2));
    std::vector<double> va, vb;
    a.forEachActiveVoxel([&](int, int, int, double p) { va.push_back(p); });
    b.forEachActiveVoxel([&](int, int, int, double p) { vb.push_back(p); });
    ASSERT_EQ(va.size(), vb.size());
    double worst = 0;
    for (std::size_t i = 0; i < va.size(); ++i) worst = std::max(worst, std::fabs(va[i] - vb[i]));
    EXPECT_EQ(worst, 0.0);
    EXPECT_EQ(a.stats().sweeps, b.stats().sweeps);
}

// Quads passed as quads give the same field as the same quads split in two triangles (planar).
TEST(FieldInput, QuadsAndTrianglesAgree)
{
    const Vec3 half(0.5, 0.4, 0.3);
    const DistanceField q = computeDistanceField(box(half, 3, true), opts(0.05, 0.2, Side::Both));
    const DistanceField t = computeDistanceField(box(half, 3, false), opts(0.05, 0.2, Side::Both));
    EXPECT_EQ(q.stats().activeVoxels, t.stats().activeVoxels);
    EXPECT_NEAR(q.phi(Vec3(0.61, 0.1, 0.05)), t.phi(Vec3(0.61, 0.1, 0.05)), 1e-5);
    EXPECT_NEAR(q.phi(Vec3(0.61, 0.1, 0.05)), 0.11, 0.05 * 0.1);
}

TEST(FieldInput, BadOptionsAreRefused)
{
    const Surface s = icosphere(1.0, 1);
    EXPECT_THROW(computeDistanceField(s, opts(0.0, 0.1, Side::Both)), std::invalid_argument);
    EXPECT_THROW(computeDistanceField(s, opts(0.1, 0.0, Side::Both)), std::invalid_argument);
    EXPECT_THROW(computeDistanceField(s, opts(-0.1, 0.1, Side::Both)), std::invalid_argument);
    EXPECT_THROW(computeDistanceField(s, opts(NAN, 0.1, Side::Both)), std::invalid_argument);
    EXPECT_THROW(computeDistanceField(Surface{}, opts(0.1, 0.1, Side::Both)), std::invalid_argument);
    EXPECT_THROW(parseSide("up"), std::invalid_argument);
    EXPECT_EQ(parseSide("in"), Side::In);
    DistanceField empty;
    EXPECT_THROW(empty.phi(Vec3::Zero()), OutsideBand);
}

TEST(FieldSampling, GradientIsUnitAndPhiIsContinuous)
{
    const DistanceField f = computeDistanceField(icosphere(1.0, 4), opts(0.05, 0.4, Side::Out));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int n = 0; n < 2000; ++n) {
        Vec3 dir(U(rng), U(rng), U(rng));
        if (dir.norm() < 1e-3) continue;
        const Vec3 p = dir.normalized() * (1.05 + 0.3 * (U(rng) + 1) / 2);
        const Vec3 g = f.gradient(p);
        EXPECT_NEAR(g.norm(), 1.0, 0.03);
        EXPECT_NEAR(f.phi(p), p.norm() - 1.0, 0.2 * 0.05);
    }
}
