// SPDX-License-Identifier: AGPL-3.0-or-later
// libFuzzer target for the volume mesh readers (`eikomesh check` / `quality` input): the bytes are written
// to a temporary file as .vtu (raw or ascii), .msh and .su2 in turn and read with readMesh; then, for the
// OpenFOAM reader (a directory), each of a valid two-tet polyMesh's five files in turn is replaced by the
// bytes. A readable result is also checked. The only acceptable failure is eiko::InputError.
#include "FuzzFile.h"

#include "io/MeshIO.h"
#include "mesh/MeshCheck.h"

#include <filesystem>

namespace {

namespace fs = std::filesystem;

void readAndCheck(const std::string& path)
{
    const eiko::HybridMesh m = eiko::readMesh(path);
    if (m.numCells() <= 4096) {
        const eiko::MeshCheckReport r = eiko::checkMesh(m);
        (void)r.text();
        (void)r.toJson().dump();
    }
}

/// Two tets sharing a face (an internal face, so owner and neighbour are both non-empty), as a case.
/// Removed when the fuzzer exits.
const fs::path& foamCase()
{
    static const struct Case {
        fs::path dir;
        ~Case()
        {
            std::error_code ec;
            fs::remove_all(dir, ec);
        }
    } foam{[] {
        const fs::path d = fs::temp_directory_path() / ("eiko_fuzz_foam_" + std::to_string(::getpid()));
        eiko::HybridMesh m;
        m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}};
        const std::int32_t a[4] = {0, 1, 2, 3}, b[4] = {0, 2, 1, 4};
        m.addCell(eiko::CellType::Tet, a, eiko::kCoreRegion);
        m.addCell(eiko::CellType::Tet, b, eiko::kCoreRegion);
        m.boundaryFaces = {{0, 1, 3, -1}, {1, 2, 3, -1}, {0, 3, 2, -1}, {0, 4, 1, -1}, {1, 4, 2, -1}, {0, 2, 4, -1}};
        m.boundaryPatch.assign(m.boundaryFaces.size(), 0);
        m.patchNames = {"wall"};
        eiko::writeMesh(m, d.string(), "foam");
        return d;
    }()};
    return foam.dir;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    eiko::fuzz::readUnderEachExtension(data, size, "eiko_fuzz_mesh_readers", {".vtu", ".msh", ".su2"}, readAndCheck);
    const fs::path poly = foamCase() / "constant" / "polyMesh";
    for (const char* file : {"points", "faces", "owner", "neighbour", "boundary"}) {
        const fs::path p = poly / file, saved = poly / (std::string(file) + ".orig");
        fs::rename(p, saved);
        eiko::fuzz::writeBytes(p.string(), data, size);
        eiko::fuzz::onlyInputErrors(std::string("polyMesh/") + file, [] { readAndCheck(foamCase().string()); });
        fs::rename(saved, p);
    }
    return 0;
}
