// Mesh writers/readers: round trips (CGNS included) keep points bit for bit, cells, regions, boundary
// faces and patches; the OpenFOAM polyMesh obeys its ordering rules; errors are InputErrors; writes are atomic.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "InputErrorOf.h"
#include "common/Error.h"
#include "core/Core.h"
#include "io/MeshIO.h"
#include "mesh/MeshCheck.h"
#include "mesh/MeshFixtures.h"
#include "mesh_io/ReadFile.h"
#include "mesh_io/ScratchDir.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

using namespace eiko;
namespace fs = std::filesystem;

namespace {

fs::path tmpDir() { return test::scratchDir("mesh_io"); }

/// Prisms + hexes + pyramids + tets, internal, several patches.
const HybridMesh& hybrid()
{
    static const HybridMesh m = [] {
        const Surface s = test::quadCube(2, 1.0, true);
        return buildHybridMesh(s, test::extrude(s, {0.05, 0.1}, false), CoreOptions{});
    }();
    return m;
}

/// Prisms + tets in a far-field box.
const HybridMesh& external()
{
    static const HybridMesh m = [] {
        const Surface s = test::icosphere(1);
        CoreOptions o;
        o.farfield.kind = FarfieldOptions::Kind::Box;
        o.farfield.padding = 1.0;
        return buildHybridMesh(s, test::extrude(s, {0.05}, true), o);
    }();
    return m;
}

void expectSameMesh(const HybridMesh& a, const HybridMesh& b, bool regions)
{
    ASSERT_EQ(a.numPoints(), b.numPoints());
    for (std::size_t i = 0; i < a.numPoints(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << "point " << i;
    ASSERT_EQ(a.numCells(), b.numCells());
    // Gmsh groups cells by region and type: compare as multisets of (type, nodes, region).
    auto cells = [&](const HybridMesh& m) {
        std::multiset<std::vector<std::int32_t>> s;
        for (std::size_t c = 0; c < m.numCells(); ++c) {
            std::vector<std::int32_t> v(m.cell(c), m.cell(c) + cellNodeCount(m.cellType[c]));
            v.push_back(static_cast<std::int32_t>(m.cellType[c]));
            if (regions) v.push_back(m.cellRegion[c]);
            s.insert(v);
        }
        return s;
    };
    EXPECT_EQ(cells(a), cells(b));
    auto faces = [&](const HybridMesh& m) {
        std::multiset<std::pair<std::string, Surface::Face>> s;
        for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) s.insert({m.patchNames[m.boundaryPatch[f]], m.boundaryFaces[f]});
        return s;
    };
    EXPECT_EQ(faces(a), faces(b));
}

std::vector<std::string> foamTokens(const fs::path& file)
{
    std::string s = test::readFile(file);
    const auto body = s.find("}\n", s.find("FoamFile"));
    s = s.substr(body + 2);
    for (auto& c : s)
        if (c == '(' || c == ')') c = ' ';
    std::istringstream is(s);
    std::vector<std::string> t;
    for (std::string w; is >> w;) t.push_back(w);
    return t;
}

} // namespace

class RoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, KeepsEverything)
{
    const std::string fmt = GetParam();
    for (const HybridMesh* m : {&hybrid(), &external()}) {
        const fs::path p = tmpDir() / ("m." + std::string(fmt == "msh2" ? "msh" : fmt == "vtu-ascii" ? "vtu" : fmt));
        std::vector<double> field(m->numCells());
        for (std::size_t c = 0; c < field.size(); ++c) field[c] = 0.5 * c;
        writeMesh(*m, p.string(), fmt, {{"NES", field}});
        const HybridMesh r = readMesh(p.string());
        expectSameMesh(*m, r, fmt != "su2");
        const MeshCheckReport rep = checkMesh(r);
        EXPECT_TRUE(rep.ok()) << fmt << "\n" << rep.text();
    }
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values("vtu", "vtu-ascii", "msh", "msh2", "su2"));

/// A mesh whose files are several reader windows long, with more cells of a kind than the CGNS writer's
/// partial-write chunk (65,536).
const HybridMesh& bigMesh()
{
    static const HybridMesh m = [] {
        const Surface s = test::icosphere(4);
        CoreOptions o;
        o.maxSize = 0.06;
        return buildHybridMesh(s, test::extrude(s, {0.02}, false), o);
    }();
    return m;
}

TEST(MeshIO, FilesLargerThanTheReadersWindowRoundTrip)
{
    // The MSH and SU2 readers hold a 4 MiB window of the file (issue #7): numbers, words and skipped
    // sections that cross a refill must read as they would from the whole file.
    const HybridMesh& m = bigMesh();
    std::map<std::string, std::uintmax_t> bytes;
    std::vector<double> nes(m.numCells()); // full-precision values, as real cell data has
    for (std::size_t c = 0; c < nes.size(); ++c) nes[c] = std::fmod(0.1 * std::sqrt(static_cast<double>(c)), 1.0);
    for (const std::string fmt : {"msh", "msh2", "su2", "vtu-ascii", "vtu"}) {
        const fs::path p = tmpDir() / ("big." + std::string(fmt == "msh2" ? "msh" : fmt == "vtu-ascii" ? "vtu" : fmt));
        writeMesh(m, p.string(), fmt, {{"NES", nes}});
        bytes[fmt] = fs::file_size(p);
        ASSERT_GT(bytes[fmt], std::uintmax_t(8) << 20) << fmt; // at least two refills
        const HybridMesh r = readMesh(p.string());
        expectSameMesh(m, r, fmt != "su2");
    }
    // raw binary: 4-byte indices and 8-byte doubles against their ascii digits
    EXPECT_LT(bytes["vtu"], bytes["vtu-ascii"]);
    std::cout << "vtu raw " << bytes["vtu"] << " bytes, ascii " << bytes["vtu-ascii"] << "\n";
}

TEST(MeshIO, FormatByExtension)
{
    EXPECT_EQ(meshFormatFor("a.vtu"), "vtu");
    EXPECT_EQ(meshFormatFor("a.MSH"), "msh");
    EXPECT_EQ(meshFormatFor("a.msh", "msh2"), "msh2");
    EXPECT_EQ(meshFormatFor("a.su2"), "su2");
    EXPECT_EQ(meshFormatFor("case"), "foam");
    EXPECT_EQ(meshFormatFor("case/constant/polyMesh/"), "foam");
    EXPECT_THROW(meshFormatFor("a.xyz"), InputError);
    // a case directory whose name has a dot: a trailing '/', or the directory already there
    EXPECT_EQ(meshFormatFor("run_0.5/"), "foam");
    EXPECT_THROW(meshFormatFor("run_0.5"), InputError);
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "eiko_case_0.5";
    std::filesystem::create_directories(dir);
    EXPECT_EQ(meshFormatFor(dir.string()), "foam");
    std::filesystem::remove_all(dir);
}

TEST(MeshIO, FoamPolyMeshOrderingRules)
{
    const HybridMesh& m = external();
    const fs::path c = tmpDir() / "case";
    writeMesh(m, c.string());
    const fs::path pm = c / "constant/polyMesh";
    ASSERT_TRUE(fs::exists(c / "system/controlDict"));
    const auto owner = foamTokens(pm / "owner"), neigh = foamTokens(pm / "neighbour"), faces = foamTokens(pm / "faces");
    const std::size_t nf = std::stoul(owner[0]), ni = std::stoul(neigh[0]);
    ASSERT_EQ(owner.size(), nf + 1);
    // every cell face once: internal faces twice-counted
    std::size_t cellFacesTotal = 0;
    for (std::size_t k = 0; k < m.numCells(); ++k) cellFacesTotal += cellFaces(m.cellType[k]).numFaces;
    EXPECT_EQ(2 * ni + (nf - ni), cellFacesTotal);
    EXPECT_EQ(nf - ni, m.boundaryFaces.size());
    long prevO = -1, prevN = -1;
    for (std::size_t f = 0; f < ni; ++f) {
        const long o = std::stol(owner[f + 1]), n = std::stol(neigh[f + 1]);
        EXPECT_LT(o, n);
        EXPECT_TRUE(o > prevO || (o == prevO && n > prevN)) << "not upper-triangular at face " << f;
        prevO = o, prevN = n;
    }
    // boundary file: patches contiguous, covering [ni, nf)
    const std::string text = test::readFile(pm / "boundary");
    EXPECT_NE(text.find("farfield"), std::string::npos);
    EXPECT_NE(text.find("type            patch;"), std::string::npos);
    EXPECT_NE(text.find("type            wall;"), std::string::npos);
    std::size_t expectStart = ni, pos = 0, covered = 0;
    while ((pos = text.find("nFaces", pos)) != std::string::npos) {
        const std::size_t n = std::stoul(text.substr(pos + 6));
        const std::size_t s0 = text.find("startFace", pos);
        const std::size_t st = std::stoul(text.substr(s0 + 9));
        EXPECT_EQ(st, expectStart);
        expectStart += n, covered += n, pos = s0;
    }
    EXPECT_EQ(covered, nf - ni);
    // face normals: owner -> neighbour, i.e. the face points away from the owner's centroid
    const auto pts = foamTokens(pm / "points");
    std::vector<Vec3> P;
    for (std::size_t i = 1; i + 2 < pts.size(); i += 3) P.emplace_back(std::stod(pts[i]), std::stod(pts[i + 1]), std::stod(pts[i + 2]));
    ASSERT_EQ(P.size(), m.numPoints());
    std::size_t t = 1, bad = 0;
    for (std::size_t f = 0; f < nf; ++f) {
        const int n = std::stoi(faces[t]);
        Vec3 fc = Vec3::Zero(), area = Vec3::Zero();
        std::vector<int> v(n);
        for (int k = 0; k < n; ++k) v[k] = std::stoi(faces[t + 1 + k]);
        t += n + 1;
        for (int k = 0; k < n; ++k) fc += P[v[k]] / n;
        for (int k = 0; k < n; ++k) area += (P[v[k]] - fc).cross(P[v[(k + 1) % n]] - fc);
        const std::size_t o = std::stoul(owner[f + 1]);
        Vec3 cc = Vec3::Zero();
        const int nn = cellNodeCount(m.cellType[o]);
        for (int k = 0; k < nn; ++k) cc += m.points[m.cell(o)[k]] / nn;
        bad += area.dot(fc - cc) <= 0;
    }
    EXPECT_EQ(bad, 0u);
}

TEST(MeshIO, ReadErrorsAreInputErrors)
{
    const fs::path d = tmpDir();
    EXPECT_THROW(readMesh((d / "missing.vtu").string()), InputError);
    for (const char* ext : {"msh", "vtu", "su2"}) {
        const fs::path src = d / (std::string("src.") + ext);
        writeMesh(hybrid(), src.string());
        const std::string full = test::readFile(src);
        for (double cut : {0.1, 0.5, 0.93}) {
            const fs::path t = d / (std::string("trunc.") + ext);
            std::ofstream(t) << full.substr(0, static_cast<std::size_t>(cut * full.size()));
            EXPECT_THROW(readMesh(t.string()), InputError) << ext << " cut at " << cut;
        }
    }
    // a node count no file of that size can hold is an error, not an allocation (found by fuzz_mesh_readers)
    const fs::path huge = d / "huge.msh";
    std::ofstream(huge) << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 22222222222 1 4\n";
    const std::string e = test::inputErrorOf([&] { readMesh(huge.string()); });
    EXPECT_NE(e.find("more than the rest of the file holds"), std::string::npos) << e;
}

TEST(MeshIO, MalformedVtuIsAnInputError)
{
    // The streaming VTU reader: each corruption of a valid file is an InputError naming the file, never
    // a crash or a silently different mesh.
    const fs::path d = tmpDir();
    const fs::path src = d / "good.vtu";
    writeMesh(hybrid(), src.string(), "vtu-ascii");
    const std::string good = test::readFile(src);
    auto replaced = [&](const std::string& what, const std::string& with) {
        std::string t = good;
        const std::size_t at = t.find(what);
        EXPECT_NE(at, std::string::npos) << what;
        return at == std::string::npos ? t : t.replace(at, what.size(), with);
    };
    // The whole opening tag of array `name`, newline included.
    auto openTag = [&](const std::string& name) {
        const std::size_t a = good.rfind('<', good.find("Name=\"" + name + "\""));
        return good.substr(a, good.find(">\n", a) + 2 - a);
    };
    const std::string conn = openTag("connectivity"), types = openTag("types"), offsets = openTag("offsets");
    const std::map<std::string, std::string> bad = {
        {"letters in the connectivity", replaced(conn, conn + "x ")},
        {"a negative node", replaced(conn, conn + "-1 ")},
        {"a fractional node", replaced(conn, conn + "0.5 ")},
        {"an unknown cell type", replaced(types, types + "3 ")},
        {"offsets off by one", replaced(offsets, offsets + "1 ")},
        {"a binary array", replaced("format=\"ascii\"", "format=\"binary\"")},
        {"no points", replaced("Name=\"Points\"", "Name=\"Pts\"")},
        {"no end", good.substr(0, good.rfind("</VTKFile>"))},
        {"an unclosed tag", good.substr(0, good.find("<Piece") + 8)},
    };
    for (const auto& [why, text] : bad) {
        const fs::path t = d / "bad.vtu";
        std::ofstream(t) << text;
        try {
            readMesh(t.string());
            ADD_FAILURE() << why << ": read without error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("bad.vtu"), std::string::npos) << why << ": " << e.what();
        }
    }
    const HybridMesh back = readMesh(src.string());
    expectSameMesh(hybrid(), back, true);
}

/// The raw appended VTU (the default): corrupted headers, sizes and values are InputErrors naming the file.
TEST(MeshIO, MalformedRawVtuIsAnInputError)
{
    const fs::path d = tmpDir();
    const fs::path src = d / "raw.vtu";
    writeMesh(hybrid(), src.string());
    const std::string good = test::readFile(src);
    ASSERT_NE(good.find("<AppendedData encoding=\"raw\">"), std::string::npos);
    auto replaced = [&](const std::string& what, const std::string& with) {
        std::string t = good;
        const std::size_t at = t.find(what);
        EXPECT_NE(at, std::string::npos) << what;
        return at == std::string::npos ? t : t.replace(at, what.size(), with);
    };
    // Byte position of array `name`'s first value in the file.
    const std::size_t data = good.find('_', good.find("<AppendedData")) + 1;
    auto valueAt = [&](const std::string& name) {
        const std::size_t tag = good.find("Name=\"" + name + "\"");
        const std::size_t off = good.find("offset=\"", tag) + 8;
        return data + std::stoull(good.substr(off, good.find('"', off) - off)) + 8;
    };
    auto patched = [&](const std::string& name, std::int32_t v) {
        std::string t = good;
        std::memcpy(&t[valueAt(name)], &v, sizeof v);
        return t;
    };
    std::string hugeCount = good;
    const std::uint64_t huge = std::uint64_t(1) << 40;
    std::memcpy(&hugeCount[data], &huge, sizeof huge);
    std::string oddCount = good;
    const std::uint64_t odd = 7;
    std::memcpy(&oddCount[valueAt("Points") - 8], &odd, sizeof odd);
    const std::map<std::string, std::string> bad = {
        {"a negative node", patched("connectivity", -1)},
        {"a node past the points", patched("connectivity", 1 << 30)},
        {"an unknown cell type", [&] {
             std::string t = good;
             t[valueAt("types")] = 3;
             return t;
         }()},
        {"offsets off by one", patched("offsets", 3)},
        {"a byte count past the end", hugeCount},
        {"a byte count not a whole number of values", oddCount},
        {"base64 encoding", replaced("encoding=\"raw\"", "encoding=\"base64\"")},
        {"compressed", replaced("header_type=", "compressor=\"vtkZLibDataCompressor\" header_type=")},
        {"big-endian", replaced("LittleEndian", "BigEndian")},
        {"a bad offset", replaced("offset=\"0\"", "offset=\"x\"")},
        {"an unknown type", replaced("type=\"Float64\"", "type=\"Float128\"")},
        {"no appended data", good.substr(0, good.find("<AppendedData")) + "</VTKFile>\n"},
        {"truncated data", good.substr(0, data + (good.size() - data) / 2)},
    };
    for (const auto& [why, text] : bad) {
        const fs::path t = d / "bad.vtu";
        std::ofstream(t, std::ios::binary) << text;
        try {
            const HybridMesh m = readMesh(t.string());
            ADD_FAILURE() << why << ": read without error";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("bad.vtu"), std::string::npos) << why << ": " << e.what();
        }
    }
    expectSameMesh(hybrid(), readMesh(src.string()), true);
}

TEST(MeshIO, FailedWriteLeavesNoFile)
{
    const fs::path d = tmpDir() / "atomic";
    fs::create_directories(d);
    const fs::path p = d / "m.vtu";
    // a cell field of the wrong length is refused before anything is written
    EXPECT_THROW(writeMesh(hybrid(), p.string(), "", {{"bad", {1.0, 2.0}}}), std::invalid_argument);
    EXPECT_FALSE(fs::exists(p));
    EXPECT_THROW(writeMesh(hybrid(), (d / "no/such/dir/m.vtu").string()), std::exception);
    EXPECT_THROW(writeMesh(hybrid(), (d / "no/such/dir/m.cgns").string()), std::exception);
    for (auto& e : fs::directory_iterator(d)) ADD_FAILURE() << "left behind: " << e.path();
}

// The polyMesh reader: what the writer wrote comes back as the same cells (the writer renumbers no
// points or cells), every patch face with its patch, and the check passes; truncated, binary or
// polyhedral files are InputErrors naming the file.
TEST(MeshIO, FoamReadBackIsTheSameMesh)
{
    for (const HybridMesh* m : {&hybrid(), &external()}) {
        const fs::path d = tmpDir() / "foam_rt";
        fs::remove_all(d);
        writeMesh(*m, d.string());
        const HybridMesh r = readMesh(d.string());
        ASSERT_EQ(r.numPoints(), m->numPoints());
        for (std::size_t i = 0; i < r.numPoints(); ++i) EXPECT_NEAR((r.points[i] - m->points[i]).norm(), 0, 1e-10 * (1 + m->points[i].norm()));
        ASSERT_EQ(r.numCells(), m->numCells());
        for (CellType t : {CellType::Tet, CellType::Pyramid, CellType::Wedge, CellType::Hex}) EXPECT_EQ(r.count(t), m->count(t));
        // same cells as node sets, in the same order
        for (std::size_t c = 0; c < r.numCells(); ++c) {
            std::vector<std::int32_t> a(r.cell(c), r.cell(c) + cellNodeCount(r.cellType[c]));
            std::vector<std::int32_t> b(m->cell(c), m->cell(c) + cellNodeCount(m->cellType[c]));
            std::sort(a.begin(), a.end()), std::sort(b.begin(), b.end());
            ASSERT_EQ(a, b) << "cell " << c;
        }
        EXPECT_EQ(r.boundaryFaces.size(), m->boundaryFaces.size());
        const MeshCheckReport rep = checkMesh(r);
        EXPECT_TRUE(rep.ok()) << rep.text();
        EXPECT_NEAR(rep.cellVolume, checkMesh(*m).cellVolume, 1e-9 * rep.cellVolume);
    }
    const fs::path d = tmpDir() / "foam_bad";
    fs::remove_all(d);
    writeMesh(hybrid(), d.string());
    const fs::path faces = d / "constant" / "polyMesh" / "faces";
    const std::string full = test::readFile(faces);
    std::ofstream(faces) << full.substr(0, full.size() / 2);
    EXPECT_THROW(readMesh(d.string()), InputError);
    std::string binary = full;
    binary.replace(binary.find("ascii"), 5, "binary");
    std::ofstream(faces) << binary;
    EXPECT_THROW(readMesh(d.string()), InputError);
    fs::remove(faces);
    EXPECT_THROW(readMesh(d.string()), InputError);
}

#ifdef EIKO_HAVE_CGNS
#include <cgnslib.h>

// CGNS: read back through the CGNS library itself: one zone of the mesh's size, one section per cell
// kind with the mesh's counts, every boundary face in a patch section, one BC per patch, the same points.
TEST(MeshIO, CgnsHoldsTheWholeMesh)
{
    for (const HybridMesh* m : {&hybrid(), &external()}) {
        const fs::path p = tmpDir() / "m.cgns";
        writeMesh(*m, p.string());
        int fn = 0;
        ASSERT_EQ(cg_open(p.c_str(), CG_MODE_READ, &fn), CG_OK) << cg_get_error();
        int nb = 0, nz = 0;
        cg_nbases(fn, &nb);
        ASSERT_EQ(nb, 1);
        cg_nzones(fn, 1, &nz);
        ASSERT_EQ(nz, 1);
        char name[64];
        cgsize_t size[3];
        ASSERT_EQ(cg_zone_read(fn, 1, 1, name, size), CG_OK);
        EXPECT_EQ(size[0], static_cast<cgsize_t>(m->numPoints()));
        EXPECT_EQ(size[1], static_cast<cgsize_t>(m->numCells()));
        std::vector<double> x(m->numPoints());
        cgsize_t lo = 1, hi = static_cast<cgsize_t>(m->numPoints());
        ASSERT_EQ(cg_coord_read(fn, 1, 1, "CoordinateY", CGNS_ENUMV(RealDouble), &lo, &hi, x.data()), CG_OK);
        for (std::size_t i = 0; i < m->numPoints(); ++i) ASSERT_EQ(x[i], m->points[i].y());
        int ns = 0;
        cg_nsections(fn, 1, 1, &ns);
        std::map<int, cgsize_t> byType;
        cgsize_t last = 0;
        for (int s = 1; s <= ns; ++s) {
            CGNS_ENUMT(ElementType_t) type;
            cgsize_t start = 0, end = 0;
            int nbnd = 0, parent = 0;
            ASSERT_EQ(cg_section_read(fn, 1, 1, s, name, &type, &start, &end, &nbnd, &parent), CG_OK);
            EXPECT_EQ(start, last + 1) << "sections number the elements contiguously";
            last = end;
            byType[static_cast<int>(type)] += end - start + 1;
        }
        EXPECT_EQ(byType[CGNS_ENUMV(TETRA_4)], static_cast<cgsize_t>(m->count(CellType::Tet)));
        EXPECT_EQ(byType[CGNS_ENUMV(PYRA_5)], static_cast<cgsize_t>(m->count(CellType::Pyramid)));
        EXPECT_EQ(byType[CGNS_ENUMV(PENTA_6)], static_cast<cgsize_t>(m->count(CellType::Wedge)));
        EXPECT_EQ(byType[CGNS_ENUMV(HEXA_8)], static_cast<cgsize_t>(m->count(CellType::Hex)));
        EXPECT_EQ(byType[CGNS_ENUMV(TRI_3)] + byType[CGNS_ENUMV(QUAD_4)], static_cast<cgsize_t>(m->boundaryFaces.size()));
        int nbc = 0;
        cg_nbocos(fn, 1, 1, &nbc);
        std::set<std::int32_t> patches(m->boundaryPatch.begin(), m->boundaryPatch.end());
        EXPECT_EQ(nbc, static_cast<int>(patches.size()));
        cg_close(fn);
    }
}

namespace {

/// Boundary faces per patch name.
std::map<std::string, std::size_t> facesPerPatch(const HybridMesh& m)
{
    std::map<std::string, std::size_t> n;
    for (auto p : m.boundaryPatch) ++n[m.patchNames[p]];
    return n;
}

/// readMesh(p) must throw an InputError whose message names p; returns the message.
std::string inputErrorOf(const fs::path& p)
{
    try {
        readMesh(p.string());
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
        return e.what();
    } catch (const std::exception& e) {
        ADD_FAILURE() << p << ": not an InputError: " << e.what();
        return "";
    }
    ADD_FAILURE() << p << " was read";
    return "";
}

/// One tet and its four outward faces (patch "wall", BC by PointRange at FaceCenter), broken as `how`
/// says: "" (valid), "nobase", "structured", "nocoords", "bar2" (an extra BAR_2 section), "badnode" (a
/// vertex past the last), "bconcell" (the BC's range takes in the tet).
void tinyCgns(const fs::path& p, const std::string& how)
{
    int fn = 0, B = 0, Z = 0, C = 0, S = 0, bc = 0;
    ASSERT_EQ(cg_open(p.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
    if (how != "nobase") {
        ASSERT_EQ(cg_base_write(fn, "Base", 3, 3, &B), CG_OK);
        if (how == "structured") {
            cgsize_t size[9] = {2, 2, 2, 1, 1, 1, 0, 0, 0};
            ASSERT_EQ(cg_zone_write(fn, B, "Block", size, CGNS_ENUMV(Structured), &Z), CG_OK);
        } else {
            cgsize_t size[3] = {4, 1, 0};
            ASSERT_EQ(cg_zone_write(fn, B, "Zone", size, CGNS_ENUMV(Unstructured), &Z), CG_OK);
            const double xyz[3][4] = {{0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
            const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
            for (int k = 0; k < 3 && how != "nocoords"; ++k)
                ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), names[k], xyz[k], &C), CG_OK);
            const cgsize_t tet[4] = {1, 2, 3, how == "badnode" ? 5 : 4};
            ASSERT_EQ(cg_section_write(fn, B, Z, "Tetrahedra", CGNS_ENUMV(TETRA_4), 1, 1, 0, tet, &S), CG_OK);
            const CellFaceTable& T = cellFaces(CellType::Tet);
            std::vector<cgsize_t> tri;
            for (int f = 0; f < T.numFaces; ++f)
                for (int k = 0; k < 3; ++k) tri.push_back(T.node[f][k] + 1);
            ASSERT_EQ(cg_section_write(fn, B, Z, "wall", CGNS_ENUMV(TRI_3), 2, 5, 0, tri.data(), &S), CG_OK);
            if (how == "bar2") {
                const cgsize_t bar[2] = {1, 2};
                ASSERT_EQ(cg_section_write(fn, B, Z, "Edges", CGNS_ENUMV(BAR_2), 6, 6, 0, bar, &S), CG_OK);
            }
            const cgsize_t range[2] = {how == "bconcell" ? 1 : 2, 5};
            ASSERT_EQ(cg_boco_write(fn, B, Z, "wall", CGNS_ENUMV(BCWall), CGNS_ENUMV(PointRange), 2, range, &bc), CG_OK);
            ASSERT_EQ(cg_boco_gridlocation_write(fn, B, Z, bc, CGNS_ENUMV(FaceCenter)), CG_OK);
        }
    }
    ASSERT_EQ(cg_close(fn), CG_OK);
}

} // namespace

// The reader: what the writer wrote comes back as the same points (bit for bit), the same cells with
// their regions (as multisets: the file groups cells by kind), the same boundary faces in the same
// patches, and passes the check with the same volume.
TEST(MeshIO, CgnsReadBackIsTheSameMesh)
{
    ASSERT_GT(bigMesh().count(CellType::Tet), std::size_t(1) << 16) << "a section written in several chunks";
    for (const HybridMesh* m : {&hybrid(), &external(), &bigMesh()}) {
        const fs::path p = tmpDir() / "rt.cgns";
        writeMesh(*m, p.string());
        const HybridMesh r = readMesh(p.string());
        ASSERT_EQ(r.numPoints(), m->numPoints());
        for (CellType t : {CellType::Tet, CellType::Pyramid, CellType::Wedge, CellType::Hex}) EXPECT_EQ(r.count(t), m->count(t));
        EXPECT_EQ(facesPerPatch(r), facesPerPatch(*m));
        expectSameMesh(*m, r, true);
        const MeshCheckReport rep = checkMesh(r);
        EXPECT_TRUE(rep.ok()) << rep.text();
        EXPECT_NEAR(rep.cellVolume, checkMesh(*m).cellVolume, 1e-12 * rep.cellVolume);
    }
    tinyCgns(tmpDir() / "tiny.cgns", "");
    const HybridMesh t = readCgns((tmpDir() / "tiny.cgns").string());
    EXPECT_EQ(t.numCells(), 1u);
    EXPECT_EQ(t.cellRegion, std::vector<Region>{kCoreRegion}) << "no region field: core";
    EXPECT_EQ(t.patchNames, std::vector<std::string>{"wall"});
    EXPECT_TRUE(checkMesh(t).ok()) << checkMesh(t).text();
}

// Another writer's layout: coordinates in single precision, the boundary faces first, cells and faces
// each in one MIXED section, BCs by PointList; the faces of a patch without a BC keep their section's name.
TEST(MeshIO, CgnsReadsMixedSectionsAndPointLists)
{
    const HybridMesh& m = hybrid();
    const fs::path p = tmpDir() / "mixed.cgns";
    int fn = 0, B = 0, Z = 0, C = 0, S = 0, bc = 0;
    ASSERT_EQ(cg_open(p.c_str(), CG_MODE_WRITE, &fn), CG_OK) << cg_get_error();
    ASSERT_EQ(cg_base_write(fn, "Base", 3, 3, &B), CG_OK);
    cgsize_t size[3] = {static_cast<cgsize_t>(m.numPoints()), static_cast<cgsize_t>(m.numCells()), 0};
    ASSERT_EQ(cg_zone_write(fn, B, "Zone", size, CGNS_ENUMV(Unstructured), &Z), CG_OK);
    const char* names[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int k = 0; k < 3; ++k) {
        std::vector<float> x;
        for (const Vec3& q : m.points) x.push_back(static_cast<float>(q[k]));
        ASSERT_EQ(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealSingle), names[k], x.data(), &C), CG_OK);
    }
    auto mixed = [&](const char* name, cgsize_t start, std::size_t n, auto element) {
        std::vector<cgsize_t> conn, offsets{0};
        for (std::size_t i = 0; i < n; ++i) {
            element(i, conn);
            offsets.push_back(static_cast<cgsize_t>(conn.size()));
        }
        const cgsize_t end = start + static_cast<cgsize_t>(n) - 1;
#if CGNS_VERSION >= 3400
        ASSERT_EQ(cg_poly_section_write(fn, B, Z, name, CGNS_ENUMV(MIXED), start, end, 0, conn.data(), offsets.data(), &S), CG_OK)
            << cg_get_error();
#else
        ASSERT_EQ(cg_section_write(fn, B, Z, name, CGNS_ENUMV(MIXED), start, end, 0, conn.data(), &S), CG_OK) << cg_get_error();
#endif
    };
    const std::size_t nf = m.boundaryFaces.size();
    mixed("Boundary", 1, nf, [&](std::size_t f, std::vector<cgsize_t>& conn) {
        const auto& F = m.boundaryFaces[f];
        conn.push_back(Surface::arity(F) == 3 ? CGNS_ENUMV(TRI_3) : CGNS_ENUMV(QUAD_4));
        for (int k = 0; k < Surface::arity(F); ++k) conn.push_back(F[k] + 1);
    });
    mixed("Cells", static_cast<cgsize_t>(nf) + 1, m.numCells(), [&](std::size_t c, std::vector<cgsize_t>& conn) {
        const CellType t = m.cellType[c];
        conn.push_back(t == CellType::Tet       ? CGNS_ENUMV(TETRA_4)
                       : t == CellType::Pyramid ? CGNS_ENUMV(PYRA_5)
                       : t == CellType::Wedge   ? CGNS_ENUMV(PENTA_6)
                                                : CGNS_ENUMV(HEXA_8));
        for (int k = 0; k < cellNodeCount(t); ++k) conn.push_back(m.cell(c)[k] + 1);
    });
    // a BC for every patch but the last
    for (std::size_t q = 0; q + 1 < m.patchNames.size(); ++q) {
        std::vector<cgsize_t> list;
        for (std::size_t f = 0; f < nf; ++f)
            if (m.boundaryPatch[f] == static_cast<std::int32_t>(q)) list.push_back(static_cast<cgsize_t>(f) + 1);
        if (list.empty()) continue;
        ASSERT_EQ(cg_boco_write(fn, B, Z, m.patchNames[q].c_str(), CGNS_ENUMV(BCWall), CGNS_ENUMV(PointList),
                                static_cast<cgsize_t>(list.size()), list.data(), &bc),
                  CG_OK);
        ASSERT_EQ(cg_boco_gridlocation_write(fn, B, Z, bc, CGNS_ENUMV(FaceCenter)), CG_OK);
    }
    ASSERT_EQ(cg_close(fn), CG_OK);

    const HybridMesh r = readMesh(p.string());
    ASSERT_EQ(r.numPoints(), m.numPoints());
    const auto single = [](double x) { return static_cast<double>(static_cast<float>(x)); };
    for (std::size_t i = 0; i < r.numPoints(); ++i)
        for (int k = 0; k < 3; ++k) ASSERT_EQ(r.points[i][k], single(m.points[i][k])) << "point " << i;
    ASSERT_EQ(r.numCells(), m.numCells());
    for (std::size_t c = 0; c < r.numCells(); ++c) {
        ASSERT_EQ(r.cellType[c], m.cellType[c]) << "cells in element order";
        ASSERT_TRUE(std::equal(r.cell(c), r.cell(c) + cellNodeCount(r.cellType[c]), m.cell(c))) << c;
    }
    std::map<std::string, std::size_t> want = facesPerPatch(m);
    want["Boundary"] = want[m.patchNames.back()];
    want.erase(m.patchNames.back());
    EXPECT_EQ(facesPerPatch(r), want);
    const MeshCheckReport rep = checkMesh(r);
    EXPECT_TRUE(rep.ok()) << rep.text();
    EXPECT_NEAR(rep.cellVolume, checkMesh(m).cellVolume, 1e-6 * rep.cellVolume);
}

// Every bad file is an InputError naming it, the problem in words; the library never crashes on it.
TEST(MeshIO, CgnsReadErrorsAreInputErrors)
{
    const fs::path d = tmpDir();
    const fs::path text = d / "text.cgns";
    std::ofstream(text) << "solid x\nendsolid x\n";
    EXPECT_NE(inputErrorOf(text).find("not a CGNS file"), std::string::npos);
    const fs::path empty = d / "empty.cgns";
    std::ofstream{empty};
    inputErrorOf(empty);
    // truncated copies of a real file
    const fs::path src = d / "src.cgns";
    writeMesh(hybrid(), src.string());
    const std::string full = test::readFile(src);
    for (double cut : {0.02, 0.1, 0.5, 0.93}) {
        const fs::path t = d / "trunc.cgns";
        std::ofstream(t, std::ios::binary) << full.substr(0, static_cast<std::size_t>(cut * full.size()));
        inputErrorOf(t);
    }
    // well-formed CGNS that is no mesh we can read
    const std::pair<const char*, const char*> broken[] = {{"nobase", "0 CGNS bases"},
                                                          {"structured", "not unstructured"},
                                                          {"nocoords", "no GridCoordinates"},
                                                          {"bar2", "BAR_2 is not supported"},
                                                          {"badnode", "refers to vertex 5 of 4"},
                                                          {"bconcell", "refers to element 1"}};
    for (const auto& [how, says] : broken) {
        const fs::path p = d / (std::string(how) + ".cgns");
        tinyCgns(p, how);
        const std::string what = inputErrorOf(p);
        EXPECT_NE(what.find(says), std::string::npos) << how << ": " << what;
    }
}
#else
TEST(MeshIO, CgnsWithoutTheLibraryIsAClearError)
{
    EXPECT_THROW(writeMesh(hybrid(), (tmpDir() / "m.cgns").string()), InputError);
    const fs::path p = tmpDir() / "m.cgns";
    std::ofstream(p) << "not read";
    const std::string e = test::inputErrorOf([&] { readMesh(p.string()); });
    EXPECT_NE(e.find("without CGNS"), std::string::npos) << e;
}
#endif
