// `eikomesh check MESH [--surface SURFACE] [--json]`: conformity, corner Jacobians, closed boundary,
// boundary == surface and volume balance of a mesh eikomesh wrote, and the two quality bounds checkMesh
// fails a valid mesh on (aspect ratio 1000, skewness 4). Exit 0 when all pass, 3 otherwise.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

#include "io/MeshIO.h"
#include "io/SurfaceIO.h"
#include "mesh/MeshCheck.h"
#include "quality/FoamCriteria.h"
#include "surface/SurfaceCheck.h"

namespace eiko::cli {

void registerCheck(CLI::App& app)
{
    struct Args {
        std::string mesh, surface;
        bool json = false;
        double tolerance = 1e-6;
    };
    auto a = std::make_shared<Args>();
    CLI::App* cmd = addCommand(app, "check",
                               "validate a volume mesh (.vtu .msh .su2 .cgns): conformity, positive Jacobians, closed "
                               "boundary, volume balance, checkMesh's aspect ratio 1000, skewness 4 and face pyramids; exit 3 if any "
                               "check fails",
                               [a]() -> int {
                                   logInfo("reading " + a->mesh);
                                   const HybridMesh mesh = readMesh(a->mesh);
                                   Surface surface;
                                   MeshCheckOptions o;
                                   o.volumeTolerance = a->tolerance;
                                   if (!a->surface.empty()) {
                                       // Welded exactly first: `--write-surface` keeps every point to the last
                                       // digit, and a surface meshed with features finer than the weld tolerance
                                       // (OpenSCAD's logo_and_text: 30 faces) is made non-manifold by it. A
                                       // user's STL whose corners were rounded apart is welded as for meshing.
                                       ReadOptions exact;
                                       exact.weldTolerance = 0;
                                       surface = readSurface(a->surface, exact);
                                       CheckOptions quick;
                                       quick.selfIntersections = false;
                                       const SurfaceReport as = checkSurface(surface, quick);
                                       if (!as.closed || !as.manifold) surface = readSurface(a->surface);
                                       // a shell stored inside out (simpleCar.stl's body) still
                                       // encloses its volume: orient every shell outward first
                                       fixOrientation(surface);
                                       o.surface = &surface;
                                   }
                                   const MeshCheckReport r = checkMesh(mesh, o);
                                   // as checkMesh fails them ("highly skew faces", "high aspect ratio cells")
                                   const FoamCriteria fc = foamCriteria(mesh);
                                   const bool ok = r.ok() && fc.ok();
                                   if (a->json) {
                                       nlohmann::json j = r.toJson();
                                       j["checkmesh_bounds"] = fc.toJson();
                                       j["ok"] = ok;
                                       j["mesh"] = a->mesh;
                                       if (!a->surface.empty()) j["surface"] = a->surface;
                                       printJson(j);
                                   } else {
                                       std::cout << r.text(false) << fc.text() << (ok ? "Mesh OK" : "Mesh has errors") << "\n";
                                   }
                                   return ok ? kExitOk : kExitMeshingFailed;
                               });
    cmd->add_option("mesh", a->mesh, "volume mesh written by eikomesh (.vtu, .msh, .su2, .cgns, or an OpenFOAM case / polyMesh directory)")->required();
    cmd->add_option("--surface", a->surface, "the input surface: the mesh boundary (without farfield) must equal it");
    cmd->add_option("--volume-tolerance", a->tolerance, "relative tolerance of the volume balance")
        ->capture_default_str();
    cmd->add_flag("--json", a->json, "JSON report on stdout");
}

} // namespace eiko::cli
