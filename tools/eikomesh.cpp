// eikomesh — command-line front end. One sub-command per pipeline job; see `eikomesh --help`.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "cli.h"

#include <exception>
#include <vector>

namespace eiko::cli {

Globals& globals()
{
    static Globals g;
    return g;
}

namespace {
std::vector<std::function<int()>>& runners()
{
    static std::vector<std::function<int()>> r;
    return r;
}
int gExit = kExitOk;
} // namespace

CLI::App* addCommand(CLI::App& app, const std::string& name, const std::string& description,
                     std::function<int()> run)
{
    CLI::App* sub = app.add_subcommand(name, description);
    sub->add_flag_callback("-q,--quiet", []() { globals().quiet = true; setQuiet(true); },
                           "no progress messages on stderr");
    sub->callback([run]() { gExit = run(); });
    return sub;
}

} // namespace eiko::cli

int main(int argc, char** argv)
{
    using namespace eiko;
    CLI::App app{"eikomesh " EIKO_VERSION
                 " — hybrid prism/tetrahedral meshes for viscous CFD from a closed surface\n"
                 "(Wang & Murgie, IMR 2006: fast-sweeping distance field, RK4 marching, TetGen core)"};
    app.set_version_flag("--version", "eikomesh " EIKO_VERSION);
    app.require_subcommand(1);
    app.add_flag_callback("-q,--quiet", []() { cli::globals().quiet = true; setQuiet(true); },
                          "no progress messages on stderr");
    app.footer("Exit codes: 0 ok, 1 bad input, 2 usage error, 3 meshing failed.");

    cli::registerInfo(app);
    cli::registerDistance(app);
    cli::registerMesh(app);
    cli::registerQuality(app);
    cli::registerCheck(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        app.exit(e);
        return kExitUsage;
    } catch (const UsageError& e) { // contradictory options found by the library: as CLI11's own
        std::cerr << e.what() << "\nRun with --help for more information." << std::endl;
        return kExitUsage;
    } catch (const InputError& e) {
        std::cerr << "eikomesh: error: " << e.what() << std::endl;
        return kExitBadInput;
    } catch (const ResourceError& e) { // the options ask for more than the machine holds: change them
        std::cerr << "eikomesh: error: " << e.what() << std::endl;
        return kExitUsage;
    } catch (const MeshingError& e) {
        std::cerr << "eikomesh: meshing failed: " << e.what() << std::endl;
        return kExitMeshingFailed;
    } catch (const std::bad_alloc&) {
        std::cerr << "eikomesh: meshing failed: out of memory" << std::endl;
        return kExitMeshingFailed;
    } catch (const std::exception& e) {
        std::cerr << "eikomesh: meshing failed: " << e.what() << std::endl;
        return kExitMeshingFailed;
    }
    return cli::gExit;
}
