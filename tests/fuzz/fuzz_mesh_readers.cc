// SPDX-License-Identifier: AGPL-3.0-or-later
// libFuzzer target for the volume mesh readers (`eikomesh check` / `quality` input): the bytes are written
// to a temporary file as .vtu (raw or ascii), .msh and .su2 in turn and read with readMesh; a readable
// result is also checked. The only acceptable failure is eiko::InputError.
#include "io/MeshIO.h"
#include "mesh/MeshCheck.h"

#include "common/Error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const std::string base = "/tmp/eiko_fuzz_mesh_readers_" + std::to_string(::getpid());
    for (const char* ext : {".vtu", ".msh", ".su2"}) {
        const std::string path = base + ext;
        {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        }
        try {
            const eiko::HybridMesh m = eiko::readMesh(path);
            if (m.numCells() <= 4096) {
                const eiko::MeshCheckReport r = eiko::checkMesh(m);
                (void)r.text();
                (void)r.toJson().dump();
            }
        } catch (const eiko::InputError&) {
            // expected for malformed input
        } catch (const std::exception& e) {
            std::fprintf(stderr, "unexpected exception for %s: %s\n", ext, e.what());
            std::abort();
        }
        std::remove(path.c_str());
    }
    return 0;
}
