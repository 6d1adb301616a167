// eikomesh — OpenFOAM polyMesh reader (ascii points, faces, owner, neighbour, boundary), so that
// `eikomesh check` can validate the very files a solver reads. Format: OpenFOAM user guide §5.1 (v1912):
// a face's normal points out of its owner; faces past nInternalFaces are boundary faces, grouped by patch.
// Cells are rebuilt from their faces as tetrahedra, pyramids, prisms or hexahedra in HybridMesh node
// order (mesh/MeshCheck.h cellFaces()); any other polyhedron is reported, not guessed.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/MeshIO.h"

#include "common/Error.h"
#include "io/ReadWholeFile.h"
#include "mesh/MeshCheck.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>

namespace fs = std::filesystem;

namespace eiko {
namespace {

/// The file's text with comments removed and the FoamFile header dictionary skipped; binary files
/// are refused (eikomesh writes ascii; `foamFormatConvert -ascii` converts others).
std::string body(const fs::path& file)
{
    const std::string raw = readWholeFile(file.string());
    std::string s;
    s.reserve(raw.size());
    for (std::size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] == '/' && i + 1 < raw.size() && raw[i + 1] == '/') {
            while (i < raw.size() && raw[i] != '\n') ++i;
        } else if (raw[i] == '/' && i + 1 < raw.size() && raw[i + 1] == '*') {
            const std::size_t e = raw.find("*/", i + 2);
            i = e == std::string::npos ? raw.size() : e + 1;
        } else {
            s.push_back(raw[i]);
        }
    }
    const std::size_t h = s.find("FoamFile");
    if (h != std::string::npos) {
        const std::size_t close = s.find('}', h);
        if (close == std::string::npos) throw InputError(file.string(), "unterminated FoamFile header");
        const std::string header = s.substr(h, close - h);
        if (header.find("binary") != std::string::npos)
            throw InputError(file.string(), "binary polyMesh files are not read (convert with foamFormatConvert -ascii)");
        s.erase(0, close + 1);
    }
    return s;
}

/// Reads numbers and parentheses from a body() string.
class Tokens {
public:
    Tokens(std::string text, std::string file) : s_(std::move(text)), file_(std::move(file)) {}
    [[noreturn]] void fail(const std::string& what) const
    {
        throw InputError(file_, what + " (at byte " + std::to_string(i_) + " after the header)");
    }
    void skipSpace()
    {
        while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
    }
    void expect(char c)
    {
        skipSpace();
        if (i_ >= s_.size() || s_[i_] != c) fail(std::string("expected '") + c + "'");
        ++i_;
    }
    long long integer()
    {
        skipSpace();
        char* end = nullptr;
        const long long v = std::strtoll(s_.c_str() + i_, &end, 10);
        if (end == s_.c_str() + i_) fail("expected an integer");
        i_ = static_cast<std::size_t>(end - s_.c_str());
        return v;
    }
    double real()
    {
        skipSpace();
        char* end = nullptr;
        const double v = std::strtod(s_.c_str() + i_, &end);
        if (end == s_.c_str() + i_) fail("expected a number");
        i_ = static_cast<std::size_t>(end - s_.c_str());
        return v;
    }
    /// The list size N of "N ( ... )", then the opening parenthesis.
    std::size_t listStart()
    {
        const long long n = integer();
        if (n < 0) fail("negative list size");
        expect('(');
        return static_cast<std::size_t>(n);
    }
    std::string word()
    {
        skipSpace();
        const std::size_t b = i_;
        while (i_ < s_.size() && !std::isspace(static_cast<unsigned char>(s_[i_])) && s_[i_] != ';' && s_[i_] != '{' &&
               s_[i_] != '}' && s_[i_] != '(' && s_[i_] != ')')
            ++i_;
        return s_.substr(b, i_ - b);
    }
    char peek()
    {
        skipSpace();
        return i_ < s_.size() ? s_[i_] : '\0';
    }
    void skip() { ++i_; }

private:
    std::string s_, file_;
    std::size_t i_ = 0;
};

std::vector<std::int64_t> labelList(const fs::path& file)
{
    Tokens t(body(file), file.string());
    const std::size_t n = t.listStart();
    std::vector<std::int64_t> v(n);
    for (auto& x : v) x = t.integer();
    t.expect(')');
    return v;
}

struct Patch {
    std::string name;
    std::size_t nFaces = 0, startFace = 0;
};

std::vector<Patch> boundaryFile(const fs::path& file)
{
    Tokens t(body(file), file.string());
    const std::size_t n = t.listStart();
    std::vector<Patch> patches(n);
    for (auto& p : patches) {
        p.name = t.word();
        if (p.name.empty()) t.fail("expected a patch name");
        t.expect('{');
        bool haveN = false, haveStart = false;
        while (t.peek() != '}') {
            if (t.peek() == '\0') t.fail("unterminated patch entry '" + p.name + "'");
            const std::string key = t.word();
            if (key.empty()) t.fail("unexpected character in patch '" + p.name + "'");
            if (key == "nFaces") p.nFaces = static_cast<std::size_t>(t.integer()), haveN = true;
            else if (key == "startFace") p.startFace = static_cast<std::size_t>(t.integer()), haveStart = true;
            // skip the rest of the entry, lists such as inGroups 1(wall) included
            int depth = 0;
            while (t.peek() != '\0' && !(depth == 0 && t.peek() == ';')) {
                if (t.peek() == '(') ++depth;
                if (t.peek() == ')') --depth;
                t.skip();
            }
            t.expect(';');
        }
        t.expect('}');
        if (!haveN || !haveStart) t.fail("patch '" + p.name + "' has no nFaces or startFace");
    }
    return patches;
}

/// Cell type from its faces' sizes, or nullopt-like false.
bool cellTypeOf(const std::vector<std::vector<std::int32_t>>& faces, CellType& t)
{
    int tri = 0, quad = 0;
    for (const auto& f : faces) tri += f.size() == 3, quad += f.size() == 4;
    if (tri + quad != static_cast<int>(faces.size())) return false;
    if (tri == 4 && quad == 0) t = CellType::Tet;
    else if (tri == 4 && quad == 1) t = CellType::Pyramid;
    else if (tri == 2 && quad == 3) t = CellType::Wedge;
    else if (tri == 0 && quad == 6) t = CellType::Hex;
    else return false;
    return true;
}

/// Does the oriented cyclic face `f` hold a → b as consecutive nodes? Returns the position of a.
int findPair(const std::vector<std::int32_t>& f, std::int32_t a, std::int32_t b)
{
    const int n = static_cast<int>(f.size());
    for (int i = 0; i < n; ++i)
        if (f[i] == a && f[(i + 1) % n] == b) return i;
    return -1;
}

/// Node order of the cell (HybridMesh convention) from its outward faces; false if they do not close a
/// cell of type t.
bool orderNodes(const std::vector<std::vector<std::int32_t>>& faces, CellType t, std::int32_t* out)
{
    const CellFaceTable& T = cellFaces(t);
    const int nn = cellNodeCount(t);
    // seed: template face 0 onto each cell face of its size, in each rotation
    for (const auto& seed : faces) {
        if (static_cast<int>(seed.size()) != T.faceSize[0]) continue;
        for (int rot = 0; rot < T.faceSize[0]; ++rot) {
            std::int32_t node[8];
            std::fill(node, node + 8, -1);
            for (int k = 0; k < T.faceSize[0]; ++k) node[T.node[0][k]] = seed[(k + rot) % T.faceSize[0]];
            // grow across template faces with an assigned consecutive pair
            for (int pass = 0; pass < 4; ++pass)
                for (int f = 1; f < T.numFaces; ++f) {
                    const int m = T.faceSize[f];
                    for (int k = 0; k < m; ++k) {
                        const std::int32_t a = node[T.node[f][k]], b = node[T.node[f][(k + 1) % m]];
                        if (a < 0 || b < 0) continue;
                        for (const auto& cf : faces) {
                            if (static_cast<int>(cf.size()) != m) continue;
                            const int at = findPair(cf, a, b);
                            if (at < 0) continue;
                            for (int j = 0; j < m; ++j) {
                                std::int32_t& slot = node[T.node[f][(k + j) % m]];
                                if (slot < 0) slot = cf[(at + j) % m];
                            }
                            break;
                        }
                        break;
                    }
                }
            bool complete = std::none_of(node, node + nn, [](std::int32_t v) { return v < 0; });
            // every template face must be one of the cell's faces, same orientation
            for (int f = 0; f < T.numFaces && complete; ++f) {
                const int m = T.faceSize[f];
                bool found = false;
                for (const auto& cf : faces)
                    if (static_cast<int>(cf.size()) == m && findPair(cf, node[T.node[f][0]], node[T.node[f][1]]) >= 0) {
                        const int at = findPair(cf, node[T.node[f][0]], node[T.node[f][1]]);
                        found = true;
                        for (int j = 0; j < m && found; ++j) found = cf[(at + j) % m] == node[T.node[f][j]];
                        if (found) break;
                    }
                complete = found;
            }
            if (complete) {
                std::copy(node, node + nn, out);
                return true;
            }
        }
    }
    return false;
}

} // namespace

HybridMesh readFoamCase(const std::string& path)
{
    std::string p = path;
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    fs::path dir(p);
    if (dir.filename() != "polyMesh") dir = dir / "constant" / "polyMesh";
    for (const char* f : {"points", "faces", "owner", "neighbour", "boundary"})
        if (!fs::exists(dir / f)) throw InputError(path, "no " + (dir / f).string() + " (not an OpenFOAM polyMesh)");

    HybridMesh m;
    {
        const fs::path file = dir / "points";
        Tokens t(body(file), file.string());
        const std::size_t n = t.listStart();
        m.points.resize(n);
        for (auto& x : m.points) {
            t.expect('(');
            for (int k = 0; k < 3; ++k) x[k] = t.real();
            t.expect(')');
        }
        t.expect(')');
    }
    std::vector<std::vector<std::int32_t>> faces;
    {
        const fs::path file = dir / "faces";
        Tokens t(body(file), file.string());
        const std::size_t n = t.listStart();
        faces.resize(n);
        for (auto& f : faces) {
            const std::size_t k = t.listStart();
            if (k < 3) t.fail("a face with fewer than 3 points");
            f.resize(k);
            for (auto& v : f) {
                const long long id = t.integer();
                if (id < 0 || static_cast<std::size_t>(id) >= m.points.size()) t.fail("a face refers to a missing point");
                v = static_cast<std::int32_t>(id);
            }
            t.expect(')');
        }
        t.expect(')');
    }
    const std::vector<std::int64_t> owner = labelList(dir / "owner"), neighbour = labelList(dir / "neighbour");
    const std::vector<Patch> patches = boundaryFile(dir / "boundary");
    if (owner.size() != faces.size())
        throw InputError((dir / "owner").string(), std::to_string(owner.size()) + " owners for " + std::to_string(faces.size()) + " faces");
    if (neighbour.size() > faces.size()) throw InputError((dir / "neighbour").string(), "more neighbours than faces");
    std::int64_t numCells = 0;
    for (auto c : owner) numCells = std::max(numCells, c + 1);
    for (auto c : neighbour) numCells = std::max(numCells, c + 1);
    for (auto c : owner)
        if (c < 0) throw InputError((dir / "owner").string(), "a negative cell index");
    for (auto c : neighbour)
        if (c < 0) throw InputError((dir / "neighbour").string(), "a negative cell index");

    // cell faces, each oriented out of the cell
    std::vector<std::vector<std::int32_t>> cellFaceIds(static_cast<std::size_t>(numCells));
    for (std::size_t f = 0; f < faces.size(); ++f) {
        cellFaceIds[owner[f]].push_back(static_cast<std::int32_t>(f));
        if (f < neighbour.size()) cellFaceIds[neighbour[f]].push_back(static_cast<std::int32_t>(~f));
    }
    std::vector<std::vector<std::int32_t>> cf;
    for (std::int64_t c = 0; c < numCells; ++c) {
        cf.clear();
        for (std::int32_t id : cellFaceIds[c]) {
            std::vector<std::int32_t> f = faces[id >= 0 ? id : ~id];
            if (id < 0) std::reverse(f.begin(), f.end());
            cf.push_back(std::move(f));
        }
        CellType t;
        std::int32_t nodes[8];
        if (!cellTypeOf(cf, t) || !orderNodes(cf, t, nodes))
            throw InputError(path, "cell " + std::to_string(c) + " (" + std::to_string(cf.size()) +
                                       " faces) is not a tetrahedron, pyramid, prism or hexahedron whose faces close it; "
                                       "eikomesh check reads those four kinds");
        m.addCell(t, nodes, kCoreRegion);
    }
    for (std::size_t q = 0; q < patches.size(); ++q) {
        const Patch& P = patches[q];
        if (P.startFace + P.nFaces > faces.size() || P.startFace < neighbour.size())
            throw InputError((dir / "boundary").string(), "patch '" + P.name + "' lies outside the boundary faces");
        m.patchNames.push_back(P.name);
        for (std::size_t f = P.startFace; f < P.startFace + P.nFaces; ++f) {
            if (faces[f].size() > 4)
                throw InputError(path, "boundary face " + std::to_string(f) + " has " + std::to_string(faces[f].size()) + " points");
            Surface::Face F{-1, -1, -1, -1};
            for (std::size_t k = 0; k < faces[f].size() && k < 4; ++k) F[k] = faces[f][k];
            m.boundaryFaces.push_back(F);
            m.boundaryPatch.push_back(static_cast<std::int32_t>(q));
        }
    }
    return m;
}

} // namespace eiko
