// SPDX-License-Identifier: AGPL-3.0-or-later
// libFuzzer target for the volume mesh readers (`eikomesh check` / `quality` input): the bytes are written
// to a temporary file as .vtu (raw or ascii), .msh and .su2 in turn and read with readMesh; a readable
// result is also checked. The only acceptable failure is eiko::InputError.
#include "FuzzFile.h"

#include "io/MeshIO.h"
#include "mesh/MeshCheck.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    eiko::fuzz::readUnderEachExtension(data, size, "eiko_fuzz_mesh_readers", {".vtu", ".msh", ".su2"}, [](const std::string& path) {
        const eiko::HybridMesh m = eiko::readMesh(path);
        if (m.numCells() <= 4096) {
            const eiko::MeshCheckReport r = eiko::checkMesh(m);
            (void)r.text();
            (void)r.toJson().dump();
        }
    });
    return 0;
}
