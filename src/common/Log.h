// eikomesh — progress messages and stage timings on stderr; silenced by -q.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <chrono>
#include <string>

namespace eiko {

void setQuiet(bool quiet);
bool quiet();
/// One progress line on stderr ("eikomesh: <msg>") unless quiet.
void logInfo(const std::string& msg);
/// Always printed.
void logWarning(const std::string& msg);

/// Peak resident set size so far, bytes: this process (/proc/self/status VmHWM) or, if larger, the
/// largest of its finished child processes (getrusage RUSAGE_CHILDREN).
std::size_t peakRssBytes();

/// The memory this process may use at most, bytes: the machine's physical memory, or the address-space
/// limit (RLIMIT_AS, `prlimit --as`) when smaller. For refusing up front what cannot fit.
double availableMemoryBytes();

/// Throws ResourceError("<what> needs about X GiB, more than this machine's Y GiB of memory: <remedy>")
/// when `bytes` exceed availableMemoryBytes(): the stages' up-front refusal of what cannot fit.
void requireMemory(double bytes, const std::string& what, const std::string& remedy);

class Stopwatch {
public:
    Stopwatch() : t0_(std::chrono::steady_clock::now()) {}
    double seconds() const
    {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    }
    void reset() { t0_ = std::chrono::steady_clock::now(); }

private:
    std::chrono::steady_clock::time_point t0_;
};

} // namespace eiko
