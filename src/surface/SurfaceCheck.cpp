// eikomesh — surface checks: topology from a sorted half-edge list (open, non-manifold and
// misoriented edges; non-manifold vertices from corner fans), shells by union-find, orientation by
// signed volume with shell nesting from generalised winding numbers (Jacobson et al. 2013, solid
// angle of a triangle by Van Oosterom & Strackee 1983), self-intersections by exact predicates.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/SurfaceCheck.h"
#include "surface/UnionFind.h"

#include "common/Error.h"
#include "surface/Predicates.h"
#include "surface/Remesh.h"
#include "surface/SelfIntersection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <queue>
#include <sstream>

namespace eiko {
namespace {

constexpr std::size_t kMaxWhere = 5; // locations quoted per problem
constexpr std::size_t kMaxNestedShells = 64; // more shells: all taken as separate bodies (nesting is O(shells²))
constexpr double kPi = 3.14159265358979323846;

/// One directed edge of a face: from -> to, with its undirected key (lo, hi).
struct HalfEdge {
    std::int32_t lo, hi, face;
    std::int8_t corner; // index of `from` in the face
    bool forward;       // from == lo
};

/// Topology shared by the checks and the fixes.
struct Topology {
    std::vector<HalfEdge> half;       // sorted by (lo, hi)
    std::vector<std::size_t> groups;  // start of each undirected edge's run in `half`, plus end
    std::vector<std::int32_t> shellOf; // per face
    std::size_t shells = 0;
};

bool validFace(const Surface& s, const Surface::Face& f)
{
    for (int k = 0; k < Surface::arity(f); ++k)
        if (f[k] < 0 || static_cast<std::size_t>(f[k]) >= s.points.size()) return false;
    return true;
}

Topology buildTopology(const Surface& s)
{
    Topology t;
    t.half.reserve(3 * s.faces.size() + s.numQuads());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const auto& q = s.faces[f];
        const int n = Surface::arity(q);
        for (int k = 0; k < n; ++k) {
            const std::int32_t a = q[k], b = q[(k + 1) % n];
            if (a == b) continue; // collapsed edge of a degenerate face
            t.half.push_back({std::min(a, b), std::max(a, b), static_cast<std::int32_t>(f), static_cast<std::int8_t>(k), a < b});
        }
    }
    std::sort(t.half.begin(), t.half.end(), [](const HalfEdge& x, const HalfEdge& y) {
        return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
    });
    for (std::size_t i = 0; i < t.half.size(); ++i)
        if (i == 0 || t.half[i].lo != t.half[i - 1].lo || t.half[i].hi != t.half[i - 1].hi) t.groups.push_back(i);
    t.groups.push_back(t.half.size());
    // Shells: faces joined through any shared edge.
    UnionFind uf(s.faces.size());
    for (std::size_t g = 0; g + 1 < t.groups.size(); ++g)
        for (std::size_t i = t.groups[g] + 1; i < t.groups[g + 1]; ++i) uf.unite(t.half[t.groups[g]].face, t.half[i].face);
    t.shellOf.assign(s.faces.size(), -1);
    std::vector<std::int32_t> id(s.faces.size(), -1);
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const std::int32_t r = uf.find(static_cast<std::int32_t>(f));
        if (id[r] < 0) id[r] = static_cast<std::int32_t>(t.shells++);
        t.shellOf[f] = id[r];
    }
    return t;
}

void flipFace(Surface::Face& f)
{
    if (Surface::isQuad(f)) std::swap(f[1], f[3]);
    else std::swap(f[1], f[2]);
}

/// Signed volume of each shell (divergence theorem, relative to the first point).
std::vector<double> shellVolumes(const Surface& s, const Topology& t)
{
    std::vector<double> v(t.shells, 0.0);
    if (s.points.empty()) return v;
    const Vec3 o = s.points.front();
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const auto& q = s.faces[f];
        const Vec3 a = s.points[q[0]] - o, b = s.points[q[1]] - o, c = s.points[q[2]] - o;
        double v6 = a.dot(b.cross(c));
        if (Surface::isQuad(q)) v6 += a.dot(c.cross(s.points[q[3]] - o));
        v[t.shellOf[f]] += v6 / 6.0;
    }
    return v;
}

/// Generalised winding number of point x with respect to the faces of shell `shell`.
double windingNumber(const Surface& s, const std::vector<std::int32_t>& shellOf, std::int32_t shell, const Vec3& x)
{
    double omega = 0;
    auto tri = [&](const Vec3& pa, const Vec3& pb, const Vec3& pc) {
        const Vec3 a = pa - x, b = pb - x, c = pc - x;
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        const double num = a.dot(b.cross(c));
        const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
        omega += 2.0 * std::atan2(num, den);
    };
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        if (shellOf[f] != shell) continue;
        const auto& q = s.faces[f];
        tri(s.points[q[0]], s.points[q[1]], s.points[q[2]]);
        if (Surface::isQuad(q)) tri(s.points[q[0]], s.points[q[2]], s.points[q[3]]);
    }
    return omega / (4.0 * kPi);
}

/// For each shell, how many other shells enclose it (0 = outermost). Outward orientation means a
/// positive volume at even depth (a body) and negative at odd depth (a cavity inside a body).
std::vector<int> nestingDepth(const Surface& s, const std::vector<std::int32_t>& shellOf, std::size_t shells)
{
    std::vector<int> depth(shells, 0);
    if (shells < 2 || shells > kMaxNestedShells) return depth; // beyond that: treat all shells as separate bodies
    std::vector<Vec3> lo(shells, Vec3::Constant(1e300)), hi(shells, Vec3::Constant(-1e300));
    std::vector<Vec3> sample(shells);
    std::vector<char> haveSample(shells, 0);
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const std::int32_t sh = shellOf[f];
        const auto& q = s.faces[f];
        for (int k = 0; k < Surface::arity(q); ++k) {
            lo[sh] = lo[sh].cwiseMin(s.points[q[k]]);
            hi[sh] = hi[sh].cwiseMax(s.points[q[k]]);
        }
        if (!haveSample[sh]) {
            sample[sh] = s.faceCentroid(f);
            haveSample[sh] = 1;
        }
    }
    for (std::size_t i = 0; i < shells; ++i)
        for (std::size_t j = 0; j < shells; ++j) {
            if (i == j) continue;
            const Vec3& x = sample[i];
            if ((x.array() < lo[j].array()).any() || (x.array() > hi[j].array()).any()) continue;
            if (std::fabs(windingNumber(s, shellOf, static_cast<std::int32_t>(j), x)) > 0.5) ++depth[i];
        }
    return depth;
}

bool degenerateFace(const Surface& s, const Surface::Face& q)
{
    const int n = Surface::arity(q);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            if (q[i] == q[j]) return true;
    const auto& p = s.points;
    if (collinear(p[q[0]], p[q[1]], p[q[2]])) return true;
    return n == 4 && collinear(p[q[0]], p[q[2]], p[q[3]]);
}

/// Unit normal of face f, flipped when `flip`.
Vec3 unitNormal(const Surface& s, std::size_t f)
{
    Vec3 n = s.faceAreaVector(f);
    const double l = n.norm();
    return l > 0 ? Vec3(n / l) : Vec3(Vec3::Zero());
}

SurfaceProblem problem(const std::string& kind, std::size_t count, bool fatal, const std::string& hint)
{
    SurfaceProblem p;
    p.kind = kind;
    p.count = count;
    p.fatal = fatal;
    p.hint = hint;
    return p;
}

} // namespace

std::string printableUtf8(const std::string& in)
{
    std::string out;
    out.reserve(in.size());
    const auto* b = reinterpret_cast<const unsigned char*>(in.data());
    const std::size_t n = in.size();
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = b[i];
        int len = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xE ? 3 : (c >> 3) == 0x1E ? 4 : 0;
        bool ok = len > 0 && i + len <= n;
        for (int k = 1; ok && k < len; ++k) ok = (b[i + k] & 0xC0) == 0x80;
        if (ok && len == 2) ok = c >= 0xC2;                                   // no overlong forms
        if (ok && len == 3) ok = !(c == 0xE0 && b[i + 1] < 0xA0) && !(c == 0xED && b[i + 1] >= 0xA0); // no overlong, no surrogates
        if (ok && len == 4) ok = !(c == 0xF0 && b[i + 1] < 0x90) && (c < 0xF4 || (c == 0xF4 && b[i + 1] < 0x90));
        if (ok && len == 1 && (c < 0x20 || c == 0x7F)) ok = false;
        if (!ok) {
            out += '?';
            ++i;
            continue;
        }
        out.append(in, i, len);
        i += len;
    }
    return out;
}

std::string SurfaceProblem::message() const
{
    const SurfaceProblem& p = *this;
    const std::string n = std::to_string(p.count);
    if (p.kind == "empty") return "the surface has no faces";
    if (p.kind == "invalid-indices") return n + " faces reference points that do not exist";
    if (p.kind == "non-finite-coordinates") return n + " points have NaN or infinite coordinates";
    if (p.kind == "degenerate-faces") return n + " degenerate (zero-area) faces";
    if (p.kind == "duplicate-faces") return n + " duplicate faces (same points as an earlier face)";
    if (p.kind == "open-edges") return n + " open (boundary) edges: the surface is not watertight";
    if (p.kind == "non-manifold-edges") return n + " non-manifold edges (shared by more than two faces)";
    if (p.kind == "non-manifold-vertices") return n + " non-manifold vertices (surface pinched at a point)";
    if (p.kind == "inconsistent-orientation") return n + " edges where neighbouring faces disagree in orientation";
    if (p.kind == "inside-out") return "the surface is inside out: its normals point into the solid (negative enclosed volume)";
    if (p.kind == "inward-shells") return n + " shell(s) oriented against their nesting (a body's normals must point out of it, a cavity's into it)";
    if (p.kind == "self-intersections") return n + " pairs of faces intersect each other";
    if (p.kind == "sliver-triangles")
        return n + " sliver triangles (longest edge over " + std::to_string(static_cast<int>(kSliverAspect)) +
               " x their altitude): cells on them can fail solvers' aspect-ratio checks";
    if (p.kind == "several-shells") return "the surface has " + n + " separate shells (a shell inside another bounds a cavity, the others are separate bodies)";
    return n + " " + p.kind;
}

bool SurfaceReport::meshable() const
{
    return std::none_of(problems.begin(), problems.end(), [](const SurfaceProblem& p) { return p.fatal; });
}

nlohmann::json SurfaceReport::toJson() const
{
    nlohmann::json j;
    j["triangles"] = triangles;
    j["quads"] = quads;
    j["vertices"] = vertices;
    j["shells"] = shells;
    j["feature_edges"] = featureEdges;
    j["closed"] = closed;
    j["manifold"] = manifold;
    j["oriented"] = oriented;
    j["outward"] = outward;
    j["self_intersections"] = selfIntersections;
    j["degenerate_faces"] = degenerateFaces;
    j["duplicate_faces"] = duplicateFaces;
    j["volume"] = volume;
    j["area"] = area;
    j["suggested_voxel"] = suggestedVoxel;
    j["bbox"] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
    j["patches"] = nlohmann::json::array();
    for (const Patch& p : patches) j["patches"].push_back({{"name", printableUtf8(p.name)}, {"faces", p.faces}, {"area", p.area}});
    j["problems"] = nlohmann::json::array();
    for (const SurfaceProblem& p : problems)
    {
        std::vector<std::string> where;
        for (const std::string& w : p.where) where.push_back(printableUtf8(w));
        j["problems"].push_back({{"kind", printableUtf8(p.kind)}, {"count", p.count}, {"where", where}, {"fatal", p.fatal},
                                 {"hint", printableUtf8(p.hint)}, {"message", printableUtf8(p.message())}});
    }
    j["meshable"] = meshable();
    return j;
}

std::string SurfaceReport::text() const
{
    std::ostringstream o;
    auto yn = [](bool b) { return b ? "yes" : "no"; };
    o << "faces:          " << triangles + quads << " (" << triangles << " triangles, " << quads << " quads)\n";
    o << "vertices:       " << vertices << "\n";
    o << "bounding box:   " << formatPoint(lo) << " .. " << formatPoint(hi) << " (diagonal " << (hi - lo).norm() << ")\n";
    o << "shells:         " << shells << "\n";
    o << "closed:         " << yn(closed) << "\n";
    o << "manifold:       " << yn(manifold) << "\n";
    o << "oriented:       " << yn(oriented) << "\n";
    o << "outward:        " << yn(outward) << "\n";
    o << "self-intersecting face pairs: " << selfIntersections << "\n";
    o << "volume:         " << volume << "\n";
    o << "area:           " << area << "\n";
    o << "feature edges:  " << featureEdges << "\n";
    o << "suggested voxel: " << suggestedVoxel << "\n";
    o << "patches:        " << patches.size() << "\n";
    for (const Patch& p : patches) o << "  " << p.name << ": " << p.faces << " faces, area " << p.area << "\n";
    if (problems.empty()) o << "problems:       none\n";
    for (const SurfaceProblem& p : problems) {
        o << (p.fatal ? "ERROR: " : "warning: ") << p.message() << "\n";
        for (const std::string& w : p.where) o << "    " << w << "\n";
        if (p.count > p.where.size() && !p.where.empty()) o << "    ...\n";
        if (!p.hint.empty()) o << "    hint: " << p.hint << "\n";
    }
    o << "verdict:        " << (meshable() ? "meshable" : "NOT meshable as it is") << "\n";
    return o.str();
}

SurfaceReport checkSurface(const Surface& s, const CheckOptions& options)
{
    SurfaceReport r;
    r.triangles = s.numTriangles();
    r.quads = s.numQuads();
    r.vertices = s.numPoints();
    s.bounds(r.lo, r.hi);
    if (s.faces.empty()) {
        r.problems.push_back(problem("empty", 0, true, "check that the file is a surface mesh"));
        return r;
    }
    // Points and indices must be usable before anything geometric.
    {
        SurfaceProblem p = problem("non-finite-coordinates", 0, true, "fix the exporter or the file");
        for (std::size_t i = 0; i < s.points.size(); ++i)
            if (!s.points[i].allFinite()) {
                if (p.where.size() < kMaxWhere) p.where.push_back("point " + std::to_string(i));
                ++p.count;
            }
        SurfaceProblem q = problem("invalid-indices", 0, true, "");
        for (std::size_t f = 0; f < s.faces.size(); ++f)
            if (!validFace(s, s.faces[f])) {
                if (q.where.size() < kMaxWhere) q.where.push_back("face " + std::to_string(f));
                ++q.count;
            }
        if (p.count) r.problems.push_back(p);
        if (q.count) r.problems.push_back(q);
        if (p.count || q.count) return r;
    }

    // Patches and area.
    std::vector<SurfaceReport::Patch> patches(s.patchNames.size());
    for (std::size_t i = 0; i < s.patchNames.size(); ++i) patches[i] = {s.patchNames[i], 0, 0.0};
    std::vector<double> areas(s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        areas[f] = s.faceArea(f);
        r.area += areas[f];
        const std::int32_t p = f < s.facePatch.size() ? s.facePatch[f] : -1;
        if (p >= 0 && static_cast<std::size_t>(p) < patches.size()) {
            ++patches[p].faces;
            patches[p].area += areas[f];
        }
    }
    for (auto& p : patches) r.patches.push_back({p.name, p.faces, p.area});
    r.volume = s.signedVolume();

    // Degenerate and duplicate faces.
    std::vector<char> degenerate(s.faces.size(), 0);
    {
        SurfaceProblem p = problem("degenerate-faces", 0, true, "remove zero-area faces (collapse short edges) in a mesh repair tool");
        for (std::size_t f = 0; f < s.faces.size(); ++f)
            if (degenerateFace(s, s.faces[f])) {
                degenerate[f] = 1;
                if (p.where.size() < kMaxWhere) p.where.push_back("face " + std::to_string(f) + " at " + formatPoint(s.faceCentroid(f)));
                ++p.count;
            }
        r.degenerateFaces = p.count;
        if (p.count) r.problems.push_back(p);
    }
    {
        // Meshable, but every cell on such a triangle is at least as thin (checkMesh fails aspect ratios
        // past 1000) whatever the layers and the core do.
        SurfaceProblem p = problem("sliver-triangles", 0, false,
                                   "eikomesh mesh remeshes such a surface first by default (--remesh needed; --defeature LENGTH for tiny "
                                   "steps and chamfers)");
        std::vector<std::pair<double, std::size_t>> worst;
        for (std::size_t f = 0; f < s.faces.size(); ++f) {
            if (degenerate[f]) continue;
            const double a = triangleAspect(s, f);
            if (a > kSliverAspect) ++p.count, worst.emplace_back(-a, f);
        }
        std::sort(worst.begin(), worst.end());
        for (std::size_t i = 0; i < worst.size() && i < kMaxWhere; ++i) {
            char ratio[32]; // %g: a fuzzed file's ratio can exceed any integer type
            std::snprintf(ratio, sizeof ratio, "%.4g", -worst[i].first);
            p.where.push_back("face " + std::to_string(worst[i].second) + " at " + formatPoint(s.faceCentroid(worst[i].second)) +
                              ", " + ratio + " : 1");
        }
        if (p.count) r.problems.push_back(p);
    }
    {
        std::vector<std::pair<Surface::Face, std::int32_t>> keys(s.faces.size());
        for (std::size_t f = 0; f < s.faces.size(); ++f) {
            Surface::Face k = s.faces[f];
            std::sort(k.begin(), k.begin() + Surface::arity(k));
            keys[f] = {k, static_cast<std::int32_t>(f)};
        }
        std::sort(keys.begin(), keys.end());
        SurfaceProblem p = problem("duplicate-faces", 0, true, "remove the repeated faces");
        for (std::size_t i = 1; i < keys.size(); ++i)
            if (keys[i].first == keys[i - 1].first) {
                if (p.where.size() < kMaxWhere)
                    p.where.push_back("face " + std::to_string(keys[i].second) + " repeats face " +
                                      std::to_string(keys[i - 1].second) + " at " + formatPoint(s.faceCentroid(keys[i].second)));
                ++p.count;
            }
        r.duplicateFaces = p.count;
        if (p.count) r.problems.push_back(p);
    }

    // Edges.
    const Topology t = buildTopology(s);
    r.shells = t.shells;
    SurfaceProblem open = problem("open-edges", 0, true, "close the holes (e.g. MeshLab: Close Holes) so the surface is watertight");
    SurfaceProblem nonMan = problem("non-manifold-edges", 0, true, "every edge must be shared by exactly two faces: remove the extra faces or split the bodies");
    SurfaceProblem misor = problem("inconsistent-orientation", 0, true, "rerun with --fix-orientation");
    std::vector<std::int32_t> mate; // for each half-edge of a manifold edge: the other half-edge index
    mate.assign(t.half.size(), -1);
    auto edgeWhere = [&](const HalfEdge& h) {
        return "edge " + std::to_string(h.lo) + "-" + std::to_string(h.hi) + " at " + formatPoint(0.5 * (s.points[h.lo] + s.points[h.hi]));
    };
    for (std::size_t g = 0; g + 1 < t.groups.size(); ++g) {
        const std::size_t b = t.groups[g], e = t.groups[g + 1];
        const HalfEdge& h = t.half[b];
        if (e - b == 1) {
            if (open.where.size() < kMaxWhere) open.where.push_back(edgeWhere(h) + " (face " + std::to_string(h.face) + ")");
            ++open.count;
        } else if (e - b > 2) {
            if (nonMan.where.size() < kMaxWhere) nonMan.where.push_back(edgeWhere(h) + " (" + std::to_string(e - b) + " faces)");
            ++nonMan.count;
        } else {
            mate[b] = static_cast<std::int32_t>(b + 1);
            mate[b + 1] = static_cast<std::int32_t>(b);
            if (t.half[b].forward == t.half[b + 1].forward) {
                if (misor.where.size() < kMaxWhere)
                    misor.where.push_back(edgeWhere(h) + " (faces " + std::to_string(h.face) + ", " + std::to_string(t.half[b + 1].face) + ")");
                ++misor.count;
            }
        }
    }
    // Non-manifold vertices: the faces around a vertex must form one fan through manifold edges.
    SurfaceProblem nmv = problem("non-manifold-vertices", 0, true, "separate the bodies touching at a point, or merge them properly");
    {
        std::vector<std::size_t> cornerBase(s.faces.size() + 1, 0);
        for (std::size_t f = 0; f < s.faces.size(); ++f) cornerBase[f + 1] = cornerBase[f] + Surface::arity(s.faces[f]);
        UnionFind corners(cornerBase.back());
        auto cornerOf = [&](std::int32_t f, std::int32_t v) -> std::int32_t {
            const auto& q = s.faces[f];
            for (int k = 0; k < Surface::arity(q); ++k)
                if (q[k] == v) return static_cast<std::int32_t>(cornerBase[f] + k);
            return -1;
        };
        for (std::size_t i = 0; i < t.half.size(); ++i) {
            if (mate[i] < 0 || static_cast<std::size_t>(mate[i]) < i) continue;
            const HalfEdge &x = t.half[i], &y = t.half[mate[i]];
            for (std::int32_t v : {x.lo, x.hi}) {
                const std::int32_t a = cornerOf(x.face, v), b = cornerOf(y.face, v);
                if (a >= 0 && b >= 0) corners.unite(a, b);
            }
        }
        std::vector<std::int32_t> fanOf(s.points.size(), -1);
        std::vector<char> counted(s.points.size(), 0);
        for (std::size_t f = 0; f < s.faces.size(); ++f) {
            if (degenerate[f]) continue;
            const auto& q = s.faces[f];
            for (int k = 0; k < Surface::arity(q); ++k) {
                const std::int32_t root = corners.find(static_cast<std::int32_t>(cornerBase[f] + k));
                const std::int32_t v = q[k];
                if (fanOf[v] < 0) fanOf[v] = root;
                else if (fanOf[v] != root && !counted[v]) {
                    counted[v] = 1;
                    if (nmv.where.size() < kMaxWhere) nmv.where.push_back("vertex " + std::to_string(v) + " at " + formatPoint(s.points[v]));
                    ++nmv.count;
                }
            }
        }
    }
    r.closed = open.count == 0;
    r.manifold = nonMan.count == 0 && nmv.count == 0;
    r.oriented = misor.count == 0 && nonMan.count == 0;
    if (open.count) r.problems.push_back(open);
    if (nonMan.count) r.problems.push_back(nonMan);
    if (nmv.count) r.problems.push_back(nmv);
    if (misor.count) r.problems.push_back(misor);

    // Outward: each closed shell's volume sign must match its nesting (body or cavity).
    if (r.oriented) {
        const std::vector<double> vol = shellVolumes(s, t);
        const std::vector<int> depth = nestingDepth(s, t.shellOf, t.shells);
        // Only closed shells enclose a volume whose sign means anything.
        std::vector<char> shellOpen(t.shells, 0);
        for (std::size_t g = 0; g + 1 < t.groups.size(); ++g)
            if (t.groups[g + 1] - t.groups[g] == 1) shellOpen[t.shellOf[t.half[t.groups[g]].face]] = 1;
        const std::size_t judged = t.shells - std::count(shellOpen.begin(), shellOpen.end(), 1);
        SurfaceProblem inward = problem("inside-out", 0, true, "rerun with --fix-orientation");
        for (std::size_t i = 0; i < t.shells; ++i) {
            const bool ok = shellOpen[i] || ((depth[i] % 2 == 0) ? vol[i] > 0 : vol[i] < 0);
            if (ok) continue;
            if (inward.where.size() < kMaxWhere) {
                std::size_t f = 0;
                while (t.shellOf[f] != static_cast<std::int32_t>(i)) ++f;
                std::ostringstream w;
                w << "shell " << i << " (face " << f << " at " << formatPoint(s.faceCentroid(f)) << ", signed volume " << vol[i] << ")";
                inward.where.push_back(w.str());
            }
            ++inward.count;
        }
        r.outward = inward.count == 0;
        // All shells inward: the surface is inside out. Only some: an exporter's slip on a
        // multi-body file (simpleCar.stl's body); not fatal, prepareSurface flips those shells.
        if (inward.count > 0 && inward.count < judged) {
            inward.kind = "inward-shells";
            inward.fatal = false;
            inward.hint = "meshing flips them outward (as --fix-orientation does)";
        }
        if (inward.count) r.problems.push_back(inward);
    }
    if (t.shells > 1) {
        SurfaceProblem p = problem("several-shells", t.shells, false, "fine if intended (several bodies, cavities); otherwise remove the stray pieces");
        std::vector<std::size_t> faces(t.shells, 0);
        for (std::int32_t sh : t.shellOf) ++faces[sh];
        for (std::size_t i = 0; i < t.shells && p.where.size() < kMaxWhere; ++i)
            p.where.push_back("shell " + std::to_string(i) + ": " + std::to_string(faces[i]) + " faces");
        r.problems.push_back(p);
    }

    // Feature edges: dihedral angle between the (consistently oriented) neighbours above the threshold.
    {
        const double cosLimit = std::cos(options.featureAngle * kPi / 180.0);
        for (std::size_t i = 0; i < t.half.size(); ++i) {
            if (mate[i] < 0 || static_cast<std::size_t>(mate[i]) < i) continue;
            const HalfEdge &x = t.half[i], &y = t.half[mate[i]];
            Vec3 nx = unitNormal(s, x.face), ny = unitNormal(s, y.face);
            if (x.forward == y.forward) ny = -ny;
            if (nx.dot(ny) < cosLimit) ++r.featureEdges;
        }
    }

    // Self-intersections.
    if (options.selfIntersections) {
        const SelfIntersections si = findSelfIntersections(s, degenerate);
        r.selfIntersections = si.pairs.size();
        if (!si.pairs.empty()) {
            SurfaceProblem p = problem("self-intersections", si.pairs.size(), true,
                                       "repair the intersecting faces (e.g. remesh or boolean-union the overlapping parts)");
            for (std::size_t k = 0; k < si.pairs.size() && k < kMaxWhere; ++k) {
                const auto [f, g] = si.pairs[k];
                p.where.push_back("faces " + std::to_string(f) + " and " + std::to_string(g) + " at " +
                                  formatPoint(0.5 * (s.faceCentroid(f) + s.faceCentroid(g))));
            }
            r.problems.push_back(p);
        }
    }

    // Suggested voxel: about half the median edge, kept between diagonal/400 and diagonal/200.
    {
        std::vector<double> len;
        len.reserve(t.groups.size());
        for (std::size_t g = 0; g + 1 < t.groups.size(); ++g) {
            const HalfEdge& h = t.half[t.groups[g]];
            len.push_back((s.points[h.lo] - s.points[h.hi]).norm());
        }
        const double diag = (r.hi - r.lo).norm();
        double v = diag / 300.0;
        if (!len.empty()) {
            std::nth_element(len.begin(), len.begin() + len.size() / 2, len.end());
            r.medianEdge = len[len.size() / 2];
            v = 0.5 * r.medianEdge;
        }
        r.suggestedVoxel = std::clamp(v, diag / 400.0, diag / 200.0);
    }
    return r;
}

std::size_t fixOrientation(Surface& s)
{
    const Topology t = buildTopology(s);
    const std::string& src = s.source;
    // The faces around every edge: only manifold edges can be oriented.
    std::vector<std::vector<std::pair<std::int32_t, bool>>> nbr(s.faces.size()); // (neighbour, same direction)
    for (std::size_t g = 0; g + 1 < t.groups.size(); ++g) {
        const std::size_t b = t.groups[g], e = t.groups[g + 1];
        if (e - b > 2) {
            const HalfEdge& h = t.half[b];
            throw InputError(src, "cannot fix orientation: edge " + std::to_string(h.lo) + "-" + std::to_string(h.hi) + " at " +
                                      formatPoint(0.5 * (s.points[h.lo] + s.points[h.hi])) + " is shared by " + std::to_string(e - b) +
                                      " faces (non-manifold)");
        }
        if (e - b == 2) {
            const HalfEdge &x = t.half[b], &y = t.half[b + 1];
            if (x.face == y.face) continue;
            const bool same = x.forward == y.forward;
            nbr[x.face].emplace_back(y.face, same);
            nbr[y.face].emplace_back(x.face, same);
        }
    }
    // BFS per shell: a neighbour traversing the shared edge in the same direction must flip
    // relative to the current face.
    std::vector<std::int8_t> flip(s.faces.size(), -1);
    for (std::size_t seed = 0; seed < s.faces.size(); ++seed) {
        if (flip[seed] >= 0) continue;
        flip[seed] = 0;
        std::queue<std::int32_t> q;
        q.push(static_cast<std::int32_t>(seed));
        while (!q.empty()) {
            const std::int32_t f = q.front();
            q.pop();
            for (auto [g, same] : nbr[f]) {
                const std::int8_t want = static_cast<std::int8_t>(flip[f] ^ (same ? 1 : 0));
                if (flip[g] < 0) {
                    flip[g] = want;
                    q.push(g);
                } else if (flip[g] != want) {
                    throw InputError(src, "cannot fix orientation: the surface is not orientable (Moebius-like) near face " +
                                              std::to_string(g) + " at " + formatPoint(s.faceCentroid(g)));
                }
            }
        }
    }
    for (std::size_t f = 0; f < s.faces.size(); ++f)
        if (flip[f]) flipFace(s.faces[f]);
    // Then each shell outward: positive volume for bodies, negative for cavities.
    const Topology t2 = buildTopology(s);
    const std::vector<double> vol = shellVolumes(s, t2);
    const std::vector<int> depth = nestingDepth(s, t2.shellOf, t2.shells);
    std::vector<char> shellOpen(t2.shells, 0); // open shells have no inside: left as they are
    for (std::size_t g = 0; g + 1 < t2.groups.size(); ++g)
        if (t2.groups[g + 1] - t2.groups[g] == 1) shellOpen[t2.shellOf[t2.half[t2.groups[g]].face]] = 1;
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const std::int32_t sh = t2.shellOf[f];
        const bool ok = shellOpen[sh] || ((depth[sh] % 2 == 0) ? vol[sh] > 0 : vol[sh] < 0);
        if (!ok) {
            flipFace(s.faces[f]);
            flip[f] ^= 1;
        }
    }
    return static_cast<std::size_t>(std::count(flip.begin(), flip.end(), 1));
}

std::vector<std::int32_t> faceShells(const Surface& s, std::size_t* count)
{
    // By shared points (a closed manifold shell is one by edges and by points alike; no edge table)
    UnionFind uf(s.points.size());
    for (const auto& q : s.faces)
        for (int k = 1; k < Surface::arity(q); ++k) uf.unite(q[0], q[k]);
    std::vector<std::int32_t> id(s.points.size(), -1), shellOf(s.faces.size());
    std::size_t shells = 0;
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const std::int32_t r = uf.find(s.faces[f][0]);
        if (id[r] < 0) id[r] = static_cast<std::int32_t>(shells++);
        shellOf[f] = id[r];
    }
    if (count) *count = shells;
    return shellOf;
}

std::vector<int> faceNestingDepth(const Surface& s)
{
    std::size_t shells = 0;
    const std::vector<std::int32_t> shellOf = faceShells(s, &shells);
    const std::vector<int> depth = nestingDepth(s, shellOf, shells);
    std::vector<int> out(s.faces.size());
    for (std::size_t f = 0; f < s.faces.size(); ++f) out[f] = depth[shellOf[f]];
    return out;
}

std::size_t splitPatchesByFeatureAngle(Surface& s, double degrees)
{
    if (s.faces.empty()) return s.patchNames.size();
    if (s.facePatch.size() != s.faces.size()) s.facePatch.assign(s.faces.size(), 0);
    if (s.patchNames.empty()) s.patchNames = {""};
    const Topology t = buildTopology(s);
    const double cosLimit = std::cos(degrees * kPi / 180.0);
    UnionFind uf(s.faces.size());
    for (std::size_t g = 0; g + 1 < t.groups.size(); ++g) {
        const std::size_t b = t.groups[g], e = t.groups[g + 1];
        if (e - b != 2) continue; // open and non-manifold edges always separate patches
        const HalfEdge &x = t.half[b], &y = t.half[b + 1];
        if (s.facePatch[x.face] != s.facePatch[y.face]) continue;
        Vec3 nx = unitNormal(s, x.face), ny = unitNormal(s, y.face);
        if (x.forward == y.forward) ny = -ny;
        if (nx.dot(ny) >= cosLimit) uf.unite(x.face, y.face);
    }
    // Number the components per original patch, in order of their first face.
    const bool unnamed = s.patchNames.size() == 1 && (s.patchNames[0].empty() || s.patchNames[0] == "wall");
    std::vector<std::int32_t> compId(s.faces.size(), -1);
    std::vector<std::vector<std::int32_t>> comps(s.patchNames.size()); // new patch ids per old patch
    std::vector<std::int32_t> newPatch(s.faces.size());
    std::vector<std::int32_t> oldOfNew;
    for (std::size_t f = 0; f < s.faces.size(); ++f) {
        const std::int32_t root = uf.find(static_cast<std::int32_t>(f));
        if (compId[root] < 0) {
            compId[root] = static_cast<std::int32_t>(oldOfNew.size());
            oldOfNew.push_back(s.facePatch[f]);
            comps[s.facePatch[f]].push_back(compId[root]);
        }
        newPatch[f] = compId[root];
    }
    std::vector<std::string> names(oldOfNew.size());
    for (std::size_t p = 0; p < comps.size(); ++p)
        for (std::size_t k = 0; k < comps[p].size(); ++k) {
            const std::string base = unnamed ? std::string("patch") : s.patchNames[p];
            names[comps[p][k]] = comps[p].size() == 1 && !unnamed ? base : base + "_" + std::to_string(k + 1);
        }
    s.patchNames = std::move(names);
    s.facePatch = std::move(newPatch);
    return s.patchNames.size();
}

} // namespace eiko
