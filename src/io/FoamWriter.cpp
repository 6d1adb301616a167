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

struct Face {
    std::array<std::int32_t, 4> v; ///< oriented out of the owner
    std::int32_t owner = -1, neighbour = -1;
    std::int32_t patch = -1;
};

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

void writeLabels(std::ostream& o, const std::vector<std::int32_t>& v)
{
    o << v.size() << "\n(\n";
    char buf[32];
    for (auto x : v) {
        char* p = std::to_chars(buf, buf + sizeof buf, x).ptr;
        *p++ = '\n';
        o.write(buf, p - buf);
    }
    o << ")\n";
}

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
    std::string n = name;
    for (auto& c : n) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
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

    // --- faces: sorted (nodes, cell) entries; equal faces become neighbours, the lower cell owns --
    struct Entry {
        Key key;
        std::int32_t cell;
        std::uint8_t face;
    };
    std::vector<Entry> entries;
    entries.reserve(mesh.numCells() * 4);
    for (std::size_t c = 0; c < mesh.numCells(); ++c) {
        const auto& T = cellFaces(mesh.cellType[c]);
        const auto* cv = mesh.cell(c);
        for (int f = 0; f < T.numFaces; ++f) {
            std::int32_t v[4] = {-1, -1, -1, -1};
            for (int k = 0; k < T.faceSize[f]; ++k) v[k] = cv[T.node[f][k]];
            entries.push_back({keyOf(v, T.faceSize[f]), static_cast<std::int32_t>(c), static_cast<std::uint8_t>(f)});
        }
    }
    std::sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
        return a.key != b.key ? a.key < b.key : a.cell < b.cell;
    });
    std::vector<Face> faces;
    faces.reserve(entries.size() / 2 + 16);
    for (std::size_t i = 0; i < entries.size();) {
        std::size_t j = i + 1;
        while (j < entries.size() && entries[j].key == entries[i].key) ++j;
        if (j - i > 2)
            throw MeshingError("OpenFOAM writer: a face is shared by " + std::to_string(j - i) + " cells (cell " +
                               std::to_string(entries[i].cell) + "); run `eikomesh check`");
        const Entry& o = entries[i];
        const auto& T = cellFaces(mesh.cellType[o.cell]);
        Face F;
        F.v = {-1, -1, -1, -1};
        for (int k = 0; k < T.faceSize[o.face]; ++k) F.v[k] = mesh.cell(o.cell)[T.node[o.face][k]];
        F.owner = o.cell;
        if (j - i == 2) {
            if (entries[i + 1].cell == o.cell)
                throw MeshingError("OpenFOAM writer: cell " + std::to_string(o.cell) + " has two equal faces");
            F.neighbour = entries[i + 1].cell;
        }
        faces.push_back(F);
        i = j;
    }
    std::vector<Entry>().swap(entries);
    std::unordered_map<Key, std::int32_t, KeyHash> bpatch;
    bpatch.reserve(mesh.boundaryFaces.size());
    for (std::size_t b = 0; b < mesh.boundaryFaces.size(); ++b)
        bpatch[keyOf(mesh.boundaryFaces[b].data(), Surface::arity(mesh.boundaryFaces[b]))] = mesh.boundaryPatch[b];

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
    std::int32_t defaultPatch = -1;
    std::size_t numDefault = 0, numInternal = 0;
    for (auto& F : faces) {
        if (F.neighbour >= 0) {
            ++numInternal;
            continue;
        }
        auto it = bpatch.find(keyOf(F.v.data(), F.v[3] >= 0 ? 4 : 3));
        if (it != bpatch.end()) {
            F.patch = it->second;
        } else {
            if (defaultPatch < 0) {
                patchNames.push_back("defaultFaces");
                defaultPatch = static_cast<std::int32_t>(patchNames.size() - 1);
            }
            F.patch = defaultPatch;
            ++numDefault;
        }
    }
    if (numDefault)
        logWarning("OpenFOAM writer: " + std::to_string(numDefault) +
                   " cell faces are on no boundary patch; written to patch 'defaultFaces'");

    // Internal faces by (owner, neighbour), then boundary faces by patch (stable: keeps cell order).
    std::stable_sort(faces.begin(), faces.end(), [](const Face& a, const Face& b) {
        const bool ai = a.neighbour >= 0, bi = b.neighbour >= 0;
        if (ai != bi) return ai;
        if (ai) return a.owner != b.owner ? a.owner < b.owner : a.neighbour < b.neighbour;
        return a.patch < b.patch;
    });
    std::vector<std::size_t> patchStart(patchNames.size(), 0), patchSize(patchNames.size(), 0);
    for (std::size_t f = numInternal; f < faces.size(); ++f) ++patchSize[faces[f].patch];
    std::size_t start = numInternal;
    for (std::size_t p = 0; p < patchNames.size(); ++p) patchStart[p] = start, start += patchSize[p];

    const std::string note = "nPoints:" + std::to_string(mesh.numPoints()) + "  nCells:" + std::to_string(mesh.numCells()) +
                             "  nFaces:" + std::to_string(faces.size()) + "  nInternalFaces:" + std::to_string(numInternal);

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
            o << faces.size() << "\n(\n";
            char buf[128];
            for (const auto& F : faces) {
                const int n = F.v[3] >= 0 ? 4 : 3;
                char* e = buf;
                *e++ = static_cast<char>('0' + n);
                *e++ = '(';
                for (int k = 0; k < n; ++k) {
                    e = std::to_chars(e, buf + sizeof buf, F.v[k]).ptr;
                    *e++ = k + 1 < n ? ' ' : ')';
                }
                *e++ = '\n';
                o.write(buf, e - buf);
            }
            o << ")\n";
        });
        writeFileAtomically(dir + "/owner", [&](std::ofstream& o) {
            header(o, "labelList", "owner", note);
            std::vector<std::int32_t> v(faces.size());
            for (std::size_t f = 0; f < faces.size(); ++f) v[f] = faces[f].owner;
            writeLabels(o, v);
        });
        writeFileAtomically(dir + "/neighbour", [&](std::ofstream& o) {
            header(o, "labelList", "neighbour", note);
            std::vector<std::int32_t> v(numInternal);
            for (std::size_t f = 0; f < numInternal; ++f) v[f] = faces[f].neighbour;
            writeLabels(o, v);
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
