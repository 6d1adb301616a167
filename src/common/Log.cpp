// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Log.h"

#include <atomic>
#include <fstream>
#include <iostream>
#include <sstream>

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

std::size_t peakRssBytes()
{
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmHWM:", 0) == 0) {
            std::istringstream s(line.substr(6));
            std::size_t kb = 0;
            s >> kb;
            return kb * 1024;
        }
    }
    return 0;
}

} // namespace eiko
