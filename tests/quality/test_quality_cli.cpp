// eikomesh tests — `eikomesh quality MESH [--json]` on a small layer mesh written by writeMesh.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/MeshIO.h"
#include "layers/Layers.h"
#include "quality/Quality.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

using namespace eiko;

namespace {

std::string run(const std::string& cmd, int& status)
{
    std::string out;
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) return out;
    std::array<char, 4096> buf;
    while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
    status = pclose(p);
    return out;
}

/// Two stacked prisms on a unit right triangle (heights 0.1 and 0.2 above z = 0).
HybridMesh twoLayerPrisms()
{
    HybridMesh m;
    for (double z : {0.0, 0.1, 0.3}) {
        m.points.emplace_back(0, 0, z);
        m.points.emplace_back(1, 0, z);
        m.points.emplace_back(0, 1, z);
    }
    for (int k = 0; k < 2; ++k) {
        const std::int32_t o = 3 * k;
        const std::int32_t n[6] = {o, o + 1, o + 2, o + 3, o + 4, o + 5};
        m.addCell(CellType::Wedge, n, Region(k + 1), 0);
    }
    m.patchNames = {"wall", "top"};
    m.boundaryFaces = {{0, 2, 1, -1}, {6, 7, 8, -1}};
    m.boundaryPatch = {0, 1};
    for (int k = 0; k < 2; ++k)
        for (int i = 0; i < 3; ++i) {
            const std::int32_t a = 3 * k + i, b = 3 * k + (i + 1) % 3;
            m.boundaryFaces.push_back({a, b, b + 3, a + 3});
            m.boundaryPatch.push_back(1);
        }
    return m;
}

} // namespace

TEST(QualityCli, JsonMatchesTheLibrary)
{
    const HybridMesh m = twoLayerPrisms();
    const auto dir = std::filesystem::temp_directory_path() / ("eiko_quality_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string path = (dir / "prisms.vtu").string();
    writeMesh(m, path);
    int status = -1;
    const std::string out = run(std::string(EIKO_BINARY) + " quality " + path + " --json", status);
    ASSERT_EQ(status, 0) << out;
    const auto j = nlohmann::json::parse(out);
    const QualityReport r = summarizeQuality(m, cellQuality(m));
    EXPECT_EQ(j["cells"], 2);
    EXPECT_EQ(j["invalidCells"], 0);
    ASSERT_EQ(j["layerVolume"].size(), 2u);
    EXPECT_NEAR(j["layerVolume"][0]["min"].get<double>(), 0.05, 1e-9);
    EXPECT_NEAR(j["layerVolume"][1]["max"].get<double>(), 0.1, 1e-9);
    EXPECT_NEAR(j["aspectRatio"]["mean"].get<double>(), r.aspectMean, 1e-9);
    const std::string txt = run(std::string(EIKO_BINARY) + " quality " + path, status);
    EXPECT_EQ(status, 0);
    EXPECT_NE(txt.find("Table 4"), std::string::npos);
    // a missing file is a bad-input exit (1), with a message
    run(std::string(EIKO_BINARY) + " quality " + (dir / "nope.vtu").string() + " 2>/dev/null", status);
    EXPECT_NE(status, 0);
    std::filesystem::remove_all(dir);
}
