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
    std::string n = name;
    for (auto& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (n.find("inlet") != std::string::npos || n.find("inflow") != std::string::npos) return CGNS_ENUMV(BCInflow);
    if (n.find("outlet") != std::string::npos || n.find("outflow") != std::string::npos) return CGNS_ENUMV(BCOutflow);
    if (n.find("farfield") != std::string::npos) return CGNS_ENUMV(BCFarfield);
    return foamPatchType(name) == "wall" ? CGNS_ENUMV(BCWall) : CGNS_ENUMV(BCGeneral);
}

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
        int B = 0, Z = 0, C = 0, S = 0;
        ok(cg_base_write(fn, "Base", 3, 3, &B), "base", path);
        cgsize_t size[3] = {static_cast<cgsize_t>(m.numPoints()), static_cast<cgsize_t>(m.numCells()), 0};
        ok(cg_zone_write(fn, B, "Zone", size, CGNS_ENUMV(Unstructured), &Z), "zone", path);
        std::vector<double> xyz(m.numPoints());
        const char* coordName[3] = {"CoordinateX", "CoordinateY", "CoordinateZ"};
        for (int k = 0; k < 3; ++k) {
            for (std::size_t i = 0; i < m.numPoints(); ++i) xyz[i] = m.points[i][k];
            ok(cg_coord_write(fn, B, Z, CGNS_ENUMV(RealDouble), coordName[k], xyz.data(), &C), "coordinates", path);
        }
        cgsize_t next = 1;
        std::vector<cgsize_t> conn;
        std::vector<double> region;
        region.reserve(m.numCells());
        const struct {
            CellType t;
            CGNS_ENUMT(ElementType_t) e;
            const char* name;
        } kinds[] = {{CellType::Tet, CGNS_ENUMV(TETRA_4), "Tetrahedra"},
                     {CellType::Pyramid, CGNS_ENUMV(PYRA_5), "Pyramids"},
                     {CellType::Wedge, CGNS_ENUMV(PENTA_6), "Prisms"},
                     {CellType::Hex, CGNS_ENUMV(HEXA_8), "Hexahedra"}};
        for (const auto& k : kinds) {
            conn.clear();
            cgsize_t count = 0;
            for (std::size_t c = 0; c < m.numCells(); ++c) {
                if (m.cellType[c] != k.t) continue;
                const std::int32_t* v = m.cell(c);
                for (int j = 0; j < cellNodeCount(k.t); ++j) conn.push_back(static_cast<cgsize_t>(v[j]) + 1);
                region.push_back(c < m.cellRegion.size() ? m.cellRegion[c] : 0);
                ++count;
            }
            if (!count) continue;
            ok(cg_section_write(fn, B, Z, k.name, k.e, next, next + count - 1, 0, conn.data(), &S), "cell section", path);
            next += count;
        }
        for (std::size_t p = 0; p < m.patchNames.size(); ++p) {
            const cgsize_t first = next;
            for (const int arity : {3, 4}) {
                conn.clear();
                cgsize_t count = 0;
                for (std::size_t f = 0; f < m.boundaryFaces.size(); ++f) {
                    const auto& F = m.boundaryFaces[f];
                    if (m.boundaryPatch[f] != static_cast<std::int32_t>(p) || Surface::arity(F) != arity) continue;
                    for (int j = 0; j < arity; ++j) conn.push_back(static_cast<cgsize_t>(F[j]) + 1);
                    ++count;
                }
                if (!count) continue;
                const std::string name = cgName(m.patchNames[p] + (arity == 3 ? "" : "_quads"));
                ok(cg_section_write(fn, B, Z, name.c_str(), arity == 3 ? CGNS_ENUMV(TRI_3) : CGNS_ENUMV(QUAD_4), next,
                                    next + count - 1, 0, conn.data(), &S),
                   "boundary section", path);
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
        int sol = 0, field = 0;
        ok(cg_sol_write(fn, B, Z, "CellData", CGNS_ENUMV(CellCenter), &sol), "solution", path);
        ok(cg_field_write(fn, B, Z, sol, CGNS_ENUMV(RealDouble), "region", region.data(), &field), "region field", path);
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
