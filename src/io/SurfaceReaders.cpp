// eikomesh — streaming parsers for STL, OBJ, OFF and PLY surfaces. Hand-written rather than
// OpenMesh's readers because those drop non-manifold faces and groups (which the checks and the
// patch names need) and give no position on malformed input. Every read is bounds-checked: a
// malformed, truncated or hostile file yields InputError, never a crash or a huge allocation.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/SurfaceReaders.h"

#include "surface/Polygon.h"
#include "surface/SurfaceCheck.h" // printableUtf8

#include "common/Error.h"
#include "common/Log.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <string_view>
#include <vector>

namespace eiko::detail {
namespace {

constexpr std::size_t kMaxReserve = std::size_t(1) << 22; // never trust a header count for reserve()
constexpr std::size_t kMaxPolygon = 1 << 16;              // vertices of one polygon

std::string quoteToken(std::string_view s)
{
    std::string out = "'";
    for (char c : s.substr(0, 40)) out += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) ? '?' : c;
    if (s.size() > 40) out += "...";
    return out + "'";
}

std::ifstream openOrThrow(const std::string& path, bool binary)
{
    std::ifstream in(path, binary ? std::ios::in | std::ios::binary : std::ios::in);
    if (!in) throw InputError(path, "cannot open the file for reading");
    return in;
}

/// Reads lines and hands out whitespace-separated tokens, remembering the line number.
class LineScanner {
public:
    LineScanner(std::istream& in, const std::string& path) : in_(in), path_(path) {}

    /// Next line (without the end-of-line); false at end of file.
    bool nextLine()
    {
        if (!std::getline(in_, line_)) return false;
        ++lineNo_;
        pos_ = 0;
        return true;
    }
    /// Next token on the current line; empty when the line is exhausted.
    std::string_view token()
    {
        const std::size_t n = line_.size();
        while (pos_ < n && isSpace(line_[pos_])) ++pos_;
        const std::size_t b = pos_;
        while (pos_ < n && !isSpace(line_[pos_])) ++pos_;
        return std::string_view(line_).substr(b, pos_ - b);
    }
    /// Next token, reading further lines as needed; empty at end of file.
    std::string_view anyToken()
    {
        for (;;) {
            std::string_view t = token();
            if (!t.empty()) return t;
            if (!nextLine()) return {};
        }
    }
    /// The rest of the current line, trimmed.
    std::string rest()
    {
        std::size_t b = pos_, e = line_.size();
        while (b < e && isSpace(line_[b])) ++b;
        while (e > b && isSpace(line_[e - 1])) --e;
        pos_ = line_.size();
        return line_.substr(b, e - b);
    }
    const std::string& line() const { return line_; }
    std::size_t lineNo() const { return lineNo_; }

    [[noreturn]] void fail(const std::string& problem) const
    {
        throw InputError(path_, "line " + std::to_string(lineNo_) + ": " + problem);
    }
    double number(std::string_view t, const char* what) const
    {
        if (t.empty()) fail(std::string("expected ") + what + ", found end of line");
        if (t.front() == '+') t.remove_prefix(1);
        double v = 0;
        auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || ptr != t.data() + t.size()) fail(std::string("expected ") + what + ", found " + quoteToken(t));
        if (!std::isfinite(v)) fail(std::string("non-finite ") + what + " " + quoteToken(t));
        return v;
    }
    long long integer(std::string_view t, const char* what) const
    {
        if (t.empty()) fail(std::string("expected ") + what + ", found end of line");
        if (t.front() == '+') t.remove_prefix(1);
        long long v = 0;
        auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || ptr != t.data() + t.size()) fail(std::string("expected ") + what + ", found " + quoteToken(t));
        return v;
    }
    Vec3 point(const char* what)
    {
        const double x = number(token(), what);
        const double y = number(token(), what);
        const double z = number(token(), what);
        return {x, y, z};
    }

private:
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
    std::istream& in_;
    const std::string& path_;
    std::string line_;
    std::size_t pos_ = 0;
    std::size_t lineNo_ = 0;
};

/// Appends polygon `poly` (point indices, all read already) as a triangle, a convex quad, or the
/// triangles of its ear clipping (surface/Polygon.h).
void addPolygon(Surface& s, const std::vector<std::int32_t>& poly, std::int32_t patch)
{
    if (poly.size() == 3) {
        s.faces.push_back({poly[0], poly[1], poly[2], -1});
    } else {
        appendPolygonFaces(s.points, poly, s.faces);
    }
    s.facePatch.resize(s.faces.size(), patch);
}

/// Patch index for `name`, created on first use.
std::int32_t patchFor(Surface& s, const std::string& rawName)
{
    const std::string name = printableUtf8(rawName); // names from files end up in JSON and terminals
    const int i = s.patchIndex(name);
    if (i >= 0) return i;
    s.patchNames.push_back(name);
    return static_cast<std::int32_t>(s.patchNames.size() - 1);
}

/// Drops patches without faces and renumbers facePatch.
void compactPatches(Surface& s)
{
    std::vector<std::int32_t> used(s.patchNames.size(), 0);
    for (std::int32_t p : s.facePatch) used[p] = 1;
    std::vector<std::int32_t> map(s.patchNames.size(), -1);
    std::vector<std::string> names;
    for (std::size_t p = 0; p < used.size(); ++p)
        if (used[p]) {
            map[p] = static_cast<std::int32_t>(names.size());
            names.push_back(s.patchNames[p]);
        }
    for (std::int32_t& p : s.facePatch) p = map[p];
    s.patchNames = std::move(names);
}

void requireFaces(const Surface& s, const std::string& path)
{
    if (s.faces.empty()) throw InputError(path, "empty: the file contains no faces");
}

// ------------------------------------------------------------------------------------------- STL

Surface readStlBinary(std::istream& in, const std::string& path, std::uint64_t count)
{
    if (count > static_cast<std::uint64_t>(INT32_MAX / 3))
        throw InputError(path, "binary STL with " + std::to_string(count) + " triangles: too large for 32-bit point ids");
    Surface s;
    s.patchNames = {kDefaultPatch};
    const std::size_t n = static_cast<std::size_t>(count);
    // Exact reserves: readStl has checked that the file holds all n records, so the count is
    // trustworthy here, and growth by doubling would hold up to 1.5x the arrays (2.3 GB more at 10 M).
    s.points.reserve(3 * n);
    s.faces.reserve(n);
    s.facePatch.reserve(n);
    // One pass in chunks: the file is never held in memory as a whole.
    constexpr std::size_t kChunk = 8192;
    std::vector<char> buf(50 * kChunk);
    std::size_t done = 0;
    while (done < n) {
        const std::size_t m = std::min(kChunk, n - done);
        in.read(buf.data(), static_cast<std::streamsize>(50 * m));
        if (static_cast<std::size_t>(in.gcount()) != 50 * m)
            throw InputError(path, "truncated binary STL: triangle " + std::to_string(done + in.gcount() / 50) +
                                       " of " + std::to_string(n) + " is missing");
        for (std::size_t t = 0; t < m; ++t) {
            const char* rec = buf.data() + 50 * t + 12; // skip the normal
            std::array<std::int32_t, 4> f{-1, -1, -1, -1};
            for (int v = 0; v < 3; ++v) {
                float xyz[3];
                std::memcpy(xyz, rec + 12 * v, 12);
                if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
                    throw InputError(path, "triangle " + std::to_string(done + t) + " has a non-finite coordinate");
                f[v] = static_cast<std::int32_t>(s.points.size());
                s.points.emplace_back(xyz[0], xyz[1], xyz[2]);
            }
            s.faces.push_back(f);
            s.facePatch.push_back(0);
        }
        done += m;
    }
    return s;
}

/// Case-insensitive keyword match (some exporters write FACET NORMAL ...).
bool keyword(std::string_view t, std::string_view word)
{
    if (t.size() != word.size()) return false;
    for (std::size_t i = 0; i < t.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(t[i])) != word[i]) return false;
    return true;
}

Surface readStlAscii(std::istream& in, const std::string& path)
{
    Surface s;
    LineScanner sc(in, path);
    int unnamed = 0;
    std::vector<std::int32_t> poly;
    auto expect = [&](std::string_view word) {
        const std::string_view t = sc.anyToken();
        if (t.empty()) sc.fail("truncated: expected '" + std::string(word) + "', found end of file");
        if (!keyword(t, word)) sc.fail("expected '" + std::string(word) + "', found " + quoteToken(t));
    };
    for (;;) {
        std::string_view t = sc.anyToken();
        if (t.empty()) break;
        if (!keyword(t, "solid")) sc.fail("expected 'solid', found " + quoteToken(t));
        std::string name = sc.rest();
        if (name.empty()) name = "patch_" + std::to_string(++unnamed);
        const std::int32_t patch = patchFor(s, name);
        for (;;) {
            t = sc.anyToken();
            if (t.empty()) sc.fail("truncated: file ends inside solid '" + name + "' (missing 'endsolid')");
            if (keyword(t, "endsolid")) {
                sc.rest();
                break;
            }
            if (!keyword(t, "facet")) sc.fail("expected 'facet' or 'endsolid', found " + quoteToken(t));
            expect("normal");
            sc.point("normal component");
            expect("outer");
            expect("loop");
            poly.clear();
            for (;;) {
                t = sc.anyToken();
                if (t.empty()) sc.fail("truncated: file ends inside a facet");
                if (keyword(t, "endloop")) break;
                if (!keyword(t, "vertex")) sc.fail("expected 'vertex' or 'endloop', found " + quoteToken(t));
                if (poly.size() >= kMaxPolygon) sc.fail("facet with too many vertices");
                poly.push_back(static_cast<std::int32_t>(s.points.size()));
                s.points.push_back(sc.point("vertex coordinate"));
            }
            if (poly.size() < 3) sc.fail("facet with " + std::to_string(poly.size()) + " vertices");
            expect("endfacet");
            addPolygon(s, poly, patch);
        }
    }
    if (s.patchNames.size() == 1 && unnamed == 1) s.patchNames[0] = kDefaultPatch;
    compactPatches(s);
    return s;
}

// ------------------------------------------------------------------------------------------- OBJ

/// Resolves an OBJ index ("7", "-1", "7/2/3") against the number of points read so far.
std::int32_t objIndex(std::string_view t, std::size_t nPoints, const LineScanner& sc)
{
    const std::size_t slash = t.find('/');
    const long long i = sc.integer(t.substr(0, slash), "vertex index");
    long long r = i > 0 ? i - 1 : static_cast<long long>(nPoints) + i;
    if (i == 0 || r < 0 || r >= static_cast<long long>(nPoints))
        sc.fail("vertex index " + std::to_string(i) + " out of range (" + std::to_string(nPoints) + " vertices so far)");
    return static_cast<std::int32_t>(r);
}

} // namespace

Surface readStl(const std::string& path)
{
    std::ifstream in = openOrThrow(path, true);
    in.seekg(0, std::ios::end);
    const std::uint64_t size = static_cast<std::uint64_t>(std::max<std::streamoff>(0, in.tellg()));
    in.seekg(0);
    if (size == 0) throw InputError(path, "empty file");
    char head[84] = {};
    in.read(head, 84);
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    std::size_t k = 0;
    while (k < got && std::strchr(" \t\r\n", head[k]) && head[k]) ++k;
    const bool saysSolid = got >= k + 5 && keyword(std::string_view(head + k, 5), "solid");
    std::uint32_t count = 0;
    if (got == 84) std::memcpy(&count, head + 80, 4);
    const std::uint64_t expected = 84 + 50 * static_cast<std::uint64_t>(count);
    Surface s;
    if (got == 84 && size == expected) { // binary, even when the header starts with "solid"
        s = readStlBinary(in, path, count);
    } else if (saysSolid) {
        in.clear();
        in.seekg(0);
        s = readStlAscii(in, path);
    } else if (got < 84) {
        throw InputError(path, "not an STL file: too short for a binary STL and no 'solid' keyword");
    } else if (size < expected) {
        throw InputError(path, "truncated binary STL: the header announces " + std::to_string(count) + " triangles (" +
                                   std::to_string(expected) + " bytes) but the file has " + std::to_string(size) + " bytes");
    } else {
        logWarning(path + ": " + std::to_string(size - expected) + " bytes after the last binary STL triangle ignored");
        s = readStlBinary(in, path, count);
    }
    requireFaces(s, path);
    return s;
}

Surface readObj(const std::string& path)
{
    std::ifstream in = openOrThrow(path, false);
    LineScanner sc(in, path);
    Surface s;
    std::int32_t patch = -1;
    std::vector<std::int32_t> poly;
    while (sc.nextLine()) {
        const std::string_view key = sc.token();
        if (key.empty() || key.front() == '#') continue;
        if (key == "v") {
            s.points.push_back(sc.point("vertex coordinate"));
        } else if (key == "f") {
            poly.clear();
            for (std::string_view t = sc.token(); !t.empty(); t = sc.token()) {
                if (poly.size() >= kMaxPolygon) sc.fail("face with too many vertices");
                poly.push_back(objIndex(t, s.points.size(), sc));
            }
            if (poly.size() < 3) sc.fail("face with " + std::to_string(poly.size()) + " vertices");
            if (patch < 0) patch = patchFor(s, kDefaultPatch);
            addPolygon(s, poly, patch);
        } else if (key == "g" || key == "o") {
            std::string name = sc.rest();
            if (name.empty() || name == "default") name = kDefaultPatch;
            patch = patchFor(s, name);
        }
        // vt, vn, usemtl, mtllib, s, l, p, ...: not geometry of the surface.
    }
    if (in.bad()) throw InputError(path, "read error");
    requireFaces(s, path);
    compactPatches(s);
    return s;
}

Surface readOff(const std::string& path)
{
    std::ifstream in = openOrThrow(path, false);
    LineScanner sc(in, path);
    // Next significant line: comments (#...) and blank lines skipped.
    auto significant = [&](const char* what) {
        for (;;) {
            if (!sc.nextLine()) sc.fail(std::string("truncated: expected ") + what + ", found end of file");
            const std::string_view t = sc.token();
            if (t.empty() || t.front() == '#') continue;
            return t;
        }
    };
    std::string_view t = significant("the OFF header");
    const bool isOff = t.size() >= 3 && t.substr(t.size() - 3) == "OFF" && t.size() <= 6 &&
                       t.find_first_not_of("CNST") == t.size() - 3;
    if (!isOff) sc.fail("not an OFF file: expected 'OFF', found " + quoteToken(t));
    const bool texture = t.find("ST") != std::string_view::npos;
    (void)texture; // extra per-vertex values after x y z are ignored
    std::string_view c = sc.token();
    if (c == "BINARY") sc.fail("binary OFF is not supported");
    if (c.empty()) c = significant("vertex and face counts");
    const long long nv = sc.integer(c, "vertex count");
    const long long nf = sc.integer(sc.token(), "face count");
    if (nv < 0 || nf < 0 || nv > INT32_MAX || nf > INT32_MAX) sc.fail("invalid vertex/face counts");
    Surface s;
    s.patchNames = {kDefaultPatch};
    s.points.reserve(std::min<std::size_t>(nv, kMaxReserve));
    s.faces.reserve(std::min<std::size_t>(nf, kMaxReserve));
    for (long long i = 0; i < nv; ++i) {
        const std::string_view x = significant("a vertex line");
        const double px = sc.number(x, "vertex coordinate");
        const double py = sc.number(sc.token(), "vertex coordinate");
        const double pz = sc.number(sc.token(), "vertex coordinate");
        s.points.emplace_back(px, py, pz);
    }
    std::vector<std::int32_t> poly;
    for (long long i = 0; i < nf; ++i) {
        const long long n = sc.integer(significant("a face line"), "face vertex count");
        if (n < 3 || n > static_cast<long long>(kMaxPolygon)) sc.fail("face with " + std::to_string(n) + " vertices");
        poly.clear();
        for (long long k = 0; k < n; ++k) {
            const long long v = sc.integer(sc.token(), "vertex index");
            if (v < 0 || v >= nv) sc.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(nv) + " vertices)");
            poly.push_back(static_cast<std::int32_t>(v));
        }
        addPolygon(s, poly, 0);
    }
    requireFaces(s, path);
    return s;
}

// ------------------------------------------------------------------------------------------- PLY

namespace {

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool plyType(std::string_view t, PlyType& out)
{
    static const std::map<std::string_view, PlyType> types = {
        {"char", PlyType::Int8},     {"int8", PlyType::Int8},     {"uchar", PlyType::UInt8},
        {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},   {"int16", PlyType::Int16},
        {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16}, {"int", PlyType::Int32},
        {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},   {"uint32", PlyType::UInt32},
        {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
        {"float64", PlyType::Float64}};
    auto it = types.find(t);
    if (it == types.end()) return false;
    out = it->second;
    return true;
}

int plySize(PlyType t)
{
    switch (t) {
    case PlyType::Int8: case PlyType::UInt8: return 1;
    case PlyType::Int16: case PlyType::UInt16: return 2;
    case PlyType::Int32: case PlyType::UInt32: case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
    }
    return 0;
}

struct PlyProperty {
    std::string name;
    bool list = false;
    PlyType countType = PlyType::UInt8, type = PlyType::Float32;
};

struct PlyElement {
    std::string name;
    std::uint64_t count = 0;
    std::vector<PlyProperty> props;
};

/// Reads PLY values one at a time from an ascii token stream or a binary byte stream.
class PlyValues {
public:
    PlyValues(std::istream& in, LineScanner& sc, const std::string& path, int format)
        : in_(in), sc_(sc), path_(path), format_(format) {}

    double next(PlyType t)
    {
        if (format_ == 0) {
            const std::string_view tok = sc_.anyToken();
            if (tok.empty()) throw InputError(path_, "truncated PLY: data ends early");
            return sc_.number(tok, "PLY value");
        }
        unsigned char b[8];
        const int n = plySize(t);
        in_.read(reinterpret_cast<char*>(b), n);
        if (in_.gcount() != n) throw InputError(path_, "truncated PLY: binary data ends early");
        const bool hostLittle = [] { const std::uint16_t x = 1; unsigned char c; std::memcpy(&c, &x, 1); return c == 1; }();
        if ((format_ == 1) != hostLittle) std::reverse(b, b + n);
        switch (t) {
        case PlyType::Int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
        case PlyType::UInt8: return b[0];
        case PlyType::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
        case PlyType::UInt16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
        case PlyType::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
        case PlyType::UInt32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
        case PlyType::Float32: { float v; std::memcpy(&v, b, 4); return v; }
        case PlyType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
        }
        return 0;
    }

private:
    std::istream& in_;
    LineScanner& sc_;
    const std::string& path_;
    int format_; // 0 ascii, 1 little endian, 2 big endian
};

} // namespace

Surface readPly(const std::string& path)
{
    std::ifstream in = openOrThrow(path, true);
    LineScanner sc(in, path);
    if (!sc.nextLine() || sc.token() != "ply") sc.fail("not a PLY file: first line must be 'ply'");
    int format = -1;
    std::vector<PlyElement> elements;
    bool ended = false;
    while (sc.nextLine()) {
        const std::string_view key = sc.token();
        if (key.empty() || key == "comment" || key == "obj_info") continue;
        if (key == "end_header") {
            ended = true;
            break;
        }
        if (key == "format") {
            const std::string_view f = sc.token();
            if (f == "ascii") format = 0;
            else if (f == "binary_little_endian") format = 1;
            else if (f == "binary_big_endian") format = 2;
            else sc.fail("unknown PLY format " + quoteToken(f));
        } else if (key == "element") {
            PlyElement e;
            e.name = std::string(sc.token());
            const long long n = sc.integer(sc.token(), "element count");
            if (n < 0 || n > INT32_MAX) sc.fail("invalid element count");
            e.count = static_cast<std::uint64_t>(n);
            elements.push_back(e);
        } else if (key == "property") {
            if (elements.empty()) sc.fail("'property' before any 'element'");
            PlyProperty p;
            std::string_view t = sc.token();
            if (t == "list") {
                p.list = true;
                if (!plyType(sc.token(), p.countType)) sc.fail("unknown PLY list count type");
                t = sc.token();
            }
            if (!plyType(t, p.type)) sc.fail("unknown PLY property type " + quoteToken(t));
            p.name = std::string(sc.token());
            elements.back().props.push_back(p);
        } else {
            sc.fail("unknown PLY header line " + quoteToken(sc.line()));
        }
    }
    if (!ended) sc.fail("truncated PLY header: no 'end_header'");
    if (format < 0) sc.fail("PLY header without 'format'");

    Surface s;
    s.patchNames = {kDefaultPatch};
    PlyValues values(in, sc, path, format);
    std::vector<std::int32_t> poly;
    bool haveVertices = false;
    for (const PlyElement& e : elements) {
        const bool isVertex = e.name == "vertex", isFace = e.name == "face";
        int ix = -1, iy = -1, iz = -1, iList = -1;
        for (std::size_t k = 0; k < e.props.size(); ++k) {
            const std::string& n = e.props[k].name;
            if (!e.props[k].list && n == "x") ix = static_cast<int>(k);
            if (!e.props[k].list && n == "y") iy = static_cast<int>(k);
            if (!e.props[k].list && n == "z") iz = static_cast<int>(k);
            if (e.props[k].list && (n == "vertex_indices" || n == "vertex_index") && iList < 0) iList = static_cast<int>(k);
        }
        if (isVertex && (ix < 0 || iy < 0 || iz < 0)) throw InputError(path, "PLY 'vertex' element without x, y, z");
        if (isFace && iList < 0) throw InputError(path, "PLY 'face' element without a vertex_indices list");
        if (isVertex) {
            haveVertices = true;
            s.points.reserve(std::min<std::size_t>(e.count, kMaxReserve));
        }
        for (std::uint64_t r = 0; r < e.count; ++r) {
            Vec3 p = Vec3::Zero();
            for (std::size_t k = 0; k < e.props.size(); ++k) {
                const PlyProperty& pr = e.props[k];
                if (!pr.list) {
                    const double v = values.next(pr.type);
                    if (isVertex && (static_cast<int>(k) == ix || static_cast<int>(k) == iy || static_cast<int>(k) == iz)) {
                        if (!std::isfinite(v)) throw InputError(path, "vertex " + std::to_string(r) + " has a non-finite coordinate");
                        p[static_cast<int>(k) == ix ? 0 : static_cast<int>(k) == iy ? 1 : 2] = v;
                    }
                    continue;
                }
                const double cnt = values.next(pr.countType);
                if (!(cnt >= 0) || cnt > static_cast<double>(kMaxPolygon) || cnt != std::floor(cnt))
                    throw InputError(path, e.name + " " + std::to_string(r) + ": invalid list length");
                const bool wanted = isFace && static_cast<int>(k) == iList;
                if (wanted) poly.clear();
                for (int i = 0; i < static_cast<int>(cnt); ++i) {
                    const double v = values.next(pr.type);
                    if (!wanted) continue;
                    if (!(v >= 0) || v != std::floor(v) || v >= static_cast<double>(INT32_MAX))
                        throw InputError(path, "face " + std::to_string(r) + ": invalid vertex index");
                    poly.push_back(static_cast<std::int32_t>(v));
                }
                if (wanted) {
                    if (poly.size() < 3) throw InputError(path, "face " + std::to_string(r) + " with " + std::to_string(poly.size()) + " vertices");
                    for (std::int32_t v : poly)
                        if (!haveVertices || static_cast<std::size_t>(v) >= s.points.size())
                            throw InputError(path, "face " + std::to_string(r) + ": vertex index " + std::to_string(v) + " out of range");
                    addPolygon(s, poly, 0);
                }
            }
            if (isVertex) s.points.push_back(p);
        }
    }
    requireFaces(s, path);
    return s;
}

} // namespace eiko::detail
