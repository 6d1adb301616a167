// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Log.h"

#include "common/Error.h"

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include <sys/resource.h>
#include <unistd.h>

namespace eiko {

namespace {
std::atomic<bool> gQuiet{false};
}

void setQuiet(bool q) { gQuiet = q; }
bool quiet() { return gQuiet; }

void logInfo(const std::string& msg)
{
    if (!gQuiet) std::cerr << "eikomesh: " << msg << std::endl;
}

void logWarning(const std::string& msg) { std::cerr << "eikomesh: warning: " << msg << std::endl; }

double availableMemoryBytes()
{
    double bytes = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    rlimit as{};
    if (getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY) bytes = std::min(bytes, double(as.rlim_cur));
    return bytes > 0 ? bytes : std::numeric_limits<double>::infinity();
}

void requireMemory(double bytes, const std::string& what, const std::string& remedy)
{
    const double memory = availableMemoryBytes();
    if (!(bytes > memory)) return;
    std::ostringstream m;
    m << what << " needs about " << bytes / double(1u << 30) << " GiB, more than this machine's "
      << memory / double(1u << 30) << " GiB of memory: " << remedy;
    throw ResourceError(m.str());
}

std::size_t peakRssBytes()
{
    std::size_t self = 0;
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmHWM:", 0) == 0) {
            std::istringstream s(line.substr(6));
            std::size_t kb = 0;
            s >> kb;
            self = kb * 1024;
            break;
        }
    }
    // TetGen runs in a child process (src/core): its peak counts too.
    rusage children{};
    getrusage(RUSAGE_CHILDREN, &children);
    return std::max(self, static_cast<std::size_t>(children.ru_maxrss) * 1024);
}

} // namespace eiko
