// eikomesh — giving a container's memory back.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <utility>

namespace eiko {

/// Empties `c` and frees its storage. Not `c = {}`: for std::vector that picks the
/// initializer_list assignment, which clears but keeps the capacity (issue #7: GBs at 10 M triangles).
template <class C>
void release(C& c)
{
    C().swap(c);
}

template <class C, class... Rest>
void release(C& c, Rest&... rest)
{
    release(c);
    release(rest...);
}

} // namespace eiko
