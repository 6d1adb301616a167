// eikomesh — HTML quality report: histograms of the paper's quality measures (Wang & Murgie 2006,
// Tables 1-4: per-layer prism volumes, volume ranges, aspect-ratio and NES histograms), summary,
// timings and a mesh cut, in one self-contained file (inline SVG, no scripts, no external links).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "quality/Report.h"

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "quality/MeshCut.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

namespace eiko {

namespace {

std::string fmtg(double v, int prec = 5)
{
    if (!std::isfinite(v)) return "-";
    char b[40];
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    return b;
}

std::string fmtf(double v, int decimals)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.*f", decimals, v);
    return b;
}

/// A vertical bar chart as inline SVG: one group of bars per label, one bar per series, each bar
/// labelled with its count; y axis = count.
std::string barChart(const std::vector<std::string>& labels, const std::vector<std::vector<double>>& series,
                     const std::vector<std::string>& seriesNames, const std::vector<std::string>& colours,
                     const std::string& xTitle)
{
    const int W = 720, H = 300, left = 56, right = 12, top = 28, bottom = 62;
    const int plotW = W - left - right, plotH = H - top - bottom;
    double ymax = 0;
    for (const auto& s : series)
        for (double v : s) ymax = std::max(ymax, v);
    if (ymax <= 0) ymax = 1;
    // round the axis up to a nice number
    const double p = std::pow(10.0, std::floor(std::log10(ymax)));
    double axis = p;
    for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
        if (m * p >= ymax) {
            axis = m * p;
            break;
        }
    std::ostringstream s;
    s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
      << " " << H << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
    s << "<rect x=\"0\" y=\"0\" width=\"" << W << "\" height=\"" << H << "\" fill=\"white\"/>\n";
    for (int k = 0; k <= 4; ++k) {
        const double y = top + plotH - plotH * k / 4.0;
        s << "<line x1=\"" << left << "\" y1=\"" << fmtf(y, 1) << "\" x2=\"" << W - right << "\" y2=\"" << fmtf(y, 1)
          << "\" stroke=\"#e0e0e0\"/><text x=\"" << left - 4 << "\" y=\"" << fmtf(y + 4, 1)
          << "\" text-anchor=\"end\">" << fmtg(axis * k / 4.0, 4) << "</text>\n";
    }
    const std::size_t ng = labels.size(), ns = series.size();
    const double gw = ng ? double(plotW) / ng : plotW;
    const double bw = 0.8 * gw / std::max<std::size_t>(1, ns);
    for (std::size_t g = 0; g < ng; ++g) {
        for (std::size_t k = 0; k < ns; ++k) {
            const double v = g < series[k].size() ? series[k][g] : 0;
            const double h = plotH * v / axis;
            const double x = left + g * gw + 0.1 * gw + k * bw;
            s << "<rect x=\"" << fmtf(x, 1) << "\" y=\"" << fmtf(top + plotH - h, 1) << "\" width=\""
              << fmtf(std::max(1.0, bw - 1), 1) << "\" height=\"" << fmtf(h, 1) << "\" fill=\"" << colours[k % colours.size()]
              << "\"><title>" << xmlEscape(seriesNames[k]) << ", " << xmlEscape(labels[g]) << ": " << fmtg(v, 10)
              << "</title></rect>\n";
            if (v > 0)
                s << "<text x=\"" << fmtf(x + 0.5 * bw, 1) << "\" y=\"" << fmtf(top + plotH - h - 3, 1)
                  << "\" text-anchor=\"middle\" font-size=\"9\">" << fmtg(v, 10) << "</text>\n";
        }
        // labels may be two lines: "name\nrange"
        const std::string& lab = labels[g];
        const std::size_t nl = lab.find('\n');
        const double cx = left + (g + 0.5) * gw;
        s << "<text x=\"" << fmtf(cx, 1) << "\" y=\"" << top + plotH + 14 << "\" text-anchor=\"middle\">"
          << xmlEscape(lab.substr(0, nl)) << "</text>\n";
        if (nl != std::string::npos)
            s << "<text x=\"" << fmtf(cx, 1) << "\" y=\"" << top + plotH + 27
              << "\" text-anchor=\"middle\" font-size=\"9\">" << xmlEscape(lab.substr(nl + 1)) << "</text>\n";
    }
    s << "<line x1=\"" << left << "\" y1=\"" << top + plotH << "\" x2=\"" << W - right << "\" y2=\"" << top + plotH
      << "\" stroke=\"black\"/>\n";
    s << "<text x=\"" << left + plotW / 2 << "\" y=\"" << H - 22 << "\" text-anchor=\"middle\" font-size=\"12\">"
      << xmlEscape(xTitle) << "</text>\n";
    s << "<text x=\"14\" y=\"" << top + plotH / 2 << "\" transform=\"rotate(-90 14 " << top + plotH / 2
      << ")\" text-anchor=\"middle\" font-size=\"12\">cells</text>\n";
    int lx = left;
    for (std::size_t k = 0; k < ns; ++k) {
        s << "<rect x=\"" << lx << "\" y=\"" << H - 14 << "\" width=\"10\" height=\"10\" fill=\""
          << colours[k % colours.size()] << "\"/><text x=\"" << lx + 14 << "\" y=\"" << H - 5 << "\">"
          << xmlEscape(seriesNames[k]) << "</text>\n";
        lx += 24 + 7 * int(seriesNames[k].size());
    }
    s << "<text x=\"" << left << "\" y=\"16\" font-size=\"12\">cells per bin</text>\n";
    s << "</svg>\n";
    return s.str();
}

struct Stats {
    std::size_t n = 0, nonPositive = 0;
    double min = std::numeric_limits<double>::infinity(), max = -std::numeric_limits<double>::infinity(), sum = 0;
    void add(double v)
    {
        ++n;
        nonPositive += !(v > 0);
        min = std::min(min, v);
        max = std::max(max, v);
        sum += v;
    }
    double mean() const { return n ? sum / n : std::numeric_limits<double>::quiet_NaN(); }
};

std::string pct(std::size_t k, std::size_t n) { return n ? fmtf(100.0 * k / n, 2) : "-"; }

void checkSize(const std::vector<double>& v, std::size_t n, const char* what)
{
    if (!v.empty() && v.size() != n)
        throw InputError("", std::string("report: ") + what + " has " + std::to_string(v.size()) +
                                 " values for a mesh of " + std::to_string(n) + " cells");
}

const char* kCss = R"(body{font-family:sans-serif;max-width:1000px;margin:1.5em auto;padding:0 1em;color:#222}
h1{font-size:1.5em}h2{font-size:1.2em;margin-top:1.6em;border-bottom:1px solid #ccc}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:2px 8px;text-align:right}
th{background:#f2f2f2}td.k{text-align:left}.bad{color:#b00;font-weight:bold}
pre{background:#f7f7f7;padding:.6em;overflow-x:auto;font-size:.85em}.bar{background:#4c78a8;height:10px}
.note{color:#555;font-size:.9em}svg{max-width:100%;height:auto})";

} // namespace

const std::vector<std::string>& nesClassNames()
{
    static const std::vector<std::string> names = {"Excellent", "Good", "Fair", "Poor", "Bad"};
    return names;
}

int nesClass(double nes)
{
    if (nes < 0.25) return 0;
    if (nes < 0.5) return 1;
    if (nes < 0.75) return 2;
    if (nes < 0.9) return 3;
    return 4; // also NaN: a cell whose skewness cannot be computed is Bad
}

std::string reportHtml(const ReportInput& in)
{
    const HybridMesh* m = in.mesh;
    const std::size_t nc = m ? m->numCells() : 0;
    checkSize(in.nes, nc, "nes");
    checkSize(in.aspectRatio, nc, "aspectRatio");
    checkSize(in.volume, nc, "volume");

    std::ostringstream h;
    h << "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
      << "<title>" << xmlEscape(in.title) << "</title>\n<style>" << kCss << "</style>\n</head>\n<body>\n";
    h << "<h1>" << xmlEscape(in.title.empty() ? "eikomesh report" : in.title) << "</h1>\n";
    h << "<p class=\"note\">eikomesh " << EIKO_VERSION
      << " hybrid prism/tetrahedral mesh. Quality measures as in Wang &amp; Murgie, <i>Hybrid Mesh Generation for "
         "Viscous Flow Simulation</i>, IMR 2006 (Tables 1-4).</p>\n";

    // --- summary --------------------------------------------------------------------------------
    h << "<h2>Summary</h2>\n<table>\n";
    for (const auto& [k, v] : in.summary) h << "<tr><td class=\"k\">" << xmlEscape(k) << "</td><td class=\"k\">" << xmlEscape(v) << "</td></tr>\n";
    if (m) {
        std::map<CellType, std::size_t> types;
        for (CellType t : m->cellType) ++types[t];
        std::string s;
        for (const auto& [t, n] : types) s += (s.empty() ? "" : ", ") + std::to_string(n) + " " + cellTypeName(t);
        h << "<tr><td class=\"k\">cells by type</td><td class=\"k\">" << xmlEscape(s.empty() ? "none" : s) << "</td></tr>\n";
    }
    h << "</table>\n";

    auto isLayer = [&](std::size_t c) { return m->cellRegion[c] > kCoreRegion; };

    // --- NES --------------------------------------------------------------------------------------
    if (m && !in.nes.empty()) {
        std::vector<double> lay(5, 0), core(5, 0);
        Stats sl, sc;
        for (std::size_t c = 0; c < nc; ++c) {
            const int k = nesClass(in.nes[c]);
            (isLayer(c) ? lay : core)[k] += 1;
            (isLayer(c) ? sl : sc).add(in.nes[c]);
        }
        static const char* ranges[] = {"0-0.25", "0.25-0.5", "0.5-0.75", "0.75-0.9", "0.9-1"};
        std::vector<std::string> labels;
        for (int k = 0; k < 5; ++k) labels.push_back(nesClassNames()[k] + "\n" + ranges[k]);
        h << "<h2>Normalized equiangular skewness (NES)</h2>\n";
        h << "<p class=\"note\">0 = ideal shape, 1 = degenerate. Paper's ball valve (3 layers): mean over prisms "
             "0.16386, 26 of 5286 prisms Bad.</p>\n";
        h << barChart(labels, {lay, core}, {"layer cells (prisms)", "core cells (tetrahedra)"}, {"#3b528b", "#bdbdbd"},
                      "NES class");
        h << "<table>\n<tr><th>class</th><th>range</th><th>layer cells</th><th>%</th><th>core cells</th><th>%</th></tr>\n";
        for (int k = 0; k < 5; ++k)
            h << "<tr><td class=\"k\">" << nesClassNames()[k] << "</td><td>" << ranges[k] << "</td><td>" << std::size_t(lay[k])
              << "</td><td>" << pct(std::size_t(lay[k]), sl.n) << "</td><td>" << std::size_t(core[k]) << "</td><td>"
              << pct(std::size_t(core[k]), sc.n) << "</td></tr>\n";
        h << "<tr><th class=\"k\">total</th><th></th><th>" << sl.n << "</th><th></th><th>" << sc.n << "</th><th></th></tr>\n";
        h << "<tr><td class=\"k\">mean NES</td><td></td><td>" << fmtg(sl.mean()) << "</td><td></td><td>"
          << fmtg(sc.mean()) << "</td><td></td></tr>\n</table>\n";
    }

    // --- aspect ratio ----------------------------------------------------------------------------------
    if (m && !in.aspectRatio.empty()) {
        Stats s;
        for (std::size_t c = 0; c < nc; ++c)
            if (in.aspectRatio[c] > 0) s.add(in.aspectRatio[c]);
        h << "<h2>Prism aspect ratio</h2>\n";
        h << "<p class=\"note\">Paper's definition (Table 3: the smaller the flatter; paper's mean 0.012623). 10 equal "
             "bins between the smallest and largest value; cells without an aspect ratio (0) are left out.</p>\n";
        if (s.n == 0) {
            h << "<p>No cell has an aspect ratio.</p>\n";
        } else {
            const double lo = s.min, hi = s.max, w = (hi - lo) / 10;
            std::vector<double> bins(10, 0);
            for (std::size_t c = 0; c < nc; ++c) {
                const double a = in.aspectRatio[c];
                if (!(a > 0)) continue;
                int b = w > 0 ? int((a - lo) / w) : 0;
                bins[std::clamp(b, 0, 9)] += 1;
            }
            std::vector<std::string> labels;
            for (int b = 0; b < 10; ++b) labels.push_back(fmtg(lo + b * w, 3) + "\n-" + fmtg(lo + (b + 1) * w, 3));
            h << barChart(labels, {bins}, {"prisms"}, {"#21918c"}, "aspect ratio");
            h << "<table>\n<tr><th>range</th><th>prisms</th><th>%</th></tr>\n";
            for (int b = 0; b < 10; ++b)
                h << "<tr><td>" << fmtf(lo + b * w, 6) << " - " << fmtf(lo + (b + 1) * w, 6) << "</td><td>" << std::size_t(bins[b])
                  << "</td><td>" << pct(std::size_t(bins[b]), s.n) << "</td></tr>\n";
            h << "<tr><th>total</th><th>" << s.n << "</th><th>100</th></tr>\n<tr><td class=\"k\">mean</td><td>"
              << fmtg(s.mean(), 6) << "</td><td></td></tr>\n</table>\n";
        }
    }

    // --- volumes per layer -----------------------------------------------------------------------------
    if (m && !in.volume.empty()) {
        std::map<int, Stats> per;
        Stats prisms, core;
        for (std::size_t c = 0; c < nc; ++c) {
            const double v = in.volume[c];
            per[m->cellRegion[c]].add(v);
            (isLayer(c) ? prisms : core).add(v);
        }
        h << "<h2>Cell volumes per layer</h2>\n";
        h << "<table>\n<tr><th>region</th><th>cells</th><th>min volume</th><th>max volume</th><th>mean</th>"
             "<th>non-positive</th></tr>\n";
        auto row = [&](const std::string& name, const Stats& s) {
            h << "<tr><td class=\"k\">" << xmlEscape(name) << "</td><td>" << s.n << "</td><td>" << fmtg(s.min) << "</td><td>"
              << fmtg(s.max) << "</td><td>" << fmtg(s.mean()) << "</td><td" << (s.nonPositive ? " class=\"bad\"" : "")
              << ">" << s.nonPositive << "</td></tr>\n";
        };
        for (const auto& [r, s] : per)
            if (r > kCoreRegion) row("layer " + std::to_string(r), s);
        if (prisms.n) row("all layer cells", prisms);
        if (core.n) row("core", core);
        h << "</table>\n";
    }

    // --- mesh cut ------------------------------------------------------------------------------------
    if (m && in.hasCut && nc > 0) {
        h << "<h2>Mesh cut</h2>\n";
        MeshCutOptions o;
        o.title = "cells cut by the plane through (" + fmtg(in.cutPoint.x(), 4) + ", " + fmtg(in.cutPoint.y(), 4) +
                  ", " + fmtg(in.cutPoint.z(), 4) + ") with normal (" + fmtg(in.cutNormal.x(), 3) + ", " +
                  fmtg(in.cutNormal.y(), 3) + ", " + fmtg(in.cutNormal.z(), 3) + ")";
        h << meshCutSvg(*m, in.cutPoint, in.cutNormal, o);
        // A zoom on the wall nearest the middle of the section shows the layers themselves.
        const Vec3 horiz = defaultCutHorizontal(*m, in.cutPoint, in.cutNormal);
        const std::vector<CutPolygon> polys = meshCut(*m, in.cutPoint, in.cutNormal, horiz);
        Vec2 lo(1e300, 1e300), hi(-1e300, -1e300), mid;
        for (const CutPolygon& p : polys)
            for (const Vec2& x : p.points) {
                lo = lo.cwiseMin(x);
                hi = hi.cwiseMax(x);
            }
        mid = 0.5 * (lo + hi);
        auto centroid = [](const CutPolygon& p) {
            Vec2 c = Vec2::Zero();
            for (const Vec2& x : p.points) c += x;
            return Vec2(c / double(p.points.size()));
        };
        // Wall cell (layer 1) nearest the middle of the section.
        double best = 1e300;
        Vec2 at = mid;
        for (const CutPolygon& p : polys)
            if (p.region == 1 && (centroid(p) - mid).squaredNorm() < best) {
                best = (centroid(p) - mid).squaredNorm();
                at = centroid(p);
            }
        if (best < 1e300) {
            // Stack thickness t: per layer the median of area / longest edge of its sections.
            std::map<int, std::vector<double>> thick;
            std::vector<double> wallEdge; // along the wall: the longest edge of a layer-1 section
            for (const CutPolygon& p : polys) {
                if (p.region <= kCoreRegion) continue;
                double edge = 0;
                for (std::size_t i = 0; i < p.points.size(); ++i)
                    edge = std::max(edge, (p.points[i] - p.points[(i + 1) % p.points.size()]).norm());
                if (edge > 0) thick[p.region].push_back(std::abs(polygonArea(p.points)) / edge);
                if (p.region == 1) wallEdge.push_back(edge);
            }
            double t = 0;
            int top = 1;
            for (auto& [r, v] : thick) {
                std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
                t += v[v.size() / 2];
                top = std::max(top, r);
            }
            // Centre on the outermost layer next to that wall cell, so the window shows wall, layers
            // and the first core cells.
            double near = 1e300;
            Vec2 c = at;
            for (const CutPolygon& p : polys)
                if (p.region == top && (centroid(p) - at).squaredNorm() < near) {
                    near = (centroid(p) - at).squaredNorm();
                    c = centroid(p);
                }
            at = c;
            double half = std::max(3.0 * t, 1e-6 * (hi - lo).norm());
            MeshCutOptions z = o;
            z.horizontal = horiz;
            z.hasZoom = true;
            // wide enough to show a wall cell or so
            // (90th percentile: a plane cuts many wall cells near a corner, into short slivers)
            const std::size_t q = wallEdge.size() * 9 / 10;
            std::nth_element(wallEdge.begin(), wallEdge.begin() + q, wallEdge.end());
            const double halfW = std::max(1.2 * wallEdge[q], 2 * half);
            half = std::max(half, halfW / 3); // at most 3:1, so a slanted wall stays in view
            z.zoomMin = at - Vec2(halfW, half);
            z.zoomMax = at + Vec2(halfW, half);
            z.widthPx = 720;
            z.title = "zoom on the layers nearest the middle of the section (u " + fmtg(z.zoomMin.x(), 3) + ".." +
                      fmtg(z.zoomMax.x(), 3) + ", v " + fmtg(z.zoomMin.y(), 3) + ".." + fmtg(z.zoomMax.y(), 3) + ")";
            h << meshCutSvg(*m, in.cutPoint, in.cutNormal, z);
        }
    }

    // --- paper's tables, timings --------------------------------------------------------------------------
    if (!in.tablesText.empty())
        h << "<h2>Tables 1-4 (as printed by eikomesh)</h2>\n<pre>" << xmlEscape(in.tablesText) << "</pre>\n";
    if (!in.timings.empty()) {
        double total = 0, mx = 0;
        for (const auto& t : in.timings) {
            total += t.second;
            mx = std::max(mx, t.second);
        }
        h << "<h2>Timings</h2>\n<table>\n<tr><th>stage</th><th>seconds</th><th>%</th><th></th></tr>\n";
        for (const auto& [k, v] : in.timings)
            h << "<tr><td class=\"k\">" << xmlEscape(k) << "</td><td>" << fmtf(v, 3) << "</td><td>"
              << (total > 0 ? fmtf(100 * v / total, 1) : "-") << "</td><td class=\"k\" style=\"width:220px\"><div class=\"bar\" style=\"width:"
              << (mx > 0 ? fmtf(100 * v / mx, 1) : "0") << "%\"></div></td></tr>\n";
        h << "<tr><th class=\"k\">total</th><th>" << fmtf(total, 3) << "</th><th></th><th></th></tr>\n</table>\n";
    }
    h << "</body>\n</html>\n";
    return h.str();
}

void writeReport(const std::string& path, const ReportInput& input)
{
    const std::string html = reportHtml(input);
    writeFileAtomically(path, [&](std::ofstream& out) { out << html; });
}

} // namespace eiko
