// eikomesh — OpenFOAM polyMesh writer (points, faces, owner, neighbour, boundary; ascii).
// Format: OpenFOAM user guide §5.1 "Mesh description" (v1912): faces are ordered internal first in
// upper-triangular order, then boundary faces grouped by patch; a face's normal (right-hand rule)
// points from owner to neighbour, out of the domain on the boundary; owner < neighbour.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/MeshIO.h"

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "common/Keys.h"
#include "common/Log.h"
#include "common/Text.h"
#include "mesh/FaceNeighbours.h"
#include "mesh/MeshCheck.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unordered_map>

namespace fs = std::filesystem;

namespace eiko {

namespace {

using Key = FaceKey;
using KeyHash = FaceKeyHash;
inline Key keyOf(const std::int32_t* v, int n) { return faceKey(v, n); }

void header(std::ostream& o, const char* cls, const char* object, const std::string& note = {})
{
    o << "/*--------------------------------*- C++ -*----------------------------------*\\\n"
         "  written by eikomesh\n"
         "\\*---------------------------------------------------------------------------*/\n"
         "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       "
      << cls << ";\n";
    if (!note.empty()) o << "    note        \"" << note << "\";\n";
    o << "    location    \"constant/polyMesh\";\n    object      " << object << ";\n}\n\n";
}

/// An OpenFOAM labelList streamed out: "N\n(\n", a label per line, ")\n" when destroyed.
class LabelWriter {
public:
    LabelWriter(std::ostream& o, std::size_t n) : o_(o) { o_ << n << "\n(\n"; }
    ~LabelWriter() { o_ << ")\n"; }
    void put(std::int32_t x)
    {
        char buf[16];
        char* p = std::to_chars(buf, buf + sizeof buf, x).ptr;
        *p++ = '\n';
        o_.write(buf, p - buf);
    }

private:
    std::ostream& o_;
};

void writeControlDict(const std::string& path)
{
    writeFileAtomically(path, [](std::ofstream& o) {
        o << "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
             "    object      controlDict;\n}\n\n"
             "application     simpleFoam;\nstartFrom       startTime;\nstartTime       0;\nstopAt          endTime;\n"
             "endTime         1;\ndeltaT          1;\nwriteControl    timeStep;\nwriteInterval   1;\n"
             "purgeWrite      0;\nwriteFormat     ascii;\nwritePrecision  12;\nwriteCompression off;\n"
             "timeFormat      general;\ntimePrecision   6;\nrunTimeModifiable false;\n";
    });
}

/// checkMesh (and any solver) needs system/fvSchemes and fvSolution; minimal ones when absent.
void writeSystemDicts(const std::string& system)
{
    auto dict = [](const char* object, const char* body) {
        return std::string("FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n"
                           "    object      ") + object + ";\n}\n\n" + body;
    };
    if (!fs::exists(system + "/fvSchemes"))
        writeFileAtomically(system + "/fvSchemes", [&](std::ofstream& o) {
            o << dict("fvSchemes",
                      "ddtSchemes { default steadyState; }\ngradSchemes { default Gauss linear; }\n"
                      "divSchemes { default none; }\nlaplacianSchemes { default Gauss linear corrected; }\n"
                      "interpolationSchemes { default linear; }\nsnGradSchemes { default corrected; }\n");
        });
    if (!fs::exists(system + "/fvSolution"))
        writeFileAtomically(system + "/fvSolution", [&](std::ofstream& o) { o << dict("fvSolution", "solvers {}\n"); });
}

} // namespace

std::string foamPatchType(const std::string& name)
{
    const std::string n = lowerAscii(name);
    for (const char* w : {"inlet", "outlet", "farfield", "far_field", "freestream", "inflow", "outflow",
                          "atmosphere", "open", "ambient"})
        if (n.find(w) != std::string::npos) return "patch";
    return "wall";
}

void writeFoamCase(const HybridMesh& mesh, const std::string& path)
{
    std::string p = path;
    while (p.size() > 1 && p.back() == '/') p.pop_back();
    const bool polyMeshOnly = fs::path(p).filename() == "polyMesh";
    const std::string polyDir = polyMeshOnly ? p : p + "/constant/polyMesh";

    // --- faces: the cell across each cell face; the lower cell owns (no table of all faces: ~40 B per
    // cell, issue #7) ----------------------------------------------------------------------------
    std::int64_t shared3 = -1;
    const std::vector<std::int32_t> nb = faceNeighbours(mesh, &shared3);
    if (shared3 >= 0)
        throw MeshingError("OpenFOAM writer: a face of cell " + std::to_string(shared3) +
                           " is shared by three or more cells; run `eikomesh check`");
    std::unordered_map<Key, std::int32_t, KeyHash> bpatch;
    bpatch.reserve(mesh.boundaryFaces.size());
    for (std::size_t b = 0; b < mesh.boundaryFaces.size(); ++b)
        bpatch[keyOf(mesh.boundaryFaces[b].data(), Surface::arity(mesh.boundaryFaces[b]))] = mesh.boundaryPatch[b];
    auto faceNodes = [&](std::int32_t c, int f, std::int32_t* v) { // oriented out of c
        const auto& T = cellFaces(mesh.cellType[c]);
        for (int k = 0; k < T.faceSize[f]; ++k) v[k] = mesh.cell(c)[T.node[f][k]];
        return T.faceSize[f];
    };
    // OpenFOAM words: no blanks, quotes, braces, parentheses, semicolons or slashes; unique.
    std::vector<std::string> patchNames;
    for (std::size_t q = 0; q < mesh.patchNames.size(); ++q) {
        std::string w;
        for (char ch : mesh.patchNames[q])
            w += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.') ? ch : '_';
        if (w.empty() || !std::isalpha(static_cast<unsigned char>(w[0]))) w = "patch_" + w;
        std::string u = w;
        for (int k = 1; std::find(patchNames.begin(), patchNames.end(), u) != patchNames.end(); ++k)
            u = w + "_" + std::to_string(k);
        patchNames.push_back(u);
    }
    // Boundary cell faces by patch (cell order within a patch); internal ones are counted, then written
    // cell by cell in upper-triangular order straight from `nb`.
    struct BoundaryFace {
        std::int32_t cell;
        std::int32_t patch;
        std::uint8_t face;
    };
    std::vector<BoundaryFace> boundary;
    boundary.reserve(mesh.boundaryFaces.size());
    std::int32_t defaultPatch = -1;
    std::size_t numDefault = 0, numInternal = 0;
    for (std::size_t c = 0; c < mesh.numCells(); ++c) {
        const int nf = cellFaces(mesh.cellType[c]).numFaces;
        for (int f = 0; f < nf; ++f) {
            const std::int32_t d = nb[mesh.cellOffset[c] + f];
            if (d >= 0) {
                numInternal += static_cast<std::size_t>(d) > c;
                continue;
            }
            std::int32_t v[4];
            const int n = faceNodes(static_cast<std::int32_t>(c), f, v);
            auto it = bpatch.find(keyOf(v, n));
            std::int32_t patch;
            if (it != bpatch.end()) {
                patch = it->second;
            } else {
                if (defaultPatch < 0) {
                    patchNames.push_back("defaultFaces");
                    defaultPatch = static_cast<std::int32_t>(patchNames.size() - 1);
                }
                patch = defaultPatch;
                ++numDefault;
            }
            boundary.push_back({static_cast<std::int32_t>(c), patch, static_cast<std::uint8_t>(f)});
        }
    }
    std::unordered_map<Key, std::int32_t, KeyHash>().swap(bpatch);
    if (numDefault)
        logWarning("OpenFOAM writer: " + std::to_string(numDefault) +
                   " cell faces are on no boundary patch; written to patch 'defaultFaces'");
    std::stable_sort(boundary.begin(), boundary.end(), [](const BoundaryFace& a, const BoundaryFace& b) { return a.patch < b.patch; });
    std::vector<std::size_t> patchStart(patchNames.size(), 0), patchSize(patchNames.size(), 0);
    for (const auto& B : boundary) ++patchSize[B.patch];
    std::size_t start = numInternal;
    for (std::size_t p = 0; p < patchNames.size(); ++p) patchStart[p] = start, start += patchSize[p];
    const std::size_t numFaces = numInternal + boundary.size();
    // Every internal face once, in upper-triangular order: cell c's faces towards higher cells, by neighbour.
    auto forInternal = [&](auto&& visit) {
        std::pair<std::int32_t, int> mine[6];
        for (std::size_t c = 0; c < mesh.numCells(); ++c) {
            const int nf = cellFaces(mesh.cellType[c]).numFaces;
            int m = 0;
            for (int f = 0; f < nf; ++f) {
                const std::int32_t d = nb[mesh.cellOffset[c] + f];
                if (d >= 0 && static_cast<std::size_t>(d) > c) mine[m++] = {d, f};
            }
            for (int i = 1; i < m; ++i) // insertion sort (std::sort trips GCC's -Warray-bounds on 6)
                for (int j = i; j > 0 && mine[j] < mine[j - 1]; --j) std::swap(mine[j], mine[j - 1]);
            for (int k = 0; k < m; ++k) visit(static_cast<std::int32_t>(c), mine[k].second, mine[k].first);
        }
    };

    const std::string note = "nPoints:" + std::to_string(mesh.numPoints()) + "  nCells:" + std::to_string(mesh.numCells()) +
                             "  nFaces:" + std::to_string(numFaces) + "  nInternalFaces:" + std::to_string(numInternal);

    writeDirectoryAtomically(polyDir, [&](const std::string& dir) {
        writeFileAtomically(dir + "/points", [&](std::ofstream& o) {
            header(o, "vectorField", "points");
            o << mesh.numPoints() << "\n(\n";
            char buf[128];
            for (const auto& q : mesh.points) {
                char* e = buf;
                *e++ = '(';
                for (int k = 0; k < 3; ++k) {
                    e = std::to_chars(e, buf + sizeof buf, q[k]).ptr;
                    *e++ = k < 2 ? ' ' : ')';
                }
                *e++ = '\n';
                o.write(buf, e - buf);
            }
            o << ")\n";
        });
        writeFileAtomically(dir + "/faces", [&](std::ofstream& o) {
            header(o, "faceList", "faces");
            o << numFaces << "\n(\n";
            char buf[128];
            auto put = [&](std::int32_t c, int f) {
                std::int32_t v[4];
                const int n = faceNodes(c, f, v);
                char* e = buf;
                *e++ = static_cast<char>('0' + n);
                *e++ = '(';
                for (int k = 0; k < n; ++k) {
                    e = std::to_chars(e, buf + sizeof buf, v[k]).ptr;
                    *e++ = k + 1 < n ? ' ' : ')';
                }
                *e++ = '\n';
                o.write(buf, e - buf);
            };
            forInternal([&](std::int32_t c, int f, std::int32_t) { put(c, f); });
            for (const auto& B : boundary) put(B.cell, B.face);
            o << ")\n";
        });
        writeFileAtomically(dir + "/owner", [&](std::ofstream& o) {
            header(o, "labelList", "owner", note);
            LabelWriter w(o, numFaces);
            forInternal([&](std::int32_t c, int, std::int32_t) { w.put(c); });
            for (const auto& B : boundary) w.put(B.cell);
        });
        writeFileAtomically(dir + "/neighbour", [&](std::ofstream& o) {
            header(o, "labelList", "neighbour", note);
            LabelWriter w(o, numInternal);
            forInternal([&](std::int32_t, int, std::int32_t d) { w.put(d); });
        });
        writeFileAtomically(dir + "/boundary", [&](std::ofstream& o) {
            header(o, "polyBoundaryMesh", "boundary");
            o << patchNames.size() << "\n(\n";
            for (std::size_t q = 0; q < patchNames.size(); ++q) {
                const std::string type = foamPatchType(patchNames[q]);
                o << "    " << patchNames[q] << "\n    {\n        type            " << type << ";\n";
                if (type == "wall") o << "        inGroups        List<word> 1(wall);\n";
                o << "        nFaces          " << patchSize[q] << ";\n        startFace       " << patchStart[q]
                  << ";\n    }\n";
            }
            o << ")\n";
        });
    });
    if (!polyMeshOnly) {
        fs::create_directories(p + "/system");
        if (!fs::exists(p + "/system/controlDict")) writeControlDict(p + "/system/controlDict");
        writeSystemDicts(p + "/system");
    }
}

} // namespace eiko
