// `eikomesh distance SURFACE --voxel H --band D [--side in|out|both] -o field.vdb [--json]`:
// the narrow-band signed distance field alone (Wang & Murgie 2006 §3 step 1), written as an
// OpenVDB level set (grid "phi", world units) readable by vdb_print, Houdini, Blender.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"
#include "common/AtomicFile.h"

#include "field/DistanceField.h"
#include "surface/SurfaceCheck.h"

#include <cmath>

namespace eiko::cli {

namespace {

int usageError(const std::string& msg)
{
    std::cerr << "eikomesh distance: error: " << msg << std::endl;
    return kExitUsage;
}

} // namespace

void registerDistance(CLI::App& app)
{
    struct Args {
        std::string surface, output, side = "both";
        double voxel = 0, band = 0, tolerance = 1e-4, exactBand = 3;
        int threads = 0, maxIterations = 50;
        bool json = false, fixOrientation = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = addCommand(
        app, "distance",
        "narrow-band signed distance field (negative inside) by sparse fast sweeping, written as .vdb",
        [a]() -> int {
            // Argument checks before any work.
            if (!(a->voxel > 0) || !std::isfinite(a->voxel)) return usageError("--voxel must be a positive number");
            if (!(a->band > 0) || !std::isfinite(a->band)) return usageError("--band must be a positive number");
            if (!(a->tolerance > 0)) return usageError("--tolerance must be > 0");
            if (a->maxIterations < 1) return usageError("--max-iterations must be >= 1");
            FieldOptions o;
            try {
                o.side = parseSide(a->side);
            } catch (const std::invalid_argument& e) {
                return usageError(e.what());
            }
            o.voxel = a->voxel;
            o.band = a->band;
            o.threads = a->threads;
            o.tolerance = a->tolerance;
            o.maxIterations = a->maxIterations;
            o.exactBand = a->exactBand;

            requireWritable(a->output, false); // before the solve, not after it
            Stopwatch total;
            PrepareOptions po;
            po.fixOrientation = a->fixOrientation;
            logInfo("reading " + a->surface);
            SurfaceReport report;
            const Surface surface = prepareSurface(a->surface, po, &report); // InputError -> exit 1
            const double readSeconds = total.seconds();

            // Refuse absurd resolutions before allocating.
            Vec3 lo, hi;
            surface.bounds(lo, hi);
            const double extent = std::max((hi - lo).maxCoeff(), lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff());
            if (extent / a->voxel + a->band / a->voxel > double(1 << 28))
                return usageError("--voxel " + std::to_string(a->voxel) + " puts the model " +
                                  std::to_string(extent / a->voxel) + " voxels across: beyond the grid's index range");
            const double est = estimateActiveVoxels(surface, o); // more than memory holds: computeDistanceField refuses
            logInfo("distance field: voxel " + std::to_string(a->voxel) + ", band " + std::to_string(a->band) +
                    ", side " + a->side + ", ~" + std::to_string(std::llround(est)) + " voxels estimated");
            DistanceField f;
            try {
                f = computeDistanceField(surface, o);
            } catch (const std::invalid_argument& e) {
                return usageError(e.what());
            }
            Stopwatch wsw;
            f.writeVdb(a->output);
            const double writeSeconds = wsw.seconds();
            const FieldStats& s = f.stats();
            const double bpv = s.activeVoxels ? double(s.memoryBytes) / double(s.activeVoxels) : 0.0;
            if (a->json) {
                nlohmann::json j;
                j["surface"] = a->surface;
                j["output"] = a->output;
                j["voxel"] = a->voxel;
                j["band"] = a->band;
                j["side"] = a->side;
                j["triangles"] = surface.numTriangles();
                j["quads"] = surface.numQuads();
                j["active_voxels"] = s.activeVoxels;
                j["estimated_voxels"] = est;
                j["leaf_nodes"] = s.leafNodes;
                j["swept_leaves"] = s.sweptLeaves;
                j["memory_bytes"] = s.memoryBytes;
                j["bytes_per_active_voxel"] = bpv;
                j["peak_rss_bytes"] = peakRssBytes();
                j["iterations"] = s.iterations;
                j["sweeps"] = s.sweeps;
                j["voxel_updates"] = s.voxelUpdates;
                j["last_change_voxels"] = s.lastChange;
                j["tolerance_voxels"] = a->tolerance;
                j["exact_band_voxels"] = a->exactBand;
                j["seconds"] = {{"read", readSeconds}, {"init", s.initSeconds}, {"extend", s.extendSeconds},
                                {"solve", s.solveSeconds}, {"write", writeSeconds}, {"total", total.seconds()}};
                printJson(j);
            } else {
                std::printf("distance field  %s -> %s\n", a->surface.c_str(), a->output.c_str());
                std::printf("  voxel %g, band %g (%.1f voxels + %.0f margin), side %s\n", a->voxel, a->band,
                            a->band / a->voxel, kBandMarginVoxels, a->side.c_str());
                std::printf("  active voxels   %zu in %zu leaves (%zu leaves swept)\n", s.activeVoxels, s.leafNodes,
                            s.sweptLeaves);
                std::printf("  memory          %.1f MiB at rest, %.2f B/active voxel; peak RSS %.1f MiB\n",
                            double(s.memoryBytes) / 1048576.0, bpv, double(peakRssBytes()) / 1048576.0);
                std::printf("  sweeping        %d cycles (%d sweeps), last change %.2g voxels (tolerance %g)\n",
                            s.iterations, s.sweeps, s.lastChange, a->tolerance);
                std::printf("  time            read %.3f s, init %.3f s, extend %.3f s, solve %.3f s, write %.3f s\n",
                            readSeconds, s.initSeconds, s.extendSeconds, s.solveSeconds, writeSeconds);
            }
            return kExitOk;
        });
    cmd->add_option("surface", a->surface, "closed surface (.stl .obj .off .ply)")->required();
    cmd->add_option("--voxel", a->voxel, "voxel edge length, world units")->required();
    cmd->add_option("--band", a->band, "distance to cover on the requested side(s), world units")->required();
    cmd->add_option("--side", a->side, "in | out | both")->capture_default_str();
    cmd->add_option("-o,--output", a->output, "output .vdb")->required();
    cmd->add_option("--threads", a->threads, "TBB threads (0 = all)")->capture_default_str();
    cmd->add_option("--tolerance", a->tolerance, "stop when a full sweep cycle changes no voxel by more (voxels)")
        ->capture_default_str();
    cmd->add_option("--max-iterations", a->maxIterations, "max full sweep cycles")->capture_default_str();
    cmd->add_option("--exact-band", a->exactBand,
                    "exact closest-triangle distance out to this many voxels, sweeping beyond "
                    "(large = exact everywhere, slower)")
        ->capture_default_str();
    cmd->add_flag("--fix-orientation", a->fixOrientation, "fix inconsistent or inside-out orientation");
    cmd->add_flag("--json", a->json, "JSON summary on stdout");
}

} // namespace eiko::cli
