// eikomesh — CGNS reader (the counterpart of CgnsWriter.cpp, so that `eikomesh check` reads a .cgns).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// One base (cell dimension 3), one unstructured zone: CoordinateX/Y/Z (any real type, read as double),
// Elements_t sections of TETRA_4, PYRA_5, PENTA_6, HEXA_8 (cells) and TRI_3, QUAD_4 (boundary faces), or
// MIXED of them, in any order as long as no two number the same elements. SIDS node orders are
// HybridMesh's (the writer copies them), so nodes only lose the 1-base. Cells come in element-number
// order, which is the order of the cell-centred "region" field (the writer's FlowSolution; without one
// every cell is core). A boundary face's patch is the BC_t that points at it as an element (PointRange /
// PointList at FaceCenter as the writer does, or ElementRange / ElementList), else its section's name;
// Vertex-located BCs name no face (a face whose nodes all lie on two such BCs has no one patch).
#ifdef EIKO_HAVE_CGNS // without libcgns-dev this file is empty and readMesh refuses .cgns
#include "io/MeshIO.h"

#include "common/Error.h"

#include <cgnslib.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>

namespace eiko {
namespace {

/// Closes the file on every way out of readCgns.
struct OpenFile {
    int fn = -1;
    ~OpenFile()
    {
        if (fn >= 0) cg_close(fn);
    }
};

/// One Elements_t node: elements start..end; face[i] is the boundary face that element start+i
/// became, or -1 for a cell.
struct Section {
    int S = 0;
    std::string name;
    CGNS_ENUMT(ElementType_t) type{};
    cgsize_t start = 0, end = 0;
    int parentFlag = 0;
    std::vector<std::int32_t> face;
};

/// Node count of an element type we read (0: not one), and whether it is a cell or a boundary face.
int nodesOf(CGNS_ENUMT(ElementType_t) t, bool& isCell)
{
    isCell = true;
    switch (t) {
    case CGNS_ENUMV(TETRA_4): return 4;
    case CGNS_ENUMV(PYRA_5): return 5;
    case CGNS_ENUMV(PENTA_6): return 6;
    case CGNS_ENUMV(HEXA_8): return 8;
    default: break;
    }
    isCell = false;
    return t == CGNS_ENUMV(TRI_3) ? 3 : t == CGNS_ENUMV(QUAD_4) ? 4 : 0;
}

std::string typeName(CGNS_ENUMT(ElementType_t) t)
{
    const int i = static_cast<int>(t);
    // a corrupt file may hold any number: only index the library's name table within it
    return i >= 0 && i < NofValidElementTypes ? cg_ElementTypeName(t) : "element type " + std::to_string(i);
}

std::string shortest(double x)
{
    char buf[32];
    return std::string(buf, std::to_chars(buf, buf + sizeof buf, x).ptr);
}

} // namespace

HybridMesh readCgns(const std::string& path)
{
    const auto fail = [&](const std::string& problem) { return InputError(path, problem); };
    const auto ok = [&](int status, const std::string& what) {
        if (status != CG_OK) throw InputError(path, "cannot read CGNS " + what + " (" + cg_get_error() + ")");
    };
    int fileType = 0;
    if (cg_is_cgns(path.c_str(), &fileType) != CG_OK) throw fail("not a CGNS file (or a truncated one)");
    OpenFile file;
    int fn = -1;
    ok(cg_open(path.c_str(), CG_MODE_READ, &fn), "file");
    file.fn = fn;

    // --- base and zone ---------------------------------------------------------------------------
    int nb = 0, nz = 0, cellDim = 0, physDim = 0;
    char name[64] = {}; // CGNS names are at most 32 characters
    ok(cg_nbases(fn, &nb), "bases");
    if (nb != 1) throw fail(std::to_string(nb) + " CGNS bases (eikomesh reads one base with one unstructured zone)");
    const int B = 1, Z = 1;
    ok(cg_base_read(fn, B, name, &cellDim, &physDim), "base");
    if (cellDim != 3 || physDim != 3)
        throw fail("base '" + std::string(name) + "' has cell/physical dimension " + std::to_string(cellDim) + "/" +
                   std::to_string(physDim) + " (a volume mesh has 3/3)");
    ok(cg_nzones(fn, B, &nz), "zones");
    if (nz != 1) throw fail(std::to_string(nz) + " zones (eikomesh reads one unstructured zone)");
    CGNS_ENUMT(ZoneType_t) zoneType{};
    ok(cg_zone_type(fn, B, Z, &zoneType), "zone");
    cgsize_t size[9] = {};
    ok(cg_zone_read(fn, B, Z, name, size), "zone");
    const std::string zone = name;
    if (zoneType != CGNS_ENUMV(Unstructured)) throw fail("zone '" + zone + "' is not unstructured (eikomesh reads unstructured zones)");
    const cgsize_t nv = size[0], nc = size[1];
    if (nv < 1 || nv > std::numeric_limits<std::int32_t>::max())
        throw fail("zone '" + zone + "' has " + std::to_string(nv) + " vertices");

    // --- coordinates: the arrays' own lengths are checked before anything is allocated -------------
    HybridMesh m;
    if (cg_goto(fn, B, "Zone_t", Z, "GridCoordinates", 0, "end") != CG_OK) throw fail("zone '" + zone + "' has no GridCoordinates");
    int na = 0;
    ok(cg_narrays(&na), "coordinates");
    std::vector<double> xyz[3];
    const char* coordName[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
    for (int A = 1; A <= na; ++A) {
        CGNS_ENUMT(DataType_t) type{};
        int dim = 0;
        cgsize_t dims[12] = {};
        ok(cg_array_info(A, name, &type, &dim, dims), "coordinates");
        for (int k = 0; k < 3; ++k) {
            if (std::string(name) != coordName[k]) continue;
            if (dim != 1 || dims[0] != nv)
                throw fail(std::string(coordName[k]) + " holds " + std::to_string(dim == 1 ? dims[0] : 0) + " values for " +
                           std::to_string(nv) + " vertices");
            xyz[k].resize(static_cast<std::size_t>(nv));
            ok(cg_array_read_as(A, CGNS_ENUMV(RealDouble), xyz[k].data()), coordName[k]);
        }
    }
    for (int k = 0; k < 3; ++k)
        if (xyz[k].empty()) throw fail("zone '" + zone + "' has no " + coordName[k]);
    m.points.reserve(static_cast<std::size_t>(nv));
    for (std::size_t i = 0; i < static_cast<std::size_t>(nv); ++i) m.points.emplace_back(xyz[0][i], xyz[1][i], xyz[2][i]);
    for (auto& v : xyz) std::vector<double>().swap(v);

    // --- sections, in element-number order --------------------------------------------------------
    int ns = 0;
    ok(cg_nsections(fn, B, Z, &ns), "sections");
    std::vector<Section> secs(static_cast<std::size_t>(std::max(ns, 0)));
    for (int S = 1; S <= ns; ++S) {
        Section& s = secs[S - 1];
        int nbndry = 0;
        s.S = S;
        ok(cg_section_read(fn, B, Z, S, name, &s.type, &s.start, &s.end, &nbndry, &s.parentFlag), "section");
        s.name = name;
        bool isCell = false;
        if (s.type != CGNS_ENUMV(MIXED) && !nodesOf(s.type, isCell))
            throw fail("section '" + s.name + "': " + typeName(s.type) +
                       " is not supported (TETRA_4, PYRA_5, PENTA_6, HEXA_8, TRI_3, QUAD_4, or MIXED of them)");
        if (s.start < 1 || s.end < s.start)
            throw fail("section '" + s.name + "' numbers elements " + std::to_string(s.start) + ".." + std::to_string(s.end));
    }
    std::sort(secs.begin(), secs.end(), [](const Section& a, const Section& b) { return a.start < b.start; });
    for (std::size_t i = 1; i < secs.size(); ++i)
        if (secs[i].start <= secs[i - 1].end)
            throw fail("sections '" + secs[i - 1].name + "' and '" + secs[i].name + "' number the same elements");
    std::vector<std::int32_t> faceSection; // per boundary face, its index in secs
    std::vector<cgsize_t> conn, offsets, parent;
    for (std::size_t si = 0; si < secs.size(); ++si) {
        Section& s = secs[si];
        const cgsize_t count = s.end - s.start + 1;
        cgsize_t dataSize = 0;
        ok(cg_ElementDataSize(fn, B, Z, s.S, &dataSize), "section '" + s.name + "'");
        bool isCell = false;
        const int npe = nodesOf(s.type, isCell); // 0 for MIXED: a type code before each element
        const std::int64_t n64 = count; // a corrupt range must not overflow cgsize_t (32 bits in Debian's build)
        if (npe ? dataSize != n64 * npe : dataSize < 2 * n64)
            throw fail("section '" + s.name + "' holds " + std::to_string(dataSize) + " connectivity values for " +
                       std::to_string(count) + " " + typeName(s.type) + " elements");
        conn.assign(static_cast<std::size_t>(dataSize), 0);
        parent.assign(s.parentFlag ? static_cast<std::size_t>(4 * n64) : 0, 0);
        cgsize_t* pd = s.parentFlag ? parent.data() : nullptr;
#if CGNS_VERSION >= 3400
        // from 3.4 on the library reads MIXED (and its element offsets) through cg_poly_elements_read
        if (!npe) {
            offsets.assign(static_cast<std::size_t>(count + 1), 0);
            ok(cg_poly_elements_read(fn, B, Z, s.S, conn.data(), offsets.data(), pd), "section '" + s.name + "'");
        } else
#endif
            ok(cg_elements_read(fn, B, Z, s.S, conn.data(), pd), "section '" + s.name + "'");
        s.face.assign(static_cast<std::size_t>(count), -1);
        std::size_t pos = 0;
        std::int32_t v[8];
        for (cgsize_t e = 0; e < count; ++e) {
            CGNS_ENUMT(ElementType_t) t = s.type;
            int n = npe;
            if (!npe) {
                t = static_cast<CGNS_ENUMT(ElementType_t)>(conn[pos++]);
                n = nodesOf(t, isCell);
                if (!n) throw fail("section '" + s.name + "': MIXED element " + std::to_string(s.start + e) + " is " + typeName(t) + ", not supported");
            }
            if (pos + static_cast<std::size_t>(n) > conn.size())
                throw fail("section '" + s.name + "': connectivity ends inside element " + std::to_string(s.start + e));
            for (int k = 0; k < n; ++k) {
                const cgsize_t id = conn[pos++];
                if (id < 1 || id > nv)
                    throw fail("section '" + s.name + "': element " + std::to_string(s.start + e) + " refers to vertex " +
                               std::to_string(id) + " of " + std::to_string(nv));
                v[k] = static_cast<std::int32_t>(id - 1);
            }
            if (isCell) {
                m.addCell(static_cast<CellType>(n), v, kCoreRegion);
            } else {
                Surface::Face F{-1, -1, -1, -1};
                std::copy(v, v + n, F.begin());
                s.face[e] = static_cast<std::int32_t>(m.boundaryFaces.size());
                m.boundaryFaces.push_back(F);
                faceSection.push_back(static_cast<std::int32_t>(si));
            }
        }
        if (pos != conn.size()) throw fail("section '" + s.name + "' has connectivity left over after its elements");
    }
    if (static_cast<cgsize_t>(m.numCells()) != nc)
        throw fail("zone '" + zone + "' declares " + std::to_string(nc) + " cells, its sections hold " + std::to_string(m.numCells()));

    // --- patches: element-located BCs first, then the section names of the faces left -------------
    std::map<std::string, std::int32_t> patchOf;
    const auto patch = [&](const std::string& n) {
        const auto [it, added] = patchOf.emplace(n, static_cast<std::int32_t>(m.patchNames.size()));
        if (added) m.patchNames.push_back(n);
        return it->second;
    };
    const auto faceOf = [&](cgsize_t e) -> std::int32_t {
        auto it = std::upper_bound(secs.begin(), secs.end(), e, [](cgsize_t x, const Section& s) { return x < s.start; });
        if (it == secs.begin() || e > (--it)->end) return -1;
        return it->face[static_cast<std::size_t>(e - it->start)];
    };
    m.boundaryPatch.assign(m.boundaryFaces.size(), -1);
    int nbc = 0;
    ok(cg_nbocos(fn, B, Z, &nbc), "boundary conditions");
    std::vector<cgsize_t> pnts;
    for (int bc = 1; bc <= nbc; ++bc) {
        CGNS_ENUMT(BCType_t) bcType{};
        CGNS_ENUMT(PointSetType_t) ptset{};
        CGNS_ENUMT(DataType_t) normalType{};
        CGNS_ENUMT(GridLocation_t) loc{};
        cgsize_t npnts = 0, normalSize = 0;
        int normalIndex[3] = {}, ndataset = 0;
        ok(cg_boco_info(fn, B, Z, bc, name, &bcType, &ptset, &npnts, normalIndex, &normalSize, &normalType, &ndataset),
           "boundary condition");
        const std::string bcName = name;
        ok(cg_boco_gridlocation_read(fn, B, Z, bc, &loc), "boundary condition '" + bcName + "'");
        const bool range = ptset == CGNS_ENUMV(PointRange) || ptset == CGNS_ENUMV(ElementRange);
        const bool list = ptset == CGNS_ENUMV(PointList) || ptset == CGNS_ENUMV(ElementList);
        if (!range && !list) throw fail("boundary condition '" + bcName + "': point set type " + std::to_string(ptset) + " is not supported");
        const bool elements = ptset == CGNS_ENUMV(ElementRange) || ptset == CGNS_ENUMV(ElementList) || loc != CGNS_ENUMV(Vertex);
        if (!elements) continue; // see the header: vertex sets name no face
        if (npnts < 0 || (range && npnts != 2)) throw fail("boundary condition '" + bcName + "' has " + std::to_string(npnts) + " points");
        pnts.assign(static_cast<std::size_t>(npnts), 0);
        std::vector<double> normals(static_cast<std::size_t>(std::max<cgsize_t>(normalSize, 0)));
        ok(cg_boco_read(fn, B, Z, bc, pnts.data(), normals.empty() ? nullptr : normals.data()), "boundary condition '" + bcName + "'");
        const std::int32_t p = patch(bcName);
        const auto assign = [&](cgsize_t e) {
            const std::int32_t f = faceOf(e);
            if (f < 0) throw fail("boundary condition '" + bcName + "' refers to element " + std::to_string(e) + ", which is no TRI_3 or QUAD_4 face");
            if (m.boundaryPatch[f] >= 0 && m.boundaryPatch[f] != p)
                throw fail("boundary face (element " + std::to_string(e) + ") is in boundary conditions '" +
                           m.patchNames[m.boundaryPatch[f]] + "' and '" + bcName + "'");
            m.boundaryPatch[f] = p;
        };
        if (range) {
            if (pnts[1] < pnts[0]) throw fail("boundary condition '" + bcName + "' has the empty range " + std::to_string(pnts[0]) + ".." + std::to_string(pnts[1]));
            for (cgsize_t e = pnts[0]; e <= pnts[1]; ++e) assign(e); // stops at the first element that is no face
        } else {
            for (cgsize_t e : pnts) assign(e);
        }
    }
    for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f)
        if (m.boundaryPatch[f] < 0) m.boundaryPatch[f] = patch(secs[faceSection[f]].name);

    // --- regions: the cell-centred field "region", in element-number order -------------------------
    int nsol = 0;
    ok(cg_nsols(fn, B, Z, &nsol), "solutions");
    for (int S = 1; S <= nsol; ++S) {
        CGNS_ENUMT(GridLocation_t) loc{};
        ok(cg_sol_info(fn, B, Z, S, name, &loc), "solution");
        if (loc != CGNS_ENUMV(CellCenter)) continue;
        const std::string sol = name;
        int nf = 0;
        ok(cg_nfields(fn, B, Z, S, &nf), "solution '" + sol + "'");
        for (int F = 1; F <= nf; ++F) {
            CGNS_ENUMT(DataType_t) type{};
            ok(cg_field_info(fn, B, Z, S, F, &type, name), "solution '" + sol + "'");
            if (std::string(name) != "region") continue;
            int dim = 0;
            cgsize_t dims[3] = {};
            ok(cg_sol_size(fn, B, Z, S, &dim, dims), "solution '" + sol + "'");
            if (dim != 1 || dims[0] != nc)
                throw fail("field 'region' of solution '" + sol + "' holds " + std::to_string(dim == 1 ? dims[0] : 0) +
                           " values for " + std::to_string(nc) + " cells");
            std::vector<double> r(static_cast<std::size_t>(nc));
            cgsize_t lo = 1, hi = nc;
            ok(cg_field_read(fn, B, Z, S, "region", CGNS_ENUMV(RealDouble), &lo, &hi, r.data()), "field 'region'");
            for (std::size_t c = 0; c < r.size(); ++c) {
                if (!(r[c] >= 0 && r[c] <= std::numeric_limits<Region>::max() && r[c] == std::floor(r[c])))
                    throw fail("field 'region' of cell " + std::to_string(c + 1) + " is " + shortest(r[c]) + ", not a region number");
                m.cellRegion[c] = static_cast<Region>(r[c]);
            }
            return m;
        }
    }
    return m;
}

} // namespace eiko
#endif // EIKO_HAVE_CGNS
