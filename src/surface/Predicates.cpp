// eikomesh — exact orientation predicates (Shewchuk 1997): static filter, then an exact
// nonoverlapping-expansion evaluation of the determinant from the raw coordinates.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Predicates.h"

#include <cmath>
#include <limits>

namespace eiko {
namespace {

// Expansions live in caller-owned stack buffers: nonoverlapping components in increasing magnitude,
// zeros eliminated (Shewchuk's *_zeroelim routines), so the exact path never allocates.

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

/// h = e + f (Linear-Expansion-Sum via repeated Grow-Expansion); returns the length of h.
int sumExp(int elen, const double* e, int flen, const double* f, double* h)
{
    // Grow e by each component of f in turn; h holds the running sum.
    int hlen = 0;
    for (int i = 0; i < elen; ++i) h[hlen++] = e[i];
    double tmp[256];
    for (int j = 0; j < flen; ++j) {
        double q = f[j];
        int n = 0;
        for (int i = 0; i < hlen; ++i) {
            double qn, hi;
            twoSum(q, h[i], qn, hi);
            if (hi != 0.0) tmp[n++] = hi;
            q = qn;
        }
        if (q != 0.0) tmp[n++] = q;
        for (int i = 0; i < n; ++i) h[i] = tmp[i];
        hlen = n;
    }
    return hlen;
}

/// h = e * b (Scale-Expansion); returns the length of h.
int scaleExp(int elen, const double* e, double b, double* h)
{
    if (elen == 0 || b == 0.0) return 0;
    int n = 0;
    double q, hh;
    twoProd(e[0], b, q, hh);
    if (hh != 0.0) h[n++] = hh;
    for (int i = 1; i < elen; ++i) {
        double t1, t0, s, hi;
        twoProd(e[i], b, t1, t0);
        twoSum(q, t0, s, hi);
        if (hi != 0.0) h[n++] = hi;
        twoSum(t1, s, q, hi);
        if (hi != 0.0) h[n++] = hi;
    }
    if (q != 0.0) h[n++] = q;
    return n;
}

/// h = e * f; returns the length of h (h needs 2 * elen * flen entries).
int mulExp(int elen, const double* e, int flen, const double* f, double* h)
{
    int hlen = 0;
    double part[64], acc[256];
    for (int j = 0; j < flen; ++j) {
        const int plen = scaleExp(elen, e, f[j], part);
        hlen = sumExp(hlen, h, plen, part, acc);
        for (int i = 0; i < hlen; ++i) h[i] = acc[i];
    }
    return hlen;
}

/// a - b as an expansion of length <= 2.
int diffExp(double a, double b, double* h)
{
    double x, y;
    twoSum(a, -b, x, y);
    int n = 0;
    if (y != 0.0) h[n++] = y;
    if (x != 0.0) h[n++] = x;
    return n;
}

int negExp(int n, double* e)
{
    for (int i = 0; i < n; ++i) e[i] = -e[i];
    return n;
}

int signExp(int n, const double* e) { return n == 0 ? 0 : (e[n - 1] > 0 ? 1 : -1); }

/// 2x2 minor p*s - q*r of 2-component expansions; returns the length (<= 16).
int minor2(int pl, const double* p, int sl, const double* s, int ql, const double* q, int rl, const double* r, double* h)
{
    double a[8], b[8];
    const int al = mulExp(pl, p, sl, s, a);
    const int bl = negExp(mulExp(ql, q, rl, r, b), b);
    return sumExp(al, a, bl, b, h);
}

int orient3dExact(const Vec3& pa, const Vec3& pb, const Vec3& pc, const Vec3& pd)
{
    double d[9][2];
    int l[9];
    const Vec3* rows[3] = {&pa, &pb, &pc};
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) l[3 * i + k] = diffExp((*rows[i])[k], pd[k], d[3 * i + k]);
    // det = a . (b x c) with a, b, c the rows of differences.
    double m[3][16], t[3][64], s1[128], s2[192];
    const int ml0 = minor2(l[4], d[4], l[8], d[8], l[5], d[5], l[7], d[7], m[0]); // by*cz - bz*cy
    const int ml1 = minor2(l[5], d[5], l[6], d[6], l[3], d[3], l[8], d[8], m[1]); // bz*cx - bx*cz
    const int ml2 = minor2(l[3], d[3], l[7], d[7], l[4], d[4], l[6], d[6], m[2]); // bx*cy - by*cx
    const int tl0 = mulExp(ml0, m[0], l[0], d[0], t[0]);
    const int tl1 = mulExp(ml1, m[1], l[1], d[1], t[1]);
    const int tl2 = mulExp(ml2, m[2], l[2], d[2], t[2]);
    const int sl1 = sumExp(tl0, t[0], tl1, t[1], s1);
    const int sl2 = sumExp(sl1, s1, tl2, t[2], s2);
    return signExp(sl2, s2);
}

int orient2dExact(double ax, double ay, double bx, double by, double cx, double cy)
{
    double acx[2], acy[2], bcx[2], bcy[2], h[16];
    const int l1 = diffExp(ax, cx, acx), l2 = diffExp(ay, cy, acy), l3 = diffExp(bx, cx, bcx), l4 = diffExp(by, cy, bcy);
    return signExp(minor2(l1, acx, l4, bcy, l2, acy, l3, bcx, h), h);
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
    // Four points on one axis-aligned plane (CAD faces): a difference is 0 only for equal coordinates, so
    // this zero is exact, and it spares the exact arithmetic the filter below cannot avoid at det = 0.
    if ((adz == 0 && bdz == 0 && cdz == 0) || (adx == 0 && bdx == 0 && cdx == 0) || (ady == 0 && bdy == 0 && cdy == 0))
        return 0;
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
