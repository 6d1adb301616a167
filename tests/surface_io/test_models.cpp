// SPDX-License-Identifier: AGPL-3.0-or-later
// Every public model gets the verdict of ../shared/data/README.md, with the counts of its
// models.json (an independent numpy/CGAL report); and `eikomesh info` exits accordingly.
#include "io/SurfaceIO.h"
#include "surface/SurfaceCheck.h"

#include "common/Error.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

using namespace eiko;
namespace fs = std::filesystem;

namespace {

const std::string kData = EIKO_SHARED_DATA;

nlohmann::json models()
{
    std::ifstream in(kData + "/models.json");
    return nlohmann::json::parse(in);
}

/// The problem each defective model must be rejected for (README, "Defective on purpose").
const std::map<std::string, std::string> kDefect = {
    {"defective/elephant-with-holes.off", "open-edges"},
    {"defective/oblong-shuffled.off", "inconsistent-orientation"},
    {"defective/bad-stl-wing.stl", "self-intersections"},
    {"defective/mushroom_inward.off", "inside-out"},
};

bool hasProblem(const SurfaceReport& r, const std::string& kind)
{
    for (const auto& p : r.problems)
        if (p.kind == kind && p.fatal) return true;
    return false;
}

/// Runs a command, returns its exit status and stdout.
int run(const std::string& cmd, std::string& out)
{
    out.clear();
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
    if (!pipe) return -1;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), pipe.get())) > 0) out.append(buf.data(), n);
    const int status = pclose(pipe.release());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

TEST(PublicModels, EveryModelGetsItsReadmeVerdict)
{
    if (!fs::exists(kData + "/models.json")) GTEST_SKIP() << "no public data set at " << kData;
    int good = 0, bad = 0;
    for (const auto& m : models()) {
        const std::string file = m["file"];
        SCOPED_TRACE(file);
        const auto& st = m["stats"];
        const Surface s = readSurface(kData + "/" + file);
        const SurfaceReport r = checkSurface(s);
        // Counts as the independent report has them (polygons fan-split into triangles there,
        // coincident positions welded here).
        EXPECT_EQ(r.triangles + 2 * r.quads, st["triangles"].get<std::size_t>());
        EXPECT_EQ(r.vertices, st["vertices_used"].get<std::size_t>() - st["duplicate_positions"].get<std::size_t>());
        const auto it = kDefect.find(file);
        if (it == kDefect.end()) {
            ++good;
            EXPECT_TRUE(r.meshable()) << r.text();
            EXPECT_TRUE(r.closed && r.manifold && r.oriented);
            EXPECT_EQ(r.shells, st["components"].get<std::size_t>());
            EXPECT_EQ(r.featureEdges, st["feature_edges_gt_30"].get<std::size_t>());
            ASSERT_TRUE(m.contains("cgal") && m["cgal"].contains("self_intersecting_pairs"));
            EXPECT_EQ(r.selfIntersections, m["cgal"]["self_intersecting_pairs"].get<std::size_t>());
            EXPECT_NEAR(std::fabs(r.volume), std::fabs(st["signed_volume"].get<double>()),
                        1e-9 * std::fabs(st["signed_volume"].get<double>()));
        } else {
            ++bad;
            EXPECT_FALSE(r.meshable());
            EXPECT_TRUE(hasProblem(r, it->second)) << r.text();
        }
    }
    EXPECT_EQ(good, 29);
    EXPECT_EQ(bad, 4);
}

TEST(PublicModels, UnweldedDefectsMatchTheIndependentCounts)
{
    // Read as stored (indexed formats unwelded; STL welded on identical coordinates only, as the
    // reference does), the defective files show exactly the independent counts: CGAL's
    // self-intersecting pairs and numpy's open / misoriented edges.
    if (!fs::exists(kData + "/models.json")) GTEST_SKIP() << "no public data set at " << kData;
    for (const auto& m : models()) {
        const std::string file = m["file"];
        if (file.rfind("defective/", 0) != 0) continue;
        SCOPED_TRACE(file);
        ReadOptions raw;
        raw.weldTolerance = fs::path(file).extension() == ".stl" ? 0.0 : -1.0;
        const SurfaceReport r = checkSurface(readSurface(kData + "/" + file, raw));
        std::size_t open = 0, misoriented = 0;
        for (const auto& p : r.problems) {
            if (p.kind == "open-edges") open = p.count;
            if (p.kind == "inconsistent-orientation") misoriented = p.count;
        }
        EXPECT_EQ(open, m["stats"]["boundary_edges"].get<std::size_t>());
        EXPECT_EQ(misoriented, m["stats"]["misoriented_edges"].get<std::size_t>());
        const nlohmann::json cgal = m.value("cgal", nlohmann::json::object());
        if (cgal.contains("self_intersecting_pairs") && cgal["self_intersecting_pairs"].is_number()) // n/a when not oriented
            EXPECT_EQ(r.selfIntersections, cgal["self_intersecting_pairs"].get<std::size_t>());
    }
}

TEST(PublicModels, FixOrientationRepairsTheOrientationDefects)
{
    if (!fs::exists(kData + "/models.json")) GTEST_SKIP() << "no public data set at " << kData;
    for (const char* file : {"defective/mushroom_inward.off", "defective/oblong-shuffled.off", "simpleCar.stl"}) {
        SCOPED_TRACE(file);
        PrepareOptions o;
        o.fixOrientation = true;
        SurfaceReport r;
        const Surface s = prepareSurface(kData + "/" + file, o, &r);
        EXPECT_TRUE(r.oriented && r.outward) << r.text();
        EXPECT_GT(s.signedVolume(), 0);
    }
    // Without the flag the defects are fatal; the message names file, problem and hint.
    auto refusal = [](const std::string& file, const PrepareOptions& o) -> std::string {
        try {
            prepareSurface(kData + "/" + file, o);
        } catch (const InputError& e) {
            return e.what();
        }
        ADD_FAILURE() << file << ": no exception";
        return "";
    };
    const std::string w = refusal("defective/mushroom_inward.off", PrepareOptions{});
    EXPECT_NE(w.find("mushroom_inward.off"), std::string::npos) << w;
    EXPECT_NE(w.find("inside out"), std::string::npos) << w;
    EXPECT_NE(w.find("--fix-orientation"), std::string::npos) << w;
    // oblong-shuffled.off also has a sliver, which is remeshed by default: the orientation is still what
    // the message names (the remesher used to fail first: "faces 10-9-7 do not form a manifold ...")
    PrepareOptions o;
    o.remeshSlivers = true; // as `eikomesh mesh` does by default
    const std::string v = refusal("defective/oblong-shuffled.off", o);
    EXPECT_NE(v.find("oblong-shuffled.off"), std::string::npos) << v;
    EXPECT_NE(v.find("disagree in orientation"), std::string::npos) << v;
    EXPECT_NE(v.find("--fix-orientation"), std::string::npos) << v;
    EXPECT_EQ(v.find("remesh"), std::string::npos) << v;
}

TEST(PublicModels, FeatureAngleSplitsAnUnpatchedPart)
{
    if (!fs::exists(kData + "/fichera_netgen.stl")) GTEST_SKIP() << "no public data set at " << kData;
    PrepareOptions o;
    o.featureAngle = 30;
    const Surface s = prepareSurface(kData + "/fichera_netgen.stl", o);
    EXPECT_EQ(s.numPatches(), 9u); // a cube with one octant removed: 9 planar faces
    for (const auto& n : s.patchNames) EXPECT_EQ(n.rfind("patch_", 0), 0u) << n;
}

TEST(InfoCommand, ExitCodesAndJson)
{
    if (!fs::exists(kData + "/models.json")) GTEST_SKIP() << "no public data set at " << kData;
    std::string out;
    const std::string bin = EIKO_BINARY;
    EXPECT_EQ(run(bin + " info --json " + kData + "/lever.stl 2>/dev/null", out), 0);
    const auto j = nlohmann::json::parse(out); // stdout is JSON only
    EXPECT_EQ(j["triangles"], 774);
    EXPECT_EQ(j["closed"], true);
    EXPECT_EQ(j["self_intersections"], 0);
    for (const auto& [file, kind] : kDefect) {
        SCOPED_TRACE(file);
        EXPECT_EQ(run(bin + " info " + kData + "/" + file + " 2>&1 >/dev/null", out), 1);
        EXPECT_NE(out.find(fs::path(file).filename().string()), std::string::npos) << out; // stderr names the file
    }
    EXPECT_EQ(run(bin + " info " + kData + "/no_such_file.stl 2>&1", out), 1);
    EXPECT_NE(out.find("cannot open"), std::string::npos) << out;
    EXPECT_EQ(run(bin + " info 2>&1", out), 2); // usage error
}
