// eikomesh — readSurface / writeSurface: format dispatch by extension, welding, atomic writers.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/SurfaceIO.h"

#include "common/AtomicFile.h"
#include "common/Error.h"
#include "common/Log.h"
#include "common/Text.h"
#include "io/SurfaceReaders.h"
#include "surface/Weld.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>

namespace eiko {
namespace {

std::string lowerExtension(const std::string& path)
{
    return lowerAscii(std::filesystem::path(path).extension().string());
}

void checkWritable(const Surface& s, const std::string& path)
{
    if (s.faces.empty()) throw InputError(path, "refusing to write a surface without faces");
    if (s.facePatch.size() != s.faces.size()) throw InputError(path, "surface has no patch id per face");
    for (const auto& f : s.faces)
        for (int k = 0; k < Surface::arity(f); ++k)
            if (f[k] < 0 || static_cast<std::size_t>(f[k]) >= s.points.size())
                throw InputError(path, "surface has a face with an invalid point index");
    for (std::int32_t p : s.facePatch)
        if (p < 0 || static_cast<std::size_t>(p) >= s.patchNames.size())
            throw InputError(path, "surface has a face with an invalid patch id");
}

/// Patch names safe for one-word keywords (STL solid, OBJ g): whitespace replaced by '_'.
std::string oneWord(std::string n)
{
    for (char& c : n)
        if (std::isspace(static_cast<unsigned char>(c))) c = '_';
    return n.empty() ? std::string(detail::kDefaultPatch) : n;
}

void writeStl(const Surface& s, std::ostream& out)
{
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    for (std::size_t p = 0; p < s.patchNames.size(); ++p) {
        const std::string name = oneWord(s.patchNames[p]);
        out << "solid " << name << "\n";
        for (std::size_t f = 0; f < s.faces.size(); ++f) {
            if (s.facePatch[f] != static_cast<std::int32_t>(p)) continue;
            const auto& q = s.faces[f];
            // STL holds triangles only: a quad goes out as its two triangles (0,1,2), (0,2,3).
            for (int t = 0; t < (Surface::isQuad(q) ? 2 : 1); ++t) {
                const Vec3& a = s.points[q[0]];
                const Vec3& b = s.points[q[1 + t]];
                const Vec3& c = s.points[q[2 + t]];
                Vec3 n = (b - a).cross(c - a);
                if (n.norm() > 0) n.normalize();
                out << "  facet normal " << n.x() << " " << n.y() << " " << n.z() << "\n    outer loop\n";
                for (const Vec3* v : {&a, &b, &c}) out << "      vertex " << v->x() << " " << v->y() << " " << v->z() << "\n";
                out << "    endloop\n  endfacet\n";
            }
        }
        out << "endsolid " << name << "\n";
    }
}

void writeObj(const Surface& s, std::ostream& out)
{
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    out << "# eikomesh surface: " << s.points.size() << " vertices, " << s.faces.size() << " faces\n";
    for (const Vec3& p : s.points) out << "v " << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (std::size_t p = 0; p < s.patchNames.size(); ++p) {
        out << "g " << oneWord(s.patchNames[p]) << "\n";
        for (std::size_t f = 0; f < s.faces.size(); ++f) {
            if (s.facePatch[f] != static_cast<std::int32_t>(p)) continue;
            out << "f";
            for (int k = 0; k < Surface::arity(s.faces[f]); ++k) out << " " << s.faces[f][k] + 1;
            out << "\n";
        }
    }
}

void writeOff(const Surface& s, std::ostream& out)
{
    out << std::setprecision(std::numeric_limits<double>::max_digits10);
    out << "OFF\n" << s.points.size() << " " << s.faces.size() << " 0\n";
    for (const Vec3& p : s.points) out << p.x() << " " << p.y() << " " << p.z() << "\n";
    for (const auto& f : s.faces) {
        out << Surface::arity(f);
        for (int k = 0; k < Surface::arity(f); ++k) out << " " << f[k];
        out << "\n";
    }
}

} // namespace

Surface readSurface(const std::string& path, const ReadOptions& options)
{
    if (std::filesystem::is_directory(path)) throw InputError(path, "is a directory, not a surface file");
    const std::string ext = lowerExtension(path);
    Surface s;
    if (ext == ".stl") s = detail::readStl(path);
    else if (ext == ".obj") s = detail::readObj(path);
    else if (ext == ".off") s = detail::readOff(path);
    else if (ext == ".ply") s = detail::readPly(path);
    else
        throw InputError(path, "unknown surface format '" + ext + "' (expected .stl, .obj, .off or .ply)");
    s.source = path;
    // Every length downstream (weld tolerance, voxel, sizes, volumes as their cubes) derives from the
    // diagonal; beyond 1e±60 its cube leaves a double's range, and -1e308 .. 1e308 overflows it outright.
    const double diagonal = s.diagonal();
    if (!std::isfinite(diagonal))
        throw InputError(path, "the coordinates span more than a double can hold (the bounding box's diagonal overflows); rescale the surface");
    if (diagonal > 0 && (diagonal > 1e60 || diagonal < 1e-60)) {
        std::ostringstream msg;
        msg << "the bounding box's diagonal " << diagonal << " is outside the supported 1e-60 .. 1e60; rescale the surface";
        throw InputError(path, msg.str());
    }
    if (options.weldTolerance >= 0) {
        std::size_t dropped = 0;
        weldPoints(s, options.weldTolerance * diagonal, &dropped);
        if (dropped)
            logInfo(path + ": dropped " + std::to_string(dropped) +
                    " zero-area faces the weld collapsed to a segment or a point (two or more corners at one point)");
        if (const std::size_t repeated = dropRepeatedFaces(s))
            logInfo(path + ": dropped " + std::to_string(repeated) + " faces that repeat an earlier face (same points, same orientation)");
    }
    return s;
}

void writeSurface(const Surface& surface, const std::string& path)
{
    const std::string ext = lowerExtension(path);
    void (*writer)(const Surface&, std::ostream&) = nullptr;
    if (ext == ".stl") writer = writeStl;
    else if (ext == ".obj") writer = writeObj;
    else if (ext == ".off") writer = writeOff;
    else throw InputError(path, "cannot write surface format '" + ext + "' (expected .stl, .obj or .off)");
    checkWritable(surface, path);
    writeFileAtomically(path, [&](std::ofstream& out) { writer(surface, out); });
}

} // namespace eiko
