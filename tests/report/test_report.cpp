// eikomesh — tests of the mesh cut (src/quality/MeshCut) and the HTML report (src/quality/Report).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Error.h"
#include "quality/MeshCut.h"
#include "quality/Report.h"
#include "mesh/MeshFixtures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace eiko;

namespace {

/// The box [0,1]^2 x [z0,z1] as n^3 cubes, each split into the 6 Kuhn tetrahedra (positive volume).
void addTetBox(HybridMesh& m, int n, double z0, double z1) { test::addKuhnBox(m, n, Vec3(0, 0, z0), Vec3(1, 1, z1)); }

/// Prisms on an n x n grid of the unit square (two triangles per square), `layers` layers of
/// height h from z = 0; region = layer index.
void addPrismSlab(HybridMesh& m, int n, int layers, double h)
{
    const int base = int(m.points.size());
    for (int l = 0; l <= layers; ++l)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) m.points.emplace_back(double(i) / n, double(j) / n, l * h);
    auto id = [&](int i, int j, int l) { return base + i + (n + 1) * (j + (n + 1) * l); };
    for (int l = 0; l < layers; ++l)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const int tris[2][3][2] = {{{0, 0}, {1, 0}, {1, 1}}, {{0, 0}, {1, 1}, {0, 1}}};
                for (const auto& t : tris) {
                    std::int32_t w[6];
                    for (int v = 0; v < 3; ++v) {
                        w[v] = id(i + t[v][0], j + t[v][1], l);
                        w[v + 3] = id(i + t[v][0], j + t[v][1], l + 1);
                    }
                    m.addCell(CellType::Wedge, w, Region(l + 1), 0);
                }
            }
}

double cutArea(const HybridMesh& m, const Vec3& p, const Vec3& n, std::map<int, double>* perRegion = nullptr)
{
    double a = 0;
    for (const CutPolygon& poly : meshCut(m, p, n)) {
        const double s = polygonArea(poly.points);
        EXPECT_GT(s, 0) << "cut polygon of cell " << poly.cell << " is not counter-clockwise";
        a += s;
        if (perRegion) (*perRegion)[poly.region] += s;
    }
    return a;
}

/// Debian's python3 (a faster start than a pyenv shim), else the one on PATH; empty when none.
std::string python()
{
    if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
    return std::system("python3 -c '' > /dev/null 2>&1") == 0 ? "python3" : "";
}

/// Exit status of python3's XML parser on the files: 0 when every one is well-formed XML.
int parseXml(const std::string& py, const std::vector<std::string>& paths)
{
    std::string cmd = py + " -c 'import sys, xml.etree.ElementTree as E\nfor f in sys.argv[1:]: E.parse(f)'";
    for (const std::string& p : paths) cmd += " '" + p + "'";
    return std::system(cmd.c_str());
}

std::string tmpPath(const std::string& name)
{
    return (fs::temp_directory_path() / ("eiko_report_" + std::to_string(::getpid()) + "_" + name)).string();
}

} // namespace

TEST(MeshCut, SectionAreasOfATetCubeSumToTheCubeSection)
{
    HybridMesh m;
    addTetBox(m, 4, 0, 1);
    const Vec3 c(0.5, 0.5, 0.5);
    // axis plane: area 1
    EXPECT_NEAR(cutArea(m, Vec3(0.3, 0.37, 0.41), Vec3::UnitZ()), 1.0, 1e-12);
    // tilted plane leaving through the four side faces: area |n| / |n_z|
    const Vec3 t(0, 0.3, 1);
    EXPECT_NEAR(cutArea(m, c, t), t.norm(), 1e-12);
    // the regular hexagon x + y + z = 1.5: area 3 sqrt(3) / 4
    EXPECT_NEAR(cutArea(m, c, Vec3(1, 1, 1)), 3 * std::sqrt(3.0) / 4, 1e-12);
    // a plane that misses the cube
    EXPECT_TRUE(meshCut(m, Vec3(0, 0, 2), Vec3::UnitZ()).empty());
}

TEST(MeshCut, PlaneThroughNodesAndFacesCountsEachPointOnce)
{
    HybridMesh m;
    addTetBox(m, 2, 0, 1);
    // z = 0.5 holds a layer of nodes and faces; the half-open rule must not double or drop area
    EXPECT_NEAR(cutArea(m, Vec3(0, 0, 0.5), Vec3::UnitZ()), 1.0, 1e-12);
    EXPECT_NEAR(cutArea(m, Vec3(0, 0, 0.5), -Vec3::UnitZ()), 1.0, 1e-12);
    // the diagonal plane x = y contains the cube diagonal edges of every Kuhn cell
    EXPECT_NEAR(cutArea(m, Vec3::Zero(), Vec3(1, -1, 0)), std::sqrt(2.0), 1e-12);
}

TEST(MeshCut, PrismLayersAndCoreKeepTheirRegions)
{
    HybridMesh m;
    addPrismSlab(m, 3, 2, 0.1);
    addTetBox(m, 3, 0.2, 1.0);
    std::map<int, double> per;
    EXPECT_NEAR(cutArea(m, Vec3(0.43, 0, 0), Vec3::UnitX(), &per), 1.0, 1e-12);
    EXPECT_NEAR(per[1], 0.1, 1e-12);
    EXPECT_NEAR(per[2], 0.1, 1e-12);
    EXPECT_NEAR(per[kCoreRegion], 0.8, 1e-12);
    // oblique through the prisms: the wedge sections are exact (planar faces)
    const Vec3 n(1, 0.2, 0.1);
    std::map<int, double> per2;
    cutArea(m, Vec3(0.5, 0.5, 0.5), n, &per2);
    const double expect = 0.1 * n.norm() / n.x(); // the slab 0 < z < 0.1 seen along x: dA = |n| / n_x dy dz
    EXPECT_NEAR(per2[1], expect, 1e-9);
}

TEST(MeshCut, BasisIsOrthonormalAndFollowsTheHorizontal)
{
    Vec3 u, v;
    const Vec3 n = Vec3(0.2, 1, 0.1).normalized();
    cutPlaneBasis(n, Vec3::UnitZ(), u, v);
    EXPECT_NEAR(u.dot(n), 0, 1e-14);
    EXPECT_NEAR(v.dot(n), 0, 1e-14);
    EXPECT_NEAR(u.dot(v), 0, 1e-14);
    EXPECT_NEAR(u.norm(), 1, 1e-14);
    EXPECT_NEAR(n.cross(u).dot(v), 1, 1e-14); // right-handed (u, v, n)
    EXPECT_GT(u.z(), 0.9);
    EXPECT_THROW(meshCut(HybridMesh{}, Vec3::Zero(), Vec3::Zero()), InputError);
}

TEST(MeshCut, SvgIsWellFormedAndDrawsEveryCutCell)
{
    HybridMesh m;
    addPrismSlab(m, 3, 2, 0.1);
    addTetBox(m, 3, 0.2, 1.0);
    MeshCutOptions o;
    o.title = "slab & box <test>";
    const std::string svg = meshCutSvg(m, Vec3(0.43, 0, 0), Vec3::UnitX(), o);
    const std::size_t cut = meshCut(m, Vec3(0.43, 0, 0), Vec3::UnitX()).size();
    std::size_t polys = 0;
    for (std::size_t p = svg.find("<polygon"); p != std::string::npos; p = svg.find("<polygon", p + 1)) ++polys;
    EXPECT_EQ(polys, cut);
    EXPECT_NE(svg.find(regionColour(1, 2)), std::string::npos);
    EXPECT_NE(svg.find(regionColour(kCoreRegion, 2)), std::string::npos);
    EXPECT_NE(svg.find("slab &amp; box &lt;test&gt;"), std::string::npos);
    // zoom on the layers keeps only the cells in the window
    o.hasZoom = true;
    o.horizontal = Vec3::UnitY();
    o.zoomMin = Vec2(0, 0);
    o.zoomMax = Vec2(0.3, 0.15);
    const std::string zoom = meshCutSvg(m, Vec3(0.43, 0, 0), Vec3::UnitX(), o);
    std::size_t zpolys = 0;
    for (std::size_t p = zoom.find("<polygon"); p != std::string::npos; p = zoom.find("<polygon", p + 1)) ++zpolys;
    EXPECT_GT(zpolys, 0u);
    EXPECT_LT(zpolys, polys);
    const std::string empty = meshCutSvg(m, Vec3(5, 0, 0), Vec3::UnitX());
    EXPECT_NE(empty.find("cuts no cell"), std::string::npos);
    const std::string py = python();
    if (py.empty()) GTEST_SKIP() << "python3 not found: XML well-formedness not checked";
    std::vector<std::string> paths;
    for (const std::string* s : {&svg, &zoom, &empty}) {
        paths.push_back(tmpPath("cut" + std::to_string(paths.size()) + ".svg"));
        std::ofstream(paths.back()) << *s;
    }
    EXPECT_EQ(parseXml(py, paths), 0);
    for (const std::string& p : paths) fs::remove(p);
}

TEST(Report, NesClassesFollowThePaper)
{
    EXPECT_EQ(nesClass(0.0), 0);
    EXPECT_EQ(nesClass(0.2499), 0);
    EXPECT_EQ(nesClass(0.25), 1);
    EXPECT_EQ(nesClass(0.5), 2);
    EXPECT_EQ(nesClass(0.75), 3);
    EXPECT_EQ(nesClass(0.9), 4);
    EXPECT_EQ(nesClass(1.0), 4);
    EXPECT_EQ(nesClass(std::nan("")), 4);
    EXPECT_EQ(nesClassNames().size(), 5u);
}

namespace {
ReportInput fixtureReport(HybridMesh& m)
{
    addPrismSlab(m, 3, 2, 0.1);
    addTetBox(m, 3, 0.2, 1.0);
    ReportInput in;
    in.title = "fixture <slab & box>";
    in.mesh = &m;
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        const bool prism = m.cellType[c] == CellType::Wedge;
        in.nes.push_back(prism ? 0.1 * (c % 10) : 0.3);
        in.aspectRatio.push_back(prism ? 0.01 + 0.001 * (c % 7) : 0.0);
        in.volume.push_back(prism ? 1.0 / 180 : 1.0 / 270 / 6);
    }
    in.timings = {{"distance", 0.5}, {"layers", 1.25}};
    in.summary = {{"coverage", "100% of wall faces"}};
    in.tablesText = "Table 1 <per layer> & more";
    in.hasCut = true;
    in.cutPoint = Vec3(0.43, 0.5, 0.5);
    in.cutNormal = Vec3::UnitX();
    return in;
}
} // namespace

TEST(Report, HtmlHasEverySectionAndIsWellFormed)
{
    HybridMesh m;
    const ReportInput in = fixtureReport(m);
    const std::string path = tmpPath("report.html");
    writeReport(path, in);
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    const std::string html = ss.str();
    for (const char* s : {"Excellent", "Good", "Fair", "Poor", "Bad", "aspect ratio", "layer 1", "layer 2", "core",
                          "Mesh cut", "zoom", "coverage", "Timings", "Table 1 &lt;per layer&gt; &amp; more",
                          "fixture &lt;slab &amp; box&gt;"})
        EXPECT_NE(html.find(s), std::string::npos) << "missing: " << s;
    // every layer has its row with the right count: 2 layers x 18 prisms
    EXPECT_NE(html.find("<td class=\"k\">layer 1</td><td>18</td>"), std::string::npos);
    EXPECT_NE(html.find("<td class=\"k\">core</td><td>162</td>"), std::string::npos);
    const std::string py = python();
    if (!py.empty()) {
        EXPECT_EQ(parseXml(py, {path}), 0) << path;
    }
    fs::remove(path);
}

TEST(Report, BadInputThrowsAndLeavesNoFile)
{
    HybridMesh m;
    ReportInput in = fixtureReport(m);
    in.nes.pop_back();
    const std::string path = tmpPath("bad.html");
    EXPECT_THROW(writeReport(path, in), InputError);
    EXPECT_FALSE(fs::exists(path));
    in = fixtureReport(m = HybridMesh{});
    EXPECT_ANY_THROW(writeReport("/nonexistent-dir-eiko/report.html", in));
    EXPECT_FALSE(fs::exists("/nonexistent-dir-eiko/report.html"));
}
