// eikomesh — exact orientation predicates (Shewchuk 1997): static filter, then an exact
// nonoverlapping-expansion evaluation of the determinant from the raw coordinates.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Predicates.h"

#include <cmath>
#include <limits>
#include <vector>

namespace eiko {
namespace {

using Expansion = std::vector<double>; // nonoverlapping, increasing magnitude, zeros eliminated

constexpr double kEps = std::numeric_limits<double>::epsilon() * 0.5; // Shewchuk's epsilon
const double kO3Bound = (7.0 + 56.0 * kEps) * kEps;
const double kO2Bound = (3.0 + 16.0 * kEps) * kEps;

inline void twoSum(double a, double b, double& x, double& y)
{
    x = a + b;
    const double bv = x - a;
    const double av = x - bv;
    y = (a - av) + (b - bv);
}

inline void twoProd(double a, double b, double& x, double& y)
{
    x = a * b;
    y = std::fma(a, b, -x);
}

/// e + b (Grow-Expansion with zero elimination).
Expansion grow(const Expansion& e, double b)
{
    Expansion h;
    h.reserve(e.size() + 1);
    double q = b;
    for (double ei : e) {
        double qn, hi;
        twoSum(q, ei, qn, hi);
        if (hi != 0.0) h.push_back(hi);
        q = qn;
    }
    if (q != 0.0 || h.empty()) h.push_back(q);
    return h;
}

Expansion add(const Expansion& e, const Expansion& f)
{
    Expansion h = e;
    for (double fi : f) h = grow(h, fi);
    return h;
}

/// e * b (Scale-Expansion with zero elimination).
Expansion scale(const Expansion& e, double b)
{
    Expansion h;
    if (e.empty()) return h;
    h.reserve(2 * e.size());
    double q, hh;
    twoProd(e[0], b, q, hh);
    if (hh != 0.0) h.push_back(hh);
    for (std::size_t i = 1; i < e.size(); ++i) {
        double t1, t0, s, hi;
        twoProd(e[i], b, t1, t0);
        twoSum(q, t0, s, hi);
        if (hi != 0.0) h.push_back(hi);
        twoSum(t1, s, q, hi); // t1 and s: |s| <= |t1| not guaranteed, so use twoSum, not fastTwoSum
        if (hi != 0.0) h.push_back(hi);
    }
    if (q != 0.0 || h.empty()) h.push_back(q);
    return h;
}

Expansion mul(const Expansion& e, const Expansion& f)
{
    Expansion h{0.0};
    for (double fi : f) h = add(h, scale(e, fi));
    return h;
}

Expansion diff(double a, double b)
{
    double x, y;
    twoSum(a, -b, x, y);
    Expansion e;
    if (y != 0.0) e.push_back(y);
    e.push_back(x);
    return e;
}

Expansion neg(Expansion e)
{
    for (double& v : e) v = -v;
    return e;
}

int sign(const Expansion& e)
{
    for (auto it = e.rbegin(); it != e.rend(); ++it)
        if (*it != 0.0) return *it > 0 ? 1 : -1;
    return 0;
}

int orient3dExact(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    const Expansion adx = diff(a.x(), d.x()), ady = diff(a.y(), d.y()), adz = diff(a.z(), d.z());
    const Expansion bdx = diff(b.x(), d.x()), bdy = diff(b.y(), d.y()), bdz = diff(b.z(), d.z());
    const Expansion cdx = diff(c.x(), d.x()), cdy = diff(c.y(), d.y()), cdz = diff(c.z(), d.z());
    const Expansion m1 = add(mul(bdy, cdz), neg(mul(bdz, cdy)));
    const Expansion m2 = add(mul(bdz, cdx), neg(mul(bdx, cdz)));
    const Expansion m3 = add(mul(bdx, cdy), neg(mul(bdy, cdx)));
    return sign(add(add(mul(adx, m1), mul(ady, m2)), mul(adz, m3)));
}

int orient2dExact(double ax, double ay, double bx, double by, double cx, double cy)
{
    const Expansion acx = diff(ax, cx), acy = diff(ay, cy), bcx = diff(bx, cx), bcy = diff(by, cy);
    return sign(add(mul(acx, bcy), neg(mul(acy, bcx))));
}

int orient2dRaw(double ax, double ay, double bx, double by, double cx, double cy)
{
    const double l = (ax - cx) * (by - cy), r = (ay - cy) * (bx - cx);
    const double det = l - r;
    const double bound = kO2Bound * (std::fabs(l) + std::fabs(r));
    if (det > bound) return 1;
    if (-det > bound) return -1;
    return orient2dExact(ax, ay, bx, by, cx, cy);
}

} // namespace

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d)
{
    const double adx = a.x() - d.x(), ady = a.y() - d.y(), adz = a.z() - d.z();
    const double bdx = b.x() - d.x(), bdy = b.y() - d.y(), bdz = b.z() - d.z();
    const double cdx = c.x() - d.x(), cdy = c.y() - d.y(), cdz = c.z() - d.z();
    const double bdxcdy = bdx * cdy, cdxbdy = cdx * bdy;
    const double cdxady = cdx * ady, adxcdy = adx * cdy;
    const double adxbdy = adx * bdy, bdxady = bdx * ady;
    const double det = adz * (bdxcdy - cdxbdy) + bdz * (cdxady - adxcdy) + cdz * (adxbdy - bdxady);
    const double permanent = (std::fabs(bdxcdy) + std::fabs(cdxbdy)) * std::fabs(adz) +
                             (std::fabs(cdxady) + std::fabs(adxcdy)) * std::fabs(bdz) +
                             (std::fabs(adxbdy) + std::fabs(bdxady)) * std::fabs(cdz);
    const double bound = kO3Bound * permanent;
    if (det > bound) return 1;
    if (-det > bound) return -1;
    return orient3dExact(a, b, c, d);
}

int orient2d(const Vec3& a, const Vec3& b, const Vec3& c, int drop)
{
    const int i = drop == 0 ? 1 : 0, j = drop == 2 ? 1 : 2;
    return orient2dRaw(a[i], a[j], b[i], b[j], c[i], c[j]);
}

bool collinear(const Vec3& a, const Vec3& b, const Vec3& c)
{
    return orient2d(a, b, c, 0) == 0 && orient2d(a, b, c, 1) == 0 && orient2d(a, b, c, 2) == 0;
}

} // namespace eiko
