// eikomesh info SURFACE: read a surface, run every input check, print the report (or --json).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

#include "io/SurfaceIO.h"
#include "surface/SurfaceCheck.h"

#include <algorithm>
#include <memory>

namespace eiko::cli {

void registerInfo(CLI::App& app)
{
    struct Options {
        std::string surface;
        bool json = false, fixOrientation = false, noSelfIntersections = false;
        double featureAngle = -1;
    };
    auto o = std::make_shared<Options>();
    CLI::App* cmd = addCommand(app, "info",
                               "Read a surface and check it: counts, bounding box, patches, closed / manifold / oriented / "
                               "outward verdicts, self-intersections, volume, feature edges, suggested voxel. "
                               "Exit 1 when it cannot be meshed as it is.",
                               [o]() -> int {
        Stopwatch clock;
        Surface s = readSurface(o->surface);
        logInfo("read " + o->surface + ": " + std::to_string(s.numFaces()) + " faces, " + std::to_string(s.numPoints()) +
                " points (" + std::to_string(clock.seconds()) + " s)");
        if (o->fixOrientation) {
            const SurfaceReport before = checkSurface(s, CheckOptions{false, 30.0});
            const bool nonManifoldEdges = std::any_of(before.problems.begin(), before.problems.end(),
                                                      [](const SurfaceProblem& p) { return p.kind == "non-manifold-edges"; });
            if ((!before.oriented || !before.outward) && !nonManifoldEdges) {
                const std::size_t n = fixOrientation(s);
                logInfo("--fix-orientation: flipped " + std::to_string(n) + " faces");
            }
        }
        if (o->featureAngle > 0 && s.numPatches() <= 1) splitPatchesByFeatureAngle(s, o->featureAngle);
        CheckOptions check;
        check.selfIntersections = !o->noSelfIntersections;
        if (o->featureAngle > 0) check.featureAngle = o->featureAngle;
        clock.reset();
        SurfaceReport r = checkSurface(s, check);
        closeTJunctionsAsRead(s, o->surface, ReadOptions{}, r, check); // as `eikomesh mesh` reads it
        logInfo("checks: " + std::to_string(clock.seconds()) + " s");
        if (o->json) {
            nlohmann::json j = r.toJson();
            j["file"] = printableUtf8(o->surface);
            printJson(j);
        } else {
            std::cout << o->surface << "\n" << r.text();
        }
        if (!r.meshable()) {
            std::string why;
            for (const SurfaceProblem& p : r.problems)
                if (p.fatal) why += (why.empty() ? "" : "; ") + p.message();
            std::cerr << "eikomesh: error: " << o->surface << ": cannot be meshed as it is: " << why << std::endl;
            return kExitBadInput;
        }
        return kExitOk;
    });
    cmd->add_option("surface", o->surface, "surface file (.stl ascii/binary, .obj, .off, .ply)")->required();
    cmd->add_flag("--json", o->json, "print the report as JSON on stdout (nothing else on stdout)");
    cmd->add_flag("--fix-orientation", o->fixOrientation, "make the orientation consistent and outward before checking");
    cmd->add_option("--feature-angle", o->featureAngle, "split a file without patches into patches at this dihedral angle (degrees)")
        ->check(CLI::Range(0.0, 180.0));
    cmd->add_flag("--no-self-intersections", o->noSelfIntersections, "skip the self-intersection test");
}

} // namespace eiko::cli
