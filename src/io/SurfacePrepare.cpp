// eikomesh — prepareSurface: the one call the CLI commands use to get a meshable surface.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "surface/SurfaceCheck.h"
#include "surface/Caps.h"
#include "surface/Defeature.h"
#include "surface/Polygon.h"
#include "surface/Remesh.h"
#include "surface/TJunctions.h"

#include "common/Error.h"
#include "common/Log.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace eiko {
namespace {

/// "cannot be meshed as it is:" and every fatal problem with its first locations and hint.
std::string fatalProblems(const SurfaceReport& r)
{
    std::ostringstream msg;
    msg << "cannot be meshed as it is:";
    for (const SurfaceProblem& p : r.problems) {
        if (!p.fatal) continue;
        msg << "\n  " << p.message();
        for (const std::string& w : p.where) msg << "\n      " << w;
        if (p.count > p.where.size() && !p.where.empty()) msg << "\n      ...";
        if (!p.hint.empty()) msg << "\n    hint: " << p.hint;
    }
    return msg.str();
}

} // namespace

void closeTJunctionsAsRead(Surface& s, const std::string& path, const ReadOptions& read, SurfaceReport& report,
                           const CheckOptions& check)
{
    // Points on a neighbour's open edge (an exporter that split one side of an edge only): the face split
    // there, exactly; a surface open for any other reason stays open and is reported.
    if (read.weldTolerance < 0 ||
        std::none_of(report.problems.begin(), report.problems.end(), [](const SurfaceProblem& p) { return p.kind == "open-edges"; }))
        return;
    const TJunctionRepair t = closeTJunctions(s, 10 * std::max(read.weldTolerance, 1e-9) * s.diagonal());
    if (!t.faces) return;
    logInfo(path + ": " + std::to_string(t.points) + " points lay on an edge of a neighbouring face not split there " +
            "(T-junctions): " + std::to_string(t.faces) + " faces split at them (surface/TJunctions.h)");
    report = checkSurface(s, check);
}

Surface prepareSurface(const std::string& path, const PrepareOptions& options, SurfaceReport* report)
{
    Surface s = readSurface(path, options.read);
    if (options.splitQuads) {
        const std::size_t n = splitQuads(s);
        if (n) logInfo(path + ": split " + std::to_string(n) + " quads into triangles (--keep-quads keeps them)");
    }
    CheckOptions check;
    check.selfIntersections = options.checkSelfIntersections;
    if (options.featureAngle > 0) check.featureAngle = options.featureAngle;
    {
        // Orientation can only be fixed on an orientable manifold; other problems are reported below.
        SurfaceReport before = checkSurface(s, CheckOptions{false, check.featureAngle});
        auto has = [&](const char* kind) {
            return std::any_of(before.problems.begin(), before.problems.end(), [&](const SurfaceProblem& p) { return p.kind == kind; });
        };
        closeTJunctionsAsRead(s, path, options.read, before, CheckOptions{false, check.featureAngle});
        const bool wanted = options.fixOrientation && (!before.oriented || !before.outward) && !has("non-manifold-edges");
        if (wanted || has("inward-shells")) {
            const std::size_t flipped = fixOrientation(s);
            if (wanted) logInfo(path + ": --fix-orientation flipped " + std::to_string(flipped) + " faces");
            else logWarning(path + ": flipped " + std::to_string(flipped) + " faces of shells oriented against their nesting (a body's normals point out of it, a cavity's into it)");
        }
    }
    if (options.flipCaps) {
        const std::size_t flips = flipFlatCaps(s);
        if (flips) logInfo(path + ": flipped the long edge of " + std::to_string(flips) + " flat cap triangles (surface/Caps.h)");
    }
    double remesh = options.remesh;
    std::size_t slivers = 0;
    if (remesh < 0 && options.remeshSlivers) {
        for (std::size_t f = 0; f < s.faces.size(); ++f) {
            const double a = triangleAspect(s, f);
            slivers += std::isfinite(a) && a > kSliverAspect; // degenerate faces are the check's fatal problem
        }
        if (slivers) remesh = 0;
    }
    if (remesh >= 0 || options.defeature > 0) {
        // The repairs need a closed, oriented manifold that does not cut itself; anything else gets the
        // check's report (what is wrong, where, the hint) rather than the remesher's failure on it.
        SurfaceReport pre = checkSurface(s, check);
        if (!pre.meshable()) {
            if (report) *report = pre;
            throw InputError(path, fatalProblems(pre));
        }
    }
    if (slivers) // remesh was set to 0 (auto) for them above
        logWarning(path + ": " + std::to_string(slivers) + " sliver triangles (longest edge over " +
                   std::to_string(static_cast<int>(kSliverAspect)) +
                   " x altitude; every cell on one fails checkMesh): remeshing around them, or all of the surface when "
                   "its other triangles are long too (--remesh auto remeshes all of it, --remesh off keeps it as it "
                   "is, --write-surface FILE saves what is meshed)");
    // Remeshing first: it cuts long slivers into pieces whose short edges the collapses can then take.
    bool remeshed = false, remeshedAround = false, triedAround = false;
    if (remesh >= 0) {
        RemeshOptions ro;
        ro.targetLength = remesh;
        if (options.featureAngle > 0) ro.featureAngle = options.featureAngle;
        // A few slivers in a surface made with care: the rest keeps its triangles, its grading and its
        // volume (remeshed all at one length, a scan's fine detail coarsens and curved parts lose volume).
        // The region takes every face past 100 : 1, not only the slivers: a lattice's faces of 100-1000 : 1
        // left beside it thinned its layers to 1.3 % of their thickness and its core to aspect ratio 1.2e4.
        if (slivers) ro.region = sliverRegion(s, 100);
        // Where an earlier attempt's mesh had cells checkMesh would fail (the repairs): there only, too.
        bool spots = false;
        if (!options.remeshAround.empty()) {
            std::vector<std::uint8_t> near = regionAround(s, options.remeshAround, options.remeshAroundRadius);
            spots = std::find(near.begin(), near.end(), 1) != near.end();
            if (spots && ro.region.empty()) ro.region = std::move(near);
            else if (spots)
                for (std::size_t f = 0; f < near.size(); ++f) ro.region[f] |= near[f];
        }
        const RemeshReport r = remeshIsotropic(s, ro);
        std::ostringstream m;
        if (r.regions) {
            // Not `remeshed`: the repairs may still remesh all of it.
            remeshedAround = !r.kept, triedAround = true;
            m << path << ": --remesh around "
              << (spots ? slivers ? "the slivers and the cells checkMesh would fail" : "the cells checkMesh would fail"
                        : "the slivers")
              << ": ";
            if (r.kept) m << "every attempt made the surface cut through itself or left a flat face; meshing the surface as it was";
            else
                m << r.regionFaces << " faces in " << r.regions << " parts at lengths from " << r.targetLength << ", "
                  << r.facesBefore << " -> " << r.facesAfter << " faces, worst triangle aspect " << r.worstAspectBefore
                  << " -> " << r.worstAspectAfter << ", the two surfaces' points within " << r.maxDistance
                  << " of the other, the enclosed volume changed by " << 100 * r.volumeChange << " %";
            (r.kept ? logWarning : logInfo)(m.str());
        } else if (r.kept) {
            m << path << ": --remesh: every attempt (down to length " << r.targetLength
              << ") made the surface cut through itself or left a flat face; meshing the surface as it was";
            logWarning(m.str());
        } else {
            remeshed = true;
            m << path << ": --remesh " << (r.perShell ? "auto per shell, shortest " : "") << r.targetLength << ": "
              << r.facesBefore << " -> " << r.facesAfter
              << " faces (" << r.featureEdges << " feature edges and " << r.corners
              << " corners kept), worst triangle aspect " << r.worstAspectBefore << " -> " << r.worstAspectAfter
              << ", the two surfaces' points within " << r.maxDistance << " of the other (farthest at "
              << r.maxDistanceAt.transpose() << "), the enclosed volume changed by " << 100 * r.volumeChange << " %";
            if (r.preCollapsed) m << "; " << r.preCollapsed << " short edges collapsed first (a surface of slivers)";
            if (r.capFlips) m << "; " << r.capFlips << " flat caps it left flipped (surface/Caps.h)";
            if (r.attempts > 1) m << "; attempt " << r.attempts << " (longer lengths made it cut through itself, left a flat face, moved it by over 1 % of its diagonal or changed its volume by over 1 %)";
            logInfo(m.str());
        }
    }
    if (options.defeature > 0) {
        const DefeatureReport d = collapseShortEdges(s, options.defeature);
        std::ostringstream m;
        m << path << ": --defeature " << options.defeature << ": ";
        if (d.split) m << "split " << d.split << " edges across strip slivers, ";
        m << "collapsed " << d.collapsed << " short edges (the two surfaces' points within " << d.maxMove
          << " of the other)";
        if (d.refused) m << "; " << d.refused << " shorter edges kept (a collapse there would fold or tear the surface)";
        if (d.undoneRounds) m << "; the last round was undone (it made the surface cut through itself)";
        logInfo(m.str());
    }
    if (options.flipCaps && options.defeature > 0) {
        // A collapse can leave a flat cap (the remesher flips its own): the same exact repair as on the input.
        if (const std::size_t flips = flipFlatCaps(s))
            logInfo(path + ": flipped the long edge of " + std::to_string(flips) + " flat cap triangles the collapses left");
    }
    if (options.featureAngle > 0 && s.numPatches() <= 1) {
        const std::size_t n = splitPatchesByFeatureAngle(s, options.featureAngle);
        logInfo(path + ": split into " + std::to_string(n) + " patches at feature angle " + std::to_string(options.featureAngle));
    }
    SurfaceReport r = checkSurface(s, check);
    r.remeshed = remeshed;
    r.remeshedAround = remeshedAround;
    r.remeshKept = remesh >= 0 && !remeshed && !triedAround; // a failure around the slivers says nothing of all of it
    for (SurfaceProblem& p : r.problems)
        if ((remeshed || remeshedAround) && p.kind == "sliver-triangles") // the default repair ran already: what is left is a feature's
            p.hint = "left by the remeshing along feature edges (a strip narrower than its triangles: a tiny step or "
                     "chamfer); --defeature LENGTH collapses it";
    for (const SurfaceProblem& p : r.problems)
        if (!p.fatal)
            logWarning(path + ": " + p.message() + (p.where.empty() ? "" : " (first: " + p.where[0] + ")") +
                       (p.hint.empty() ? "" : "; " + p.hint));
    if (report) *report = r;
    if (!r.meshable()) throw InputError(path, fatalProblems(r));
    return s;
}

} // namespace eiko
