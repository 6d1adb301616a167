// Locating the public sample geometries (../shared/data) from tests. A user's clone has none: tests
// that need them skip with a message. In CI (CI=true) a missing folder is a failure, never a skip.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace eiko::test {

inline std::string sharedDataDir() { return EIKO_SHARED_DATA; }

inline bool inCI()
{
    const char* ci = std::getenv("CI");
    return ci && std::string(ci) == "true";
}

} // namespace eiko::test

/// Sets `var` to the full path of ../shared/data/<name>, or skips (fails in CI) when it is absent.
#define EIKO_REQUIRE_SHARED(var, name)                                                              \
    std::string var = eiko::test::sharedDataDir() + "/" + (name);                                   \
    if (!std::filesystem::exists(var)) {                                                            \
        if (eiko::test::inCI()) FAIL() << "CI must have the sample geometry " << var;               \
        GTEST_SKIP() << "sample geometry not found: " << var                                        \
                     << " (the public set lives in ../shared/data beside the clone)";               \
    }
