// SPDX-License-Identifier: AGPL-3.0-or-later
// The shared body of the reader fuzz targets: the input bytes written to a temporary file under each
// extension in turn and handed to read(path). eiko::InputError is the only acceptable failure; any other
// exception aborts (libFuzzer reports it), as do crashes and sanitizer findings.
#pragma once

#include "common/Error.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <initializer_list>
#include <string>
#include <unistd.h>

namespace eiko::fuzz {

/// Runs f(); eiko::InputError is expected for malformed input, any other exception aborts naming `what`.
template <class F>
void onlyInputErrors(const std::string& what, F&& f)
{
    try {
        f();
    } catch (const eiko::InputError&) {
        // expected for malformed input
    } catch (const std::exception& e) {
        std::fprintf(stderr, "unexpected exception for %s: %s\n", what.c_str(), e.what());
        std::abort();
    }
}

/// Writes the bytes to `path` (replacing it).
inline void writeBytes(const std::string& path, const std::uint8_t* data, std::size_t size)
{
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

template <class Read>
void readUnderEachExtension(const std::uint8_t* data, std::size_t size, const char* name,
                            std::initializer_list<const char*> extensions, Read&& read)
{
    const std::string base = std::string("/tmp/") + name + "_" + std::to_string(::getpid());
    for (const char* ext : extensions) {
        const std::string path = base + ext;
        writeBytes(path, data, size);
        onlyInputErrors(ext, [&] { read(path); });
        std::remove(path.c_str());
    }
}

} // namespace eiko::fuzz
