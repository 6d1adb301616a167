// SPDX-License-Identifier: AGPL-3.0-or-later
// libFuzzer target for the surface readers: the input bytes are written to a temporary file under
// each extension in turn and read with readSurface; a readable result is also checked. The only
// acceptable failure is eiko::InputError — anything else (crash, sanitizer report, leak, other
// exception) is a bug.
#include "FuzzFile.h"

#include "io/SurfaceIO.h"
#include "surface/SurfaceCheck.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    eiko::fuzz::readUnderEachExtension(data, size, "eiko_fuzz_readers", {".stl", ".obj", ".off", ".ply"}, [](const std::string& path) {
        const eiko::Surface s = eiko::readSurface(path);
        if (s.numFaces() <= 4096) {
            const eiko::SurfaceReport r = eiko::checkSurface(s);
            (void)r.text();
            (void)r.toJson().dump();
        }
    });
    return 0;
}
