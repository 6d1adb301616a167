// `eikomesh mesh`: the whole pipeline (pipeline/MeshPipeline.h) — surface -> distance field -> prism
// layers -> TetGen core -> hybrid mesh -> quality, with its repairs — then the writers and the summary.
// This file only parses the options, calls meshSurface and writes what it returns.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"
#include "common/AtomicFile.h"
#include "common/Text.h"

#include "io/MeshIO.h"
#include "pipeline/MeshPipeline.h"
#include "quality/Report.h"

#include <cmath>
#include <fstream>
#include <sstream>

namespace eiko::cli {

namespace {

struct MeshArgs {
    MeshJob job;
    std::string output, format, report, config, side = "auto", farfield = "auto";
    double padding = 0;
    bool json = false, noSelfIntersections = false, noCoreSeeds = false;
};

/// --config case.json: keys are the long option names (e.g. "first-height", "no-layers"); a value given on
/// the command line wins over the file.
void applyConfig(CLI::App* cmd, const std::string& path)
{
    std::ifstream in(path);
    if (!in) throw InputError(path, "cannot open the case file");
    nlohmann::json j;
    try {
        in >> j;
    } catch (const std::exception& e) {
        throw InputError(path, std::string("not valid JSON: ") + e.what());
    }
    if (!j.is_object()) throw InputError(path, "the case file must be a JSON object of option: value");
    for (auto it = j.begin(); it != j.end(); ++it) {
        CLI::Option* opt = nullptr;
        try {
            opt = cmd->get_option(it.key() == "surface" ? it.key() : "--" + it.key());
        } catch (const CLI::OptionNotFound&) {
            throw InputError(path, "unknown option '" + it.key() + "' (see eikomesh mesh --help)");
        }
        if (opt->count() > 0) continue; // the command line wins
        std::vector<std::string> vals;
        auto str = [](const nlohmann::json& v) {
            return v.is_string() ? v.get<std::string>() : v.dump();
        };
        if (it->is_array())
            for (const auto& v : *it) vals.push_back(str(v));
        else if (it->is_boolean()) {
            if (!it->get<bool>()) continue;
            vals.push_back("true");
        } else
            vals.push_back(str(*it));
        try {
            opt->add_result(vals);
            opt->run_callback();
        } catch (const CLI::Error& e) {
            throw InputError(path, "bad value for '" + it.key() + "': " + e.what());
        }
    }
}

/// --side and --farfield: an external farfield implies outward layers, and vice versa.
void resolveDomain(const MeshArgs& a, MeshJob& job)
{
    FarfieldOptions far;
    Side side = Side::In;
    if (a.side != "auto") side = parseSide(a.side);
    if (side == Side::Both) throw CLI::ValidationError("--side", "the layers grow on one side: in or out");
    if (a.farfield == "box") far.kind = FarfieldOptions::Kind::Box;
    else if (a.farfield == "sphere") far.kind = FarfieldOptions::Kind::Sphere;
    else if (a.farfield == "none") far.kind = FarfieldOptions::Kind::None;
    if (a.side == "auto" && far.kind != FarfieldOptions::Kind::None && a.farfield != "auto") side = Side::Out;
    if (a.farfield == "auto") far.kind = side == Side::Out ? FarfieldOptions::Kind::Box : FarfieldOptions::Kind::None;
    if (side == Side::Out && far.kind == FarfieldOptions::Kind::None)
        throw CLI::ValidationError("--farfield", "external flow (--side out) needs a farfield: box or sphere");
    if (side == Side::In && far.kind != FarfieldOptions::Kind::None)
        throw CLI::ValidationError("--farfield", "a farfield needs external flow (--side out)");
    if (a.padding > 0) far.padding = a.padding;
    job.side = side;
    job.farfield = far;
}

int runMesh(const MeshArgs& a)
{
    const Stopwatch total;
    // Outputs that could never be written are refused before any meshing.
    requireWritable(a.output, meshFormatFor(a.output, a.format) == "foam");
    if (!a.report.empty()) requireWritable(a.report, false);
    if (!a.job.writeSurfaceTo.empty()) requireWritable(a.job.writeSurfaceTo, false);
    MeshJob job = a.job;
    resolveDomain(a, job);
    job.checkSelfIntersections = !a.noSelfIntersections;
    job.seedCore = !a.noCoreSeeds;
    MeshResult r = meshSurface(job);
    const HybridMesh& mesh = r.mesh;
    auto& timings = r.timings;

    Stopwatch sw;
    writeMesh(mesh, a.output, a.format, r.cellData);
    timings.emplace_back("write", sw.seconds());
    logInfo("wrote " + a.output);

    const bool layered = r.layers > 0;
    const double T = r.distances.empty() ? 0.0 : r.distances.back();
    const bool fcDone = r.foamCriteriaDone;
    std::vector<std::pair<std::string, std::string>> rows = {
        {"surface", job.surface},
        {"cells", std::to_string(mesh.numCells())},
        {"prisms", std::to_string(mesh.count(CellType::Wedge))},
        {"hexahedra", std::to_string(mesh.count(CellType::Hex))},
        {"tetrahedra", std::to_string(mesh.count(CellType::Tet))},
        {"points", std::to_string(mesh.numPoints())},
        {"layers", std::to_string(r.layers)},
        {"first height", fmt(r.distances.empty() ? 0.0 : r.distances.front())},
        {"total thickness requested", fmt(T)},
        {"wall faces with all layers", layered ? fmt(100 * r.wallFacesAllLayers, 4) + " %" : "-"},
        {"wall faces with full thickness", layered ? fmt(100 * r.wallFacesFullThickness, 4) + " %" : "-"},
        {"thickness reached (area-weighted)", layered ? fmt(100 * r.thicknessReached, 4) + " %" : "-"},
        {"side", sideName(r.side)},
        {"voxel", fmt(r.voxel)},
        {"peak memory", fmt(peakRssBytes() / 1048576.0, 4) + " MiB"},
        {"cells past checkMesh's aspect ratio 1000", std::to_string(r.needles)},
        {"faces past checkMesh's skewness 4", fcDone ? std::to_string(r.foam.skewFaces) : "not computed"},
        {"max face skewness (checkMesh's)", fcDone ? fmt(r.foam.maxSkewness, 4) : "not computed"},
        {"inverted face pyramids (checkMesh's)", fcDone ? std::to_string(r.foam.wrongPyramids) : "not computed"},
        {"faces failing face tets (checkMesh -allGeometry's)", fcDone ? std::to_string(r.foam.faceTets) : "not computed"},
    };

    if (!a.report.empty()) {
        sw.reset();
        ReportInput ri;
        ri.title = "eikomesh: " + job.surface;
        ri.mesh = &mesh;
        ri.nes = r.cellData[1].second;
        ri.aspectRatio = r.cellData[2].second;
        ri.volume = r.cellData[3].second;
        ri.timings = timings;
        ri.summary = rows;
        ri.tablesText = r.quality.tables();
        ri.cutPoint = 0.5 * (r.lo + r.hi);
        // Cut across the thinnest extent, so an elongated body (a pipe) shows its length.
        const Vec3 ext = r.hi - r.lo;
        int axis = 0;
        for (int k = 1; k < 3; ++k)
            if (ext[k] < ext[axis]) axis = k;
        ri.cutNormal = Vec3::Unit(axis);
        ri.hasCut = true;
        writeReport(a.report, ri);
        timings.emplace_back("report", sw.seconds());
        logInfo("wrote " + a.report);
    }

    if (a.json) {
        nlohmann::json j;
        for (const auto& [k, v] : rows) j["summary"][k] = v;
        j["cells"] = {{"total", mesh.numCells()},
                      {"prism", mesh.count(CellType::Wedge)},
                      {"hex", mesh.count(CellType::Hex)},
                      {"tet", mesh.count(CellType::Tet)},
                      {"pyramid", mesh.count(CellType::Pyramid)}};
        j["points"] = mesh.numPoints();
        j["surface"] = {{"file", job.surface}, {"triangles", r.triangles}, {"quads", r.quads}, {"patches", r.patches}};
        j["layers"] = {{"requested", r.layers},
                       {"distances", r.distances},
                       {"wall_faces_full_thickness", r.wallFacesFullThickness},
                       {"wall_faces_all_layers", r.wallFacesAllLayers},
                       {"nodes_layers_end", r.collapsedNodes},
                       {"thickness_reached", r.thicknessReached},
                       {"min_thickness_ratio", r.minThicknessRatio}};
        j["field"] = {{"voxel", r.voxel},
                      {"active_voxels", r.field.activeVoxels},
                      {"memory_bytes", r.field.memoryBytes},
                      {"iterations", r.field.iterations}};
        for (const auto& [k, v] : timings) j["timings"][k] = v;
        j["timings"]["total"] = total.seconds();
        j["peak_rss_bytes"] = peakRssBytes();
        j["quality"] = r.quality.toJson();
        j["invalid_cells"] = r.invalidCells;
        if (fcDone) j["checkmesh_bounds"] = r.foam.toJson();
        j["output"] = a.output;
        printJson(j);
    } else {
        std::cout << r.quality.tables() << "\n";
        std::cout << "Summary\n";
        for (const auto& [k, v] : rows) std::cout << "  " << k << ": " << v << "\n";
        std::cout << "Timings (s)\n";
        for (const auto& [k, v] : timings) std::cout << "  " << k << ": " << fmt(v, 3) << "\n";
        std::cout << "  total: " << fmt(total.seconds(), 3) << std::endl;
    }
    return kExitOk;
}

} // namespace

void registerMesh(CLI::App& app)
{
    auto a = std::make_shared<MeshArgs>();
    CLI::App* cmd = addCommand(app, "mesh",
                               "the whole pipeline: prism layers on the walls, TetGen tetrahedra in the core",
                               [a]() { return runMesh(*a); });
    cmd->add_option("surface", a->job.surface, "closed surface: .stl .obj .off .ply");
    cmd->add_option("-o,--output", a->output,
                    "output mesh: .vtu .msh (Gmsh 4.1) .msh2 .su2, or a directory for an OpenFOAM polyMesh");
    cmd->add_option("--format", a->format, "vtu (binary) | vtu-ascii | msh | msh2 | su2 | foam | cgns (default: from the extension)");
    cmd->add_option("--layers", a->job.layers, "number of prism layers N (0: tetrahedra only)")
        ->check(CLI::Range(0, 1000))
        ->capture_default_str();
    cmd->add_option("--first-height", a->job.firstHeight,
                    "first layer height h1 (default: 5e-4 x the layered walls' bounding-box diagonal, inside at most 1e-2 x the hydraulic diameter 4V/A, at least 1/500 of the walls' longest edge)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--growth", a->job.growth, "geometric growth ratio r of the layer heights")
        ->check(CLI::Range(0.5, 10.0))
        ->capture_default_str();
    cmd->add_option("--thickness", a->job.thickness, "total layer thickness T (with two of N, h1, r)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--side", a->side, "in: fluid inside the surface; out: external flow (default: in, or out with --farfield)")
        ->check(CLI::IsMember({"auto", "in", "out"}));
    cmd->add_option("--no-layers", a->job.noLayers, "patches without layers, e.g. inlet,outlet")->delimiter(',');
    cmd->add_option("--collapse-angle", a->job.collapseAngle,
                    "end the layers at wall edges where the surface normal turns by more than this (degrees; "
                    "0: never). Thin prisms across sharper edges fail checkMesh's skewness")
        ->check(CLI::Range(0.0, 180.0))
        ->capture_default_str();
    cmd->add_option("--collapse-ratio", a->job.collapseRatio,
                    "end the layers where collisions would leave less than this share of the thickness (0: never)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    cmd->add_option("--collapse-skewness", a->job.collapseSkewness,
                    "thin, then end, the layers where OpenFOAM's face skewness of a layer face is above this (0: never)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    cmd->add_option("--face-tets-cut", a->job.faceTetsCut,
                    "thin the layers by this factor a round where a side face between layer cells fails checkMesh "
                    "-allGeometry's face tets (a twisted quad beside a sliver prism; 0: never)")
        ->check(CLI::Range(0.0, 0.99))
        ->capture_default_str();
    cmd->add_flag("--keep-quads", a->job.keepQuads,
                  "keep the surface's quads: hexahedral layers over them (by default each quad is split into two "
                  "triangles on its shorter diagonal; split anyway when the layers or the core fail on them)");
    cmd->add_flag("--scale-layers", a->job.scaleLayers,
                  "where the thickness is limited, scale every layer (default: keep the first height, re-solve the growth)");
    cmd->add_option("--voxel", a->job.voxel, "distance-field voxel size (default: from the surface)")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--max-size", a->job.maxSize, "largest tetrahedron edge in the core (default: 1/20 of the domain's diagonal inside, 1/10 of the farfield's outside). Surface edges longer than 1.5 times it (by default 1.5/20 of the surface's diagonal) are split at their midpoints unless --remesh off or --remesh LENGTH")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--farfield", a->farfield, "external flow domain: box | sphere | none")
        ->check(CLI::IsMember({"auto", "box", "sphere", "none"}));
    cmd->add_option("--farfield-padding", a->padding, "farfield distance from the body, x bounding-box diagonal")
        ->check(CLI::PositiveNumber);
    cmd->add_option("--feature-angle", a->job.featureAngle,
                    "split a surface without patches into patches at edges sharper than DEG")
        ->check(CLI::Range(0.0, 180.0));
    cmd->add_flag("--fix-orientation", a->job.fixOrientation, "fix inconsistent or inside-out orientation");
    cmd->add_flag("--no-self-intersections", a->noSelfIntersections, "skip the self-intersection check");
    cmd->add_option("--defeature", a->job.defeature,
                    "collapse surface edges shorter than this length (tiny chamfers and steps; moves the surface "
                    "by up to it)")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--remesh", a->job.remesh,
                    "remesh the surface isotropically to edge length LENGTH (or 'auto': about as many faces, more "
                    "while the enclosed volume would move by over 1 %) keeping creases, corners and patches: for "
                    "sliver triangles no cell can fix. 'needed' "
                    "(the default) remeshes around sliver triangles (the faces past 100 : 1 and two rings of neighbours, each "
                    "part at the length of the edges around it; all of the surface at 'auto' when that is over a quarter "
                    "of it or its faces are a CAD tessellation's, over 4 % past 10 : 1), remeshes where the mesh has cells "
                    "checkMesh would fail, then 'auto' (then with --defeature at their width too), splits edges longer than 1.5 "
                    "--max-size at their midpoints and flips the flat parts' triangles to Delaunay (the geometry kept), and splits wall triangles far larger than "
                    "the layers are thick where the layers thin out across them (in the repairs also triangles across gaps "
                    "of the fluid narrower than 1/50 of their size); 'off' never")
        ->capture_default_str()
        ->check([](const std::string& v) -> std::string {
            if (v == "auto" || v == "needed" || v == "off") return {};
            try {
                std::size_t used = 0;
                const double x = std::stod(v, &used);
                if (used == v.size() && x > 0 && std::isfinite(x)) return {};
            } catch (...) {
            }
            return "--remesh takes a positive length, 'auto', 'needed' or 'off', not '" + v + "'";
        });
    cmd->add_option("--write-surface", a->job.writeSurfaceTo,
                    "also write the surface as meshed (after cap flips, --defeature and --remesh): .stl .obj .off .ply, for "
                    "`eikomesh check --surface`");
    cmd->add_flag("--no-core-seeds", a->noCoreSeeds,
                  "let TetGen's refinement place every core point (slower on large cores) instead of inserting "
                  "a lattice at the graded size first");
    cmd->add_option("--core-subdomain-faces", a->job.subdomainFaces,
                    "mesh a core of more than 4 N surface triangles in subdomains of about N cut by planes, two TetGen "
                    "runs at a time (large surfaces: TetGen's refinement slows down and its memory grows with the "
                    "mesh); 0: one run")
        ->capture_default_str();
    cmd->add_option("--tetgen-time-limit", a->job.tetgenTimeLimit,
                    "seconds per TetGen run before it is killed and the core tried another way (TetGen 1.5 can "
                    "walk a cycle of tetrahedra for good; a refinement that makes no progress for max(20 s, its CPU time so "
                    "far) of CPU time is stopped sooner); 0: max(600, 1 ms per input point); negative: none (and no "
                    "stall watch)")
        ->capture_default_str();
    cmd->add_flag("--verbose-core", a->job.verboseCore, "TetGen's own phase report and the core's sizing on stdout");
    cmd->add_option("--threads", a->job.threads, "worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--report", a->report, "write an HTML report: quality histograms, layers, a cut through the mesh");
    cmd->add_option("--config", a->config, "JSON case file of option: value (the command line wins)");
    cmd->add_flag("--json", a->json, "machine-readable summary on stdout");
    cmd->footer("Example:\n  eikomesh mesh data/ball_valve.stl -o valve.vtu --layers 5 --first-height 0.005 "
                "--growth 1.2 --no-layers inlet,outlet --report valve.html\n"
                "  eikomesh mesh body.stl -o case/ --side out --farfield box --layers 10");
    cmd->preparse_callback([](std::size_t) {});
    cmd->parse_complete_callback([cmd, a]() {
        if (!a->config.empty()) applyConfig(cmd, a->config);
        if (a->job.surface.empty()) throw CLI::RequiredError("surface");
        if (a->output.empty()) throw CLI::RequiredError("--output");
        // T fixes one of (N, h1, r): all four given is a contradiction the growth used to lose silently
        if (cmd->count("--thickness") && cmd->count("--layers") && cmd->count("--first-height") && cmd->count("--growth"))
            throw CLI::ValidationError("--thickness", "give it with two of --layers, --first-height and --growth (the third follows), not all three");
    });
}

} // namespace eiko::cli
