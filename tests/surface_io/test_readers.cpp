// SPDX-License-Identifier: AGPL-3.0-or-later
// Surface readers and writers: round trips for every format, format corner cases, and the
// errors on broken files (each must be an InputError naming the file, never a crash).
#include "InputErrorOf.h"
#include "mesh_io/ScratchDir.h"
#include "io/SurfaceIO.h"
#include "surface/Polygon.h"
#include "surface/SurfaceCheck.h"

#include "common/Error.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

using namespace eiko;
namespace fs = std::filesystem;

namespace {

fs::path tmpDir() { return eiko::test::scratchDir("surface_io"); }

std::string writeText(const std::string& name, const std::string& text)
{
    const std::string p = (tmpDir() / name).string();
    std::ofstream(p, std::ios::binary) << text;
    return p;
}

/// Unit cube: 6 quads in two patches ("bottom" = the z = 0 face, "rest").
Surface quadCube()
{
    Surface s;
    for (int i = 0; i < 8; ++i) s.points.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    s.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    s.facePatch = {0, 1, 1, 1, 1, 1};
    s.patchNames = {"bottom", "rest"};
    return s;
}

/// Binary STL of the 12 triangles of `s` (quads split), with the given 80-byte header text.
std::string binaryStl(const Surface& s, const std::string& header, std::size_t dropBytes = 0)
{
    std::string out(80, ' ');
    std::memcpy(out.data(), header.data(), std::min<std::size_t>(80, header.size()));
    std::vector<std::array<Vec3, 3>> tris;
    for (const auto& f : s.faces) {
        tris.push_back({s.points[f[0]], s.points[f[1]], s.points[f[2]]});
        if (Surface::isQuad(f)) tris.push_back({s.points[f[0]], s.points[f[2]], s.points[f[3]]});
    }
    const std::uint32_t n = static_cast<std::uint32_t>(tris.size());
    out.append(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : tris) {
        float rec[12] = {0, 0, 0};
        for (int v = 0; v < 3; ++v)
            for (int k = 0; k < 3; ++k) rec[3 + 3 * v + k] = static_cast<float>(t[v][k]);
        out.append(reinterpret_cast<const char*>(rec), 48);
        out.append(2, '\0');
    }
    out.resize(out.size() - dropBytes);
    return out;
}

using test::inputErrorOf;

} // namespace

TEST(SurfaceIO, ObjRoundTripKeepsQuadsAndPatches)
{
    const std::string p = (tmpDir() / "cube.obj").string();
    writeSurface(quadCube(), p);
    const Surface s = readSurface(p);
    EXPECT_EQ(s.numPoints(), 8u);
    EXPECT_EQ(s.numQuads(), 6u);
    ASSERT_EQ(s.numPatches(), 2u);
    EXPECT_EQ(s.patchNames[0], "bottom");
    EXPECT_EQ(s.patchNames[1], "rest");
    EXPECT_EQ(std::count(s.facePatch.begin(), s.facePatch.end(), 0), 1);
    EXPECT_NEAR(s.signedVolume(), 1.0, 1e-15);
    EXPECT_EQ(s.source, p);
}

TEST(SurfaceIO, StlRoundTripKeepsPatchesAsSolids)
{
    const std::string p = (tmpDir() / "cube.STL").string(); // extension is case-insensitive
    writeSurface(quadCube(), p);
    const Surface s = readSurface(p);
    EXPECT_EQ(s.numPoints(), 8u); // welded
    EXPECT_EQ(s.numTriangles(), 12u);
    ASSERT_EQ(s.numPatches(), 2u);
    EXPECT_EQ(s.patchNames[0], "bottom");
    EXPECT_EQ(std::count(s.facePatch.begin(), s.facePatch.end(), 0), 2);
    EXPECT_NEAR(s.signedVolume(), 1.0, 1e-15);
}

TEST(SurfaceIO, OffRoundTripIsExact)
{
    Surface c = quadCube();
    // needs all 17 digits; its quads stay convex (a non-convex one is read as two triangles, surface/Polygon.h)
    c.points[5] = Vec3(1.0 - 0.1 / 3.0, 0.1 / 3.0, std::nextafter(1.0, 2.0));
    const std::string p = (tmpDir() / "cube.off").string();
    writeSurface(c, p);
    const Surface s = readSurface(p);
    ASSERT_EQ(s.numPoints(), 8u);
    for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(s.points[i], c.points[i]);
    EXPECT_EQ(s.faces, c.faces);
}

TEST(SurfaceIO, BinaryStlWhoseHeaderSaysSolidIsReadAsBinary)
{
    const std::string p = writeText("solidheader.stl", binaryStl(quadCube(), "solid exported by a careless tool"));
    const Surface s = readSurface(p);
    EXPECT_EQ(s.numTriangles(), 12u);
    EXPECT_EQ(s.numPoints(), 8u);
    EXPECT_NEAR(s.signedVolume(), 1.0, 1e-7);
}

TEST(SurfaceIO, TruncatedBinaryStlIsAnInputError)
{
    const std::string p = writeText("trunc.stl", binaryStl(quadCube(), "binary", 30));
    const std::string e = inputErrorOf([&] { readSurface(p); });
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    EXPECT_NE(e.find(p), std::string::npos) << e;
}

TEST(SurfaceIO, MultiSolidAsciiStlGivesOnePatchPerSolid)
{
    std::string text;
    const char* names[2] = {"left", "right"};
    for (int k = 0; k < 2; ++k) {
        text += std::string("solid ") + names[k] + "\n";
        text += "facet normal 0 0 1\n outer loop\n  vertex 0 0 " + std::to_string(k) + "\n  vertex 1 0 " +
                std::to_string(k) + "\n  vertex 0 1 " + std::to_string(k) + "\n endloop\nendfacet\n";
        text += std::string("endsolid ") + names[k] + "\n";
    }
    const Surface s = readSurface(writeText("two.stl", text));
    ASSERT_EQ(s.numPatches(), 2u);
    EXPECT_EQ(s.patchNames[1], "right");
    EXPECT_EQ(s.facePatch[0], 0);
    EXPECT_EQ(s.facePatch[1], 1);
}

TEST(SurfaceIO, AsciiStlErrorsNameTheLine)
{
    const std::string good = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n";
    EXPECT_EQ(readSurface(writeText("ok.stl", good)).numFaces(), 1u);
    std::string e = inputErrorOf([&] { readSurface(writeText("cut.stl", good.substr(0, 50))); });
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    e = inputErrorOf([&] { readSurface(writeText("nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 nan 0\n")); });
    EXPECT_NE(e.find("non-finite"), std::string::npos) << e;
    EXPECT_NE(e.find("line 4"), std::string::npos) << e;
    e = inputErrorOf([&] { readSurface(writeText("junk.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n")); });
    EXPECT_NE(e.find("expected vertex coordinate"), std::string::npos) << e;
}

TEST(SurfaceIO, ObjGroupsNegativeIndicesSlashesAndPolygons)
{
    const std::string text =
        "# a pyramid with a square base and a pentagon lid elsewhere\n"
        "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 0.5 1\nvt 0 0\nvn 0 0 1\n"
        "g base\nf 1/1/1 4//1 3 2\n"
        "o sides\nf -5 -4 -1\nf 2 3 5\nf 3 4 5\nf 4 1 5\n"
        "g\nv 0 0 5\nv 1 0 5\nv 1.5 1 5\nv 0.5 1.5 5\nv -0.5 1 5\nf 6 7 8 9 10\n";
    const Surface s = readSurface(writeText("pyr.obj", text));
    EXPECT_EQ(s.numQuads(), 1u);
    EXPECT_EQ(s.numTriangles(), 4u + 3u); // pentagon fan-triangulated
    ASSERT_EQ(s.numPatches(), 3u);
    EXPECT_EQ(s.patchNames[0], "base");
    EXPECT_EQ(s.patchNames[1], "sides");
    EXPECT_EQ(s.faces[1][0], 0); // -5 with 5 vertices so far is vertex 1
    std::string e = inputErrorOf([&] { readSurface(writeText("bad.obj", "v 0 0 0\nf 1 2 3\n")); });
    EXPECT_NE(e.find("out of range"), std::string::npos) << e;
    e = inputErrorOf([&] { readSurface(writeText("novert.obj", "# nothing\n")); });
    EXPECT_NE(e.find("empty"), std::string::npos) << e;
}

TEST(SurfaceIO, OffVariants)
{
    const Surface a = readSurface(writeText("a.off", "OFF\n# comment\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
                                                     "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n"));
    EXPECT_EQ(a.numTriangles(), 4u);
    EXPECT_NEAR(a.signedVolume(), 1.0 / 6.0, 1e-15);
    // Colours after the coordinates / indices, counts on the header line.
    const Surface b = readSurface(writeText("b.off", "COFF 4 4 0\n0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n0 1 0 1 1 1 1\n0 0 1 1 1 1 1\n"
                                                     "3 0 2 1 1 0 0\n3 0 1 3\n3 1 2 3\n3 2 0 3\n"));
    EXPECT_EQ(b.numTriangles(), 4u);
    EXPECT_NEAR(b.signedVolume(), 1.0 / 6.0, 1e-15);
    std::string e = inputErrorOf([&] { readSurface(writeText("c.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 9\n")); });
    EXPECT_NE(e.find("out of range"), std::string::npos) << e;
    e = inputErrorOf([&] { readSurface(writeText("d.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n")); });
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    e = inputErrorOf([&] { readSurface(writeText("e.off", "OFF\n1000000000 1000000000 0\n0 0 0\n")); });
    EXPECT_NE(e.find("truncated"), std::string::npos) << e; // huge counts: no huge allocation
    e = inputErrorOf([&] { readSurface(writeText("f.off", "PLY\n")); });
    EXPECT_NE(e.find("not an OFF file"), std::string::npos) << e;
}

namespace {
std::string plyHeader(const std::string& format)
{
    return "ply\nformat " + format + " 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty float y\n"
           "property float z\nproperty uchar red\nelement face 4\nproperty list uchar int vertex_indices\n"
           "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
}

template <class T>
void put(std::string& out, T v, bool big)
{
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

std::string plyBinary(bool big)
{
    std::string out = plyHeader(big ? "binary_big_endian" : "binary_little_endian");
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (const auto& p : v) {
        for (float c : p) put(out, c, big);
        put<std::uint8_t>(out, 7, big);
    }
    const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {2, 0, 3}};
    for (const auto& t : f) {
        put<std::uint8_t>(out, 3, big);
        for (int i : t) put<std::int32_t>(out, i, big);
    }
    put<std::int32_t>(out, 0, big);
    put<std::int32_t>(out, 1, big);
    return out;
}
} // namespace

TEST(SurfaceIO, PlyAsciiAndBinaryBothEndians)
{
    const std::string ascii = plyHeader("ascii") + "0 0 0 7\n1 0 0 7\n0 1 0 7\n0 0 1 7\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n0 1\n";
    for (const std::string& text : {ascii, plyBinary(false), plyBinary(true)}) {
        const Surface s = readSurface(writeText("t.ply", text));
        EXPECT_EQ(s.numTriangles(), 4u);
        EXPECT_NEAR(s.signedVolume(), 1.0 / 6.0, 1e-7);
    }
    std::string cut = plyBinary(false);
    cut.resize(cut.size() - 12);
    std::string e = inputErrorOf([&] { readSurface(writeText("cut.ply", cut)); });
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
    e = inputErrorOf([&] { readSurface(writeText("nohdr.ply", "ply\nformat ascii 1.0\nelement vertex 1\n")); });
    EXPECT_NE(e.find("end_header"), std::string::npos) << e;
}

TEST(SurfaceIO, UnreadableInputsAreInputErrors)
{
    EXPECT_NE(inputErrorOf([&] { readSurface((tmpDir() / "missing.stl").string()); }).find("cannot open"), std::string::npos);
    EXPECT_NE(inputErrorOf([&] { readSurface(writeText("empty.stl", "")); }).find("empty"), std::string::npos);
    EXPECT_NE(inputErrorOf([&] { readSurface(writeText("x.step", "ISO-10303-21;")); }).find("unknown surface format"), std::string::npos);
    EXPECT_NE(inputErrorOf([&] { readSurface(tmpDir().string() + "/"); }).find("directory"), std::string::npos);
    EXPECT_NE(inputErrorOf([&] { readSurface(writeText("short.stl", "abc")); }).find("not an STL"), std::string::npos);
    // finite coordinates whose bounding box overflows a double (found by fuzz_readers)
    EXPECT_NE(inputErrorOf([&] { readSurface(writeText("huge.obj", "v -1e308 0 0\nv 1e308 0 0\nv 0 1 0\nf 1 2 3\n")); }).find("overflows"),
              std::string::npos);
    EXPECT_NE(inputErrorOf([&] { readSurface(writeText("tiny.obj", "v 0 0 0\nv 1e-150 0 0\nv 0 1e-150 0\nf 1 2 3\n")); }).find("supported"),
              std::string::npos);
}

TEST(SurfaceIO, WriteFailsCleanly)
{
    EXPECT_THROW(writeSurface(quadCube(), (tmpDir() / "cube.xyz").string()), InputError);
    EXPECT_THROW(writeSurface(Surface{}, (tmpDir() / "none.obj").string()), InputError);
    const fs::path bad = tmpDir() / "no_such_dir" / "cube.obj";
    EXPECT_ANY_THROW(writeSurface(quadCube(), bad.string()));
    EXPECT_FALSE(fs::exists(bad));
}

TEST(SurfaceIO, WeldToleranceIsRelativeToTheDiagonal)
{
    // Two triangles whose shared corner differs by 1e-9 (diagonal ~1.4): welded by default,
    // kept apart with tolerance 0 and with welding off.
    const std::string text = "OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1e-9 0\n0 1 0\n1 1 0\n3 0 1 2\n3 3 5 4\n";
    const std::string p = writeText("near.off", text);
    EXPECT_EQ(readSurface(p).numPoints(), 4u);
    ReadOptions exact;
    exact.weldTolerance = 0;
    EXPECT_EQ(readSurface(p, exact).numPoints(), 5u);
    ReadOptions none;
    none.weldTolerance = -1;
    EXPECT_EQ(readSurface(p, none).numPoints(), 6u);
}

// An export that wrote a facet twice: the copy goes (the box is a closed manifold again); a copy turned the
// other way is another face, reported by the check.
TEST(SurfaceIO, AFaceWrittenTwiceIsReadOnce)
{
    Surface s = quadCube();
    splitQuads(s);
    const std::size_t faces = s.numFaces();
    s.faces.push_back({s.faces[3][1], s.faces[3][2], s.faces[3][0], -1}); // face 3 again, rotated
    s.facePatch.push_back(0);
    const std::string p = (tmpDir() / "twice.stl").string();
    writeSurface(s, p);
    const Surface r = readSurface(p);
    EXPECT_EQ(r.numFaces(), faces);
    EXPECT_TRUE(checkSurface(r).meshable());
    s.faces.back() = {s.faces[3][0], s.faces[3][2], s.faces[3][1], -1}; // turned the other way
    writeSurface(s, p);
    const SurfaceReport bad = checkSurface(readSurface(p));
    EXPECT_EQ(bad.duplicateFaces, 1u);
    EXPECT_FALSE(bad.meshable());
}
