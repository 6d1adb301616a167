// eikomesh — volume mesh writers and readers: VTK XML UnstructuredGrid (raw appended binary or ascii),
// Gmsh MSH 4.1 and 2.2, SU2 native. Formats: VTK file formats (kitware.com, "VTK File Formats", XML UnstructuredGrid);
// Gmsh reference manual §10 "File formats" (MSH 4.1 and legacy 2.2); SU2 mesh file documentation
// (su2code.github.io, "Mesh File"). SU2 and VTK number wedge nodes with the base triangle's normal
// pointing away from the top; HybridMesh (and Gmsh) towards it, hence the wedge permutation.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/MeshIO.h"

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "common/Text.h"
#include "io/FileWindow.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <type_traits>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace fs = std::filesystem;

namespace eiko {

namespace {

// --- streaming helpers --------------------------------------------------------------------------

/// Appends numbers to a line buffer with std::to_chars (shortest round-trip form for doubles).
struct Line {
    char buf[512];
    char* p = buf;
    Line& num(double x)
    {
        p = std::to_chars(p, buf + sizeof buf, x).ptr;
        *p++ = ' ';
        return *this;
    }
    Line& num(long long x)
    {
        p = std::to_chars(p, buf + sizeof buf, x).ptr;
        *p++ = ' ';
        return *this;
    }
    Line& num(int x) { return num(static_cast<long long>(x)); }
    Line& str(const char* s)
    {
        const std::size_t n = std::strlen(s);
        std::memcpy(p, s, n);
        p += n;
        return *this;
    }
    void flush(std::ostream& o)
    {
        if (p > buf && p[-1] == ' ') --p;
        *p++ = '\n';
        o.write(buf, p - buf);
        p = buf;
    }
};

/// HybridMesh -> VTK/SU2 local node order (an involution: the same map goes back).
const int* toVtkOrder(CellType t)
{
    static const int wedge[6] = {0, 2, 1, 3, 5, 4};
    static const int identity[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    return t == CellType::Wedge ? wedge : identity;
}

int vtkType(CellType t)
{
    switch (t) {
    case CellType::Tet: return 10;
    case CellType::Pyramid: return 14;
    case CellType::Wedge: return 13;
    case CellType::Hex: return 12;
    }
    return 0;
}
bool fromVtkType(int code, CellType& t)
{
    switch (code) {
    case 10: t = CellType::Tet; return true;
    case 14: t = CellType::Pyramid; return true;
    case 13: t = CellType::Wedge; return true;
    case 12: t = CellType::Hex; return true;
    }
    return false;
}
int gmshType(CellType t)
{
    switch (t) {
    case CellType::Tet: return 4;
    case CellType::Pyramid: return 7;
    case CellType::Wedge: return 6;
    case CellType::Hex: return 5;
    }
    return 0;
}

std::string regionName(Region r) { return r == kCoreRegion ? "core" : "layer" + std::to_string(r); }
bool parseRegionName(const std::string& s, Region& r)
{
    if (s == "core") return r = kCoreRegion, true;
    if (s.rfind("layer", 0) == 0 && s.size() > 5) {
        try {
            r = static_cast<Region>(std::stoi(s.substr(5)));
            return true;
        } catch (...) {
        }
    }
    return false;
}

std::vector<Region> regionsOf(const HybridMesh& m)
{
    // A table of the 2^16 tags, not a sorted copy of every cell's (issue #7: 100 M cells)
    constexpr int kLow = std::numeric_limits<Region>::min();
    std::vector<char> seen(std::size_t(1) << (8 * sizeof(Region)), 0);
    for (const Region c : m.cellRegion) seen[static_cast<std::size_t>(c - kLow)] = 1;
    std::vector<Region> r;
    for (std::size_t i = 0; i < seen.size(); ++i)
        if (seen[i]) r.push_back(static_cast<Region>(static_cast<int>(i) + kLow));
    if (r.empty()) r.push_back(kCoreRegion);
    return r;
}

Region regionOfCell(const HybridMesh& m, std::size_t c) { return c < m.cellRegion.size() ? m.cellRegion[c] : kCoreRegion; }

std::string gmshName(const std::string& s)
{
    std::string o;
    for (char c : s) o += (c == '"' ? '_' : c);
    return o;
}

// --- VTU ----------------------------------------------------------------------------------------
//
// One description of the document (vtuDocument) drives three sinks: ascii (numbers inline), and for
// the default binary encoding a header pass (tags with each array's offset into the appended block)
// and a data pass (VTK's raw appended layout: per array a UInt64 byte count, then little-endian values).
// Offsets are known before any data is written, so the file streams out in one pass over the mesh:
// nothing of the size of the file is built in memory (issue #7).

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the raw VTU writer copies values as little-endian bytes");

template <class T> const char* vtkTypeName()
{
    if (std::is_same_v<T, double>) return "Float64";
    if (std::is_same_v<T, std::int64_t>) return "Int64";
    if (std::is_same_v<T, std::int32_t>) return "Int32";
    return "UInt8";
}

/// The document's arrays in order; `gen(put)` calls put(value) for each value of an array.
template <class Sink>
void vtuDocument(const HybridMesh& m, const std::vector<std::pair<std::string, std::vector<double>>>& cellData, Sink& s)
{
    std::string names;
    for (const auto& n : m.patchNames) names += n + "\n";
    const std::size_t nc = m.numCells();
    s.text("<UnstructuredGrid>\n<FieldData>\n");
    s.template array<std::uint8_t>("PatchNames", 1, names.size(), 32, [&](auto&& put) {
        for (char c : names) put(static_cast<std::uint8_t>(c));
    });
    s.template array<std::int32_t>("BoundaryFaces", 4, m.boundaryFaces.size(), 4, [&](auto&& put) {
        for (const auto& f : m.boundaryFaces)
            for (int k = 0; k < 4; ++k) put(static_cast<std::int32_t>(f[k]));
    });
    s.template array<std::int32_t>("BoundaryPatch", 1, m.boundaryPatch.size(), 16, [&](auto&& put) {
        for (auto p : m.boundaryPatch) put(static_cast<std::int32_t>(p));
    });
    s.text("</FieldData>\n<Piece NumberOfPoints=\"" + std::to_string(m.numPoints()) + "\" NumberOfCells=\"" +
           std::to_string(nc) + "\">\n<Points>\n");
    s.template array<double>("Points", 3, m.numPoints(), 3, [&](auto&& put) {
        for (const auto& p : m.points) put(p.x()), put(p.y()), put(p.z());
    });
    s.text("</Points>\n<Cells>\n");
    // Node indices are int32 in HybridMesh; offsets too while they fit (VTK widens either on reading).
    s.template array<std::int32_t>("connectivity", 1, m.cellNodes.size(), 8, [&](auto&& put) {
        for (std::size_t c = 0; c < nc; ++c) {
            const int* ord = toVtkOrder(m.cellType[c]);
            for (int k = 0; k < cellNodeCount(m.cellType[c]); ++k) put(static_cast<std::int32_t>(m.cell(c)[ord[k]]));
        }
    });
    auto offsetsAs = [&](auto zero) {
        using T = decltype(zero);
        s.template array<T>("offsets", 1, nc, 16, [&](auto&& put) {
            for (std::size_t c = 0; c < nc; ++c) put(static_cast<T>(m.cellOffset[c + 1]));
        });
    };
    if (m.cellNodes.size() <= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) offsetsAs(std::int32_t{});
    else offsetsAs(std::int64_t{});
    s.template array<std::uint8_t>("types", 1, nc, 32, [&](auto&& put) {
        for (std::size_t c = 0; c < nc; ++c) put(static_cast<std::uint8_t>(vtkType(m.cellType[c])));
    });
    s.text("</Cells>\n<CellData Scalars=\"region\">\n");
    s.template array<std::int32_t>("region", 1, nc, 32, [&](auto&& put) {
        for (std::size_t c = 0; c < nc; ++c) put(static_cast<std::int32_t>(regionOfCell(m, c)));
    });
    s.template array<std::int32_t>("patch", 1, nc, 32, [&](auto&& put) {
        for (std::size_t c = 0; c < nc; ++c) put(static_cast<std::int32_t>(c < m.cellPatch.size() ? m.cellPatch[c] : -1));
    });
    for (const auto& field : cellData) { // (no structured binding: clang 14 cannot capture one)
        const std::vector<double>& values = field.second;
        s.template array<double>(field.first, 1, values.size(), 8, [&](auto&& put) {
            for (double v : values) put(v);
        });
    }
    s.text("</CellData>\n</Piece>\n</UnstructuredGrid>\n");
}

std::string dataArrayTag(const char* type, const std::string& name, int components, std::size_t tuples, const std::string& format)
{
    std::string t = std::string("<DataArray type=\"") + type + "\" Name=\"" + name + "\"";
    if (components > 1) t += " NumberOfComponents=\"" + std::to_string(components) + "\"";
    return t + " NumberOfTuples=\"" + std::to_string(tuples) + "\" format=\"" + format + "\"";
}

struct VtuAsciiSink {
    std::ostream& o;
    Line L;
    void text(const std::string& t) { o << t; }
    template <class T, class Gen> void array(const std::string& name, int comps, std::size_t tuples, int perLine, Gen&& gen)
    {
        o << dataArrayTag(vtkTypeName<T>(), name, comps, tuples, "ascii") << ">\n";
        int k = 0;
        gen([&](T v) {
            if constexpr (std::is_floating_point_v<T>) L.num(static_cast<double>(v));
            else L.num(static_cast<long long>(v));
            if (++k == perLine) L.flush(o), k = 0;
        });
        if (k) L.flush(o);
        o << "</DataArray>\n";
    }
};

/// Tags with offsets into the appended block (byte counts known from the array sizes).
struct VtuRawHeaderSink {
    std::ostream& o;
    std::uint64_t offset = 0;
    void text(const std::string& t) { o << t; }
    template <class T, class Gen> void array(const std::string& name, int comps, std::size_t tuples, int, Gen&&)
    {
        o << dataArrayTag(vtkTypeName<T>(), name, comps, tuples, "appended") << " offset=\"" << offset << "\"/>\n";
        offset += sizeof(std::uint64_t) + sizeof(T) * comps * tuples;
    }
};

/// The appended block through a 1 MiB buffer.
struct VtuRawDataSink {
    std::ostream& o;
    std::vector<char> buf = std::vector<char>(std::size_t(1) << 20);
    std::size_t n = 0;
    void text(const std::string&) {}
    template <class T> void put(T v)
    {
        if (n + sizeof(T) > buf.size()) flush();
        std::memcpy(buf.data() + n, &v, sizeof(T));
        n += sizeof(T);
    }
    void flush()
    {
        o.write(buf.data(), static_cast<std::streamsize>(n));
        n = 0;
    }
    template <class T, class Gen> void array(const std::string& name, int comps, std::size_t tuples, int, Gen&& gen)
    {
        const std::uint64_t bytes = sizeof(T) * comps * tuples;
        put(bytes);
        std::uint64_t wrote = 0;
        gen([&](T v) { put(v), wrote += sizeof(T); });
        if (wrote != bytes) throw std::logic_error("writeVtu: array '" + name + "' wrote a different size than declared");
    }
};

void writeVtu(const HybridMesh& m, std::ostream& o, const std::vector<std::pair<std::string, std::vector<double>>>& cellData,
              bool binary)
{
    o << "<?xml version=\"1.0\"?>\n"
         "<!-- eikomesh hybrid mesh; FieldData carries the boundary patches -->\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
    if (!binary) {
        VtuAsciiSink s{o, {}};
        vtuDocument(m, cellData, s);
    } else {
        VtuRawHeaderSink h{o};
        vtuDocument(m, cellData, h);
        o << "<AppendedData encoding=\"raw\">\n_";
        VtuRawDataSink d{o};
        vtuDocument(m, cellData, d);
        d.flush();
        o << "\n</AppendedData>\n";
    }
    o << "</VTKFile>\n";
}

/// The VTU reader's scanner over a FileWindow: tags, their text, ascii numbers and raw bytes.
class ChunkReader {
public:
    explicit ChunkReader(const std::string& path) : w_(path) {}
    /// Skips to just after the next '<'; false at the end of the file.
    bool nextTag()
    {
        for (;;) {
            if (!w_.avail(1)) return false;
            const void* hit = std::memchr(w_.cur(), '<', w_.left());
            if (hit) {
                w_.consume(static_cast<std::size_t>(static_cast<const char*>(hit) - w_.cur()) + 1);
                return true;
            }
            w_.consume(w_.left());
        }
    }
    /// The text up to the next '>' (consumed), at most `max` bytes.
    std::string tagText(std::size_t max = 1 << 16)
    {
        std::string t;
        for (;;) {
            if (!w_.avail(1)) throw InputError(w_.path(), "truncated: a tag is not closed");
            const char* b = w_.cur();
            const void* hit = std::memchr(b, '>', w_.left());
            const std::size_t n = hit ? static_cast<std::size_t>(static_cast<const char*>(hit) - b) : w_.left();
            t.append(b, n);
            w_.consume(n + (hit ? 1 : 0));
            if (t.size() > max) throw InputError(w_.path(), "a tag longer than " + std::to_string(max) + " bytes");
            if (hit) return t;
        }
    }
    /// The next number of a DataArray's text; false when the text ends (at the '<' of its end tag).
    bool number(double& x, const std::string& array)
    {
        if (!skipSpace()) throw InputError(w_.path(), "truncated in DataArray '" + array + "'");
        if (*w_.cur() == '<') return false;
        const std::size_t n = w_.avail(64); // a number's text is shorter
        const char* b = w_.cur();
        const auto r = std::from_chars(b, b + std::min<std::size_t>(n, 64), x);
        if (r.ec != std::errc() || (r.ptr < b + n && !std::isspace(static_cast<unsigned char>(*r.ptr)) && *r.ptr != '<'))
            throw InputError(w_.path(), "bad number in DataArray '" + array + "'");
        w_.consume(static_cast<std::size_t>(r.ptr - b));
        return true;
    }
    /// Copies the next n bytes (n <= 64); false when the file ends first.
    bool bytes(void* out, std::size_t n)
    {
        if (w_.avail(n) < n) return false;
        std::memcpy(out, w_.cur(), n);
        w_.consume(n);
        return true;
    }
    /// Skips n bytes; false when the file ends first.
    bool skipBytes(std::uint64_t n)
    {
        while (n > 0) {
            const std::size_t have = w_.avail(1);
            if (have == 0) return false;
            const std::size_t k = static_cast<std::size_t>(std::min<std::uint64_t>(n, have));
            w_.consume(k), n -= k;
        }
        return true;
    }
    /// Skips whitespace; the next character, or '\0' at the end of the file.
    char peekNonSpace() { return skipSpace() ? *w_.cur() : '\0'; }
    void advance() { w_.consume(1); }
    std::uintmax_t fileSize() const { return w_.fileSize(); }

private:
    /// Skips whitespace; false at the end of the file.
    bool skipSpace()
    {
        for (;;) {
            if (!w_.avail(1)) return false;
            const char *p = w_.cur(), *e = p + w_.left();
            while (p < e && std::isspace(static_cast<unsigned char>(*p))) ++p;
            w_.consume(static_cast<std::size_t>(p - w_.cur()));
            if (p < e) return true;
        }
    }
    FileWindow w_;
};

/// The value of attribute `name` in a tag's text, empty when absent.
std::string tagAttr(const std::string& tag, const std::string& name)
{
    const std::string key = " " + name + "=\"";
    const std::size_t a = tag.find(key);
    if (a == std::string::npos) return {};
    const std::size_t b = tag.find('"', a + key.size());
    return b == std::string::npos ? std::string() : tag.substr(a + key.size(), b - a - key.size());
}

/// A DataArray's scalar type: byte size and kind ('i' signed, 'u' unsigned, 'f' floating).
struct VtkScalar {
    int size = 0;
    char kind = 0;
};
bool vtkScalarOf(const std::string& type, VtkScalar& s)
{
    static const std::map<std::string, VtkScalar> kTypes = {
        {"Int8", {1, 'i'}},  {"UInt8", {1, 'u'}},  {"Int16", {2, 'i'}},   {"UInt16", {2, 'u'}},
        {"Int32", {4, 'i'}}, {"UInt32", {4, 'u'}}, {"Int64", {8, 'i'}},   {"UInt64", {8, 'u'}},
        {"Float32", {4, 'f'}}, {"Float64", {8, 'f'}}, {"Char", {1, 'i'}}, {"UChar", {1, 'u'}}};
    const auto it = kTypes.find(type);
    if (it == kTypes.end()) return false;
    s = it->second;
    return true;
}
/// A little-endian value of type s as a double (indices are checked against int32 ranges afterwards).
double decodeLittleEndian(const unsigned char* b, VtkScalar s)
{
    auto get = [&](auto v) {
        std::memcpy(&v, b, sizeof v);
        return static_cast<double>(v);
    };
    switch (s.kind == 'f' ? s.size * 10 : s.kind == 'i' ? s.size : -s.size) {
    case 1: return get(std::int8_t{});
    case -1: return get(std::uint8_t{});
    case 2: return get(std::int16_t{});
    case -2: return get(std::uint16_t{});
    case 4: return get(std::int32_t{});
    case -4: return get(std::uint32_t{});
    case 8: return get(std::int64_t{});
    case -8: return get(std::uint64_t{});
    case 40: return get(float{});
    default: return get(double{});
    }
}

/// Reader for the VTU files writeVtu produces — raw appended binary (the default) or ascii — and such
/// VTU unstructured grids in general, streaming: the arrays go straight into the mesh, other arrays (cell
/// data) are skipped. Inline base64 ("binary"), base64-encoded or compressed appended data and
/// big-endian files are refused with the reason.
HybridMesh readVtu(const std::string& path)
{
    ChunkReader r(path);
    HybridMesh m;
    m.cellOffset.clear();
    std::vector<std::int64_t> offsets; // the file's end offsets
    std::string patchNames;
    std::vector<std::int32_t> boundary;
    bool sawPoints = false, sawConn = false, sawOffsets = false, sawTypes = false, done = false, sawAppended = false;
    auto integer = [&](double x, double lo, double hi, const std::string& array) {
        if (!(x >= lo && x <= hi) || x != std::floor(x))
            throw InputError(path, "DataArray '" + array + "': value " + std::to_string(x) + " is not an integer in range");
        return static_cast<std::int64_t>(x);
    };
    constexpr double kMaxI32 = 2147483647.0;
    // One array's values, from next(x) until it returns false, into the mesh.
    auto consume = [&](const std::string& name, auto&& next) {
        double x;
        if (name == "Points") {
            sawPoints = true;
            double c[3];
            int k = 0;
            while (next(x)) {
                c[k++] = x;
                if (k == 3) m.points.emplace_back(c[0], c[1], c[2]), k = 0;
            }
            if (k) throw InputError(path, "point array length is not a multiple of 3");
        } else if (name == "connectivity") {
            sawConn = true;
            while (next(x)) m.cellNodes.push_back(static_cast<std::int32_t>(integer(x, 0, kMaxI32, name)));
        } else if (name == "offsets") {
            sawOffsets = true;
            while (next(x)) offsets.push_back(integer(x, 0, 9.2e18, name));
        } else if (name == "types") {
            sawTypes = true;
            while (next(x)) {
                CellType t;
                if (!fromVtkType(static_cast<int>(integer(x, 0, 255, name)), t))
                    throw InputError(path, "cell " + std::to_string(m.cellType.size()) + ": VTK type " +
                                               std::to_string(static_cast<int>(x)) + " is not a tet/pyramid/wedge/hex");
                m.cellType.push_back(t);
            }
        } else if (name == "region") {
            while (next(x)) m.cellRegion.push_back(static_cast<Region>(integer(x, -32768, 32767, name)));
        } else if (name == "patch") {
            while (next(x)) m.cellPatch.push_back(static_cast<std::int32_t>(integer(x, -1, kMaxI32, name)));
        } else if (name == "PatchNames") {
            while (next(x)) patchNames += static_cast<char>(integer(x, 0, 255, name));
        } else if (name == "BoundaryFaces") {
            while (next(x)) boundary.push_back(static_cast<std::int32_t>(integer(x, -1, kMaxI32, name)));
        } else if (name == "BoundaryPatch") {
            while (next(x)) m.boundaryPatch.push_back(static_cast<std::int32_t>(integer(x, -1, kMaxI32, name)));
        } else {
            while (next(x)) {
            }
        }
    };
    struct AppendedArray {
        std::string name;
        VtkScalar type;
        std::uint64_t offset;
    };
    std::vector<AppendedArray> appended;
    int headerBytes = 4; // header_type UInt32 unless the file says otherwise
    std::string byteOrder, compressor;
    while (r.nextTag()) {
        const std::string tag = r.tagText();
        if (tag.rfind("/VTKFile", 0) == 0) {
            done = true;
            break;
        }
        if (tag.rfind("VTKFile", 0) == 0) {
            const std::string h = tagAttr(tag, "header_type");
            if (h == "UInt64") headerBytes = 8;
            else if (!h.empty() && h != "UInt32") throw InputError(path, "header_type '" + h + "' is not UInt32 or UInt64");
            byteOrder = tagAttr(tag, "byte_order");
            compressor = tagAttr(tag, "compressor");
            continue;
        }
        if (tag.rfind("Piece", 0) == 0) {
            // Reserved from the declared counts, bounded by what the file can hold (untouched capacity
            // costs no memory).
            const double cells = std::strtod(tagAttr(tag, "NumberOfCells").c_str(), nullptr);
            const double points = std::strtod(tagAttr(tag, "NumberOfPoints").c_str(), nullptr);
            const double bound = static_cast<double>(r.fileSize()) / 8;
            if (cells > 0) {
                const auto n = static_cast<std::size_t>(std::min(cells, bound));
                m.cellType.reserve(n), offsets.reserve(n), m.cellRegion.reserve(n), m.cellPatch.reserve(n);
                m.cellNodes.reserve(8 * n);
            }
            if (points > 0) m.points.reserve(static_cast<std::size_t>(std::min(points, bound)));
            continue;
        }
        if (tag.rfind("AppendedData", 0) == 0) {
            sawAppended = true;
            if (!compressor.empty()) throw InputError(path, "compressed VTU (" + compressor + ") is not read; write it uncompressed");
            if (byteOrder == "BigEndian") throw InputError(path, "big-endian VTU is not read");
            const std::string enc = tagAttr(tag, "encoding");
            if (enc != "raw") throw InputError(path, "appended data encoded as '" + enc + "' is not read (raw only)");
            if (r.peekNonSpace() != '_') throw InputError(path, "appended data does not start with '_'");
            r.advance();
            std::stable_sort(appended.begin(), appended.end(),
                             [](const AppendedArray& a, const AppendedArray& b) { return a.offset < b.offset; });
            std::uint64_t at = 0; // bytes past the '_'
            for (const AppendedArray& a : appended) {
                if (a.offset < at) throw InputError(path, "appended array '" + a.name + "' overlaps the one before it");
                if (!r.skipBytes(a.offset - at)) throw InputError(path, "truncated in the appended data");
                std::uint64_t bytes = 0;
                if (!r.bytes(&bytes, static_cast<std::size_t>(headerBytes)))
                    throw InputError(path, "truncated in the appended data ('" + a.name + "')");
                if (bytes % static_cast<std::uint64_t>(a.type.size))
                    throw InputError(path, "appended array '" + a.name + "': " + std::to_string(bytes) +
                                               " bytes is not a whole number of values");
                std::uint64_t left = bytes / static_cast<std::uint64_t>(a.type.size);
                consume(a.name, [&](double& x) {
                    if (left == 0) return false;
                    unsigned char b[8];
                    if (!r.bytes(b, static_cast<std::size_t>(a.type.size)))
                        throw InputError(path, "truncated in appended array '" + a.name + "'");
                    x = decodeLittleEndian(b, a.type);
                    --left;
                    return true;
                });
                at = a.offset + static_cast<std::uint64_t>(headerBytes) + bytes;
            }
            appended.clear();
            continue;
        }
        if (tag.rfind("DataArray", 0) != 0) continue;
        const std::string name = tagAttr(tag, "Name"), format = tagAttr(tag, "format");
        if (format == "appended") {
            if (sawAppended) throw InputError(path, "DataArray '" + name + "' comes after the AppendedData");
            AppendedArray a{name, {}, 0};
            if (!vtkScalarOf(tagAttr(tag, "type"), a.type))
                throw InputError(path, "DataArray '" + name + "': unknown type '" + tagAttr(tag, "type") + "'");
            const std::string off = tagAttr(tag, "offset");
            const auto res = std::from_chars(off.data(), off.data() + off.size(), a.offset);
            if (off.empty() || res.ec != std::errc() || res.ptr != off.data() + off.size())
                throw InputError(path, "DataArray '" + name + "': bad offset '" + off + "'");
            appended.push_back(std::move(a));
            continue;
        }
        if (!tag.empty() && tag.back() == '/') continue; // empty array
        if (format != "ascii")
            throw InputError(path, "DataArray '" + name + "' is '" + format +
                                       "' (inline base64): only ascii and raw appended VTU are read");
        consume(name, [&](double& x) { return r.number(x, name); });
    }
    if (!done) throw InputError(path, "truncated: no </VTKFile>");
    if (!appended.empty()) throw InputError(path, "appended DataArray '" + appended.front().name + "' but no AppendedData");
    if (!sawPoints || !sawConn || !sawOffsets || !sawTypes)
        throw InputError(path, std::string("no '") +
                                   (!sawPoints ? "Points" : !sawConn ? "connectivity" : !sawOffsets ? "offsets" : "types") +
                                   "' array (not a VTK unstructured grid?)");
    if (offsets.size() != m.cellType.size()) throw InputError(path, "offsets and types differ in length");
    // Offsets as HybridMesh's (a leading 0), nodes from VTK's order to ours in place (the wedge's
    // permutation swaps 1-2 and 4-5: it is its own inverse).
    m.cellOffset.reserve(offsets.size() + 1);
    m.cellOffset.push_back(0);
    for (std::size_t c = 0; c < offsets.size(); ++c) {
        const std::int64_t start = m.cellOffset.back(), end = offsets[c];
        const CellType t = m.cellType[c];
        if (end != start + cellNodeCount(t) || end > static_cast<std::int64_t>(m.cellNodes.size()))
            throw InputError(path, "cell " + std::to_string(c) + ": offsets do not match its type");
        m.cellOffset.push_back(end);
        if (t == CellType::Wedge) {
            std::swap(m.cellNodes[start + 1], m.cellNodes[start + 2]);
            std::swap(m.cellNodes[start + 4], m.cellNodes[start + 5]);
        }
    }
    std::vector<std::int64_t>().swap(offsets);
    m.cellNodes.resize(static_cast<std::size_t>(m.cellOffset.back()));
    m.cellRegion.resize(m.cellType.size(), kCoreRegion);
    m.cellPatch.resize(m.cellType.size(), -1);
    std::istringstream ns(patchNames);
    for (std::string line; std::getline(ns, line);) m.patchNames.push_back(line);
    for (std::size_t i = 0; i + 3 < boundary.size(); i += 4)
        m.boundaryFaces.push_back({boundary[i], boundary[i + 1], boundary[i + 2], boundary[i + 3]});
    m.boundaryPatch.resize(m.boundaryFaces.size(), 0);
    return m;
}

// --- Gmsh ---------------------------------------------------------------------------------------

void writeMsh4(const HybridMesh& m, std::ostream& o)
{
    Line L;
    const auto regions = regionsOf(m);
    const std::size_t np = m.patchNames.size();
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    if (!m.points.empty()) {
        lo = hi = m.points[0];
        for (const auto& p : m.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
    o << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n" << np + regions.size() << "\n";
    for (std::size_t p = 0; p < np; ++p) o << "2 " << p + 1 << " \"" << gmshName(m.patchNames[p]) << "\"\n";
    for (std::size_t r = 0; r < regions.size(); ++r) o << "3 " << np + 1 + r << " \"" << regionName(regions[r]) << "\"\n";
    o << "$EndPhysicalNames\n$Entities\n0 0 " << np << " " << regions.size() << "\n";
    for (std::size_t p = 0; p < np; ++p)
        L.num(static_cast<long long>(p + 1)).num(lo.x()).num(lo.y()).num(lo.z()).num(hi.x()).num(hi.y()).num(hi.z())
            .num(1).num(static_cast<long long>(p + 1)).num(0).flush(o);
    for (std::size_t r = 0; r < regions.size(); ++r)
        L.num(static_cast<long long>(r + 1)).num(lo.x()).num(lo.y()).num(lo.z()).num(hi.x()).num(hi.y()).num(hi.z())
            .num(1).num(static_cast<long long>(np + 1 + r)).num(0).flush(o);
    o << "$EndEntities\n$Nodes\n1 " << m.numPoints() << " 1 " << m.numPoints() << "\n3 1 0 " << m.numPoints() << "\n";
    for (std::size_t i = 0; i < m.numPoints(); ++i) L.num(static_cast<long long>(i + 1)).flush(o);
    for (const auto& p : m.points) L.num(p.x()).num(p.y()).num(p.z()).flush(o);
    o << "$EndNodes\n";

    // Element blocks: (volume entity, cell type), then (surface entity, tri/quad). Counted first, then each
    // block written in one more pass over the cells: no per-block index lists (8 B a cell; issue #7).
    std::map<Region, int> regionIndex;
    for (std::size_t r = 0; r < regions.size(); ++r) regionIndex[regions[r]] = static_cast<int>(r + 1);
    std::vector<int> entityOfRegion; // regions are small integers: a table, not a map lookup per cell
    for (const auto& [reg, e] : regionIndex) {
        const auto i = static_cast<std::size_t>(reg - regions.front());
        if (entityOfRegion.size() <= i) entityOfRegion.resize(i + 1, 0);
        entityOfRegion[i] = e;
    }
    auto cellKey = [&](std::size_t c) {
        return std::pair<int, int>{entityOfRegion[static_cast<std::size_t>(regionOfCell(m, c) - regions.front())],
                                   gmshType(m.cellType[c])};
    };
    auto faceKey = [&](std::size_t f) {
        return std::pair<int, int>{m.boundaryPatch[f] + 1, Surface::isQuad(m.boundaryFaces[f]) ? 3 : 2};
    };
    std::map<std::pair<int, int>, std::size_t> cellBlocks, faceBlocks;
    for (std::size_t c = 0; c < m.numCells(); ++c) ++cellBlocks[cellKey(c)];
    for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) ++faceBlocks[faceKey(f)];
    const std::size_t ne = m.numCells() + m.boundaryFaces.size();
    o << "$Elements\n" << cellBlocks.size() + faceBlocks.size() << " " << ne << " 1 " << ne << "\n";
    long long tag = 1;
    for (const auto& [key, count] : cellBlocks) {
        o << "3 " << key.first << " " << key.second << " " << count << "\n";
        for (std::size_t c = 0; c < m.numCells(); ++c) {
            if (cellKey(c) != key) continue;
            L.num(tag++);
            for (int k = 0; k < cellNodeCount(m.cellType[c]); ++k) L.num(m.cell(c)[k] + 1);
            L.flush(o);
        }
    }
    for (const auto& [key, count] : faceBlocks) {
        o << "2 " << key.first << " " << key.second << " " << count << "\n";
        for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) {
            if (faceKey(f) != key) continue;
            L.num(tag++);
            for (int k = 0; k < Surface::arity(m.boundaryFaces[f]); ++k) L.num(m.boundaryFaces[f][k] + 1);
            L.flush(o);
        }
    }
    o << "$EndElements\n";
}

void writeMsh2(const HybridMesh& m, std::ostream& o)
{
    Line L;
    const auto regions = regionsOf(m);
    const std::size_t np = m.patchNames.size();
    std::map<Region, int> regionIndex;
    for (std::size_t r = 0; r < regions.size(); ++r) regionIndex[regions[r]] = static_cast<int>(r);
    o << "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n" << np + regions.size() << "\n";
    for (std::size_t p = 0; p < np; ++p) o << "2 " << p + 1 << " \"" << gmshName(m.patchNames[p]) << "\"\n";
    for (std::size_t r = 0; r < regions.size(); ++r) o << "3 " << np + 1 + r << " \"" << regionName(regions[r]) << "\"\n";
    o << "$EndPhysicalNames\n$Nodes\n" << m.numPoints() << "\n";
    for (std::size_t i = 0; i < m.numPoints(); ++i)
        L.num(static_cast<long long>(i + 1)).num(m.points[i].x()).num(m.points[i].y()).num(m.points[i].z()).flush(o);
    o << "$EndNodes\n$Elements\n" << m.numCells() + m.boundaryFaces.size() << "\n";
    long long tag = 1;
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        const long long phys = static_cast<long long>(np + 1) + regionIndex[regionOfCell(m, c)];
        L.num(tag++).num(gmshType(m.cellType[c])).num(2).num(phys).num(phys);
        for (int k = 0; k < cellNodeCount(m.cellType[c]); ++k) L.num(m.cell(c)[k] + 1);
        L.flush(o);
    }
    for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) {
        const auto& F = m.boundaryFaces[f];
        const int phys = m.boundaryPatch[f] + 1;
        L.num(tag++).num(Surface::isQuad(F) ? 3 : 2).num(2).num(phys).num(phys);
        for (int k = 0; k < Surface::arity(F); ++k) L.num(F[k] + 1);
        L.flush(o);
    }
    o << "$EndElements\n";
}

/// Token reader for the Gmsh and SU2 readers over a FileWindow. Every number is parsed with at least
/// kAhead bytes (or the file's end) in the window, so none is cut by a refill.
class Tokens {
public:
    explicit Tokens(const std::string& p) : w_(p) {}
    const std::string& path() const { return w_.path(); }
    bool eof()
    {
        skip();
        return w_.left() == 0;
    }
    /// The next non-space character, '\0' at the end.
    char peek()
    {
        skip();
        return w_.left() ? *w_.cur() : '\0';
    }
    void skip()
    {
        for (;;) {
            const char *p = w_.cur(), *e = p + w_.left();
            while (p < e && std::isspace(static_cast<unsigned char>(*p))) ++p;
            w_.consume(static_cast<std::size_t>(p - w_.cur()));
            if (p < e || !w_.avail(1)) return;
        }
    }
    std::string word()
    {
        skip();
        if (!w_.left()) throw InputError(path(), "unexpected end of file");
        if (*w_.cur() == '"') {
            for (std::size_t from = 1;; from = w_.left()) { // offsets from cur(), which a refill moves
                const void* q = std::memchr(w_.cur() + from, '"', w_.left() - from);
                if (q) return take(static_cast<std::size_t>(static_cast<const char*>(q) - w_.cur()), 1, 1);
                if (!more()) throw InputError(path(), "unterminated string");
            }
        }
        std::size_t k = 0;
        for (;;) {
            while (k < w_.left() && !std::isspace(static_cast<unsigned char>(w_.cur()[k]))) ++k;
            if (k < w_.left() || !more()) break;
        }
        return take(k, 0, 0);
    }
    /// The rest of the current line (without its newline).
    std::string line()
    {
        for (std::size_t from = 0;; from = w_.left()) {
            const void* nl = std::memchr(w_.cur() + from, '\n', w_.left() - from);
            if (nl) return take(static_cast<std::size_t>(static_cast<const char*>(nl) - w_.cur()), 0, 1);
            if (!more()) return take(w_.left(), 0, 0);
        }
    }
    long long integer() { return number<long long>("an integer"); }
    double real() { return number<double>("a number"); }
    /// A count read from the file, checked against what the rest of the file can hold at minBytes per
    /// entry (FileWindow::plausible): a corrupt count is an error here, not an allocation.
    std::size_t count(std::size_t minBytes, const char* what)
    {
        const long long n = integer();
        if (n < 0 || w_.plausible(static_cast<std::size_t>(n), minBytes) < static_cast<std::size_t>(n))
            throw InputError(path(), std::string("a count of ") + std::to_string(n) + " " + what + " near byte " +
                                         std::to_string(w_.offset()) + " is more than the rest of the file holds");
        return static_cast<std::size_t>(n);
    }
    void expect(const std::string& w)
    {
        const std::string got = word();
        if (got != w) throw InputError(path(), "expected '" + w + "', found '" + got + "'");
    }
    /// Moves past the next occurrence of `s`; false if there is none.
    bool skipPast(const std::string& s)
    {
        for (;;) {
            const std::string_view v(w_.cur(), w_.left());
            const std::size_t e = v.find(s);
            if (e != std::string_view::npos) {
                w_.consume(e + s.size());
                return true;
            }
            w_.consume(v.size() - std::min(v.size(), s.size())); // a match may straddle the refill
            if (!more()) return false;
        }
    }

private:
    static constexpr std::size_t kAhead = 4096;
    template <class T> T number(const char* what)
    {
        skip();
        const std::size_t n = w_.avail(kAhead);
        T x{};
        const auto r = std::from_chars(w_.cur(), w_.cur() + n, x);
        if (r.ec != std::errc())
            throw InputError(path(), std::string("expected ") + what + " near byte " + std::to_string(w_.offset()));
        w_.consume(static_cast<std::size_t>(r.ptr - w_.cur()));
        return x;
    }
    /// Reads on, keeping the unread bytes; false at the end of the file.
    bool more()
    {
        const std::size_t n = w_.left();
        return w_.avail(n + 1) > n;
    }
    /// The text [cur() + skip, cur() + end), then moves past end + after bytes.
    std::string take(std::size_t end, std::size_t skip, std::size_t after)
    {
        std::string t(w_.cur() + skip, end - skip);
        w_.consume(end + after);
        return t;
    }
    FileWindow w_;
};

int gmshNodes(int type, CellType& t, bool& volume)
{
    volume = true;
    switch (type) {
    case 4: t = CellType::Tet; return 4;
    case 5: t = CellType::Hex; return 8;
    case 6: t = CellType::Wedge; return 6;
    case 7: t = CellType::Pyramid; return 5;
    case 2: volume = false; return 3;
    case 3: volume = false; return 4;
    case 15: volume = false; return 1;
    case 1: volume = false; return 2;
    }
    return -1;
}

HybridMesh readMsh(const std::string& path)
{
    Tokens T(path);
    T.expect("$MeshFormat");
    const std::string version = T.word();
    const long long fileType = T.integer();
    T.integer();
    T.expect("$EndMeshFormat");
    if (fileType != 0) throw InputError(path, "binary MSH is not supported (write ascii)");
    const bool v4 = version.rfind("4", 0) == 0;
    if (!v4 && version.rfind("2", 0) != 0) throw InputError(path, "MSH version " + version + " is not supported");

    std::map<std::pair<int, long long>, std::string> physNames; // (dim, tag) -> name
    std::map<long long, long long> surfacePhys, volumePhys;     // v4 entity tag -> physical tag
    std::unordered_map<long long, std::int32_t> nodeIndex;
    HybridMesh m;
    std::map<long long, std::int32_t> patchOfPhys;
    auto patchFor = [&](long long phys) {
        auto it = patchOfPhys.find(phys);
        if (it != patchOfPhys.end()) return it->second;
        auto nm = physNames.find({2, phys});
        const std::string name = nm != physNames.end() ? nm->second : "patch" + std::to_string(phys);
        m.patchNames.push_back(name);
        const auto id = static_cast<std::int32_t>(m.patchNames.size() - 1);
        patchOfPhys.emplace(phys, id);
        return id;
    };
    auto regionFor = [&](long long phys) {
        auto nm = physNames.find({3, phys});
        Region r = kCoreRegion;
        if (nm != physNames.end()) parseRegionName(nm->second, r);
        return r;
    };
    auto node = [&](long long tag) {
        auto it = nodeIndex.find(tag);
        if (it == nodeIndex.end()) throw InputError(T.path(), "element refers to unknown node " + std::to_string(tag));
        return it->second;
    };
    auto addElement = [&](int type, long long phys, const std::vector<long long>& tags) {
        CellType t = CellType::Tet;
        bool volume = false;
        const int n = gmshNodes(type, t, volume);
        std::int32_t v[8];
        for (int k = 0; k < n; ++k) v[k] = node(tags[k]);
        if (volume) m.addCell(t, v, regionFor(phys), -1);
        else if (n == 3 || n == 4) {
            m.boundaryFaces.push_back({v[0], v[1], v[2], n == 4 ? v[3] : -1});
            m.boundaryPatch.push_back(patchFor(phys));
        }
    };

    while (!T.eof()) {
        const std::string section = T.word();
        if (section == "$PhysicalNames") {
            const long long n = T.integer();
            for (long long i = 0; i < n; ++i) {
                const int dim = static_cast<int>(T.integer());
                const long long tag = T.integer();
                physNames[{dim, tag}] = T.word();
            }
            T.expect("$EndPhysicalNames");
        } else if (section == "$Entities" && v4) {
            long long cnt[4];
            for (auto& c : cnt) c = T.integer();
            for (int dim = 0; dim < 4; ++dim)
                for (long long e = 0; e < cnt[dim]; ++e) {
                    const long long tag = T.integer();
                    for (int k = 0; k < (dim == 0 ? 3 : 6); ++k) T.real();
                    const long long nphys = T.integer();
                    long long phys = 0;
                    for (long long k = 0; k < nphys; ++k) {
                        const long long p = T.integer();
                        if (k == 0) phys = p;
                    }
                    if (dim == 2) surfacePhys[tag] = phys;
                    if (dim == 3) volumePhys[tag] = phys;
                    if (dim > 0) {
                        const long long nb = T.integer();
                        for (long long k = 0; k < nb; ++k) T.integer();
                    }
                }
            T.expect("$EndEntities");
        } else if (section == "$Nodes") {
            if (v4) {
                const long long blocks = T.integer();
                const std::size_t total = T.count(8, "nodes"); // "t\nx y z\n"
                T.integer(), T.integer();
                m.points.reserve(total);
                for (long long b = 0; b < blocks; ++b) {
                    T.integer(), T.integer();
                    if (T.integer() != 0) throw InputError(path, "parametric nodes are not supported");
                    const std::size_t n = T.count(8, "nodes");
                    std::vector<long long> tags(n);
                    for (auto& t : tags) t = T.integer();
                    for (auto t : tags) {
                        const double x = T.real(), y = T.real(), z = T.real();
                        nodeIndex[t] = static_cast<std::int32_t>(m.points.size());
                        m.points.emplace_back(x, y, z);
                    }
                }
            } else {
                const long long n = T.integer();
                for (long long i = 0; i < n; ++i) {
                    const long long t = T.integer();
                    const double x = T.real(), y = T.real(), z = T.real();
                    nodeIndex[t] = static_cast<std::int32_t>(m.points.size());
                    m.points.emplace_back(x, y, z);
                }
            }
            T.expect("$EndNodes");
        } else if (section == "$Elements") {
            std::vector<long long> tags(8);
            if (v4) {
                const long long blocks = T.integer();
                T.integer(), T.integer(), T.integer();
                for (long long b = 0; b < blocks; ++b) {
                    const int dim = static_cast<int>(T.integer());
                    const long long entity = T.integer();
                    const int type = static_cast<int>(T.integer());
                    const long long n = T.integer();
                    CellType ct;
                    bool vol;
                    const int nn = gmshNodes(type, ct, vol);
                    if (nn < 0) throw InputError(path, "element type " + std::to_string(type) + " is not supported");
                    const long long phys = dim == 3 ? volumePhys[entity] : dim == 2 ? surfacePhys[entity] : 0;
                    for (long long e = 0; e < n; ++e) {
                        T.integer();
                        for (int k = 0; k < nn; ++k) tags[k] = T.integer();
                        if (dim >= 2) addElement(type, phys, tags);
                    }
                }
            } else {
                const long long n = T.integer();
                for (long long e = 0; e < n; ++e) {
                    T.integer();
                    const int type = static_cast<int>(T.integer());
                    const long long ntags = T.integer();
                    long long phys = 0;
                    for (long long k = 0; k < ntags; ++k) {
                        const long long t = T.integer();
                        if (k == 0) phys = t;
                    }
                    CellType ct;
                    bool vol;
                    const int nn = gmshNodes(type, ct, vol);
                    if (nn < 0) throw InputError(path, "element type " + std::to_string(type) + " is not supported");
                    for (int k = 0; k < nn; ++k) tags[k] = T.integer();
                    if (vol || nn >= 3) addElement(type, phys, tags);
                }
            }
            T.expect("$EndElements");
        } else if (!section.empty() && section[0] == '$') {
            const std::string end = "$End" + section.substr(1);
            if (!T.skipPast(end)) throw InputError(path, "section " + section + " is not closed");
        } else {
            throw InputError(path, "unexpected '" + section + "'");
        }
    }
    return m;
}

// --- SU2 ----------------------------------------------------------------------------------------

void writeSu2(const HybridMesh& m, std::ostream& o)
{
    Line L;
    o << "% eikomesh hybrid mesh\nNDIME= 3\nNELEM= " << m.numCells() << "\n";
    for (std::size_t c = 0; c < m.numCells(); ++c) {
        const int* ord = toVtkOrder(m.cellType[c]);
        L.num(vtkType(m.cellType[c]));
        for (int k = 0; k < cellNodeCount(m.cellType[c]); ++k) L.num(m.cell(c)[ord[k]]);
        L.num(static_cast<long long>(c)).flush(o);
    }
    o << "NPOIN= " << m.numPoints() << "\n";
    for (std::size_t i = 0; i < m.numPoints(); ++i)
        L.num(m.points[i].x()).num(m.points[i].y()).num(m.points[i].z()).num(static_cast<long long>(i)).flush(o);
    std::vector<std::vector<std::size_t>> byPatch(m.patchNames.size());
    for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) byPatch.at(m.boundaryPatch[f]).push_back(f);
    std::size_t nonEmpty = 0;
    for (const auto& b : byPatch) nonEmpty += !b.empty();
    o << "NMARK= " << nonEmpty << "\n";
    for (std::size_t p = 0; p < byPatch.size(); ++p) {
        if (byPatch[p].empty()) continue;
        o << "MARKER_TAG= " << m.patchNames[p] << "\nMARKER_ELEMS= " << byPatch[p].size() << "\n";
        for (auto f : byPatch[p]) {
            const auto& F = m.boundaryFaces[f];
            L.num(Surface::isQuad(F) ? 9 : 5);
            for (int k = 0; k < Surface::arity(F); ++k) L.num(F[k]);
            L.flush(o);
        }
    }
}

HybridMesh readSu2(const std::string& path)
{
    Tokens T(path);
    HybridMesh m;
    auto key = [&](const std::string& w, const std::string& k) { return w.rfind(k, 0) == 0; };
    // "KEY= value" may come with or without a space after '='.
    auto valueAfter = [&](const std::string& w, const std::string& k) -> long long {
        const std::string rest = w.substr(k.size());
        if (!rest.empty()) return std::stoll(rest);
        return T.integer();
    };
    std::vector<std::pair<CellType, std::array<std::int32_t, 8>>> cells;
    while (!T.eof()) {
        if (T.peek() == '%') {
            T.line();
            continue;
        }
        const std::string w = T.word();
        if (key(w, "NDIME=")) {
            if (valueAfter(w, "NDIME=") != 3) throw InputError(path, "only 3-D SU2 meshes are read");
        } else if (key(w, "NELEM=")) {
            const long long n = valueAfter(w, "NELEM=");
            for (long long e = 0; e < n; ++e) {
                CellType t = CellType::Tet;
                const int code = static_cast<int>(T.integer());
                if (!fromVtkType(code, t)) throw InputError(path, "element type " + std::to_string(code) + " is not supported");
                std::int32_t v[8];
                const int* ord = toVtkOrder(t);
                for (int k = 0; k < cellNodeCount(t); ++k) v[ord[k]] = static_cast<std::int32_t>(T.integer());
                T.line(); // the optional element index
                m.addCell(t, v, kCoreRegion, -1);
            }
        } else if (key(w, "NPOIN=")) {
            const long long n = valueAfter(w, "NPOIN=");
            T.line(); // may carry a second count (halo points)
            for (long long i = 0; i < n; ++i) {
                const double x = T.real(), y = T.real(), z = T.real();
                T.line();
                m.points.emplace_back(x, y, z);
            }
        } else if (key(w, "NMARK=")) {
            valueAfter(w, "NMARK=");
        } else if (key(w, "MARKER_TAG=")) {
            std::string name = w.substr(11);
            if (name.empty()) name = T.word();
            m.patchNames.push_back(name);
            const std::string e = T.word();
            if (!key(e, "MARKER_ELEMS=")) throw InputError(path, "expected MARKER_ELEMS= after MARKER_TAG= " + name);
            const long long n = valueAfter(e, "MARKER_ELEMS=");
            for (long long i = 0; i < n; ++i) {
                const long long code = T.integer();
                const int nn = code == 5 ? 3 : code == 9 ? 4 : -1;
                if (nn < 0) throw InputError(path, "marker element type " + std::to_string(code) + " is not supported");
                Surface::Face F{-1, -1, -1, -1};
                for (int k = 0; k < nn; ++k) F[k] = static_cast<std::int32_t>(T.integer());
                m.boundaryFaces.push_back(F);
                m.boundaryPatch.push_back(static_cast<std::int32_t>(m.patchNames.size() - 1));
            }
        } else {
            throw InputError(path, "unexpected '" + w + "'");
        }
    }
    return m;
}

void validateForWrite(const HybridMesh& m)
{
    if (m.cellOffset.size() != m.numCells() + 1 || m.cellRegion.size() != m.numCells())
        throw std::invalid_argument("writeMesh: inconsistent HybridMesh cell arrays");
    if (m.boundaryPatch.size() != m.boundaryFaces.size())
        throw std::invalid_argument("writeMesh: boundaryPatch and boundaryFaces differ in length");
    for (auto p : m.boundaryPatch)
        if (p < 0 || static_cast<std::size_t>(p) >= m.patchNames.size())
            throw std::invalid_argument("writeMesh: boundary face patch " + std::to_string(p) + " has no name");
}

} // namespace

std::string meshFormatFor(const std::string& path, const std::string& format)
{
    if (!format.empty()) {
        const std::string f = lowerAscii(format);
        if (f == "vtu" || f == "vtu-ascii" || f == "msh2" || f == "su2" || f == "foam" || f == "cgns") return f;
        if (f == "vtuascii" || f == "vtu_ascii") return "vtu-ascii";
        if (f == "msh" || f == "msh4" || f == "msh41") return "msh";
        if (f == "openfoam" || f == "polymesh") return "foam";
        throw InputError(path, "unknown mesh format '" + format + "' (vtu, vtu-ascii, msh, msh2, su2, foam, cgns)");
    }
    std::string p = path;
    // A trailing '/' or an existing directory says OpenFOAM whatever the name ("run_0.5/").
    const bool dirSyntax = p.size() > 1 && p.back() == '/';
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    const fs::path fp(p);
    const std::string ext = lowerAscii(fp.extension().string());
    std::error_code ec;
    if (fp.filename() == "polyMesh" || ext.empty() || dirSyntax || fs::is_directory(fp, ec)) return "foam";
    if (ext == ".vtu") return "vtu";
    if (ext == ".msh") return "msh";
    if (ext == ".su2") return "su2";
    if (ext == ".cgns") return "cgns";
    throw InputError(path, "unknown mesh file extension '" + ext +
                               "' (.vtu, .msh, .su2, .cgns; an OpenFOAM case directory: no extension, a trailing '/', "
                               "or --format foam)");
}

void writeMesh(const HybridMesh& mesh, const std::string& path, const std::string& format,
               const std::vector<std::pair<std::string, std::vector<double>>>& cellData)
{
    const std::string f = meshFormatFor(path, format);
    validateForWrite(mesh);
    for (const auto& [name, v] : cellData)
        if (v.size() != mesh.numCells())
            throw std::invalid_argument("writeMesh: cell field '" + name + "' has " + std::to_string(v.size()) +
                                        " values for " + std::to_string(mesh.numCells()) + " cells");
    if (f == "foam") {
        writeFoamCase(mesh, path);
        return;
    }
    if (f == "cgns") {
#ifdef EIKO_HAVE_CGNS
        writeCgns(mesh, path);
        return;
#else
        throw InputError(path, "this eikomesh was built without CGNS (install libcgns-dev and rebuild)");
#endif
    }
    writeFileAtomically(path, [&](std::ofstream& o) {
        if (f == "vtu" || f == "vtu-ascii") writeVtu(mesh, o, cellData, f == "vtu");
        else if (f == "msh") writeMsh4(mesh, o);
        else if (f == "msh2") writeMsh2(mesh, o);
        else writeSu2(mesh, o);
    }, /*binary=*/f == "vtu");
}

HybridMesh readMesh(const std::string& path)
{
    if (!fs::exists(path)) throw InputError(path, "no such file");
    const std::string f = meshFormatFor(path);
    HybridMesh m;
    try {
        if (f == "vtu") m = readVtu(path);
        else if (f == "msh") m = readMsh(path);
        else if (f == "su2") m = readSu2(path);
        else if (f == "cgns") {
#ifdef EIKO_HAVE_CGNS
            m = readCgns(path);
#else
            throw InputError(path, "this eikomesh was built without CGNS, so it cannot read .cgns (install libcgns-dev and rebuild)");
#endif
        }
        else m = readFoamCase(path);
    } catch (const InputError&) {
        throw;
    } catch (const std::exception& e) {
        throw InputError(path, e.what());
    }
    // Indices must be usable by every consumer.
    const auto np = static_cast<std::int64_t>(m.points.size());
    for (auto v : m.cellNodes)
        if (v < 0 || v >= np) throw InputError(path, "a cell refers to point " + std::to_string(v) + " of " + std::to_string(np));
    for (const auto& F : m.boundaryFaces)
        for (int k = 0; k < Surface::arity(F); ++k)
            if (F[k] < 0 || F[k] >= np) throw InputError(path, "a boundary face refers to a missing point");
    for (auto p : m.boundaryPatch)
        if (p < 0 || static_cast<std::size_t>(p) >= m.patchNames.size()) throw InputError(path, "a boundary face has no patch");
    return m;
}

} // namespace eiko
