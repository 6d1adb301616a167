// eikomesh — small string helpers shared by the stages and the CLI.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <cctype>
#include <sstream>
#include <string>

namespace eiko {

/// `s` with its ASCII letters in lower case (file extensions, format and patch names).
inline std::string lowerAscii(std::string s)
{
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

/// `v` with `prec` significant digits, as the progress messages and summaries print numbers.
inline std::string fmt(double v, int prec = 4)
{
    std::ostringstream s;
    s.precision(prec);
    s << v;
    return s.str();
}

} // namespace eiko
