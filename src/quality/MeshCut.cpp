// eikomesh — planar mesh cut as SVG (our own tool: cell/plane sections by edge crossings).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "quality/MeshCut.h"

#include "common/Error.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace eiko {

namespace {

using Edge = std::array<int, 2>;

/// Edges of a cell kind in HybridMesh (VTK) node order.
const std::vector<Edge>& cellEdges(CellType t)
{
    static const std::vector<Edge> tet = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    static const std::vector<Edge> pyr = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 4}, {1, 4}, {2, 4}, {3, 4}};
    static const std::vector<Edge> wedge = {{0, 1}, {1, 2}, {2, 0}, {3, 4}, {4, 5}, {5, 3}, {0, 3}, {1, 4}, {2, 5}};
    static const std::vector<Edge> hex = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                          {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    switch (t) {
    case CellType::Tet: return tet;
    case CellType::Pyramid: return pyr;
    case CellType::Wedge: return wedge;
    case CellType::Hex: return hex;
    }
    return tet;
}

/// Convex hull (Andrew's monotone chain) of the crossing points, counter-clockwise; drops
/// duplicates and collinear points so degenerate sections come out with < 3 points.
std::vector<Vec2> convexHull(std::vector<Vec2> p)
{
    std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
        return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    if (p.size() < 3) return p;
    auto cross = [](const Vec2& o, const Vec2& a, const Vec2& b) {
        return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    };
    std::vector<Vec2> h(2 * p.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
        h[k++] = p[i];
    }
    for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
        h[k++] = p[i - 1];
    }
    h.resize(k - 1);
    return h;
}

std::string num(double v)
{
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}

/// Round "nice" length (1, 2 or 5 times a power of ten) not above x.
double niceLength(double x)
{
    if (!(x > 0)) return 0;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    for (double m : {5.0, 2.0, 1.0})
        if (m * p <= x) return m * p;
    return p;
}

} // namespace

std::string xmlEscape(const std::string& s)
{
    std::string o;
    o.reserve(s.size());
    for (char c : s) {
        switch (c) {
        case '&': o += "&amp;"; break;
        case '<': o += "&lt;"; break;
        case '>': o += "&gt;"; break;
        case '"': o += "&quot;"; break;
        default: o += c;
        }
    }
    return o;
}

void cutPlaneBasis(const Vec3& normal, const Vec3& horizontal, Vec3& u, Vec3& v)
{
    const Vec3 n = normal.normalized();
    Vec3 h = horizontal - horizontal.dot(n) * n;
    if (h.norm() <= 1e-9 * std::max(1.0, horizontal.norm())) {
        int axis = 0;
        for (int k = 1; k < 3; ++k)
            if (std::abs(n[k]) < std::abs(n[axis]) - 1e-12) axis = k;
        const Vec3 e = Vec3::Unit(axis);
        h = e - e.dot(n) * n;
    }
    u = h.normalized();
    v = n.cross(u);
}

double polygonArea(const std::vector<Vec2>& poly)
{
    double a = 0;
    for (std::size_t i = 0, n = poly.size(); i < n; ++i) {
        const Vec2& p = poly[i];
        const Vec2& q = poly[(i + 1) % n];
        a += p.x() * q.y() - q.x() * p.y();
    }
    return 0.5 * a;
}

std::vector<CutPolygon> meshCut(const HybridMesh& mesh, const Vec3& point, const Vec3& normal,
                                const Vec3& horizontal)
{
    if (!(normal.norm() > 0) || !normal.allFinite())
        throw InputError("", "mesh cut: the plane normal must be a non-zero finite vector");
    const Vec3 n = normal.normalized();
    Vec3 u, v;
    cutPlaneBasis(n, horizontal, u, v);
    std::vector<CutPolygon> out;
    std::vector<double> d(8);
    std::vector<Vec2> pts;
    for (std::size_t c = 0; c < mesh.numCells(); ++c) {
        const std::int32_t* nodes = mesh.cell(c);
        const int nn = cellNodeCount(mesh.cellType[c]);
        bool pos = false, neg = false;
        for (int i = 0; i < nn; ++i) {
            d[i] = (mesh.points[nodes[i]] - point).dot(n);
            (d[i] >= 0 ? pos : neg) = true;
        }
        if (!pos || !neg) continue;
        pts.clear();
        for (const Edge& e : cellEdges(mesh.cellType[c])) {
            const double da = d[e[0]], db = d[e[1]];
            if ((da >= 0) == (db >= 0)) continue;
            const Vec3& a = mesh.points[nodes[e[0]]];
            const Vec3& b = mesh.points[nodes[e[1]]];
            const double t = da / (da - db);
            const Vec3 x = a + t * (b - a) - point;
            pts.emplace_back(x.dot(u), x.dot(v));
        }
        CutPolygon poly;
        poly.cell = c;
        poly.region = mesh.cellRegion.empty() ? kCoreRegion : mesh.cellRegion[c];
        poly.points = convexHull(pts);
        if (poly.points.size() >= 3) out.push_back(std::move(poly));
    }
    return out;
}

Vec3 defaultCutHorizontal(const HybridMesh& mesh, const Vec3& point, const Vec3& normal)
{
    const std::vector<CutPolygon> probe = meshCut(mesh, point, normal, Vec3::UnitX());
    Vec3 u, v;
    cutPlaneBasis(normal, Vec3::UnitX(), u, v);
    Vec3 horizontal = u;
    double best = -1;
    for (int k = 0; k < 3; ++k) {
        const Vec3 e = Vec3::Unit(k);
        Vec2 dir(e.dot(u), e.dot(v));
        if (dir.norm() < 1e-6) continue;
        dir.normalize();
        double lo = 1e300, hi = -1e300;
        for (const CutPolygon& p : probe)
            for (const Vec2& x : p.points) {
                lo = std::min(lo, x.dot(dir));
                hi = std::max(hi, x.dot(dir));
            }
        if (hi - lo > best + 1e-12) {
            best = hi - lo;
            horizontal = e;
        }
    }
    return horizontal;
}

std::string regionColour(Region region, int layers)
{
    if (region <= kCoreRegion) return "#d9d9d9";
    // viridis-like ramp, sampled at t in [0, 0.85] so the last layer stays distinct from the core
    static const double ramp[][3] = {{68, 1, 84},    {59, 82, 139}, {33, 145, 140},
                                     {94, 201, 98},  {253, 231, 37}};
    const double t = layers > 1 ? 0.85 * (region - 1) / double(layers - 1) : 0.0;
    const double s = t * 4;
    const int i = std::min(3, int(s));
    const double f = s - i;
    char b[8];
    std::snprintf(b, sizeof b, "#%02x%02x%02x", int(ramp[i][0] + f * (ramp[i + 1][0] - ramp[i][0]) + 0.5),
                  int(ramp[i][1] + f * (ramp[i + 1][1] - ramp[i][1]) + 0.5),
                  int(ramp[i][2] + f * (ramp[i + 1][2] - ramp[i][2]) + 0.5));
    return b;
}

std::string meshCutSvg(const HybridMesh& mesh, const Vec3& point, const Vec3& normal, const MeshCutOptions& opt)
{
    const Vec3 horizontal = opt.horizontal.norm() > 0 ? opt.horizontal : defaultCutHorizontal(mesh, point, normal);
    Vec3 u, v;
    cutPlaneBasis(normal, horizontal, u, v);
    const std::vector<CutPolygon> polys = meshCut(mesh, point, normal, horizontal);

    int layers = 0;
    for (Region r : mesh.cellRegion) layers = std::max<int>(layers, r);

    Vec2 lo(1e300, 1e300), hi(-1e300, -1e300);
    for (const CutPolygon& p : polys)
        for (const Vec2& x : p.points) {
            lo = lo.cwiseMin(x);
            hi = hi.cwiseMax(x);
        }
    if (opt.hasZoom) {
        lo = opt.zoomMin.cwiseMin(opt.zoomMax);
        hi = opt.zoomMin.cwiseMax(opt.zoomMax);
    }
    const int W = std::max(64, opt.widthPx);
    const int margin = 10;
    const int top = opt.title.empty() ? margin : 34;
    const int bottom = opt.legend ? 46 : margin;
    std::ostringstream s;
    const Vec3 nn = normal.normalized();
    auto vec = [](const Vec3& a) { return "(" + num(a.x()) + " " + num(a.y()) + " " + num(a.z()) + ")"; };
    if (polys.empty() || !(hi.x() > lo.x()) || !(hi.y() > lo.y())) {
        s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"60\" viewBox=\"0 0 " << W
          << " 60\"><text x=\"10\" y=\"35\" font-family=\"sans-serif\" font-size=\"14\">"
          << xmlEscape(opt.title.empty() ? "" : opt.title + ": ") << "the plane through " << vec(point)
          << " with normal " << vec(nn) << " cuts no cell</text></svg>\n";
        return s.str();
    }
    const double scale = (W - 2.0 * margin) / (hi.x() - lo.x());
    const int plotH = std::max(1, int(std::ceil((hi.y() - lo.y()) * scale)));
    const int H = top + plotH + bottom;
    auto X = [&](double x) { return margin + (x - lo.x()) * scale; };
    auto Y = [&](double y) { return top + (hi.y() - y) * scale; }; // SVG y points down

    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 "
      << W << " " << H << "\" font-family=\"sans-serif\">\n";
    s << "<desc>eikomesh mesh cut: plane point " << vec(point) << ", normal " << vec(nn) << "; horizontal axis u "
      << vec(u) << ", vertical v " << vec(v) << "; window u " << num(lo.x()) << ".." << num(hi.x()) << ", v "
      << num(lo.y()) << ".." << num(hi.y()) << "; " << polys.size() << " cells cut</desc>\n";
    s << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n";
    if (!opt.title.empty())
        s << "<text x=\"" << margin << "\" y=\"22\" font-size=\"15\">" << xmlEscape(opt.title) << "</text>\n";
    s << "<clipPath id=\"cutwin\"><rect x=\"" << margin << "\" y=\"" << top << "\" width=\"" << W - 2 * margin
      << "\" height=\"" << plotH << "\"/></clipPath>\n";
    // Edges thin relative to the cells shown: stroke scales with the typical polygon size.
    double meanSize = 0;
    for (const CutPolygon& p : polys) meanSize += std::sqrt(std::abs(polygonArea(p.points)));
    meanSize = meanSize / polys.size() * scale;
    const double stroke = std::clamp(0.08 * meanSize, 0.15, 0.8);
    s << "<g clip-path=\"url(#cutwin)\" stroke=\"#202020\" stroke-width=\"" << num(stroke)
      << "\" stroke-linejoin=\"round\">\n";
    // Group by region: one fill per group keeps the file small.
    std::vector<Region> regions;
    for (const CutPolygon& p : polys) regions.push_back(p.region);
    std::sort(regions.begin(), regions.end());
    regions.erase(std::unique(regions.begin(), regions.end()), regions.end());
    for (Region r : regions) {
        s << "<g fill=\"" << regionColour(r, layers) << "\">\n";
        for (const CutPolygon& p : polys) {
            if (p.region != r) continue;
            Vec2 plo = p.points[0], phi = p.points[0];
            for (const Vec2& x : p.points) {
                plo = plo.cwiseMin(x);
                phi = phi.cwiseMax(x);
            }
            if (phi.x() < lo.x() || plo.x() > hi.x() || phi.y() < lo.y() || plo.y() > hi.y()) continue;
            s << "<polygon points=\"";
            for (std::size_t i = 0; i < p.points.size(); ++i)
                s << (i ? " " : "") << num(X(p.points[i].x())) << "," << num(Y(p.points[i].y()));
            s << "\"/>\n";
        }
        s << "</g>\n";
    }
    s << "</g>\n";
    if (opt.legend) {
        const int y0 = top + plotH + 14;
        int x = margin;
        auto swatch = [&](const std::string& colour, const std::string& label) {
            s << "<rect x=\"" << x << "\" y=\"" << y0 << "\" width=\"14\" height=\"14\" fill=\"" << colour
              << "\" stroke=\"#202020\" stroke-width=\"0.5\"/><text x=\"" << x + 18 << "\" y=\"" << y0 + 12
              << "\" font-size=\"12\">" << label << "</text>\n";
            x += 26 + 7 * int(label.size());
        };
        const int shown = std::min(layers, 10);
        for (int k = 1; k <= shown; ++k) {
            // with many layers show every few, always the first and the last
            if (layers > 10 && k != 1 && k != shown) continue;
            const int r = (layers > 10 && k == shown) ? layers : k;
            swatch(regionColour(Region(r), layers), "layer " + std::to_string(r));
        }
        swatch(regionColour(kCoreRegion, layers), "core");
        const double len = niceLength(0.2 * (hi.x() - lo.x()));
        const double px = len * scale;
        const double bx = W - margin - px;
        s << "<line x1=\"" << num(bx) << "\" y1=\"" << y0 + 7 << "\" x2=\"" << num(bx + px) << "\" y2=\"" << y0 + 7
          << "\" stroke=\"black\" stroke-width=\"2\"/><text x=\"" << W - margin << "\" y=\"" << y0 + 26
          << "\" font-size=\"12\" text-anchor=\"end\">";
        char b[32];
        std::snprintf(b, sizeof b, "%g", len);
        s << b << " (mesh units)</text>\n";
    }
    s << "</svg>\n";
    return s.str();
}

} // namespace eiko
