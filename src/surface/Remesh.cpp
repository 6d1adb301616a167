// eikomesh — isotropic remeshing through CGAL (see Remesh.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/Remesh.h"
#include "surface/AabbTree.h"
#include "surface/Caps.h"
#include "surface/ClosestPoints.h"
#include "surface/Defeature.h"
#include "surface/SurfaceCheck.h"

#include "surface/SelfIntersection.h"
#include "surface/UnionFind.h"

#include "common/Error.h"
#include "common/Keys.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_set>

namespace eiko {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using VD = Mesh::Vertex_index;
using FD = Mesh::Face_index;
using ED = Mesh::Edge_index;

Vec3 toVec(const K::Point_3& p) { return {p.x(), p.y(), p.z()}; }

double aspectOf(const Vec3& a, const Vec3& b, const Vec3& c)
{
    const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    const double twiceArea = (b - a).cross(c - a).norm();
    return twiceArea > 0 ? l2 / twiceArea : std::numeric_limits<double>::infinity();
}

} // namespace

double triangleAspect(const Surface& s, std::size_t f)
{
    const auto& F = s.faces[f];
    const auto& p = s.points;
    double a = aspectOf(p[F[0]], p[F[1]], p[F[2]]);
    if (Surface::isQuad(F)) a = std::max(a, aspectOf(p[F[0]], p[F[2]], p[F[3]]));
    return a;
}

double farthestPointDistance(const Surface& from, const Surface& to, Vec3* where)
{
    std::vector<K::Triangle_3> tris;
    tris.reserve(to.numFaces() * 2);
    auto P = [&](std::int32_t i) { return K::Point_3(to.points[i].x(), to.points[i].y(), to.points[i].z()); };
    for (const auto& F : to.faces) {
        tris.emplace_back(P(F[0]), P(F[1]), P(F[2]));
        if (Surface::isQuad(F)) tris.emplace_back(P(F[0]), P(F[2]), P(F[3]));
    }
    using Primitive = CGAL::AABB_triangle_primitive<K, std::vector<K::Triangle_3>::const_iterator>;
    CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>> tree(tris.cbegin(), tris.cend());
    tree.accelerate_distance_queries();
    double worst = 0;
    for (const Vec3& p : from.points) {
        const double d = std::sqrt(tree.squared_distance(K::Point_3(p.x(), p.y(), p.z())));
        if (d > worst) {
            worst = d;
            if (where) *where = p;
        }
    }
    return worst;
}

double worstTriangleAspect(const Surface& s)
{
    double w = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) w = std::max(w, triangleAspect(s, f));
    return w;
}

namespace {

/// Edge of the equilateral triangle of area `area / triangles`: 0 for no triangles.
double equalAreaLength(double area, std::size_t triangles)
{
    return triangles ? std::sqrt(4.0 * area / (std::sqrt(3.0) * static_cast<double>(triangles))) : 0;
}

} // namespace

double autoRemeshLength(const Surface& s)
{
    double area = 0;
    std::size_t n = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) area += s.faceArea(f), n += Surface::arity(s.faces[f]) - 2;
    return n ? std::max(equalAreaLength(area, n), s.diagonal() / 1000.0) : 0;
}

namespace {

/// `in` grown by `rings` rings of faces sharing a point with it.
void growRegion(const Surface& s, std::vector<std::uint8_t>& in, int rings)
{
    std::vector<std::uint8_t> touched(s.numPoints());
    for (int ring = 0; ring < rings; ++ring) {
        std::fill(touched.begin(), touched.end(), 0);
        for (std::size_t f = 0; f < s.numFaces(); ++f)
            if (in[f])
                for (int k = 0; k < Surface::arity(s.faces[f]); ++k) touched[s.faces[f][k]] = 1;
        for (std::size_t f = 0; f < s.numFaces(); ++f)
            for (int k = 0; k < Surface::arity(s.faces[f]) && !in[f]; ++k) in[f] = touched[s.faces[f][k]];
    }
}

} // namespace

std::vector<std::uint8_t> sliverRegion(const Surface& s, double aspect, int rings)
{
    std::vector<std::uint8_t> in(s.numFaces(), 0);
    for (std::size_t f = 0; f < s.numFaces(); ++f) in[f] = triangleAspect(s, f) > aspect;
    growRegion(s, in, rings);
    return in;
}

std::vector<std::uint8_t> regionAround(const Surface& s, const std::vector<Vec3>& points, const std::vector<double>& radii,
                                       int rings)
{
    std::vector<std::uint8_t> in(s.numFaces(), 0);
    if (points.empty() || s.numFaces() == 0) return in;
    std::vector<AabbBox> boxes(s.numFaces());
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        const Vec3& a = s.points[s.faces[f][0]];
        boxes[f] = {a, a};
        for (int k = 1; k < Surface::arity(s.faces[f]); ++k) {
            const Vec3& q = s.points[s.faces[f][k]];
            boxes[f].lo = boxes[f].lo.cwiseMin(q), boxes[f].hi = boxes[f].hi.cwiseMax(q);
        }
    }
    const AabbTree tree(std::move(boxes));
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3& p = points[i];
        const double r = i < radii.size() ? radii[i] : 0.0;
        const AabbBox q{p - Vec3::Constant(r), p + Vec3::Constant(r)};
        tree.anyOverlapping(q, [&](std::int32_t f) {
            const auto& face = s.faces[static_cast<std::size_t>(f)];
            // Triangles, and a quad as its two halves.
            for (int h = 0; h + 2 < Surface::arity(face) && !in[f]; ++h)
                in[f] = (closestOnTriangle(p, s.points[face[0]], s.points[face[h + 1]], s.points[face[h + 2]]) - p).norm() <= r;
            return false;
        });
    }
    growRegion(s, in, rings);
    return in;
}

namespace {

/// The region's parts (faces sharing a point are in one part: a collapse in one part then never touches
/// another's faces), each as its faces.
std::vector<std::vector<std::size_t>> regionParts(const Surface& s, const std::vector<std::uint8_t>& region)
{
    UnionFind uf(s.numPoints());
    for (std::size_t f = 0; f < s.numFaces(); ++f)
        if (region[f])
            for (int k = 1; k < Surface::arity(s.faces[f]); ++k) uf.unite(s.faces[f][0], s.faces[f][k]);
    std::vector<std::int32_t> partOf(s.numPoints(), -1);
    std::vector<std::vector<std::size_t>> parts;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        if (!region[f]) continue;
        std::int32_t& id = partOf[uf.find(s.faces[f][0])];
        if (id < 0) id = static_cast<std::int32_t>(parts.size()), parts.emplace_back();
        parts[id].push_back(f);
    }
    return parts;
}

/// The length a part is remeshed at: the median length of its border edges (those it shares with faces it
/// leaves as they were), so that it meets its surroundings at their own size; a part with no border (a
/// whole shell) at autoRemeshLength's equal-area length of its faces.
double partLength(const Surface& s, const std::vector<std::size_t>& part)
{
    std::unordered_set<std::uint64_t> inner; // edges of the part's faces, seen once so far
    for (const std::size_t f : part)
        for (int k = 0, m = Surface::arity(s.faces[f]); k < m; ++k) {
            const std::uint64_t e = edgeKey(s.faces[f][k], s.faces[f][(k + 1) % m]);
            if (!inner.insert(e).second) inner.erase(e); // interior to the part: twice
        }
    std::vector<double> border;
    for (const std::uint64_t e : inner)
        border.push_back((s.points[static_cast<std::int32_t>(e >> 32)] - s.points[static_cast<std::int32_t>(e & 0xffffffffu)]).norm());
    if (!border.empty()) {
        std::nth_element(border.begin(), border.begin() + border.size() / 2, border.end());
        return border[border.size() / 2];
    }
    double area = 0;
    std::size_t n = 0;
    for (const std::size_t f : part) area += s.faceArea(f), n += Surface::arity(s.faces[f]) - 2;
    return equalAreaLength(area, n);
}

/// Points CGAL's first split pass would add on the edges of slivers (faces of aspect over 100): every
/// such edge longer than 4/3 L cut into pieces of at most 4/3 L. On well-shaped faces they stay.
double pointsSplitsAddOnSlivers(const Surface& s, double L)
{
    std::unordered_set<std::uint64_t> seen;
    double n = 0;
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        if (!(triangleAspect(s, f) > 100)) continue;
        const auto& F = s.faces[f];
        for (int k = 0, m = Surface::arity(F); k < m; ++k) {
            const std::int32_t a = std::min(F[k], F[(k + 1) % m]), b = std::max(F[k], F[(k + 1) % m]);
            if (!seen.insert(static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint32_t>(b)).second) continue;
            n += std::max(0.0, std::ceil((s.points[a] - s.points[b]).norm() / (4.0 / 3.0 * L)) - 1);
        }
    }
    return n;
}

/// With options.region, `partScale` times each part's partLength when `automatic`, else options.targetLength.
RemeshReport remeshOnce(Surface& s, const RemeshOptions& options, bool automatic = false, double partScale = 1)
{
    RemeshReport rep;
    rep.facesBefore = s.numFaces();
    rep.worstAspectBefore = worstTriangleAspect(s);
    rep.targetLength = options.targetLength > 0 ? options.targetLength : autoRemeshLength(s);
    if (!(rep.targetLength > 0) || s.numFaces() == 0) return rep;
    const bool regional = options.region.size() == s.numFaces();
    std::vector<std::vector<std::size_t>> parts;
    std::vector<double> partLengths;
    if (regional) {
        parts = regionParts(s, options.region);
        for (const auto& part : parts) {
            rep.regionFaces += part.size();
            partLengths.push_back(automatic ? partScale * partLength(s, part) : options.targetLength);
        }
        rep.regions = parts.size();
        if (!parts.empty()) rep.targetLength = *std::min_element(partLengths.begin(), partLengths.end());
    }

    // CGAL splits before it collapses: on a surface of slivers every long edge becomes long/L points that
    // the collapses then merge back across the strips, superlinearly (NACA0012, 16k faces of 1-long strips:
    // 26 s and 1 GB; a CAD cylinder of 4000 facets: 247 s and 3.6 GB). When the splits on slivers would
    // more than double the points, the short edges are collapsed first as the remesher would (features kept,
    // surface/Defeature.h), which leaves it the points it would keep anyway. The input stays the reference.
    Surface collapsed;
    const Surface* in = &s;
    // (Not in a region: the collapses would renumber its faces; remeshIsotropic remeshes all of such a surface.)
    if (!regional && options.collapseFirst && pointsSplitsAddOnSlivers(s, rep.targetLength) > static_cast<double>(s.numPoints())) {
        collapsed = s;
        rep.preCollapsed = collapseShortEdges(collapsed, 0.3 * rep.targetLength, options.featureAngle, 60.0, true).collapsed;
        if (rep.preCollapsed) in = &collapsed;
    }

    Mesh mesh;
    std::vector<VD> vs;
    vs.reserve(in->numPoints());
    for (const Vec3& p : in->points) vs.push_back(mesh.add_vertex(K::Point_3(p.x(), p.y(), p.z())));
    auto patch = mesh.add_property_map<FD, int>("f:patch", 0).first;
    auto addTri = [&](std::int32_t a, std::int32_t b, std::int32_t c, int pid) {
        const FD f = mesh.add_face(vs[a], vs[b], vs[c]);
        if (f == Mesh::null_face())
            throw InputError(in->source, "cannot remesh: faces " + std::to_string(a) + "-" + std::to_string(b) + "-" +
                                           std::to_string(c) + " do not form a manifold oriented surface");
        patch[f] = pid;
    };
    std::vector<std::uint32_t> firstFace; // input face f is CGAL's faces firstFace[f] .. firstFace[f + 1] - 1
    firstFace.reserve(in->numFaces() + 1);
    for (std::size_t f = 0; f < in->numFaces(); ++f) {
        firstFace.push_back(static_cast<std::uint32_t>(mesh.number_of_faces()));
        const auto& F = in->faces[f];
        const int pid = in->facePatch.size() == in->numFaces() ? in->facePatch[f] : 0;
        if (!Surface::isQuad(F)) {
            addTri(F[0], F[1], F[2], pid);
        } else if ((in->points[F[0]] - in->points[F[2]]).squaredNorm() <= (in->points[F[1]] - in->points[F[3]]).squaredNorm()) {
            addTri(F[0], F[1], F[2], pid), addTri(F[0], F[2], F[3], pid);
        } else {
            addTri(F[0], F[1], F[3], pid), addTri(F[1], F[2], F[3], pid);
        }
    }

    // Creases and patch borders are constrained; their corners are fixed.
    auto constrainedEdge = mesh.add_property_map<ED, bool>("e:constrained", false).first;
    auto constrainedVertex = mesh.add_property_map<VD, bool>("v:constrained", false).first;
    const double cosFeature = std::cos(options.featureAngle * M_PI / 180.0);
    auto normal = [&](FD f) {
        const auto h = mesh.halfedge(f);
        const Vec3 a = toVec(mesh.point(mesh.source(h))), b = toVec(mesh.point(mesh.target(h))),
                   c = toVec(mesh.point(mesh.target(mesh.next(h))));
        return (b - a).cross(c - a).normalized();
    };
    std::vector<std::vector<VD>> featureNeighbours(mesh.number_of_vertices());
    for (ED e : mesh.edges()) {
        const auto h = mesh.halfedge(e), o = mesh.opposite(h);
        if (mesh.is_border(h) || mesh.is_border(o)) continue; // a closed surface has none
        const FD f0 = mesh.face(h), f1 = mesh.face(o);
        if (patch[f0] != patch[f1] || normal(f0).dot(normal(f1)) < cosFeature) {
            constrainedEdge[e] = true;
            ++rep.featureEdges;
            featureNeighbours[mesh.source(h).idx()].push_back(mesh.target(h));
            featureNeighbours[mesh.target(h).idx()].push_back(mesh.source(h));
        }
    }
    for (VD v : mesh.vertices()) {
        const auto& nb = featureNeighbours[v.idx()];
        bool corner = nb.size() == 1 || nb.size() >= 3;
        if (nb.size() == 2) {
            const Vec3 p = toVec(mesh.point(v));
            const Vec3 a = (p - toVec(mesh.point(nb[0]))).normalized(), b = (toVec(mesh.point(nb[1])) - p).normalized();
            corner = a.dot(b) < cosFeature; // the crease turns sharply here: no collapse may take it
        }
        if (corner) constrainedVertex[v] = true, ++rep.corners;
    }

    firstFace.push_back(static_cast<std::uint32_t>(mesh.number_of_faces()));

    namespace PMP = CGAL::Polygon_mesh_processing;
    auto remesh = [&](const auto& faces, double length) {
        PMP::isotropic_remeshing(faces, length, mesh,
                             CGAL::parameters::number_of_iterations(options.iterations)
                                 .edge_is_constrained_map(constrainedEdge)
                                 .vertex_is_constrained_map(constrainedVertex)
                                 .face_patch_map(patch) // updated for the new faces
                                 .protect_constraints(false)
                                 // CGAL 5.5 never projects a point on a constrained polyline, so points
                                 // sliding along a curved crease would leave it (cheese.off: hole rims
                                 // shrank by 0.8 L): they stay, new ones go on the input's crease edges.
                                 .relax_constraints(false)
                                 .number_of_relaxation_steps(1));
    };
    if (!regional) {
        remesh(mesh.faces(), rep.targetLength);
    } else {
        // CGAL keeps the border of a face range as a polyline (split and collapsed along itself, the faces
        // outside split with it), so the parts stay conforming with the faces they leave as they were.
        for (std::size_t p = 0; p < parts.size(); ++p) {
            std::vector<FD> range;
            for (const std::size_t f : parts[p])
                for (std::uint32_t i = firstFace[f]; i < firstFace[f + 1]; ++i) range.push_back(FD(i));
            remesh(range, partLengths[p]);
        }
    }
    mesh.collect_garbage();

    Surface out;
    out.source = s.source;
    out.patchNames = s.patchNames;
    out.points.reserve(mesh.number_of_vertices());
    for (VD v : mesh.vertices()) out.points.push_back(toVec(mesh.point(v)));
    out.faces.reserve(mesh.number_of_faces());
    out.facePatch.reserve(mesh.number_of_faces());
    for (FD f : mesh.faces()) {
        Surface::Face F{-1, -1, -1, -1};
        int k = 0;
        for (VD v : mesh.vertices_around_face(mesh.halfedge(f))) F[k++] = static_cast<std::int32_t>(v.idx());
        out.faces.push_back(F);
        out.facePatch.push_back(patch[f]);
    }
    if (s.facePatch.size() != s.numFaces()) out.facePatch.clear(); // it had none: keep it that way
    rep.facesAfter = out.numFaces();
    rep.worstAspectAfter = worstTriangleAspect(out);
    rep.maxDistance = farthestPointDistance(out, s, &rep.maxDistanceAt);
    Vec3 at;
    if (const double back = farthestPointDistance(s, out, &at); back > rep.maxDistance) rep.maxDistance = back, rep.maxDistanceAt = at;
    s = std::move(out);
    return rep;
}

/// With the automatic length, each shell at its own (about as many faces per shell): one length for a small
/// body in a large wind tunnel would leave the body a few hundred faces. `scale` multiplies the lengths.
RemeshReport remeshShells(Surface& s, const std::vector<std::int32_t>& shellOf, std::size_t shells,
                          const RemeshOptions& options, double scale)
{
    std::vector<Surface> part(shells);
    std::vector<std::int32_t> local(s.numPoints(), -1);
    for (std::size_t f = 0; f < s.numFaces(); ++f) {
        Surface& p = part[static_cast<std::size_t>(shellOf[f])];
        Surface::Face F = s.faces[f];
        for (int k = 0; k < Surface::arity(F); ++k) {
            std::int32_t& id = local[static_cast<std::size_t>(F[k])];
            if (id < 0) id = static_cast<std::int32_t>(p.points.size()), p.points.push_back(s.points[F[k]]);
            F[k] = id;
        }
        p.faces.push_back(F);
        if (s.facePatch.size() == s.numFaces()) p.facePatch.push_back(s.facePatch[f]);
    }
    RemeshReport rep;
    rep.targetLength = std::numeric_limits<double>::infinity();
    Surface out;
    out.source = s.source;
    out.patchNames = s.patchNames;
    for (Surface& p : part) {
        p.source = s.source;
        p.patchNames = s.patchNames;
        RemeshOptions o = options;
        o.targetLength = scale * autoRemeshLength(p);
        const RemeshReport r = remeshOnce(p, o);
        rep.facesBefore += r.facesBefore, rep.facesAfter += r.facesAfter;
        rep.featureEdges += r.featureEdges, rep.corners += r.corners, rep.preCollapsed += r.preCollapsed;
        rep.targetLength = std::min(rep.targetLength, r.targetLength);
        rep.worstAspectBefore = std::max(rep.worstAspectBefore, r.worstAspectBefore);
        rep.worstAspectAfter = std::max(rep.worstAspectAfter, r.worstAspectAfter);
        if (r.maxDistance > rep.maxDistance) rep.maxDistance = r.maxDistance, rep.maxDistanceAt = r.maxDistanceAt;
        const auto base = static_cast<std::int32_t>(out.points.size());
        out.points.insert(out.points.end(), p.points.begin(), p.points.end());
        for (Surface::Face F : p.faces) {
            for (int k = 0; k < Surface::arity(F); ++k) F[k] += base;
            out.faces.push_back(F);
        }
        out.facePatch.insert(out.facePatch.end(), p.facePatch.begin(), p.facePatch.end());
    }
    rep.perShell = true;
    s = std::move(out);
    return rep;
}

} // namespace

RemeshReport remeshIsotropic(Surface& s, const RemeshOptions& options)
{
    // CGAL projects each point onto its own patch and checks only the faces around a move, so on thin
    // walls a coarse target can fold the surface through itself: then finer, and else the input as it was.
    const bool cleanBefore = findSelfIntersections(s).pairs.empty();
    RemeshOptions o = options;
    const bool automatic = !(o.targetLength > 0);
    if (o.region.size() != s.numFaces()) o.region.clear();
    if (!o.region.empty()) {
        // Only a well-shaped surface is remeshed around its slivers: where more than a quarter of it is the
        // region, or more than 4 % of its faces are past 10 : 1, all of it is. Those are CAD and CSG
        // tessellations' fans, where a part takes in long fans at the short length of the edges around them
        // and its border splits the long faces outside into slivers (OpenSCAD's example010: 9,542 -> 109,348
        // faces and 392 slivers instead of 7; lever.stl's layers at full thickness on 60 % of its faces
        // instead of 93 %), and marching tetrahedra's lattices (5.6-7.4 %), whose tiny edges made the parts
        // 1.5-10 times finer than the surface remeshed all; the sample scans and meshed CAD models have
        // 0-3.6 %. One of long slivers would also be split into many more points than it has (remeshOnce
        // collapses those first, on a whole surface only).
        std::size_t n = 0, longFaces = 0;
        double shortest = std::numeric_limits<double>::infinity();
        for (const auto& part : regionParts(s, o.region))
            n += part.size(), shortest = std::min(shortest, automatic ? partLength(s, part) : o.targetLength);
        for (std::size_t f = 0; f < s.numFaces(); ++f) longFaces += triangleAspect(s, f) > 10;
        if (4 * n > s.numFaces() || 25 * longFaces > s.numFaces() ||
            (options.collapseFirst && pointsSplitsAddOnSlivers(s, shortest) > static_cast<double>(s.numPoints())))
            o.region.clear();
    }
    const bool regional = !o.region.empty();
    std::size_t shells = 1;
    const std::vector<std::int32_t> shellOf = o.targetLength > 0 || regional ? std::vector<std::int32_t>() : faceShells(s, &shells);
    if (!(o.targetLength > 0)) o.targetLength = autoRemeshLength(s);
    // CGAL also leaves a flat cap now and then along a constrained crease (a cheese.off rotated and
    // stretched 0.34 x 2.37 x 1.12: aspect 1051 -> 9.7e14; a Manifold CSG box cut by a 96-gon cylinder:
    // 3e4 -> 1.1e6), on which no prism can grow or whose cells fail checkMesh's aspect ratio: flipped as
    // on an input, and an attempt that still has a flat face is redone like one that cuts itself.
    const bool flatBefore = worstTriangleAspect(s) > kFlatAspect;
    RemeshReport rep;
    double scale = 1;
    // The first attempt that was good but for its distance from the input: what is kept when no finer one is.
    Surface far;
    RemeshReport farRep;
    bool haveFar = false;
    for (int attempt = 0; attempt < 3; ++attempt, o.targetLength *= 0.5, scale *= 0.5) {
        Surface trial = s;
        rep = shells > 1 ? remeshShells(trial, shellOf, shells, o, scale) : remeshOnce(trial, o, automatic, scale);
        rep.attempts = attempt + 1;
        if (rep.worstAspectAfter > 1e4) { // flipFlatCaps' own bound: caps less flat are left as they are
            rep.capFlips = flipFlatCaps(trial);
            rep.worstAspectAfter = worstTriangleAspect(trial);
        }
        if (!flatBefore && rep.worstAspectAfter > kFlatAspect) continue;
        if (cleanBefore && !findSelfIntersections(trial).pairs.empty()) continue;
        // At a long length CGAL drops the points of creases under the feature angle (a 12-gon's 30-degree turns:
        // a CSG solid 2.6 across moved by 0.10): finer while the two surfaces are further apart than 1 % of the
        // diagonal, when the length is the automatic one; if no finer attempt is good, this one.
        // Likewise while the enclosed volume moved by more than 1 %: a uniform length coarser than the curvature
        // cuts corners off curved parts (OpenSCAD's animation example, tubes of radius 2 at edge 1.26: 10 edges
        // round instead of the input's 30, -4.6 % of the volume).
        const double v0 = s.signedVolume();
        rep.volumeChange = v0 != 0 ? (trial.signedVolume() - v0) / v0 : 0;
        if (automatic && attempt < 2 &&
            (rep.maxDistance > 0.01 * s.diagonal() || std::abs(rep.volumeChange) > 0.01)) {
            if (!haveFar) far = std::move(trial), farRep = rep, haveFar = true;
            continue;
        }
        s = std::move(trial);
        return rep;
    }
    if (haveFar) {
        s = std::move(far);
        return farRep;
    }
    rep.kept = true;
    rep.facesAfter = rep.facesBefore;
    rep.worstAspectAfter = rep.worstAspectBefore;
    rep.maxDistance = 0;
    rep.volumeChange = 0;
    return rep;
}

} // namespace eiko
