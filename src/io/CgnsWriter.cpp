// eikomesh — CGNS writer (CGNS/SIDS unstructured zone, through the CGNS mid-level library, libcgns-dev).
// SPDX-License-Identifier: AGPL-3.0-or-later
//
// One base, one unstructured zone: GridCoordinates (double), one Elements_t section per cell kind
// (TETRA_4, PYRA_5, PENTA_6, HEXA_8: SIDS node orders, which are HybridMesh's), then per patch one
// section of its boundary faces (TRI_3 and/or QUAD_4, contiguous) and a BC_t over them by PointRange
// at FaceCenter (SIDS §9.3, the CGNS 3.x way of pointing at boundary elements), BCWall / BCInflow /
// BCOutflow / BCFarfield by the patch's name. Cells are numbered by kind, so their order is not the
// mesh's; the FlowSolution "CellData" carries each cell's region (0 core, k layer k) in that order.
#ifdef EIKO_HAVE_CGNS // without libcgns-dev this file is empty and writeMesh refuses .cgns
#include "io/MeshIO.h"

#include "common/Error.h"
#include "common/Text.h"

#include <cgnslib.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace eiko {
namespace {

/// Throws "<path>: cannot write CGNS (<step>: <library message>)".
void ok(int status, const char* what, const std::string& path)
{
    if (status != CG_OK)
        throw std::runtime_error(path + ": cannot write CGNS (" + what + ": " + cg_get_error() + ")");
}

CGNS_ENUMT(BCType_t) bcType(const std::string& name)
{
    const std::string n = lowerAscii(name);
    if (n.find("inlet") != std::string::npos || n.find("inflow") != std::string::npos) return CGNS_ENUMV(BCInflow);
    if (n.find("outlet") != std::string::npos || n.find("outflow") != std::string::npos) return CGNS_ENUMV(BCOutflow);
    if (n.find("farfield") != std::string::npos) return CGNS_ENUMV(BCFarfield);
    return foamPatchType(name) == "wall" ? CGNS_ENUMV(BCWall) : CGNS_ENUMV(BCGeneral);
}

/// Entries per partial write.
constexpr std::size_t kChunk = std::size_t(1) << 16; // 2 MiB of hexahedra: faster than 1 M (cache), and bounded

/// One Elements_t section of `count` elements numbered from `first`, filled in order by add(), written by
/// partial writes of kChunk elements; with a solution index, each element's region goes to the "region" field
/// at the same (cell) numbers.
class SectionWriter {
public:
    SectionWriter(int fn, int B, int Z, const std::string& name, CGNS_ENUMT(ElementType_t) type, cgsize_t first,
                  cgsize_t count, int sol, const std::string& path)
        : fn_(fn), B_(B), Z_(Z), sol_(sol), first_(first), path_(path)
    {
        ok(cg_section_partial_write(fn, B, Z, name.c_str(), type, first, first + count - 1, 0, &S_), "section", path);
    }
    void add(const std::int32_t* v, int n, Region region)
    {
        for (int j = 0; j < n; ++j) conn_.push_back(static_cast<cgsize_t>(v[j]) + 1);
        region_.push_back(region);
        if (region_.size() == kChunk) flush();
    }
    void flush()
    {
        if (region_.empty()) return;
        cgsize_t last = first_ + static_cast<cgsize_t>(region_.size()) - 1;
        ok(cg_elements_partial_write(fn_, B_, Z_, S_, first_, last, conn_.data()), "section", path_);
        if (sol_ > 0) {
            int field = 0;
            ok(cg_field_partial_write(fn_, B_, Z_, sol_, CGNS_ENUMV(RealDouble), "region", &first_, &last, region_.data(),
                                      &field),
               "region field", path_);
        }
        first_ = last + 1;
        conn_.clear();
        region_.clear();
    }

private:
    int fn_, B_, Z_, sol_, S_ = 0;
    cgsize_t first_;
    std::string path_;
    std::vector<cgsize_t> conn_;
    std::vector<double> region_;
};

/// CGNS names are at most 32 characters.
std::string cgName(const std::string& s) { return s.substr(0, 32); }

} // namespace

void writeCgns(const HybridMesh& m, const std::string& path)
{
    // The library writes to a file name: write a sibling temporary, then rename over the target.
    const fs::path target(path);
    const fs::path tmp = target.parent_path() / (".tmp." + target.filename().string() + "." + std::to_string(::getpid()));
    int fn = -1;
    try {
        ok(cg_open(tmp.c_str(), CG_MODE_WRITE, &fn), "open", path);
        int B = 0, Z = 0, C = 0;
        ok(cg_base_write(fn, "Base", 3, 3, &B), "base", path);
        cgsize_t size[3] = {static_cast<cgsize_t>(m.numPoints()), static_cast<cgsize_t>(m.numCells()), 0};
        ok(cg_zone_write(fn, B, "Zone", size, CGNS_ENUMV(Unstructured), &Z), "zone", path);
        // Every array goes through partial writes of kChunk entries: the writer's memory is bounded, not a
        // copy of the connectivity (issue #7; 105 M cells would be ~2 GB of cgsize_t).
        std::vector<double> xyz;
        const char* coordName[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
        for (int k = 0; k < 3; ++k) {
            for (std::size_t i0 = 0; i0 < m.numPoints(); i0 += kChunk) {
                const std::size_t i1 = std::min(m.numPoints(), i0 + kChunk);
                xyz.clear();
                for (std::size_t i = i0; i < i1; ++i) xyz.push_back(m.points[i][k]);
                const cgsize_t lo = static_cast<cgsize_t>(i0 + 1), hi = static_cast<cgsize_t>(i1);
                ok(cg_coord_partial_write(fn, B, Z, CGNS_ENUMV(RealDouble), coordName[k], &lo, &hi, xyz.data(), &C),
                   "coordinates", path);
            }
        }
        cgsize_t next = 1;
        int sol = 0;
        ok(cg_sol_write(fn, B, Z, "CellData", CGNS_ENUMV(CellCenter), &sol), "solution", path);
        const struct {
            CellType t;
            CGNS_ENUMT(ElementType_t) e;
            const char* name;
        } kinds[] = {{CellType::Tet, CGNS_ENUMV(TETRA_4), "Tetrahedra"},
                     {CellType::Pyramid, CGNS_ENUMV(PYRA_5), "Pyramids"},
                     {CellType::Wedge, CGNS_ENUMV(PENTA_6), "Prisms"},
                     {CellType::Hex, CGNS_ENUMV(HEXA_8), "Hexahedra"}};
        for (const auto& k : kinds) {
            const auto count = static_cast<cgsize_t>(std::count(m.cellType.begin(), m.cellType.end(), k.t));
            if (!count) continue;
            SectionWriter w(fn, B, Z, k.name, k.e, next, count, sol, path);
            for (std::size_t c = 0; c < m.numCells(); ++c)
                if (m.cellType[c] == k.t) w.add(m.cell(c), cellNodeCount(k.t), c < m.cellRegion.size() ? m.cellRegion[c] : 0);
            w.flush();
            next += count;
        }
        for (std::size_t p = 0; p < m.patchNames.size(); ++p) {
            const cgsize_t first = next;
            for (const int arity : {3, 4}) {
                auto inPatch = [&](std::size_t f) {
                    return m.boundaryPatch[f] == static_cast<std::int32_t>(p) && Surface::arity(m.boundaryFaces[f]) == arity;
                };
                cgsize_t count = 0;
                for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) count += inPatch(f);
                if (!count) continue;
                SectionWriter w(fn, B, Z, cgName(m.patchNames[p] + (arity == 3 ? "" : "_quads")),
                                arity == 3 ? CGNS_ENUMV(TRI_3) : CGNS_ENUMV(QUAD_4), next, count, 0, path);
                for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f)
                    if (inPatch(f)) w.add(m.boundaryFaces[f].data(), arity, 0);
                w.flush();
                next += count;
            }
            if (next == first) continue;
            cgsize_t range[2] = {first, next - 1};
            int bc = 0;
            ok(cg_boco_write(fn, B, Z, cgName(m.patchNames[p]).c_str(), bcType(m.patchNames[p]), CGNS_ENUMV(PointRange), 2,
                             range, &bc),
               "boundary condition", path);
            ok(cg_boco_gridlocation_write(fn, B, Z, bc, CGNS_ENUMV(FaceCenter)), "boundary location", path);
        }
        ok(cg_close(fn), "close", path);
        fn = -1;
        fs::rename(tmp, target);
    } catch (...) {
        if (fn >= 0) cg_close(fn);
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

} // namespace eiko
#endif // EIKO_HAVE_CGNS
