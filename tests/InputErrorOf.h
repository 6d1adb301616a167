// The message of the InputError a call throws, for tests of the readers' errors.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include "common/Error.h"

#include <exception>
#include <string>

namespace eiko::test {

/// What f() threw as an InputError; "WRONG EXCEPTION: ..." or "NO EXCEPTION" otherwise (neither
/// contains a message a test looks for).
template <class F>
std::string inputErrorOf(F&& f)
{
    try {
        f();
    } catch (const InputError& e) {
        return e.what();
    } catch (const std::exception& e) {
        return std::string("WRONG EXCEPTION: ") + e.what();
    }
    return "NO EXCEPTION";
}

} // namespace eiko::test
