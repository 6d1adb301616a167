// eikomesh — a planar cut through a hybrid mesh, drawn as SVG, so the boundary layer can be seen
// without ParaView.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "mesh/HybridMesh.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace eiko {

using Vec2 = Eigen::Vector2d;

/// Orthonormal in-plane axes (u, v) of the plane with normal `normal`: u is `horizontal` projected
/// into the plane (normalised), v = n x u. When `horizontal` is zero or (nearly) parallel to the
/// normal, u is the projection of the coordinate axis least aligned with n (lowest index on ties).
/// Plane coordinates of a point x are ((x - point)·u, (x - point)·v).
void cutPlaneBasis(const Vec3& normal, const Vec3& horizontal, Vec3& u, Vec3& v);

/// The section of one cell by the plane: a convex polygon in plane coordinates, counter-clockwise
/// seen from the +normal side.
struct CutPolygon {
    std::size_t cell = 0;
    Region region = kCoreRegion;
    std::vector<Vec2> points;
};

/// Sections of every cell the plane (point, normal) crosses. A node exactly on the plane counts as
/// on the + side, so a face lying in the plane is drawn once (by the cell below it) and the
/// polygons tile the section without overlap. Each polygon is the convex hull of the plane's
/// crossings with the cell's edges: exact for tets and for prisms/pyramids/hexes with planar faces.
/// `horizontal` as in cutPlaneBasis. Throws InputError on a zero normal.
std::vector<CutPolygon> meshCut(const HybridMesh& mesh, const Vec3& point, const Vec3& normal,
                                const Vec3& horizontal = Vec3::Zero());

/// Signed area of a polygon (shoelace formula): positive when counter-clockwise.
double polygonArea(const std::vector<Vec2>& poly);

/// The horizontal meshCutSvg uses when none is given: of the x, y, z axes projected into the
/// plane, the one along which the section of `mesh` is longest (lowest index on ties).
Vec3 defaultCutHorizontal(const HybridMesh& mesh, const Vec3& point, const Vec3& normal);

struct MeshCutOptions {
    int widthPx = 960;            ///< SVG width; the height follows the aspect ratio of the window
    Vec3 horizontal = Vec3::Zero(); ///< in-plane direction drawn left-to-right; zero = the longest
                                    ///< extent of the section among the projected x, y, z axes
    bool hasZoom = false;         ///< draw only the window [zoomMin, zoomMax] (plane coordinates)
    Vec2 zoomMin = Vec2::Zero(), zoomMax = Vec2::Zero();
    bool legend = true;           ///< region colour legend and a scale bar
    std::string title;            ///< drawn above the section when not empty
};

/// SVG of the cells of `mesh` cut by the plane (point, normal): each cell the plane crosses drawn as
/// its cross-section polygon, coloured by region (layer k / core), so the boundary layer is visible
/// without ParaView. Optional zoom window (in plane coordinates, see cutPlaneBasis with the
/// `horizontal` actually used, which the SVG records in its <desc>). A standalone SVG document
/// (starts with "<svg"), well-formed XML. An empty section gives an SVG saying so.
std::string meshCutSvg(const HybridMesh& mesh, const Vec3& point, const Vec3& normal,
                       const MeshCutOptions& opt = {});

/// Colour of a region in the cut and report: layers run from dark blue (layer 1, at the wall) to
/// yellow-green; the core is light grey. `layers` = number of layers in the mesh.
std::string regionColour(Region region, int layers);

/// `s` with & < > " escaped for XML text and attribute values (SVG, XHTML).
std::string xmlEscape(const std::string& s);

} // namespace eiko
