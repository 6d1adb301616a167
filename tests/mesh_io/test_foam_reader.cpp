// The OpenFOAM polyMesh reader (src/io/FoamReader.cpp) streams each file through a 4 MiB window:
// comments anywhere between tokens (also longer than the window), lists laid out as OpenFOAM writes
// them, numbers across the window's edge and files several windows long read back as the written mesh;
// binary headers, truncated files and invalid meshes are InputErrors naming the file (and the line).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Error.h"
#include "core/Core.h"
#include "io/FileWindow.h"
#include "io/MeshIO.h"
#include "mesh/MeshCheck.h"
#include "mesh/MeshFixtures.h"
#include "mesh_io/ReadFile.h"
#include "mesh_io/ScratchDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace eiko {
namespace {

/// The reader's window (io/FileWindow.h): its first refill is at this file offset.
constexpr std::size_t kWindow = FileWindow::kMaxBytes;

fs::path tmpDir() { return test::scratchDir("foam_reader"); }

void writeText(const fs::path& p, const std::string& s)
{
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
    ASSERT_TRUE(out.good()) << p;
}

const char* const kFiles[] = {"points", "faces", "owner", "neighbour", "boundary"};

fs::path polyMesh(const fs::path& cas) { return cas / "constant" / "polyMesh"; }

/// Prisms + hexes + pyramids + tets, several patches (as in test_mesh_io.cpp).
const HybridMesh& hybrid()
{
    static const HybridMesh m = [] {
        const Surface s = test::quadCube(2, 1.0, true);
        return buildHybridMesh(s, test::extrude(s, {0.05, 0.1}, false), CoreOptions{});
    }();
    return m;
}

/// An n^3 block of cubes, each split into 6 positive tetrahedra around its diagonal (conforming),
/// point (i, j, k) at scale .* (i + 1, j + 1, k + 1); one patch per block side.
HybridMesh tetBlock(int n, const Vec3& scale)
{
    HybridMesh m;
    const int s = n + 1;
    test::addKuhnBox(m, n, scale, scale * s);
    m.patchNames = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
    const auto& T = cellFaces(CellType::Tet);
    for (std::size_t c = 0; c < m.numCells(); ++c)
        for (int f = 0; f < T.numFaces; ++f) {
            Surface::Face F{-1, -1, -1, -1};
            int lo[3] = {n, n, n}, hi[3] = {0, 0, 0};
            for (int q = 0; q < 3; ++q) {
                F[q] = m.cell(c)[T.node[f][q]];
                const int ijk[3] = {F[q] % s, F[q] / s % s, F[q] / (s * s)};
                for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], ijk[a]), hi[a] = std::max(hi[a], ijk[a]);
            }
            for (int a = 0; a < 3; ++a)
                if (lo[a] == hi[a] && (lo[a] == 0 || lo[a] == n)) {
                    m.boundaryFaces.push_back(F);
                    m.boundaryPatch.push_back(2 * a + (lo[a] == n));
                }
        }
    return m;
}

fs::path writeCase(const HybridMesh& m, const std::string& name)
{
    const fs::path d = tmpDir() / name;
    fs::remove_all(d);
    writeMesh(m, d.string());
    return d;
}

/// Two reads of the same polyMesh: equal in every array.
void expectIdentical(const HybridMesh& a, const HybridMesh& b)
{
    ASSERT_EQ(a.numPoints(), b.numPoints());
    for (std::size_t i = 0; i < a.numPoints(); ++i) ASSERT_EQ(a.points[i], b.points[i]) << "point " << i;
    EXPECT_EQ(a.cellType, b.cellType);
    EXPECT_EQ(a.cellOffset, b.cellOffset);
    EXPECT_EQ(a.cellNodes, b.cellNodes);
    EXPECT_EQ(a.boundaryFaces, b.boundaryFaces);
    EXPECT_EQ(a.boundaryPatch, b.boundaryPatch);
    EXPECT_EQ(a.patchNames, b.patchNames);
}

/// A read against the mesh that was written: the same points (bit for bit: the writer prints the
/// shortest round-trip text), the same cells in the same order (as node sets, the reader picks its
/// own first node), the same boundary faces with their patch names.
void expectWritten(const HybridMesh& written, const HybridMesh& r)
{
    ASSERT_EQ(r.numPoints(), written.numPoints());
    for (std::size_t i = 0; i < r.numPoints(); ++i) ASSERT_EQ(r.points[i], written.points[i]) << "point " << i;
    ASSERT_EQ(r.numCells(), written.numCells());
    for (std::size_t c = 0; c < r.numCells(); ++c) {
        ASSERT_EQ(r.cellType[c], written.cellType[c]) << "cell " << c;
        std::vector<std::int32_t> a(r.cell(c), r.cell(c) + cellNodeCount(r.cellType[c]));
        std::vector<std::int32_t> b(written.cell(c), written.cell(c) + cellNodeCount(written.cellType[c]));
        std::sort(a.begin(), a.end()), std::sort(b.begin(), b.end());
        ASSERT_EQ(a, b) << "cell " << c;
    }
    auto faces = [](const HybridMesh& m) {
        std::multiset<std::pair<std::string, Surface::Face>> s;
        for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) {
            Surface::Face F = m.boundaryFaces[f];
            std::sort(F.begin(), F.begin() + (F[3] < 0 ? 3 : 4));
            s.insert({m.patchNames[m.boundaryPatch[f]], F});
        }
        return s;
    };
    EXPECT_EQ(faces(r), faces(written));
}

/// Where the FoamFile header ends (just after its closing brace's line) in a file eikomesh wrote.
std::size_t bodyStart(const std::string& s)
{
    const std::size_t h = s.find("FoamFile");
    EXPECT_NE(h, std::string::npos);
    return s.find("}\n", h) + 2;
}

/// The body with a comment, blank run or line break between every two tokens: between a list size and
/// its '(', after '(' and before ')', between numbers, in patch entries; ten kinds in turn.
std::string decorate(const std::string& body)
{
    static const char* const kSeparators[] = {
        " /* c */ ", "\n// to the end of the line ( ) } ; 3 /* \n", "/*\n  a comment ( 12 ) over\n  three lines */",
        "\n\n", "/**/", "/* ** / * // */", "//\n", "\t/*x*/\r\n", " \n \n", "/* 4(1 2 3 4) */\n",
    };
    auto single = [](char c) { return c == '(' || c == ')' || c == ';' || c == '{' || c == '}'; };
    auto blank = [](char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; };
    std::string out;
    std::size_t k = 0;
    for (std::size_t i = 0; i < body.size();) {
        if (blank(body[i])) {
            ++i;
            continue;
        }
        std::size_t j = i + 1;
        if (!single(body[i]))
            while (j < body.size() && !blank(body[j]) && !single(body[j])) ++j;
        out.append(body, i, j - i);
        out += kSeparators[k++ % std::size(kSeparators)];
        i = j;
    }
    return out + "// a trailing comment with no newline";
}

std::string decoratedHeader(const std::string& header)
{
    std::string h = header;
    h.replace(h.find("FoamFile"), 8, "/* banner\n  over lines */ FoamFile // the header\n");
    h.replace(h.find("{"), 1, "{ /* { */\n    note \"a // b /* c */ ; } format binary;\"; // format binary;\n");
    return h;
}

void rewrite(const fs::path& file, const std::function<std::string(const std::string&)>& f) { writeText(file, f(test::readFile(file))); }

void expectInputError(const std::function<void()>& read, const fs::path& file, const std::string& what)
{
    try {
        read();
        ADD_FAILURE() << "no error; expected one naming " << file << ": " << what;
    } catch (const InputError& e) {
        EXPECT_EQ(fs::path(e.file), file) << e.what();
        EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
}

} // namespace

TEST(FoamReader, CommentsAnywhereAndOpenFoamLayoutsReadAsWritten)
{
    const HybridMesh& m = hybrid();
    const fs::path d = writeCase(m, "layout");
    const HybridMesh plain = readFoamCase(d.string());
    expectWritten(m, plain);

    // comments between every two tokens, /* */ over lines, a header with comments and a string
    for (const char* f : kFiles)
        rewrite(polyMesh(d) / f, [](const std::string& s) {
            const std::size_t b = bodyStart(s);
            return decoratedHeader(s.substr(0, b)) + decorate(s.substr(b));
        });
    ASSERT_NE(test::readFile(polyMesh(d) / "faces").find("3 /* c */ ("), std::string::npos);
    ASSERT_NE(test::readFile(polyMesh(d) / "faces").find("3\n// to the end of the line"), std::string::npos);
    expectIdentical(plain, readFoamCase(d.string()));

    // lists on one line ("N(...)", as OpenFOAM writes short lists), CRLF line ends, no header at all
    const fs::path e = writeCase(m, "layout2");
    for (const char* f : kFiles) {
        rewrite(polyMesh(e) / f, [&](const std::string& s) {
            std::string body = s.substr(bodyStart(s));
            if (std::string(f) == "owner" || std::string(f) == "faces") {
                std::replace(body.begin(), body.end(), '\n', ' ');
                body.erase(0, body.find_first_not_of(' '));
                body.erase(body.find(' '), 1); // "N(" with no blank
            } else if (std::string(f) == "points") {
                std::string crlf;
                for (char c : body) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
                return s.substr(0, bodyStart(s)) + crlf;
            } else if (std::string(f) == "neighbour") {
                return body;
            }
            return s.substr(0, bodyStart(s)) + body;
        });
    }
    const std::string owner = test::readFile(polyMesh(e) / "owner");
    ASSERT_EQ(owner.find('\n', bodyStart(owner)), std::string::npos) << "the owner list is on one line";
    expectIdentical(plain, readFoamCase(e.string()));
}

TEST(FoamReader, CommentsLongerThanTheWindow)
{
    const HybridMesh& m = hybrid();
    const fs::path d = writeCase(m, "longcomment");
    const HybridMesh plain = readFoamCase(d.string());
    const std::string block = [] { // 5 MiB of '*', '/', parentheses and newlines, no "*/"
        std::string s;
        while (s.size() < (std::size_t(5) << 20)) s += " * ** / // ( 3 ) { } ;\n*";
        return "/*" + s + "*/";
    }();
    const std::string line = "//" + std::string(std::size_t(5) << 20, 'x') + "\n";
    rewrite(polyMesh(d) / "faces", [&](const std::string& s) {
        const std::size_t b = bodyStart(s), open = s.find('(', b);
        return s.substr(0, open) + block + s.substr(open); // between the size and '('
    });
    rewrite(polyMesh(d) / "owner", [&](const std::string& s) {
        const std::size_t b = bodyStart(s);
        return s.substr(0, b) + line + block + s.substr(b);
    });
    ASSERT_GT(fs::file_size(polyMesh(d) / "owner"), 2 * kWindow);
    expectIdentical(plain, readFoamCase(d.string()));

    // lines are counted through the long comments: an error after them is reported on its own line
    const fs::path faces = polyMesh(d) / "faces";
    std::string s = test::readFile(faces);
    const std::size_t at = s.find("\n3(", s.find("*/")) + 1;
    s.replace(at, 1, "x");
    writeText(faces, s);
    const auto lineNo = std::count(s.begin(), s.begin() + at, '\n') + 1;
    expectInputError([&] { readFoamCase(d.string()); }, faces, "line " + std::to_string(lineNo) + ",");
}

TEST(FoamReader, NumbersAndCommentsAcrossTheWindowEdge)
{
    // Long coordinates (17 digits, exponents, signs) and the first refill landing on each byte of the
    // list's start in turn: the window's edge inside the size, the '(', a comment's end, and before,
    // inside and after each number of the first two entries.
    const HybridMesh m = tetBlock(2, Vec3(1.0 / 3, -1.0 / 7, 1e-7 / 3));
    const fs::path d = writeCase(m, "edge");
    const HybridMesh plain = readFoamCase(d.string());
    expectWritten(m, plain);
    for (const char* f : {"points", "faces"}) {
        const fs::path file = polyMesh(d) / f;
        const std::string s = test::readFile(file);
        const std::size_t b = bodyStart(s), first = s.find("(\n", b) + 2; // the first entry's line
        const std::size_t span = s.find('\n', s.find('\n', first) + 1) + 1 - first; // two entries
        // header, a "//" line, then a "/* */" comment of dashes up to the body; only the tail past
        // `fixed` changes from one edge position to the next
        const std::string head = s.substr(0, b) + "//" + std::string(1000, '-') + "\n/*";
        const std::size_t fixed = kWindow - 4096;
        writeText(file, head + std::string(fixed - head.size(), '-'));
        const long lead = static_cast<long>(first - b) + 3; // the edge from 3 bytes before the comment's end
        for (long r = -lead; r < static_cast<long>(span); ++r) {
            // the first entry starts at kWindow - r
            const std::size_t dashes = kWindow - r - (first - b) - 2 - head.size();
            const std::string tail = std::string(head.size() + dashes - fixed, '-') + "*/" + s.substr(b);
            {
                std::fstream io(file, std::ios::binary | std::ios::in | std::ios::out);
                io.seekp(static_cast<std::streamoff>(fixed));
                io.write(tail.data(), static_cast<std::streamsize>(tail.size()));
                ASSERT_TRUE(io.good());
            }
            fs::resize_file(file, fixed + tail.size());
            if (r == -lead) {
                ASSERT_EQ(test::readFile(file).substr(kWindow - r, 8), s.substr(first, 8));
            }
            const HybridMesh rd = readFoamCase(d.string());
            SCOPED_TRACE(std::string(f) + ": the window's edge " + std::to_string(r) + " bytes into the first entry");
            ASSERT_NO_FATAL_FAILURE(expectIdentical(plain, rd));
        }
        writeText(file, s);
    }
}

TEST(FoamReader, FilesSeveralWindowsLongReadAsWritten)
{
    const HybridMesh m = tetBlock(38, Vec3(0.1, 0.3, 0.7));
    const fs::path d = writeCase(m, "big");
    ASSERT_GT(fs::file_size(polyMesh(d) / "faces"), 2 * kWindow + kWindow / 2);
    ASSERT_GT(fs::file_size(polyMesh(d) / "owner"), kWindow);
    const HybridMesh r = readFoamCase(d.string());
    expectWritten(m, r);
    EXPECT_EQ(r.count(CellType::Tet), m.numCells());
    const MeshCheckReport rep = checkMesh(r);
    EXPECT_TRUE(rep.ok()) << rep.text();
}

TEST(FoamReader, BinaryHeaderIsRefused)
{
    const fs::path d = writeCase(hybrid(), "binary");
    for (const char* f : {"points", "boundary"}) {
        const fs::path file = polyMesh(d) / f;
        const std::string full = test::readFile(file);
        std::string binary = full;
        binary.replace(binary.find("ascii"), 5, "binary");
        writeText(file, binary);
        expectInputError([&] { readFoamCase(d.string()); }, file,
                         "binary polyMesh files are not read (convert with foamFormatConvert -ascii)");
        writeText(file, full);
    }
    // "binary" in a comment or a string of the header is no format
    for (const char* f : kFiles)
        rewrite(polyMesh(d) / f, [](const std::string& s) { return decoratedHeader(s.substr(0, bodyStart(s))) + s.substr(bodyStart(s)); });
    EXPECT_NO_THROW(readFoamCase(d.string()));
}

TEST(FoamReader, TruncatedFilesAreInputErrorsNamingTheFile)
{
    const fs::path d = writeCase(hybrid(), "truncated");
    for (const char* f : kFiles) {
        const fs::path file = polyMesh(d) / f;
        const std::string full = test::readFile(file);
        const std::size_t b = bodyStart(full), open = full.find('(', b);
        std::vector<std::size_t> cuts = {0, 10, full.find("format") + 3, b - 1, b, open - 1, open, open + 1,
                                         full.size() / 3, full.size() / 2, 2 * full.size() / 3, full.size() - 3, full.size() - 2};
        const std::size_t digit = full.find_first_of("123456789", full.size() / 2);
        cuts.push_back(digit + 1); // in a number
        for (std::size_t cut : cuts) {
            ASSERT_LT(cut, full.size());
            writeText(file, full.substr(0, cut));
            SCOPED_TRACE(std::string(f) + " cut at " + std::to_string(cut));
            expectInputError([&] { readFoamCase(d.string()); }, file, "(line ");
        }
        writeText(file, full);
    }
    EXPECT_NO_THROW(readFoamCase(d.string()));
}

TEST(FoamReader, InvalidMeshesAreInputErrors)
{
    const HybridMesh& m = hybrid();
    const fs::path d = writeCase(m, "invalid");
    const fs::path dir = polyMesh(d);
    auto withEdit = [&](const char* f, const std::function<std::string(std::string)>& edit, const fs::path& named, const std::string& what) {
        const fs::path file = dir / f;
        const std::string full = test::readFile(file);
        writeText(file, edit(full));
        SCOPED_TRACE(what);
        expectInputError([&] { readFoamCase(d.string()); }, named, what);
        writeText(file, full);
    };
    // the first entry's line of a list
    auto firstEntry = [](const std::string& s) {
        const std::size_t a = s.find("(\n", bodyStart(s)) + 2;
        return std::make_pair(a, s.find('\n', a) - a);
    };
    auto replaceFirst = [&](const std::string& text) {
        return [&, text](std::string s) {
            const auto [a, n] = firstEntry(s);
            return s.replace(a, n, text);
        };
    };
    withEdit("faces", replaceFirst("2(0 1)"), dir / "faces", "a face with fewer than 3 points");
    withEdit("faces", replaceFirst("3(0 1 " + std::to_string(m.numPoints()) + ")"), dir / "faces", "a face refers to a missing point");
    withEdit("faces", replaceFirst("3(0 1 -1)"), dir / "faces", "a face refers to a missing point");
    withEdit("owner", replaceFirst("-1"), dir / "owner", "a negative cell index");
    withEdit("neighbour", replaceFirst("-3"), dir / "neighbour", "a negative cell index");
    withEdit("owner", [](std::string s) { // one owner fewer than faces
        const std::size_t b = bodyStart(s), nl = s.find('\n', b + 1);
        const long long n = std::stoll(s.substr(b, nl - b));
        s.replace(b, nl - b, "\n" + std::to_string(n - 1));
        return s.erase(s.rfind('\n', s.size() - 4) + 1, s.rfind('\n', s.size() - 3) - s.rfind('\n', s.size() - 4));
    }, dir / "owner", "owners for");
    withEdit("neighbour", [&](std::string s) { // more neighbours than faces
        const std::size_t faces = [&] {
            const std::string t = test::readFile(dir / "faces");
            const std::size_t b = bodyStart(t);
            return std::stoull(t.substr(b, t.find('(', b) - b));
        }();
        std::string list = std::to_string(faces + 1) + "\n(\n";
        for (std::size_t i = 0; i <= faces; ++i) list += "0\n";
        return s.substr(0, bodyStart(s)) + list + ")\n";
    }, dir / "neighbour", "more neighbours than faces");
    withEdit("boundary", [](std::string s) {
        const std::size_t a = s.find("startFace") + 9, e = s.find(';', a);
        return s.replace(a, e - a, " 0");
    }, dir / "boundary", "lies outside the boundary faces");
    withEdit("boundary", [](std::string s) {
        const std::size_t a = s.find("nFaces") + 6, e = s.find(';', a);
        return s.replace(a, e - a, " 100000000");
    }, dir / "boundary", "lies outside the boundary faces");
    // an internal face turned over: its two cells no longer close
    withEdit("faces", [&](std::string s) {
        const auto [a, n] = firstEntry(s);
        std::string face = s.substr(a, n); // "k(v0 v1 ... )"
        std::istringstream is(face.substr(2, face.size() - 3));
        std::vector<std::string> v;
        for (std::string w; is >> w;) v.push_back(w);
        std::string turned = face.substr(0, 2);
        for (std::size_t i = v.size(); i-- > 0;) turned += v[i] + (i ? " " : ")");
        return s.replace(a, n, turned);
    }, d, "is not a tetrahedron, pyramid, prism or hexahedron");
    withEdit("owner", replaceFirst("1000000"), d, "cells without faces");
    withEdit("owner", replaceFirst("3000000000"), dir / "owner", "is too large");
    EXPECT_NO_THROW(readFoamCase(d.string()));
}

} // namespace eiko
