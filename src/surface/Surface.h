// eikomesh — Surface: the plain data every pipeline stage consumes.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry> // cross products

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace eiko {

using Vec3 = Eigen::Vector3d;

/// A closed boundary surface made of triangles and quads.
///
/// faces[f] holds 3 or 4 point indices (a triangle has faces[f][3] == -1), counter-clockwise seen
/// from outside the solid, i.e. the right-hand normal points out of the enclosed volume.
/// facePatch[f] indexes patchNames. `source` names the file it came from, for error messages.
struct Surface {
    using Face = std::array<std::int32_t, 4>;

    std::vector<Vec3> points;
    std::vector<Face> faces;
    std::vector<std::int32_t> facePatch;
    std::vector<std::string> patchNames;
    std::string source;

    static bool isQuad(const Face& f) { return f[3] >= 0; }
    static int arity(const Face& f) { return isQuad(f) ? 4 : 3; }

    std::size_t numPoints() const { return points.size(); }
    std::size_t numFaces() const { return faces.size(); }
    std::size_t numTriangles() const;
    std::size_t numQuads() const { return numFaces() - numTriangles(); }
    std::size_t numPatches() const { return patchNames.size(); }

    /// Axis-aligned bounding box of the points; (0,0,0)-(0,0,0) when empty.
    void bounds(Vec3& lo, Vec3& hi) const;
    double diagonal() const;

    /// Area-weighted (unnormalised) face normal: for a quad, half the cross product of its
    /// diagonals (exact for planar quads, the vector area otherwise).
    Vec3 faceAreaVector(std::size_t f) const;
    double faceArea(std::size_t f) const { return faceAreaVector(f).norm(); }
    Vec3 faceCentroid(std::size_t f) const;
    double faceLongestEdge(std::size_t f) const;

    /// Signed enclosed volume by the divergence theorem: positive when oriented outward.
    double signedVolume() const;

    /// Index of a patch by name, or -1.
    int patchIndex(const std::string& name) const;
};

/// "(x, y, z)" with 6 significant digits: how messages name a location.
std::string formatPoint(const Vec3& p);

} // namespace eiko
