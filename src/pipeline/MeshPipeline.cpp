// eikomesh — the whole pipeline and its repair ladder (MeshPipeline.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "pipeline/MeshPipeline.h"

#include "common/Error.h"
#include "common/Log.h"
#include "common/Release.h"
#include "common/Text.h"
#include "core/Core.h"
#include "field/DistanceField.h"
#include "io/SurfaceIO.h"
#include "layers/Layers.h"
#include "quality/FoamCriteria.h"
#include "quality/Quality.h"
#include "surface/DelaunayFlips.h"
#include "surface/Refine.h"
#include "surface/Remesh.h"
#include "surface/SurfaceCheck.h"
#include "surface/ThinGaps.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace eiko {

namespace {

/// One attempt of the ladder: the job, and what the repairs set (never an option).
struct Attempt : MeshJob {
    explicit Attempt(const MeshJob& job) : MeshJob(job) {}
    /// Split triangles across thin gaps (splitAcrossThinGaps) first.
    bool thinGaps = false;
    /// The fingerprint of the surface the last attempt meshed (surfaceFingerprint); an attempt whose repairs
    /// leave that same surface stops before the field (kSameSurface).
    std::uint64_t lastSurface = 0;
    /// An earlier attempt's automatic remeshing failed on this input (it is deterministic).
    bool remeshFailed = false;
    /// Remesh only around these points (PrepareOptions::remeshAround), if the surface is remeshed.
    std::vector<Vec3> remeshAround;
    std::vector<double> remeshAroundRadius;
    /// Remesh at the layers' scale where they reach under 3/4 of their thickness on long thin triangles
    /// (off once the surface so remeshed could not be meshed: the surface as it was keeps its thinned layers).
    bool layersRemesh = true;
};

/// runMeshOnce made the mesh (the result is filled).
constexpr int kDone = 0;

/// Returned by runMeshOnce when it stopped before the result so that the surface can be repaired.
constexpr int kRepairAndRetry = -1;
/// Returned by runMeshOnce when its repairs left the surface the last attempt meshed (Attempt::lastSurface):
/// the same mesh would follow (a remesher that kept the surface, say).
constexpr int kSameSurface = -2;
/// A repair attempt that threw (the ladder's `attempt`): the ladder goes on with what the last attempt found.
constexpr int kAttemptFailed = -3;

/// FNV-1a over the points' coordinates, the faces and their patches: equal for the same surface.
std::uint64_t surfaceFingerprint(const Surface& s)
{
    std::uint64_t h = 1469598103934665603ull;
    auto mix = [&](const void* data, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
    };
    mix(s.points.data(), s.points.size() * sizeof(Vec3));
    mix(s.faces.data(), s.faces.size() * sizeof(Surface::Face));
    mix(s.facePatch.data(), s.facePatch.size() * sizeof(std::int32_t));
    return h;
}
/// Above this many cells the summary leaves out checkMesh's face skewness (its face index: ~40 B per cell).
constexpr std::size_t kFoamCriteriaMaxCells = 20000000;
/// A layer needle whose base triangle is longer than this many times its altitude is the surface's.
constexpr double kStripAspect = 10;

/// Triangle (p0, p1, p2) as a strip of the surface: its width (the shortest altitude) and whether its
/// longest edge is over kStripAspect times that.
struct Strip {
    double width = 0;
    bool thin = false;
};
Strip stripOf(const Vec3& p0, const Vec3& p1, const Vec3& p2)
{
    const double longest = std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
    const double altitude = (p1 - p0).cross(p2 - p0).norm() / longest;
    return {altitude, longest > kStripAspect * altitude};
}

/// The most faces a repair may give a surface of `faces` before meshing it costs more than it helps: 20
/// times as many, at least 100,000 and at most 2 million.
double repairFaceBudget(std::size_t faces) { return std::min(std::max(20.0 * double(faces), 1e5), 2e6); }

/// Wall triangles larger than the layers are thick, one of whose corners a thin gap or a layer end holds
/// down, tilt their whole layer top (raw CSG and CAD exports: a box face in two triangles): refined there
/// (layers/Layers.h, refineWhereLayersThin), said, and the surface written again.
void refineWhereLayersThin(Surface& surface, LayerStack& stack, const DistanceField& field, const LayerOptions& lo,
                           const Attempt& a)
{
    const LayerRefinement r = refineWhereLayersThin(surface, stack, field, lo);
    if (!r.edgesSplit) return;
    logInfo("layers: the surface refined where its triangles are larger than the layers are thick and the layers "
            "thin out across them (--remesh off keeps it as it is): " + std::to_string(r.edgesSplit) + " edges split in " +
            std::to_string(r.rounds) + (r.rounds == 1 ? " round, " : " rounds, ") + std::to_string(r.facesBefore) +
            " -> " + std::to_string(r.facesAfter) + " faces; full thickness on " + fmt(100 * r.fullBefore, 4) + "% -> " +
            fmt(100 * stack.wallFacesFullThickness, 4) + "% of wall faces, thickness reached " +
            fmt(100 * r.reachedBefore, 4) + "% -> " + fmt(100 * stack.thicknessReached, 4) + "%");
    if (!a.writeSurfaceTo.empty()) {
        writeSurface(surface, a.writeSurfaceTo);
        logInfo("wrote the surface as meshed (refined) to " + a.writeSurfaceTo);
    }
}

/// A first layer thinner than 1/1000 of its wall triangles (an explicit --first-height: 0.0003 on triangles 0.64
/// long) makes prisms past checkMesh's aspect ratio 1000 (about half the edge over the height): the wall edges
/// longer than `maxLength` are split (surface/Refine.h: the input's geometry exactly), if the surface stays of
/// a size to mesh (at most 20 times its faces, 2 million).
std::size_t splitWallEdgesLongerThan(Surface& surface, double maxLength, const std::vector<std::string>& noLayers)
{
    std::vector<char> wall(std::max<std::size_t>(surface.numPatches(), 1), 1);
    for (const auto& n : noLayers)
        if (const int p = surface.patchIndex(n); p >= 0) wall[static_cast<std::size_t>(p)] = 0;
    const std::size_t before = surface.numFaces();
    const LongEdgeSplit r = splitEdgesLongerThan(surface, maxLength, wall, repairFaceBudget(before));
    if (r.refused)
        logWarning("the first layer " + fmt(maxLength / 1000, 3) + " thick is under 1/1000 of wall triangles " +
                   fmt(r.longest, 3) + " long: their prisms can fail checkMesh's aspect ratio 1000; splitting them "
                   "would make ~" + fmt(r.projectedFaces, 3) + " faces (a larger --first-height keeps them within it)");
    if (r.split)
        logInfo("surface: " + std::to_string(r.split) + " wall edges longer than 1000 first layers (" + fmt(maxLength, 3) +
                ") split at their midpoints, " + std::to_string(before) + " -> " + std::to_string(surface.numFaces()) +
                " faces: the prisms on them stay within checkMesh's aspect ratio (--remesh off keeps the triangles)");
    return r.split;
}

/// The core's tetrahedra are at most --max-size (by default a twentieth of the surface's diagonal), and TetGen
/// keeps the surface face for face: a coarser surface (a CAD export's box face in two triangles) left the
/// whole core as coarse as its triangles and its prisms as wide (a 12-triangle cube: 12 core tetrahedra, 72
/// cells). Its edges longer than the core's (`maxLength`: 1.5 times that, which TetGen's refinement keeps its
/// edges within, see Core.cpp) are split at their midpoints (surface/Refine.h), if the surface stays of a size
/// to mesh; before and after, the flat parts' triangles are flipped to Delaunay (surface/DelaunayFlips.h: a
/// CAD fan's slivers, which the splits alone only shorten), and what the flips made long is split again. The
/// input's geometry exactly, but for the flatness tolerance of the flips; all of it said.
bool refineToCoreSize(Surface& surface, double maxLength, bool explicitSize)
{
    const std::size_t before = surface.numFaces();
    const std::string size = explicitSize ? "1.5 --max-size (" + fmt(maxLength, 3) + ")"
                                          : "the core's tetrahedra (" + fmt(maxLength, 3) + ", 1.5/20 of the diagonal)";
    // Flipped first: the fan's spokes split at their midpoints crowd their points towards the apex (a slab's
    // fan: 0.9 degrees before and after); flipped, split, flipped: 8.1 degrees (tests/surface).
    std::size_t split = 0, flips = flipCoplanarToDelaunay(surface);
    for (int round = 0; round < 3; ++round) {
        const LongEdgeSplit r = splitEdgesLongerThan(surface, maxLength, {}, repairFaceBudget(before));
        if (r.refused && round == 0) // the core then takes the triangles' size: a mesh all the same
            logInfo("surface: triangles up to " + fmt(r.longest, 3) + " long, coarser than " + size +
                    ", not split: that would make ~" + fmt(r.projectedFaces, 3) + " faces");
        split += r.split;
        if (!r.split) break;
        flips += flipCoplanarToDelaunay(surface);
    }
    if (split)
        logInfo("surface: " + std::to_string(split) + " edges longer than " + size + " split at their midpoints, " +
                std::to_string(before) + " -> " + std::to_string(surface.numFaces()) + " faces (kept as they are with remeshing off)");
    if (flips)
        logInfo("surface: " + std::to_string(flips) + " edges flipped to Delaunay in the flat parts (their triangles' "
                "shapes; the points and creases kept; not with remeshing off)");
    return split || flips;
}

/// Facing triangles across a thin gap of the fluid larger than kThinGapRatio times it (coarse CAD or CSG
/// exports: two box faces 0.001 apart in two triangles each) leave the core only tetrahedra about as flat as
/// L / gap (checkMesh fails past 1000): split there (surface/ThinGaps.h), if the surface stays of a size to
/// mesh, and said. Only in the repairs' attempts: up front it cost cheese.off, whose holes come within
/// 2e-6 of its surface, 7 points of full thickness and 3.6 times the time for a mesh it made anyway. 50
/// keeps those tets near the core's sliver target (aspect ratio 100) with the layers in the gap taking up to
/// half of it; 8 made 70 times the faces on a channel 0.001 high, and the sliver removal spent minutes on
/// the tets along its rims.
constexpr double kThinGapRatio = 50;
/// A gap the rounds cannot bring within kThinGapRatio is still split as far as they go while that brings it
/// within this ratio, the cells across it then within checkMesh's aspect ratio 1000 (two 12-triangle cubes
/// 1e-4 apart: 6 rounds leave triangles 220 times the gap); past it the faces are in contact, not a gap.
constexpr double kThinGapLimit = 400;
bool splitAcrossThinGaps(Surface& surface, Side side, double diag)
{
    const std::size_t before = surface.numFaces();
    const ThinGapRefinement r =
        refineAcrossThinGaps(surface, side == Side::Out, kThinGapRatio, repairFaceBudget(before), 1e-5 * diag, 6, kThinGapLimit);
    if (r.budgetHit)
        logWarning("surface: triangles facing each other across gaps as narrow as " + fmt(r.narrowest, 3) +
                   " are larger than " + fmt(kThinGapRatio) + " times the gap, and splitting them further would take the "
                   "surface past " + fmt(repairFaceBudget(before), 3) + " faces: the cells in the gap can fail checkMesh's "
                   "aspect ratio (--remesh LENGTH, or a finer surface there)");
    if (!r.edgesSplit) return false;
    logInfo("surface: " + std::to_string(r.edgesSplit) + " edges split in " + std::to_string(r.rounds) +
            (r.rounds == 1 ? " round" : " rounds") + " where triangles face each other across gaps of the fluid narrower " +
            "than 1/" + fmt(kThinGapRatio) + " of their size (narrowest " + fmt(r.narrowest, 3) + "), " +
            std::to_string(before) + " -> " + std::to_string(r.facesAfter) +
            " faces: the cells in the gaps stay within checkMesh's aspect ratio (--remesh off keeps the triangles)");
    return true;
}

/// What a first attempt found that checkMesh would fail (runMeshOnce with `repair`).
struct RepairHint {
    bool remeshed = false;      ///< the surface was remeshed already
    bool remeshedAround = false; ///< the first attempt's surface was remeshed around its slivers
    bool remeshKept = false;    ///< the automatic remeshing was tried and failed (the surface kept as it was)
    std::size_t quads = 0;      ///< quads in the surface as meshed
    double defeatureLength = 0; ///< collapse surface edges below this in the last attempt
    double remeshLength = 0;    ///< > 0: remesh at this length (layer ends as thin as the layers)
    bool layersThin = false;    ///< remeshLength because the layers thinned out on long thin triangles
    std::uint64_t surface = 0;  ///< surfaceFingerprint of the surface meshed
    std::string where;
    /// Where the cells checkMesh would fail stand, and how far around each the surface made them: what a
    /// repair remeshes first (PrepareOptions::remeshAround).
    std::vector<Vec3> around;
    std::vector<double> aroundRadius;
};

/// The pipeline once: kDone with `out` filled. With `repair`, a mesh checkMesh would fail is not returned:
/// the function returns kRepairAndRetry and fills `repair`. `repeat`: an earlier attempt ran (its time is
/// reported, what it logged about the options is not logged again).
int runMeshOnce(const Attempt& a, RepairHint* repair, const Stopwatch& total, bool repeat, MeshResult& out)
{
    std::vector<std::pair<std::string, double>> timings;
    if (repeat) timings.emplace_back("earlier attempts (surface repair)", total.seconds());
    Stopwatch sw;

    // 1. Surface: read, weld, check, optional fixes and feature-angle patches.
    PrepareOptions prep;
    prep.fixOrientation = a.fixOrientation;
    prep.featureAngle = a.featureAngle;
    prep.checkSelfIntersections = a.checkSelfIntersections;
    prep.defeature = a.defeature;
    prep.splitQuads = !a.keepQuads;
    prep.remeshSlivers = a.remesh == "needed";
    prep.remeshAround = a.remeshAround;
    prep.remeshAroundRadius = a.remeshAroundRadius;
    prep.remesh = a.remesh == "needed" || a.remesh == "off" ? -1 : a.remesh == "auto" ? 0 : std::stod(a.remesh);
    if (a.remeshFailed && prep.remesh <= 0) {
        prep.remesh = -1, prep.remeshSlivers = false;
        logInfo("surface: not remeshed (its automatic remeshing failed in an earlier attempt)");
    }
    SurfaceReport srep;
    logInfo("reading " + a.surface);
    Surface surface = prepareSurface(a.surface, prep, &srep);
    if (repair) // known before a later stage can fail
        repair->remeshed = srep.remeshed, repair->remeshedAround = srep.remeshedAround, repair->remeshKept = srep.remeshKept,
        repair->quads = surface.numQuads();
    if (!a.writeSurfaceTo.empty()) {
        writeSurface(surface, a.writeSurfaceTo);
        logInfo("wrote the surface as meshed to " + a.writeSurfaceTo);
    }
    timings.emplace_back("surface", sw.seconds());
    logInfo("surface: " + std::to_string(surface.numFaces()) + " faces, " +
            std::to_string(surface.numPatches()) + " patches (" + fmt(sw.seconds(), 3) + " s)");

    const double diag = surface.diagonal();
    // --no-layers names: spaces around them ("inlet, outlet") dropped; a name that matches no patch
    // exactly but one patch without regard to case is that patch.
    std::vector<std::string> noLayers;
    for (std::string p : a.noLayers) {
        p.erase(0, p.find_first_not_of(" \t"));
        p.erase(p.find_last_not_of(" \t") + 1);
        if (p.empty()) continue;
        if (surface.patchIndex(p) < 0) {
            std::vector<std::string> like;
            for (const auto& n : surface.patchNames)
                if (lowerAscii(n) == lowerAscii(p)) like.push_back(n);
            if (like.size() == 1) {
                if (!repeat) logInfo("--no-layers " + p + ": the patch '" + like[0] + "'");
                p = like[0];
            } else {
                std::string names;
                for (const auto& n : surface.patchNames) names += (names.empty() ? "" : ", ") + n;
                throw InputError(a.surface, "--no-layers names patch '" + p +
                                                "', which the surface does not have (patches: " + names + ")");
            }
        }
        noLayers.push_back(p);
    }

    // 2. Side and farfield: an external farfield implies outward layers, and vice versa.
    const FarfieldOptions far = a.farfield;
    const Side side = a.side;
    if (side == Side::Both) throw UsageError("--side", "the layers grow on one side: in or out");
    if (side == Side::Out && far.kind == FarfieldOptions::Kind::None)
        throw UsageError("--farfield", "external flow (--side out) needs a farfield: box or sphere");
    if (side == Side::In && far.kind != FarfieldOptions::Kind::None)
        throw UsageError("--farfield", "a farfield needs external flow (--side out)");

    // Not after --remesh LENGTH: the surface is then at the length asked for.
    bool refined = (a.remesh == "needed" || a.remesh == "auto") &&
                   refineToCoreSize(surface, 1.5 * (a.maxSize > 0 ? a.maxSize : diag / 20), a.maxSize > 0);

    // 3. Layer distances.
    LayerOptions lo;
    lo.layers = a.layers;
    lo.growth = a.growth;
    lo.thickness = a.thickness;
    lo.firstHeight = a.firstHeight;
    if (lo.firstHeight <= 0 && lo.thickness <= 0) {
        lo.firstHeight = defaultFirstHeight(surface, noLayers, side);
    }
    lo.side = side;
    lo.noLayers = noLayers;
    lo.collapseAngle = a.collapseAngle;
    lo.collapseRatio = a.collapseRatio;
    lo.collapseSkewness = a.collapseSkewness;
    lo.faceTetsCut = a.faceTetsCut;
    lo.keepFirstHeight = !a.scaleLayers;
    lo.threads = a.threads;
    std::vector<double> d;
    try {
        d = layerDistances(lo);
    } catch (const std::invalid_argument& e) {
        std::string m = e.what();
        if (m.rfind("layers: ", 0) == 0) m.erase(0, 8); // UsageError adds the name
        throw UsageError("layers", m);
    }
    const double T = d.empty() ? 0.0 : d.back();
    refined = (a.thinGaps && a.remesh != "off" && splitAcrossThinGaps(surface, side, diag)) || refined;
    refined = (lo.layers > 0 && a.remesh != "off" && splitWallEdgesLongerThan(surface, 1000 * d.front(), noLayers)) || refined;
    if (refined && !a.writeSurfaceTo.empty()) writeSurface(surface, a.writeSurfaceTo);
    if (repair) {
        repair->surface = surfaceFingerprint(surface);
        if (repair->surface == a.lastSurface) {
            logWarning("the repairs left the surface as the last attempt meshed it: not meshed again");
            return kSameSurface;
        }
    }

    // 4. Distance field, only as far out as the layers need.
    LayerStack stack;
    FieldStats fstats;
    double voxel = a.voxel > 0 ? a.voxel : srep.suggestedVoxel;
    if (!(voxel > 0)) voxel = diag / 256;
    // Inside, a band deeper than usefulBandDepth holds nothing, and coarsening the voxel for it would only
    // blur the field where the layers collide (a pipe 1 across asked for 495 of layers: voxel 7.7 before).
    const double depth = usefulBandDepth(surface, side, T);
    if (!(a.voxel > 0) && lo.layers > 0 && depth > kMaxBandDepth * voxel) {
        const double coarse = depth / kMaxBandDepth;
        logWarning("the layers' total thickness " + fmt(T) + " is " + fmt(T / diag, 3) + " times the surface's diagonal" +
                   (depth < T ? ", its band " + fmt(depth) + " deep inside" : std::string()) + " (" +
                   fmt(depth / voxel, 3) + " voxels of " + fmt(voxel) + "): the distance field is solved at voxel " +
                   fmt(coarse) + ", as a band that deep grows with its cube (--voxel sets it)");
        voxel = coarse;
    }
    if (lo.layers > 0) {
        sw.reset();
        FieldOptions fo;
        fo.voxel = voxel;
        fo.band = depth + kBandMarginVoxels * voxel;
        fo.side = side;
        fo.threads = a.threads;
        logInfo("distance field: voxel " + fmt(voxel) + ", band " + fmt(fo.band) + " (" + sideName(side) + ")");
        DistanceField field = computeDistanceField(surface, fo);
        fstats = field.stats();
        timings.emplace_back("field", sw.seconds());
        logInfo("distance field: " + std::to_string(fstats.activeVoxels) + " active voxels, " +
                std::to_string(fstats.iterations) + " sweep cycles (" + fmt(sw.seconds(), 3) + " s)");

        sw.reset();
        logInfo("layers: " + std::to_string(lo.layers) + " layers, first height " + fmt(d.front()) +
                ", total " + fmt(T));
        stack = growLayers(surface, field, lo);
        if (a.remesh != "off") refineWhereLayersThin(surface, stack, field, lo, a);
        timings.emplace_back("layers", sw.seconds());
        // Under 3/4 of the thickness on a surface of long thin triangles (raw CSG and CAD exports, aspect 450 but
        // under the sliver bound): the prisms on them are invalid at any height until the limiter has collapsed
        // most of the wall (a Manifold CSG box: 2.4 % of the thickness reached; remeshed at 4 T: 91 %). Remeshed
        // at the layers' scale before the core is built, as the needles are, if the surface stays of a size.
        // (Not after the remeshing around slivers, which remeshed every triangle past 100 : 1: what limits the
        // layers there is the geometry, a lattice's thin walls, say, as on a surface remeshed all.)
        if (repair && a.remesh == "needed" && a.layersRemesh && !srep.remeshed && !srep.remeshedAround &&
            stack.thicknessReached < 0.75) {
            const double worst = worstTriangleAspect(surface);
            // At four times the thickness (the thin spots' recovery, LayerOptions::maxThicknessSlope), but at most
            // 16 times the faces: two layers 0.005 thick on a 146-triangle solid 2 across gave 173k cells at 4 T.
            const double automatic = autoRemeshLength(surface);
            const double length = std::min(automatic, std::max(4 * T, 0.25 * automatic));
            const double faces = srep.area / (0.433 * length * length);
            if (worst > 20 && faces <= repairFaceBudget(surface.numFaces())) {
                repair->remeshed = false;
                repair->remeshLength = length;
                repair->layersThin = true;
                repair->where = "the layers reached " + fmt(100 * stack.thicknessReached, 3) +
                                "% of their thickness on a surface of triangles up to " + fmt(worst, 3) +
                                " : 1 (prisms on long thin triangles are invalid at any height)";
                return kRepairAndRetry;
            }
        }
        logInfo("layers: " + std::to_string(stack.cells.numCells()) + " cells; all layers on " +
                fmt(100 * stack.wallFacesAllLayers, 4) + "% of wall faces, full thickness on " +
                fmt(100 * stack.wallFacesFullThickness, 4) + "%, thickness reached " +
                fmt(100 * stack.thicknessReached, 4) + "% (" + fmt(sw.seconds(), 3) + " s)");
    } else {
        stack = growLayers(surface, FieldSampler{}, lo);
    }

    // 5. Core.
    sw.reset();
    CoreOptions co;
    co.maxSize = a.maxSize;
    co.farfield = far;
    co.seedInterior = a.seedCore;
    co.subdomainFaces = a.subdomainFaces;
    co.tetgenTimeLimit = a.tetgenTimeLimit;
    co.verbose = a.verboseCore;
    logInfo("core: TetGen");
    CoreReport coreReport;
    HybridMesh mesh;
    try {
        mesh = buildHybridMesh(surface, std::move(stack), co, &coreReport);
    } catch (MeshingError& e) {
        for (double& r : e.radius) r += T; // on the layer tops: as far from the wall as the layers reach
        throw;
    }
    const double tetgenSeconds = coreReport.tetgenSeconds;
    timings.emplace_back("core", sw.seconds());
    timings.emplace_back("core (TetGen alone)", tetgenSeconds);
    logInfo("core: " + std::to_string(mesh.count(CellType::Tet)) + " tetrahedra (" + fmt(sw.seconds(), 3) + " s)");
    // The mesh took the cells and points; only the stack's statistics are used below (issue #7: at 10 M
    // triangles its geometry is GBs).
    stack.core = Surface{};
    release(stack.points, stack.corePointId, stack.coreFaceIsBoundary, stack.boundaryFaces, stack.boundaryPatch,
            stack.nodeThicknessRatio);

    // 6. Quality.
    sw.reset();
    std::vector<CellQuality> q = cellQuality(mesh);
    const QualityReport qr = summarizeQuality(mesh, q);
    timings.emplace_back("quality", sw.seconds());
    logInfo("quality: " + std::to_string(q.size()) + " cells (" + fmt(sw.seconds(), 3) + " s)");

    std::size_t invalid = 0, needles = 0, worstNeedle = 0;
    for (std::size_t c = 0; c < q.size(); ++c) {
        invalid += q[c].minJacobian <= 0;
        if (q[c].foamAspect > FoamCriteria::kMaxAspect) ++needles;
        if (q[c].foamAspect > q[worstNeedle].foamAspect) worstNeedle = c;
    }
    if (invalid > 0)
        throw MeshingError(std::to_string(invalid) + " cells with a non-positive Jacobian; no mesh written");
    // Where a repair remeshes first (RepairHint::around): about a failing cell's centre, as far as the layers
    // reach (a core cell stands on the layer tops, not on the wall) and twice its size.
    auto around = [&](const Vec3& at, double size) {
        if (!repair) return;
        repair->around.push_back(at);
        repair->aroundRadius.push_back(T + 2 * size);
    };
    if (needles && repair)
        for (std::size_t c = 0; c < q.size(); ++c) {
            if (!(q[c].foamAspect > FoamCriteria::kMaxAspect)) continue;
            const std::int32_t* v = mesh.cell(c);
            const int n = cellNodeCount(mesh.cellType[c]);
            Vec3 centre = Vec3::Zero();
            double size = 0;
            for (int i = 0; i < n; ++i) centre += mesh.points[v[i]] / n;
            for (int i = 0; i < n; ++i) size = std::max(size, (mesh.points[v[i]] - centre).norm());
            around(centre, size);
        }
    if (needles) {
        // Valid, but OpenFOAM's checkMesh fails the mesh on them.
        const std::int32_t* v = mesh.cell(worstNeedle);
        const int n = cellNodeCount(mesh.cellType[worstNeedle]);
        double shortest = std::numeric_limits<double>::infinity(), longest = 0;
        Vec3 c = Vec3::Zero();
        for (int i = 0; i < n; ++i) {
            c += mesh.points[v[i]] / n;
            for (int j = i + 1; j < n; ++j) {
                const double l = (mesh.points[v[i]] - mesh.points[v[j]]).norm();
                shortest = std::min(shortest, l), longest = std::max(longest, l);
            }
        }
        const std::string where = std::to_string(needles) + " cells past checkMesh's aspect ratio 1000, worst " +
                                  fmt(q[worstNeedle].foamAspect, 4) + " at " + formatPoint(c);
        // The surface's own features make core needles (a cell on a 100 : 1 bevel strip is one whatever
        // the core does): the caller remeshes, then collapses the edges about as short as the needle's
        // shortest one. A layer cell's thinness is the first height's, unless its base triangle is a
        // strip itself (a step 0.002 high on a face 0.1 wide): then the strip's width is what to collapse.
        const CellType worstType = mesh.cellType[worstNeedle];
        double width = shortest;
        bool surfaceMade = mesh.cellRegion[worstNeedle] == kCoreRegion;
        if (!surfaceMade && worstType == CellType::Wedge) {
            const Strip base = stripOf(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]]);
            surfaceMade = base.thin;
            width = base.width;
        }
        if (repair && surfaceMade) {
            repair->remeshed = srep.remeshed;
            repair->defeatureLength = std::min(2 * width, 0.005 * diag);
            repair->where = where;
            return kRepairAndRetry;
        }
        if (repair && worstType != CellType::Hex) { // not surfaceMade: returned above
            // A pyramid or tetrahedron where the layers end is about as flat as the layer is thin over its
            // wall triangle (an explicit --first-height under ~1/1000 of the triangles, s13 of the random
            // CAD sweep), and a prism as flat where the layers were thinned (a thin gap: 0.00065 thick on
            // triangles 1.42 long): triangles short enough to bring the worst to ~600, if the surface stays
            // of a size to mesh (at most 20 times its faces, 2 million).
            const double length = longest * 600.0 / q[worstNeedle].foamAspect;
            const double faces = srep.area / (0.433 * length * length); // srep: the surface as meshed
            if (faces <= repairFaceBudget(surface.numFaces())) {
                repair->remeshed = srep.remeshed;
                repair->remeshLength = length;
                repair->where = where + (worstType == CellType::Wedge ? ": a prism of layers thinned there"
                                                                        : ": a cell where the layers end") +
                                ", as thin as the layers over wall triangles too long for them";
                return kRepairAndRetry;
            }
        }
        if (mesh.cellRegion[worstNeedle] != kCoreRegion)
            // a layer cell on a wall triangle of normal shape: its thinness is the layer height's (with
            // an explicit --first-height below 1/1000 of the triangles, the pyramids and tetrahedra where
            // the layers end are ~2x flatter than the prisms by checkMesh's measure)
            logWarning(where + ": a " + cellTypeName(worstType) + " of the layers, " + fmt(shortest, 3) +
                       " thick on a wall triangle " + fmt(longest, 3) + " long; a larger --first-height, or a surface of "
                       "smaller triangles (--remesh LENGTH), keeps the layer cells within it");
        else
            logWarning(where + ", next to surface features far thinner than their neighbours (bevels, steps): "
                       "--remesh auto and --defeature LENGTH change the surface there");
    }
    // checkMesh also fails a mesh on one face past skewness 4. The layers end theirs below that; what
    // the core's sliver removal cannot bring down stands on the surface as it is (a core tet on a small
    // wall triangle where the layers end, leaning on the layer tops around it): repaired the same way.
    const SliverReport& sl = coreReport.slivers;
    if (sl.worstSkewness > FoamCriteria::kMaxSkewness) {
        const std::string where = "a core face of checkMesh skewness " + fmt(sl.worstSkewness, 4) + " (past " +
                                  fmt(FoamCriteria::kMaxSkewness) + ") at " + formatPoint(sl.worstSkewnessAt);
        if (repair) {
            around(sl.worstSkewnessAt, std::max(2 * sl.worstSkewnessEdge, srep.medianEdge));
            repair->remeshed = srep.remeshed;
            repair->defeatureLength = std::min(2 * sl.worstSkewnessEdge, 0.005 * diag);
            repair->where = where;
            return kRepairAndRetry;
        }
        logWarning(where + ": --remesh auto and --defeature LENGTH change the surface there");
    }
    // checkMesh's two bounds over every cell and face, as `eikomesh check` computes them: the verdict the
    // solver's checkMesh will give, in the summary. Its face index costs ~40 B per cell: skipped on the
    // largest meshes (issue #7), where the per-cell aspect ratio above still stands.
    FoamCriteria fc;
    const bool fcDone = mesh.numCells() <= kFoamCriteriaMaxCells;
    if (fcDone) {
        sw.reset();
        fc = foamCriteria(mesh);
        timings.emplace_back("checkMesh bounds", sw.seconds());
        if (fc.skewFaces && fc.maxSkewnessOnBoundary && fc.maxSkewnessFaceSize == 3) {
            // A wall triangle as thin as a strip (a cap: one corner a hair from the opposite edge, left by the
            // remeshing on a flat face) under a cell whose centre is off it sideways by more than that hair
            // (lever.stl outside, 10 layers: 0.41 long, 0.001 wide, skewness 4.42): collapsed like the needles.
            const auto& p = fc.maxSkewnessFace;
            const Strip face = stripOf(p[0], p[1], p[2]);
            if (repair && face.thin) {
                around(fc.maxSkewnessAt, std::max({(p[1] - p[0]).norm(), (p[2] - p[1]).norm(), (p[0] - p[2]).norm()}));
                repair->remeshed = srep.remeshed;
                repair->defeatureLength = std::min(2 * face.width, 0.005 * diag);
                repair->where = "a wall face of checkMesh skewness " + fmt(fc.maxSkewness, 4) + " (past " +
                                fmt(FoamCriteria::kMaxSkewness) + ") at " + formatPoint(fc.maxSkewnessAt) +
                                ", a strip " + fmt(face.width, 3) + " wide";
                return kRepairAndRetry;
            }
        }
        if (fc.skewFaces && repair && fc.maxSkewnessFaceSize >= 3) {
            // The worst face far smaller than the surface's triangles: a cluster of tiny wall faces (a CAD
            // sliver face gmsh meshed at 1/500 of its neighbours' size) under cells the size of the core's,
            // whose centres line misses the tiny face (a recombined CAD surface, cad_sweep --quads s01:
            // 107 faces past 4, worst 7.56). Remeshed, then collapsed at twice that face's size, as the needles.
            double longest = 0;
            for (int i = 0; i < fc.maxSkewnessFaceSize; ++i)
                longest = std::max(longest, (fc.maxSkewnessFace[i] - fc.maxSkewnessFace[(i + 1) % fc.maxSkewnessFaceSize]).norm());
            const double median = srep.medianEdge; // srep: the surface as meshed
            if (longest < 0.1 * median) {
                around(fc.maxSkewnessAt, median);
                repair->remeshed = srep.remeshed;
                repair->defeatureLength = std::min(2 * longest, 0.005 * diag);
                repair->where = std::to_string(fc.skewFaces) + " faces past checkMesh's skewness 4, worst " + fmt(fc.maxSkewness, 4) +
                                " at " + formatPoint(fc.maxSkewnessAt) + " on a face " + fmt(longest, 3) +
                                " across (the surface's edges: " + fmt(median, 3) + ")";
                return kRepairAndRetry;
            }
        }
        if (fc.wrongPyramids && fc.wrongPyramidCell >= 0) {
            // A cell whose OpenFOAM centre falls outside one of its faces: a prism on a wall strip (a step
            // 1e-3 high left by a CSG cut, remeshed into triangles 0.37 long: Manifold sweep, seed 2004)
            // or a cell as flat among tiny wall faces. Collapsed at the strip's width, as the needles.
            const auto c = static_cast<std::size_t>(fc.wrongPyramidCell);
            const std::int32_t* v = mesh.cell(c);
            const int n = cellNodeCount(mesh.cellType[c]);
            double width = std::numeric_limits<double>::infinity();
            bool surfaceMade = false;
            if (mesh.cellType[c] == CellType::Wedge) {
                const Strip base = stripOf(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]]);
                surfaceMade = base.thin, width = base.width;
            } else {
                for (int i = 0; i < n; ++i)
                    for (int j = i + 1; j < n; ++j) width = std::min(width, (mesh.points[v[i]] - mesh.points[v[j]]).norm());
                surfaceMade = width < 0.1 * srep.medianEdge;
            }
            const std::string where = std::to_string(fc.wrongPyramids) + " inverted face pyramids (checkMesh's "
                                      "\"incorrectly oriented\" faces) of a " + cellTypeName(mesh.cellType[c]) + " at " +
                                      formatPoint(fc.wrongPyramidAt);
            if (repair && surfaceMade) {
                double size = 0;
                for (int i = 0; i < n; ++i) size = std::max(size, (mesh.points[v[i]] - fc.wrongPyramidAt).norm());
                around(fc.wrongPyramidAt, size);
                repair->remeshed = srep.remeshed;
                repair->defeatureLength = std::min(2 * width, 0.005 * diag);
                repair->where = where + ", on surface features " + fmt(width, 3) + " wide";
                return kRepairAndRetry;
            }
            logWarning(where + ": checkMesh will fail the mesh; --remesh auto and --defeature LENGTH change the surface there");
        }
        if (fc.skewFaces)
            logWarning(std::to_string(fc.skewFaces) + " faces past checkMesh's skewness 4 (worst " + fmt(fc.maxSkewness, 4) +
                       " at " + formatPoint(fc.maxSkewnessAt) + "): checkMesh will fail the mesh");
    }

    // 7. The result: the cell data the writers take, and the summary's figures.
    // Built in place: a braced list of the four arrays would copy them (32 B per cell more at the write).
    std::vector<std::pair<std::string, std::vector<double>>>& cellData = out.cellData;
    cellData.clear();
    for (const char* name : {"layer", "NES", "aspect_ratio", "volume"}) cellData.emplace_back(name, std::vector<double>(q.size()));
    std::vector<double>&layer = cellData[0].second, &nes = cellData[1].second, &ar = cellData[2].second,
                        &vol = cellData[3].second;
    for (std::size_t c = 0; c < mesh.numCells(); ++c) {
        layer[c] = mesh.cellRegion[c];
        nes[c] = q[c].nes;
        ar[c] = q[c].aspectRatio;
        vol[c] = q[c].volume;
    }
    release(q); // 40 B per cell, no longer needed once copied (issue #7)
    out.quality = qr;
    out.triangles = surface.numTriangles();
    out.quads = surface.numQuads();
    out.patches = surface.patchNames;
    surface.bounds(out.lo, out.hi);
    out.layers = lo.layers;
    out.distances = d;
    out.wallFacesAllLayers = stack.wallFacesAllLayers;
    out.wallFacesFullThickness = stack.wallFacesFullThickness;
    out.thicknessReached = stack.thicknessReached;
    out.minThicknessRatio = stack.minThicknessRatio;
    out.collapsedNodes = stack.collapsedNodes;
    out.side = side;
    out.voxel = voxel;
    out.field = fstats;
    out.invalidCells = invalid;
    out.needles = needles;
    out.foamCriteriaDone = fcDone;
    out.foam = fc;
    out.timings = std::move(timings);
    out.mesh = std::move(mesh);
    return kDone;
}

/// The pipeline, repairing the surface where checkMesh would fail (the default, --remesh needed,
/// without --defeature): a mesh with cells past its aspect ratio 1000 is made again from the surface
/// remeshed (unless it was already), then with the edges shorter than about the needles' width
/// collapsed too. The last attempt is returned whatever it holds; each step says what it changed.
int runMesh(const Attempt& a, MeshResult& out)
{
    const Stopwatch total;
    if (a.remesh != "needed" || a.defeature > 0) return runMeshOnce(a, nullptr, total, false, out);
    RepairHint hint;
    int rc = 0;
    Attempt meshable = a; // the last surface a mesh was made from: what a failed repair falls back to
    bool remeshedFirst = false; // the first attempt remeshed the input (or around its slivers): as it is, never meshed
    try {
        rc = runMeshOnce(a, &hint, total, false, out);
        // Remeshed around its slivers too: a gyroid lattice's 23 slivers (42,483 : 1) carried no needle as they
        // were, the faces remeshed around them 13, and the repairs 4 (lattices sweep seed 12, s01).
        remeshedFirst = hint.remeshed || hint.remeshedAround;
    } catch (const ResourceError&) {
        throw;
    } catch (const MeshingError& e) {
        // The layers or the core failed on the surface as it is. Quads kept (--keep-quads) are split first
        // (the same surface; the layers can end on triangles), then the remeshed surface is one more chance
        // (TetGen rejecting a PLC of needle-thin triangles, say) before the error stands. The mesh made goes
        // through the same repairs (double-torus-example.off's folded fan: remeshed, then two core needles at
        // aspect ratio 5740 next to a bevel, which were written as they were).
        if (hint.remeshed) throw;
        std::string failed = e.what();
        bool made = false;
        if (hint.quads > 0) {
            logWarning(failed + ": meshing again with the surface's " + std::to_string(hint.quads) +
                       " quads split into triangles (as without --keep-quads)");
            meshable.keepQuads = false;
            RepairHint second;
            try {
                rc = runMeshOnce(meshable, &second, total, true, out);
                hint = second;
                made = true;
            } catch (const ResourceError&) {
                throw;
            } catch (const std::runtime_error& again) { // MeshingError, or InputError on the split surface
                if (second.remeshed) throw MeshingError(failed + "; with the quads split: " + again.what());
                failed += std::string("; with the quads split: ") + again.what();
            }
        }
        if (!made && !e.at.empty()) {
            // Where the stage said it failed (TetGen not keeping 2 of cheese.off's layer-top triangles): the surface
            // remeshed there first, the rest of it kept (all of it for a CAD tessellation, remeshIsotropic).
            Attempt local = meshable;
            local.remesh = "auto";
            local.thinGaps = true;
            local.remeshFailed = hint.remeshKept;
            local.lastSurface = hint.surface;
            for (std::size_t i = 0; i < e.at.size(); ++i) {
                local.remeshAround.emplace_back(e.at[i][0], e.at[i][1], e.at[i][2]);
                local.remeshAroundRadius.push_back(i < e.radius.size() ? e.radius[i] : 0.0);
            }
            logWarning(failed + ": meshing again from the surface remeshed where it failed, the rest kept as it is unless "
                       "the surface is a CAD tessellation (--remesh off keeps it all as it is)");
            RepairHint second;
            try {
                rc = runMeshOnce(local, &second, total, true, out);
                if (rc != kSameSurface) {
                    made = true;
                    local.lastSurface = 0;
                    meshable = local;
                    hint = second;
                }
            } catch (const ResourceError&) {
                throw;
            } catch (const std::runtime_error& again) {
                if (second.remeshed) // it was remeshed all: no other surface to try
                    throw MeshingError(failed + "; and from the surface remeshed: " + again.what());
                failed += std::string("; remeshed where it failed: ") + again.what();
            }
        }
        if (!made) {
            logWarning(failed + ": meshing again from the surface remeshed (--remesh auto; --remesh off keeps the surface "
                       "as it is)");
            meshable.remesh = "auto";
            meshable.thinGaps = true;
            meshable.remeshFailed = hint.remeshKept;
            meshable.lastSurface = hint.surface; // 0 when the failure came before the surface was done
            RepairHint second;
            try {
                rc = runMeshOnce(meshable, &second, total, true, out);
            } catch (const ResourceError&) {
                throw;
            } catch (const std::runtime_error& again) {
                throw MeshingError(failed + "; and from the surface remeshed: " + again.what());
            }
            if (rc == kSameSurface) throw MeshingError(failed + " (the surface could not be remeshed)");
            meshable.lastSurface = 0;
            hint = second;
        }
    }
    if (rc != kRepairAndRetry) return rc;
    // A repair that fails (a remeshed surface TetGen rejects, say) must not cost the mesh already made: a
    // repair attempt that throws is kAttemptFailed (the ladder goes on, what the last attempt found stands),
    // and the attempt written last falls back to `fallback`, then to the surface a mesh was made from.
    auto written = [&](const Attempt& c, const Attempt* fallback) {
        try {
            return runMeshOnce(c, nullptr, total, true, out);
        } catch (const std::runtime_error& e) { // InputError, MeshingError (ResourceError too: a smaller surface may fit)
            logWarning(std::string("the repaired surface could not be meshed (") + e.what() + "); writing the mesh of " +
                       (fallback ? "the next surface" : "the surface as it was"));
        }
        if (fallback) {
            try {
                return runMeshOnce(*fallback, nullptr, total, true, out);
            } catch (const std::runtime_error& e) {
                logWarning(std::string("that surface could not be meshed either (") + e.what() +
                           "); writing the mesh of the surface as it was");
            }
        }
        return runMeshOnce(meshable, nullptr, total, true, out);
    };
    auto attempt = [&](Attempt b, RepairHint* next, const Attempt* fallback = nullptr) {
        b.remeshFailed = b.remeshFailed || (hint.remeshKept && b.remesh == "auto");
        if (!next) return written(b, fallback);
        b.lastSurface = hint.surface;
        try {
            const int rc = runMeshOnce(b, next, total, true, out);
            if (rc != kSameSurface) return rc;
        } catch (const std::runtime_error& e) {
            logWarning(std::string("the repaired surface could not be meshed (") + e.what() + ")");
            *next = hint;
            return kAttemptFailed;
        }
        *next = hint; // what the last attempt found stands
        return kRepairAndRetry;
    };
    auto again = [](int rc) { return rc == kRepairAndRetry || rc == kAttemptFailed; };
    Attempt b = meshable;
    b.remesh = "auto";
    b.thinGaps = true;
    const Attempt earlier = b; // where a repair remeshed already (remeshAround), if it did
    b.remeshAround.clear(), b.remeshAroundRadius.clear();
    // Remeshed around the cells checkMesh would fail first, the rest of the surface kept face for face (a
    // scan keeps its detail, a graded surface its grading, a curved part its volume); all of it when that is
    // not enough. kSameSurface: the attempt remeshed all of it anyway (a CAD tessellation: remeshIsotropic).
    auto aroundFirst = [&](const Attempt& all, const std::string& how) {
        if (hint.around.empty()) return kRepairAndRetry;
        Attempt local = all; // where an earlier repair remeshed, and there
        local.remeshAround = earlier.remeshAround;
        local.remeshAroundRadius = earlier.remeshAroundRadius;
        local.remeshAround.insert(local.remeshAround.end(), hint.around.begin(), hint.around.end());
        local.remeshAroundRadius.insert(local.remeshAroundRadius.end(), hint.aroundRadius.begin(), hint.aroundRadius.end());
        logWarning(hint.where + "; meshing again from the surface remeshed " + how + (how.empty() ? "" : " ") + "where " +
                   (hint.around.size() == 1 ? std::string("that cell stands") : "those " + std::to_string(hint.around.size()) + " cells stand") +
                   ", the rest kept as it is unless the surface is a CAD tessellation (--remesh off keeps it all as it is)");
        RepairHint second;
        const int rc = attempt(local, &second);
        if (!again(rc)) return rc;
        if (rc == kAttemptFailed) return kRepairAndRetry;
        hint = second;
        return second.remeshed ? kSameSurface : kRepairAndRetry;
    };
    // At most twice: once more when the surface remeshed at the layers' scale could not be meshed, from the
    // surface as it was with its layers thinned (which cannot ask for that remeshing again).
    for (bool layersThinKept = false;;) {
        if (hint.remeshLength > 0) {
            std::ostringstream len;
            len << std::setprecision(17) << hint.remeshLength;
            b.remesh = len.str();
            const std::string at = "at edge length " + fmt(hint.remeshLength, 3);
            rc = aroundFirst(b, at);
            if (rc != kRepairAndRetry && rc != kSameSurface) return rc;
            if (rc == kRepairAndRetry) {
                logWarning(hint.where + "; meshing again from " + (hint.around.empty() ? "the" : "all of the") +
                           " surface remeshed " + at + " (--remesh " + fmt(hint.remeshLength, 3) +
                           "; --remesh off keeps the surface as it is)");
                RepairHint second;
                rc = attempt(b, &second);
                if (!again(rc)) return rc;
                if (rc == kAttemptFailed && hint.layersThin && !layersThinKept) {
                    // The layers' remeshing failed (Manifold sweep seed 53 s10: no valid prism in a gap 2.6e-6 wide
                    // the remeshing left): the surface as it was, its layers thinned where they are, and the
                    // repairs of what its mesh holds (there a core face of skewness 15.4, written as it was).
                    logWarning("so the surface as it was, its layers thinned where they are (as with --remesh off), "
                               "and the repairs of what its mesh holds");
                    meshable.layersRemesh = false;
                    RepairHint kept;
                    rc = runMeshOnce(meshable, &kept, total, true, out);
                    if (rc != kRepairAndRetry) return rc;
                    hint = kept;
                    b = meshable;
                    b.remesh = "auto";
                    b.thinGaps = true;
                    b.remeshAround.clear(), b.remeshAroundRadius.clear();
                    layersThinKept = true;
                    continue;
                }
                if (rc == kAttemptFailed) return written(meshable, nullptr);
                hint = second;
            }
            if (!(hint.defeatureLength > 0)) { // a second length would not be the last: the mesh as it is
                logWarning(hint.where + ": written as it is (--remesh LENGTH and --defeature LENGTH change the surface there)");
                return attempt(b, nullptr);
            }
        } else if (!hint.remeshed) {
            rc = aroundFirst(b, "");
            if (rc != kRepairAndRetry && rc != kSameSurface) return rc;
            if (rc == kRepairAndRetry) {
                logWarning(hint.where + ": meshing again from " + (hint.around.empty() ? "the" : "all of the") +
                           " surface remeshed (--remesh auto; --remesh off keeps the surface as it is)");
                RepairHint second;
                rc = attempt(b, &second);
                if (!again(rc)) return rc;
                hint = second;
            }
        }
        break;
    }
    logWarning(hint.where + ": meshing again with the surface edges shorter than " + fmt(hint.defeatureLength, 3) +
               " collapsed (--remesh " + (b.remesh == "auto" ? std::string("auto") : fmt(std::stod(b.remesh), 3)) +
               " --defeature " + fmt(hint.defeatureLength, 3) + "; --remesh off keeps the surface as it is)");
    b.defeature = hint.defeatureLength;
    // The same edges collapsed on the surface as it is, never remeshed: where TetGen cannot mesh the remeshed and
    // defeatured one (a CSG step's strip 1.4e-5 wide: TetGen asserts in add_steinerpt_in_segment on every try,
    // Manifold sweep seed 51 s00), or its mesh still fails.
    // At twice the length: the features are the input's own, not those the remeshing left, and their widths
    // fall on either side of it (a strip 1.42e-5 wide: at 2.848e-5 four of its edges collapsed and a face
    // pyramid stayed inverted, at 2.85e-5 five and "Mesh OK").
    Attempt collapsedOnly = a;
    collapsedOnly.remesh = "off";
    collapsedOnly.defeature = 2 * b.defeature;
    // Repaired, the mesh still has cells checkMesh rejects: the surface as it is, never meshed so far (remeshed
    // for its slivers first: a core tet of aspect ratio 1.1e5 in a gap 0.0044 wide between two bodies, Manifold
    // sweep seed 4024; or split by the pipeline's own refinements, its long wall edges split at midpoints into
    // needles whose prisms reached 1253 where the surface as it is had none past 1000: Manifold --neighbours
    // sweep seed 55 s00), then with those edges collapsed; the repaired mesh is written if both fail too.
    RepairHint third;
    rc = attempt(b, &third);
    if (!again(rc)) return rc;
    const bool repairedThrew = rc == kAttemptFailed;
    logWarning(third.where + ": meshing the surface as it is (--remesh off), " +
               (remeshedFirst ? "whose slivers were the reason to remesh it"
                              : "without the splits and the remeshing of the repairs"));
    Attempt given = a;
    given.remesh = "off";
    RepairHint fourth;
    try {
        rc = runMeshOnce(given, &fourth, total, true, out);
    } catch (const ResourceError&) {
        throw;
    } catch (const std::runtime_error& e) {
        logWarning(std::string("the surface as it is could not be meshed (") + e.what() + ")");
        rc = kRepairAndRetry;
    }
    if (rc != kRepairAndRetry) return rc;
    if (collapsedOnly.defeature > 0) {
        logWarning((fourth.where.empty() ? std::string("so") : fourth.where + " as it is too") +
                   ": meshing the surface as it is with the edges shorter than " + fmt(collapsedOnly.defeature, 3) +
                   " collapsed (--remesh off --defeature " + fmt(collapsedOnly.defeature, 3) + ")");
        if (fourth.surface) hint = fourth; // its surface is the one not to mesh again
        RepairHint fifth;
        rc = attempt(collapsedOnly, &fifth);
        if (!again(rc)) return rc;
    }
    logWarning(std::string("writing the mesh of the ") + (repairedThrew ? "surface as it was" : "repaired surface"));
    return repairedThrew ? written(meshable, nullptr) : attempt(b, nullptr);
}

} // namespace

MeshResult meshSurface(const MeshJob& job)
{
    MeshResult out;
    if (runMesh(Attempt(job), out) != kDone) throw MeshingError("no mesh was made (an internal error: please report it)");
    return out;
}

} // namespace eiko
