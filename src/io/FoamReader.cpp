// eikomesh — OpenFOAM polyMesh reader (ascii points, faces, owner, neighbour, boundary), so that
// `eikomesh check` can validate the very files a solver reads. Format: OpenFOAM user guide §5.1 (v1912):
// a face's normal points out of its owner; faces past nInternalFaces are boundary faces, grouped by patch.
// Cells are rebuilt from their faces as tetrahedra, pyramids, prisms or hexahedra in HybridMesh node
// order (mesh/MeshCheck.h cellFaces()); any other polyhedron is reported, not guessed.
// Each file streams through a 4 MiB window (io/FileWindow.h; comments and the FoamFile header are
// skipped as they come); faces are held as one offsets and one node array, each cell's faces as a
// counting-sorted index, so a 100 M-cell case costs its arrays and no per-face or per-cell allocation.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/MeshIO.h"

#include "common/Error.h"
#include "io/FileWindow.h"
#include "mesh/MeshCheck.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace eiko {
namespace {

/// A number's text is read from a window of this many bytes: refills keep at least that much ahead.
constexpr std::size_t kNumberBytes = 64;
constexpr std::size_t kWordBytes = std::size_t(1) << 16;

inline bool isBlank(char c) { return c == ' ' || (c >= '\t' && c <= '\r'); }

/// The tokens of an ascii OpenFOAM file (numbers, words, parentheses, braces, strings), read through a
/// FileWindow: `//` and `/* */` comments are skipped as whitespace, the FoamFile header dictionary
/// is read on construction (binary files are refused; eikomesh writes ascii and
/// `foamFormatConvert -ascii` converts others). Errors are InputErrors naming the file and the line.
class FoamStream {
public:
    explicit FoamStream(const fs::path& file) : w_(file.string()) { header(); }

    [[noreturn]] void fail(const std::string& what) const
    {
        throw InputError(w_.path(), what + " (line " + std::to_string(line_) + ", byte " + std::to_string(w_.offset()) + ")");
    }

    /// The next significant character, not consumed; '\0' at the end of the file.
    char peek()
    {
        for (;;) {
            while (w_.left()) {
                const char c = *w_.cur();
                if (isBlank(c)) {
                    line_ += c == '\n';
                    w_.consume(1);
                } else if (c != '/' || !comment()) {
                    return c;
                }
            }
            if (!w_.avail(1)) return '\0';
        }
    }
    /// Consumes the character peek() returned.
    void skip() { w_.consume(1); }

    void expect(char c)
    {
        if (peek() != c) fail(std::string("expected '") + c + "', found " + found());
        w_.consume(1);
    }

    long long integer()
    {
        const char c = peek();
        const std::size_t n = w_.avail(kNumberBytes);
        const char* b = w_.cur();
        const char* e = b + std::min(n, kNumberBytes);
        const char* s = c == '+' && n > 1 && b[1] != '-' ? b + 1 : b; // strtoll's leading '+'
        long long v = 0;
        const auto r = std::from_chars(s, e, v);
        if (r.ec == std::errc::invalid_argument) fail("expected an integer, found " + found());
        if (r.ec == std::errc::result_out_of_range) fail("an integer out of range");
        if (r.ptr == e && n > kNumberBytes) fail("a number longer than " + std::to_string(kNumberBytes - 1) + " characters");
        w_.consume(static_cast<std::size_t>(r.ptr - b));
        return v;
    }

    double real()
    {
        const char c = peek();
        const std::size_t n = w_.avail(kNumberBytes);
        const char* b = w_.cur();
        const char* e = b + std::min(n, kNumberBytes);
        const char* s = c == '+' && n > 1 && b[1] != '-' ? b + 1 : b;
        double v = 0;
        auto r = std::from_chars(s, e, v);
        if (r.ec == std::errc::invalid_argument) fail("expected a number, found " + found());
        if (r.ec == std::errc::result_out_of_range) { // over- or underflow: strtod's value (±HUGE_VAL, 0, subnormal)
            const std::string text(b, r.ptr);
            v = std::strtod(text.c_str(), nullptr);
        }
        if (r.ptr == e && n > kNumberBytes) fail("a number longer than " + std::to_string(kNumberBytes - 1) + " characters");
        w_.consume(static_cast<std::size_t>(r.ptr - b));
        return v;
    }

    /// The list size N of "N ( ... )", then the opening parenthesis (on the same line or not).
    std::size_t listStart()
    {
        const long long n = integer();
        if (n < 0) fail("negative list size");
        expect('(');
        return static_cast<std::size_t>(n);
    }

    /// A word: up to a blank, ';', a brace, a parenthesis or a comment.
    std::string word()
    {
        peek();
        std::string w;
        for (;;) {
            if (!w_.avail(1)) return w;
            const char c = *w_.cur();
            if (isBlank(c) || c == ';' || c == '{' || c == '}' || c == '(' || c == ')') return w;
            if (c == '/' && w_.avail(2) >= 2 && (w_.cur()[1] == '/' || w_.cur()[1] == '*')) return w;
            w.push_back(c);
            w_.consume(1);
            if (w.size() > kWordBytes) fail("a word longer than " + std::to_string(kWordBytes) + " bytes");
        }
    }

    /// Skips a "quoted string" (at its opening quote), escapes included.
    void skipString()
    {
        const std::size_t line = line_;
        w_.consume(1);
        for (;;) {
            if (!w_.avail(1)) fail("a string opened on line " + std::to_string(line) + " is not closed");
            const char c = *w_.cur();
            w_.consume(1);
            if (c == '"') return;
            if (c == '\n') ++line_;
            if (c == '\\' && w_.avail(1)) {
                line_ += *w_.cur() == '\n';
                w_.consume(1);
            }
        }
    }

    std::size_t plausible(std::size_t n, std::size_t minBytes) const { return w_.plausible(n, minBytes); }

private:
    /// At a '/': skips a comment and returns true, or returns false if it starts none.
    bool comment()
    {
        if (w_.avail(2) < 2) return false;
        const char c = w_.cur()[1];
        if (c == '/') { // to the end of the line (the newline is left for peek to count)
            w_.consume(2);
            for (;;) {
                const void* nl = std::memchr(w_.cur(), '\n', w_.left());
                if (nl) {
                    w_.consume(static_cast<std::size_t>(static_cast<const char*>(nl) - w_.cur()));
                    return true;
                }
                w_.consume(w_.left());
                if (!w_.avail(1)) return true;
            }
        }
        if (c != '*') return false;
        const std::size_t line = line_;
        w_.consume(2);
        for (;;) {
            if (!w_.avail(1)) fail("a /* comment opened on line " + std::to_string(line) + " is not closed");
            const char* b = w_.cur();
            const void* star = std::memchr(b, '*', w_.left());
            const std::size_t n = star ? static_cast<std::size_t>(static_cast<const char*>(star) - b) : w_.left();
            line_ += static_cast<std::size_t>(std::count(b, b + n, '\n'));
            w_.consume(n);
            if (!star) continue;
            w_.consume(1); // past the '*'
            if (w_.avail(1) && *w_.cur() == '/') {
                w_.consume(1);
                return true;
            }
        }
    }

    std::string found()
    {
        if (!w_.avail(1)) return "the end of the file";
        const char c = *w_.cur();
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126)
            return "byte " + std::to_string(static_cast<unsigned char>(c));
        return std::string("'") + c + "'";
    }

    /// The FoamFile { key value; ... } dictionary, if the file starts with one.
    void header()
    {
        const char c0 = peek();
        if (!((c0 >= 'A' && c0 <= 'Z') || (c0 >= 'a' && c0 <= 'z') || c0 == '_')) return; // no header
        const std::string w = word();
        if (w != "FoamFile") fail("expected the FoamFile header or a list size, found '" + w + "'");
        expect('{');
        for (;;) {
            const char c = peek();
            if (c == '}') {
                w_.consume(1);
                return;
            }
            if (c == '\0') fail("the FoamFile header is not closed, found " + found());
            if (c == '"') {
                skipString();
                continue;
            }
            const std::string key = word();
            if (key.empty()) { // a stray ';', '(', ')' or '{'
                w_.consume(1);
                continue;
            }
            for (bool first = true;; first = false) {
                const char v = peek();
                if (v == ';') {
                    w_.consume(1);
                    break;
                }
                if (v == '}' || v == '\0') break;
                if (v == '"') {
                    skipString();
                    continue;
                }
                const std::string value = word();
                if (value.empty()) {
                    w_.consume(1);
                    continue;
                }
                if (first && key == "format" && value == "binary")
                    fail("binary polyMesh files are not read (convert with foamFormatConvert -ascii)");
            }
        }
    }

    FileWindow w_;
    std::size_t line_ = 1;
};

/// owner or neighbour: cell indices; negative ones are kept (as -1) for the caller to report.
std::vector<std::int32_t> cellList(const fs::path& file)
{
    FoamStream t(file);
    const std::size_t n = t.listStart();
    std::vector<std::int32_t> v;
    v.reserve(t.plausible(n, 1));
    for (std::size_t i = 0; i < n; ++i) {
        const long long c = t.integer();
        if (c > std::numeric_limits<std::int32_t>::max()) t.fail("cell index " + std::to_string(c) + " is too large");
        v.push_back(c < 0 ? -1 : static_cast<std::int32_t>(c));
    }
    t.expect(')');
    return v;
}

struct Patch {
    std::string name;
    std::size_t nFaces = 0, startFace = 0;
};

std::vector<Patch> boundaryFile(const fs::path& file)
{
    FoamStream t(file);
    const std::size_t n = t.listStart();
    std::vector<Patch> patches;
    patches.reserve(t.plausible(n, 16));
    for (std::size_t i = 0; i < n; ++i) {
        Patch p;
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
            for (char c; (c = t.peek()) != '\0' && !(depth == 0 && c == ';');) {
                if (c == '(') ++depth;
                if (c == ')') --depth;
                if (c == '"') t.skipString();
                else t.skip();
            }
            t.expect(';');
        }
        t.expect('}');
        if (!haveN || !haveStart) t.fail("patch '" + p.name + "' has no nFaces or startFace");
        patches.push_back(std::move(p));
    }
    t.expect(')');
    return patches;
}

/// One face of a cell, oriented out of it; only triangles and quadrilaterals are held.
struct CellFace {
    int n;
    std::int32_t v[4];
};

/// Cell type from its faces' sizes; false for any other polyhedron.
bool cellTypeOf(const CellFace* faces, int nf, CellType& t)
{
    int tri = 0, quad = 0;
    for (int i = 0; i < nf; ++i) tri += faces[i].n == 3, quad += faces[i].n == 4;
    if (tri + quad != nf) return false;
    if (tri == 4 && quad == 0) t = CellType::Tet;
    else if (tri == 4 && quad == 1) t = CellType::Pyramid;
    else if (tri == 2 && quad == 3) t = CellType::Wedge;
    else if (tri == 0 && quad == 6) t = CellType::Hex;
    else return false;
    return true;
}

/// Does the oriented cyclic face `f` hold a → b as consecutive nodes? Returns the position of a.
int findPair(const CellFace& f, std::int32_t a, std::int32_t b)
{
    for (int i = 0; i < f.n; ++i)
        if (f.v[i] == a && f.v[(i + 1) % f.n] == b) return i;
    return -1;
}

/// Node order of the cell (HybridMesh convention) from its outward faces; false if they do not close a
/// cell of type t.
bool orderNodes(const CellFace* faces, int nf, CellType t, std::int32_t* out)
{
    const CellFaceTable& T = cellFaces(t);
    const int nn = cellNodeCount(t);
    // seed: template face 0 onto each cell face of its size, in each rotation
    for (int s = 0; s < nf; ++s) {
        const CellFace& seed = faces[s];
        if (seed.n != T.faceSize[0]) continue;
        for (int rot = 0; rot < T.faceSize[0]; ++rot) {
            std::int32_t node[8];
            std::fill(node, node + 8, -1);
            for (int k = 0; k < T.faceSize[0]; ++k) node[T.node[0][k]] = seed.v[(k + rot) % T.faceSize[0]];
            // grow across template faces with an assigned consecutive pair
            for (int pass = 0; pass < 4; ++pass)
                for (int f = 1; f < T.numFaces; ++f) {
                    const int m = T.faceSize[f];
                    for (int k = 0; k < m; ++k) {
                        const std::int32_t a = node[T.node[f][k]], b = node[T.node[f][(k + 1) % m]];
                        if (a < 0 || b < 0) continue;
                        for (int i = 0; i < nf; ++i) {
                            const CellFace& cf = faces[i];
                            if (cf.n != m) continue;
                            const int at = findPair(cf, a, b);
                            if (at < 0) continue;
                            for (int j = 0; j < m; ++j) {
                                std::int32_t& slot = node[T.node[f][(k + j) % m]];
                                if (slot < 0) slot = cf.v[(at + j) % m];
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
                for (int i = 0; i < nf; ++i) {
                    const CellFace& cf = faces[i];
                    if (cf.n != m) continue;
                    const int at = findPair(cf, node[T.node[f][0]], node[T.node[f][1]]);
                    if (at < 0) continue;
                    found = true;
                    for (int j = 0; j < m && found; ++j) found = cf.v[(at + j) % m] == node[T.node[f][j]];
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

template <class T>
void release(std::vector<T>& v)
{
    std::vector<T>().swap(v);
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
        FoamStream t(dir / "points");
        const std::size_t n = t.listStart();
        m.points.reserve(t.plausible(n, 7)); // "(0 0 0)"
        for (std::size_t i = 0; i < n; ++i) {
            t.expect('(');
            Vec3 x;
            for (int k = 0; k < 3; ++k) x[k] = t.real();
            t.expect(')');
            m.points.push_back(x);
        }
        t.expect(')');
    }
    // faces, CSR: face f's points are faceNodes[faceStart[f] .. faceStart[f + 1])
    std::vector<std::int64_t> faceStart;
    std::vector<std::int32_t> faceNodes;
    {
        FoamStream t(dir / "faces");
        const std::size_t n = t.listStart();
        if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
            t.fail("more than " + std::to_string(std::numeric_limits<std::int32_t>::max()) + " faces");
        const std::size_t r = t.plausible(n, 8); // "3(0 1 2)"
        faceStart.reserve(r + 1);
        faceNodes.reserve(r * 3 + r / 2);
        faceStart.push_back(0);
        const long long numPoints = static_cast<long long>(m.points.size());
        for (std::size_t f = 0; f < n; ++f) {
            const std::size_t k = t.listStart();
            if (k < 3) t.fail("a face with fewer than 3 points");
            for (std::size_t j = 0; j < k; ++j) {
                const long long id = t.integer();
                if (id < 0 || id >= numPoints) t.fail("a face refers to a missing point");
                faceNodes.push_back(static_cast<std::int32_t>(id));
            }
            t.expect(')');
            faceStart.push_back(static_cast<std::int64_t>(faceNodes.size()));
        }
        t.expect(')');
        if (faceNodes.capacity() > faceNodes.size() + faceNodes.size() / 4) faceNodes.shrink_to_fit();
    }
    const std::size_t numFaces = faceStart.size() - 1;
    std::vector<std::int32_t> owner = cellList(dir / "owner"), neighbour = cellList(dir / "neighbour");
    const std::vector<Patch> patches = boundaryFile(dir / "boundary");
    if (owner.size() != numFaces)
        throw InputError((dir / "owner").string(), std::to_string(owner.size()) + " owners for " + std::to_string(numFaces) + " faces");
    if (neighbour.size() > numFaces) throw InputError((dir / "neighbour").string(), "more neighbours than faces");
    std::int64_t numCells = 0;
    for (auto c : owner) numCells = std::max<std::int64_t>(numCells, c + 1);
    for (auto c : neighbour) numCells = std::max<std::int64_t>(numCells, c + 1);
    for (auto c : owner)
        if (c < 0) throw InputError((dir / "owner").string(), "a negative cell index");
    for (auto c : neighbour)
        if (c < 0) throw InputError((dir / "neighbour").string(), "a negative cell index");
    // every cell has at least 4 faces, every face at most 2 cells: more cells than faces leaves some with none
    if (static_cast<std::uint64_t>(numCells) > numFaces)
        throw InputError(path, std::to_string(numCells) + " cells (the largest owner or neighbour + 1) for " +
                                   std::to_string(numFaces) + " faces: cells without faces");

    // cell faces by counting sort, in face order: face id, or ~id where the cell is the face's
    // neighbour (the face then points into it). At most 2 * 2^31 entries: 32-bit offsets.
    const std::size_t nc = static_cast<std::size_t>(numCells);
    std::vector<std::uint32_t> cellStart(nc + 1, 0);
    std::int64_t faceSides = 0; // sum over cells of their faces' sizes, for the node count
    for (std::size_t f = 0; f < numFaces; ++f) {
        const std::int64_t size = faceStart[f + 1] - faceStart[f];
        ++cellStart[owner[f] + 1];
        faceSides += size;
        if (f < neighbour.size()) ++cellStart[neighbour[f] + 1], faceSides += size;
    }
    for (std::size_t c = 0; c < nc; ++c) cellStart[c + 1] += cellStart[c];
    std::vector<std::int32_t> cellFaceIds(cellStart[nc]);
    for (std::size_t f = 0; f < numFaces; ++f) { // cellStart[c] runs to the end of c's faces ...
        cellFaceIds[cellStart[owner[f]]++] = static_cast<std::int32_t>(f);
        if (f < neighbour.size()) cellFaceIds[cellStart[neighbour[f]]++] = ~static_cast<std::int32_t>(f);
    }
    for (std::size_t c = nc; c > 0; --c) cellStart[c] = cellStart[c - 1]; // ... and back to its start
    cellStart[0] = 0;
    const std::size_t numInternal = neighbour.size();
    release(owner);
    release(neighbour);

    // a closed cell of F faces and E = sides / 2 edges has E - F + 2 nodes (Euler)
    const std::int64_t nodes = faceSides / 2 - static_cast<std::int64_t>(cellFaceIds.size()) + 2 * numCells;
    m.cellType.reserve(nc);
    m.cellOffset.reserve(nc + 1);
    m.cellRegion.reserve(nc);
    m.cellPatch.reserve(nc);
    m.cellNodes.reserve(static_cast<std::size_t>(std::clamp<std::int64_t>(nodes, 4 * numCells, 8 * numCells)));
    CellFace cf[6];
    for (std::size_t c = 0; c < nc; ++c) {
        const int nf = static_cast<int>(cellStart[c + 1] - cellStart[c]);
        bool ok = nf <= 6;
        for (int i = 0; i < nf && ok; ++i) {
            const std::int32_t id = cellFaceIds[cellStart[c] + i];
            const std::size_t f = static_cast<std::size_t>(id >= 0 ? id : ~id);
            const std::int32_t* v = faceNodes.data() + faceStart[f];
            const std::int64_t k = faceStart[f + 1] - faceStart[f];
            ok = k <= 4;
            cf[i].n = static_cast<int>(k);
            for (std::int64_t j = 0; j < k && ok; ++j) cf[i].v[j] = id >= 0 ? v[j] : v[k - 1 - j];
        }
        CellType t;
        std::int32_t nodes8[8];
        if (!ok || !cellTypeOf(cf, nf, t) || !orderNodes(cf, nf, t, nodes8))
            throw InputError(path, "cell " + std::to_string(c) + " (" + std::to_string(nf) +
                                       " faces) is not a tetrahedron, pyramid, prism or hexahedron whose faces close it; "
                                       "eikomesh check reads those four kinds");
        m.addCell(t, nodes8, kCoreRegion);
    }
    release(cellFaceIds);
    release(cellStart);

    std::size_t numBoundary = 0;
    for (const Patch& P : patches) numBoundary += std::min(P.nFaces, numFaces);
    m.boundaryFaces.reserve(std::min(numBoundary, numFaces - numInternal));
    m.boundaryPatch.reserve(m.boundaryFaces.capacity());
    for (std::size_t q = 0; q < patches.size(); ++q) {
        const Patch& P = patches[q];
        if (P.startFace > numFaces || P.nFaces > numFaces - P.startFace || P.startFace < numInternal)
            throw InputError((dir / "boundary").string(), "patch '" + P.name + "' lies outside the boundary faces");
        m.patchNames.push_back(P.name);
        for (std::size_t f = P.startFace; f < P.startFace + P.nFaces; ++f) {
            const std::int64_t k = faceStart[f + 1] - faceStart[f];
            if (k > 4) throw InputError(path, "boundary face " + std::to_string(f) + " has " + std::to_string(k) + " points");
            Surface::Face F{-1, -1, -1, -1};
            for (std::int64_t j = 0; j < k; ++j) F[j] = faceNodes[faceStart[f] + j];
            m.boundaryFaces.push_back(F);
            m.boundaryPatch.push_back(static_cast<std::int32_t>(q));
        }
    }
    return m;
}

} // namespace eiko
