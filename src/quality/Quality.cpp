// eikomesh — cell quality measures and the Tables 1–4 summary of Wang & Murgie (IMR 2006) §4.
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// NES after the equiangle skewness of Fluent/Gambit (the paper's ref. [25]); aspect ratio = eq. (4).
#include "quality/Quality.h"
#include "quality/CellGeometry.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace eiko {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Angle in degrees between two vectors (0 when one is zero).
double angleDeg(const Vec3& a, const Vec3& b)
{
    const double s = a.cross(b).norm(), c = a.dot(b);
    if (s == 0 && c == 0) return 0.0;
    return std::atan2(s, c) * 180.0 / kPi;
}

/// Circumradius of a triangle, R = abc / (4 area); infinite for a degenerate triangle.
double circumradius(const Vec3& a, const Vec3& b, const Vec3& c)
{
    const double la = (b - c).norm(), lb = (c - a).norm(), lc = (a - b).norm();
    const double area2 = (b - a).cross(c - a).norm();
    if (area2 <= 0) return std::numeric_limits<double>::infinity();
    return la * lb * lc / (2.0 * area2);
}

std::string fmt(const char* f, double v)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

} // namespace

double faceSkewness(const double* a, int n)
{
    const double te = n == 3 ? 60.0 : 90.0;
    const double mx = *std::max_element(a, a + n), mn = *std::min_element(a, a + n);
    return std::clamp(std::max((mx - te) / (180.0 - te), (te - mn) / te), 0.0, 1.0);
}

int nesClassOf(double nes)
{
    int c = 0;
    while (c < 4 && nes >= kNesClassBounds[c]) ++c;
    return c;
}

const char* nesClassLabel(int c)
{
    static const char* names[] = {"Excellent", "Good", "Fair", "Poor", "Bad"};
    return names[std::clamp(c, 0, 4)];
}

std::vector<CellQuality> cellQuality(const HybridMesh& mesh)
{
    std::vector<CellQuality> q(mesh.numCells());
    tbb::parallel_for(std::size_t(0), mesh.numCells(), [&](std::size_t c) {
        const CellType t = mesh.cellType[c];
        const std::int32_t* nodes = mesh.cell(c);
        auto pt = [&](int i) -> const Vec3& { return mesh.points[nodes[i]]; };
        CellQuality& r = q[c];
        // skewness: max over faces
        std::array<std::int8_t, 4> fs[6];
        const int nf = cellFaces(t, fs);
        double nes = 0;
        for (int f = 0; f < nf; ++f) {
            const int m = fs[f][3] >= 0 ? 4 : 3;
            double ang[4];
            for (int i = 0; i < m; ++i) {
                const Vec3& p = pt(fs[f][i]);
                ang[i] = angleDeg(pt(fs[f][(i + 1) % m]) - p, pt(fs[f][(i + m - 1) % m]) - p);
            }
            nes = std::max(nes, faceSkewness(ang, m));
        }
        r.nes = nes;
        double det[8], sc[8];
        const int nc = cornerJacobians(t, pt, det, sc);
        r.minJacobian = *std::min_element(sc, sc + nc);
        r.volume = cellVolume(t, pt);
        r.foamAspect = foamCellAspectRatio(t, pt);
        r.aspectRatio = 0;
        if (t == CellType::Wedge) {
            const double lat = ((pt(3) - pt(0)).norm() + (pt(4) - pt(1)).norm() + (pt(5) - pt(2)).norm()) / 3;
            const double rad = 0.5 * (circumradius(pt(0), pt(1), pt(2)) + circumradius(pt(3), pt(4), pt(5)));
            r.aspectRatio = std::isfinite(rad) && rad > 0 ? lat / rad : 0.0;
        }
    });
    return q;
}

QualityReport summarizeQuality(const HybridMesh& mesh, const std::vector<CellQuality>& q)
{
    QualityReport r;
    r.cells = mesh.numCells();
    r.points = mesh.numPoints();
    auto grow = [](QualityReport::Range& g, double v) {
        if (g.count == 0) g.min = g.max = v;
        g.min = std::min(g.min, v);
        g.max = std::max(g.max, v);
        ++g.count;
    };
    double nesSum = 0, nesSumP = 0, arSum = 0;
    r.minJacobian = q.empty() ? 0.0 : 1.0;
    bool firstAr = true;
    for (std::size_t c = 0; c < q.size() && c < mesh.numCells(); ++c) {
        const CellType t = mesh.cellType[c];
        const Region reg = mesh.cellRegion.size() > c ? mesh.cellRegion[c] : kCoreRegion;
        if (reg > 0 && (t == CellType::Wedge || t == CellType::Hex)) {
            if (r.layerVolume.size() < std::size_t(reg)) r.layerVolume.resize(reg);
            grow(r.layerVolume[reg - 1], q[c].volume);
        }
        auto it = std::find_if(r.typeVolume.begin(), r.typeVolume.end(),
                               [&](const auto& e) { return e.first == t; });
        if (it == r.typeVolume.end()) {
            r.typeVolume.push_back({t, {}});
            it = r.typeVolume.end() - 1;
        }
        grow(it->second, q[c].volume);
        const int cls = nesClassOf(q[c].nes);
        ++r.nesClasses[cls];
        nesSum += q[c].nes;
        r.nesMax = std::max(r.nesMax, q[c].nes);
        if (q[c].nes >= kNesClassBounds[3]) ++r.badCells;
        if (!(q[c].minJacobian > 0) || !(q[c].volume > 0)) ++r.invalidCells;
        r.minJacobian = std::min(r.minJacobian, q[c].minJacobian);
        if (t == CellType::Wedge) {
            ++r.prisms;
            ++r.nesClassesPrisms[cls];
            nesSumP += q[c].nes;
            const double a = q[c].aspectRatio;
            arSum += a;
            if (firstAr) r.aspectMin = r.aspectMax = a, firstAr = false;
            r.aspectMin = std::min(r.aspectMin, a);
            r.aspectMax = std::max(r.aspectMax, a);
        }
    }
    std::sort(r.typeVolume.begin(), r.typeVolume.end(),
              [](const auto& a, const auto& b) { return a.first > b.first; });
    if (!q.empty()) r.nesMean = nesSum / double(q.size());
    if (r.prisms) {
        r.nesMeanPrisms = nesSumP / double(r.prisms);
        r.aspectMean = arSum / double(r.prisms);
        const double w = (r.aspectMax - r.aspectMin) / 10.0;
        for (std::size_t c = 0; c < q.size() && c < mesh.numCells(); ++c) {
            if (mesh.cellType[c] != CellType::Wedge) continue;
            int b = w > 0 ? int((q[c].aspectRatio - r.aspectMin) / w) : 0;
            ++r.aspectHistogram[std::clamp(b, 0, 9)];
        }
    }
    return r;
}

std::string QualityReport::tables() const
{
    std::ostringstream o;
    auto pct = [](std::size_t n, std::size_t tot) { return tot ? 100.0 * double(n) / double(tot) : 0.0; };
    o << "Mesh: " << cells << " cells, " << points << " points\n\n";
    o << "Table 1. Prismatic element volume range per layer\n";
    o << "  layer        count        min. size        max. size\n";
    for (std::size_t k = 0; k < layerVolume.size(); ++k)
        o << "  " << fmt("%5.0f", double(k + 1)) << fmt("%13.0f", double(layerVolume[k].count))
          << fmt("%17.4e", layerVolume[k].min) << fmt("%17.4e", layerVolume[k].max) << "\n";
    if (layerVolume.empty()) o << "  (no layer cells)\n";
    o << "\nTable 2. Overall volume range\n";
    o << "  type                count        min. size        max. size\n";
    for (const auto& [t, g] : typeVolume) {
        char name[32];
        std::snprintf(name, sizeof name, "%-14s", cellTypeName(t));
        o << "  " << name << fmt("%11.0f", double(g.count)) << fmt("%17.4e", g.min) << fmt("%17.4e", g.max)
          << "\n";
    }
    o << "\nTable 3. Histogram of aspect ratio (prisms)\n";
    o << "  range                          number of prisms          %\n";
    if (prisms) {
        const double w = (aspectMax - aspectMin) / 10.0;
        for (int b = 0; b < 10; ++b)
            o << "  " << fmt("%12.6f", aspectMin + b * w) << " - " << fmt("%-12.6f", aspectMin + (b + 1) * w)
              << fmt("%18.0f", double(aspectHistogram[b])) << fmt("%13.6f", pct(aspectHistogram[b], prisms))
              << "\n";
        o << "  total" << fmt("%43.0f", double(prisms)) << "          100\n";
        o << "  Averaged aspect ratio = " << fmt("%.6g", aspectMean) << "\n";
    } else {
        o << "  (no prisms)\n";
    }
    o << "\nTable 4. Histogram of normalized equiangular skewness\n";
    o << "  value of NES           cells          %   prisms          %   cell quality\n";
    const double lo[5] = {0, 0.25, 0.5, 0.75, 0.9}, hi[5] = {0.25, 0.5, 0.75, 0.9, 1.0};
    for (int c = 0; c < 5; ++c)
        o << "  " << fmt("%.6f", lo[c]) << " - " << fmt("%.6f", hi[c]) << fmt("%9.0f", double(nesClasses[c]))
          << fmt("%11.6f", pct(nesClasses[c], cells)) << fmt("%9.0f", double(nesClassesPrisms[c]))
          << fmt("%11.6f", pct(nesClassesPrisms[c], prisms)) << "   " << nesClassLabel(c) << "\n";
    o << "  total" << fmt("%24.0f", double(cells)) << "        100" << fmt("%9.0f", double(prisms)) << "        100\n";
    o << "  Averaged normalized equiangular skewness = " << fmt("%.6g", nesMean) << " (prisms "
      << fmt("%.6g", nesMeanPrisms) << "), max " << fmt("%.6g", nesMax) << "\n";
    o << "\nBad cells (NES >= 0.9): " << badCells << "; invalid cells (corner Jacobian or volume <= 0): "
      << invalidCells << "; min scaled corner Jacobian " << fmt("%.6g", minJacobian) << "\n";
    return o.str();
}

nlohmann::json QualityReport::toJson() const
{
    using nlohmann::json;
    json j;
    j["cells"] = cells;
    j["points"] = points;
    json layers = json::array();
    for (std::size_t k = 0; k < layerVolume.size(); ++k)
        layers.push_back({{"layer", k + 1}, {"count", layerVolume[k].count}, {"min", layerVolume[k].min},
                          {"max", layerVolume[k].max}});
    j["layerVolume"] = layers;
    json types = json::object();
    for (const auto& [t, g] : typeVolume) types[cellTypeName(t)] = {{"count", g.count}, {"min", g.min}, {"max", g.max}};
    j["typeVolume"] = types;
    json ar = {{"prisms", prisms}, {"min", aspectMin}, {"max", aspectMax}, {"mean", aspectMean}};
    ar["histogram"] = json::array();
    const double w = (aspectMax - aspectMin) / 10.0;
    for (int b = 0; b < 10; ++b)
        ar["histogram"].push_back({{"from", aspectMin + b * w}, {"to", aspectMin + (b + 1) * w},
                                   {"count", aspectHistogram[b]}});
    j["aspectRatio"] = ar;
    json nes = {{"mean", nesMean}, {"max", nesMax}, {"meanPrisms", nesMeanPrisms}};
    nes["classes"] = json::array();
    for (int c = 0; c < 5; ++c)
        nes["classes"].push_back(
            {{"class", nesClassLabel(c)}, {"cells", nesClasses[c]}, {"prisms", nesClassesPrisms[c]}});
    j["nes"] = nes;
    j["badCells"] = badCells;
    j["invalidCells"] = invalidCells;
    j["minJacobian"] = minJacobian;
    return j;
}

} // namespace eiko
