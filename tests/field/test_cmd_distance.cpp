// Tests of `eikomesh distance`: exit codes for bad arguments and bad surfaces, the JSON summary,
// and a .vdb that OpenVDB reads back as a level set with the same values.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "SharedData.h"
#include "field/Shapes.h"
#include "io/SurfaceIO.h"

#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/wait.h>

namespace {

struct CmdRun { int code; std::string out; };

CmdRun run(const std::string& args)
{
    const std::string cmd = std::string(EIKO_BINARY) + " " + args + " 2>/dev/null";
    FILE* p = popen(cmd.c_str(), "r");
    CmdRun r{-1, {}};
    if (!p) return r;
    std::array<char, 4096> buf;
    std::size_t n;
    while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
    const int st = pclose(p);
    r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
    return r;
}

std::string tempDir()
{
    const auto d = std::filesystem::temp_directory_path() / ("eiko_field_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
}

} // namespace

TEST(CmdDistance, WritesReadableLevelSetAndJson)
{
    const std::string dir = tempDir();
    const std::string surf = dir + "/sphere.off", vdb = dir + "/sphere.vdb";
    eiko::writeSurface(eiko::test::icosphere(1.0, 4), surf);
    const CmdRun r = run("distance " + surf + " --voxel 0.05 --band 0.3 --side out -o " + vdb + " --json -q");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_GT(j["active_voxels"].get<double>(), 1000);
    EXPECT_GT(j["bytes_per_active_voxel"].get<double>(), 4.0);
    EXPECT_GE(j["iterations"].get<int>(), 1);
    EXPECT_TRUE(j["seconds"].contains("solve"));

    openvdb::initialize();
    openvdb::io::File f(vdb);
    f.open();
    auto base = f.readGrid("phi");
    f.close();
    auto grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    ASSERT_TRUE(grid);
    EXPECT_EQ(grid->getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_NEAR(grid->voxelSize()[0], 0.05, 1e-12);
    EXPECT_EQ(double(grid->activeVoxelCount()), j["active_voxels"].get<double>());
    // World-unit values: a voxel at world x = 1.2 on the axis holds ≈ 0.2.
    const openvdb::Coord c = grid->transform().worldToIndexCellCentered(openvdb::Vec3d(1.2, 0, 0));
    EXPECT_NEAR(grid->tree().getValue(c), 0.2, 0.01);
    EXPECT_LT(grid->tree().getValue(openvdb::Coord(0, 0, 0)), 0.0f); // inside stays negative
    std::filesystem::remove_all(dir);
}

TEST(CmdDistance, BadArgumentsExitTwoBeforeWork)
{
    const std::string dir = tempDir();
    const std::string surf = dir + "/sphere.off", vdb = dir + "/x.vdb";
    eiko::writeSurface(eiko::test::icosphere(1.0, 2), surf);
    EXPECT_EQ(run("distance " + surf + " --voxel 0.05 --band 0 -o " + vdb).code, 2);
    EXPECT_EQ(run("distance " + surf + " --voxel -1 --band 0.1 -o " + vdb).code, 2);
    EXPECT_EQ(run("distance " + surf + " --voxel 1e-7 --band 0.1 -o " + vdb).code, 2); // ~1e15 voxels
    EXPECT_EQ(run("distance " + surf + " --voxel 0.05 --band 0.1 --side up -o " + vdb).code, 2);
    EXPECT_FALSE(std::filesystem::exists(vdb));
    std::filesystem::remove_all(dir);
}

TEST(CmdDistance, OpenSurfaceExitsOne)
{
    EIKO_REQUIRE_SHARED(path, "defective/elephant-with-holes.off");
    const std::string dir = tempDir();
    EXPECT_EQ(run("distance " + path + " --voxel 0.01 --band 0.05 -o " + dir + "/x.vdb").code, 1);
    EXPECT_FALSE(std::filesystem::exists(dir + "/x.vdb"));
    std::filesystem::remove_all(dir);
}

TEST(CmdDistance, SharedModelInMillimetres)
{
    // fandisk's coordinates are O(1); the same call on a ×1000 copy gives the same voxel count.
    EIKO_REQUIRE_SHARED(path, "fandisk.off");
    const std::string dir = tempDir();
    eiko::Surface s = eiko::readSurface(path);
    for (auto& p : s.points) p *= 1000.0;
    eiko::writeSurface(s, dir + "/fandisk_mm.off");
    const CmdRun a = run("distance " + path + " --voxel 0.02 --band 0.1 --side out -o " + dir + "/a.vdb --json -q");
    const CmdRun b = run("distance " + dir + "/fandisk_mm.off --voxel 20 --band 100 --side out -o " + dir + "/b.vdb --json -q");
    ASSERT_EQ(a.code, 0);
    ASSERT_EQ(b.code, 0);
    const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
    EXPECT_NEAR(ja["active_voxels"].get<double>(), jb["active_voxels"].get<double>(),
                1e-3 * ja["active_voxels"].get<double>());
    std::filesystem::remove_all(dir);
}
