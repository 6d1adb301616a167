// SPDX-License-Identifier: AGPL-3.0-or-later
// eikomesh benchmarks — this process's memory from /proc/self/status (Linux), for the drivers that
// report per-phase peaks (scale_read, scale_stages, mesh_formats).
#pragma once

#include <cstddef>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

namespace eiko::bench {

/// One field of /proc/self/status (VmRSS, VmHWM, ...) in bytes; 0 when absent.
inline std::size_t statusBytes(const char* key)
{
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::size_t n = std::strlen(key);
    while (std::getline(in, line))
        if (line.compare(0, n, key) == 0 && line.size() > n && line[n] == ':') {
            std::istringstream s(line.substr(n + 1));
            std::size_t kb = 0;
            s >> kb;
            return kb * 1024;
        }
    return 0;
}

/// Resets VmHWM to the current RSS, so the next phase's peak is its own (Linux >= 4.0).
inline void resetPeak() { std::ofstream("/proc/self/clear_refs") << "5"; }

} // namespace eiko::bench
