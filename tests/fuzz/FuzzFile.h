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

template <class Read>
void readUnderEachExtension(const std::uint8_t* data, std::size_t size, const char* name,
                            std::initializer_list<const char*> extensions, Read&& read)
{
    const std::string base = std::string("/tmp/") + name + "_" + std::to_string(::getpid());
    for (const char* ext : extensions) {
        const std::string path = base + ext;
        {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
        }
        try {
            read(path);
        } catch (const eiko::InputError&) {
            // expected for malformed input
        } catch (const std::exception& e) {
            std::fprintf(stderr, "unexpected exception for %s: %s\n", ext, e.what());
            std::abort();
        }
        std::remove(path.c_str());
    }
}

} // namespace eiko::fuzz
