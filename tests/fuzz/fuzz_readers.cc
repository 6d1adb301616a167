// SPDX-License-Identifier: AGPL-3.0-or-later
// libFuzzer target for the surface readers: the input bytes are written to a temporary file under
// each extension in turn and read with readSurface; a readable result is also checked. The only
// acceptable failure is eiko::InputError — anything else (crash, sanitizer report, leak, other
// exception) is a bug.
#include "io/SurfaceIO.h"
#include "surface/SurfaceCheck.h"

#include "common/Error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    static const std::string base = "/tmp/eiko_fuzz_readers_" + std::to_string(::getpid());
    for (const char* ext : {".stl", ".obj", ".off", ".ply"}) {
        const std::string path = base + ext;
        {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        }
        try {
            const eiko::Surface s = eiko::readSurface(path);
            if (s.numFaces() <= 4096) {
                const eiko::SurfaceReport r = eiko::checkSurface(s);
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
