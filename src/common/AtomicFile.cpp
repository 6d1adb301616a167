// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/AtomicFile.h"
#include "common/Error.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <unistd.h>

namespace fs = std::filesystem;

namespace eiko {

namespace {
std::string tempName(const std::string& path)
{
    return path + ".tmp." + std::to_string(::getpid());
}
} // namespace

void writeFileAtomically(const std::string& path, const std::function<void(std::ofstream&)>& write,
                         bool binary)
{
    const std::string tmp = tempName(path);
    try {
        {
            std::ofstream out(tmp, binary ? std::ios::binary | std::ios::out : std::ios::out);
            if (!out) throw std::runtime_error(path + ": cannot open for writing");
            write(out);
            out.flush();
            if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
        }
        fs::rename(tmp, path);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        throw;
    }
}

void writeDirectoryAtomically(const std::string& dir,
                              const std::function<void(const std::string& tmpDir)>& fill)
{
    const std::string tmp = tempName(dir);
    std::error_code ec;
    fs::remove_all(tmp, ec);
    try {
        fs::create_directories(tmp);
        fill(tmp);
        if (fs::exists(dir)) {
            const std::string old = dir + ".old." + std::to_string(::getpid());
            fs::rename(dir, old);
            fs::rename(tmp, dir);
            fs::remove_all(old, ec);
        } else {
            if (fs::path(dir).has_parent_path()) fs::create_directories(fs::path(dir).parent_path());
            fs::rename(tmp, dir);
        }
    } catch (...) {
        fs::remove_all(tmp, ec);
        throw;
    }
}

void requireWritable(const std::string& path, bool directory)
{
    if (path.empty()) throw InputError(path, "empty output path");
    std::error_code ec;
    fs::path p(path);
    while (p.has_relative_path() && !p.has_filename()) p = p.parent_path(); // "case/" -> "case"
    if (fs::exists(p, ec)) {
        const bool isDir = fs::is_directory(p, ec);
        if (directory && !isDir) throw InputError(path, "is a file, not a directory to write a case into");
        if (!directory && isDir) throw InputError(path, "is a directory; give a file name");
    }
    // The temporary file or directory goes beside `path` and is renamed onto it: its directory counts.
    fs::path parent = p.parent_path();
    if (parent.empty()) parent = ".";
    if (directory)
        while (!fs::exists(parent, ec) && parent.has_parent_path() && parent != parent.parent_path())
            parent = parent.parent_path();
    if (!fs::is_directory(parent, ec))
        throw InputError(path, "cannot be written: the directory " + parent.string() + " does not exist");
    if (::access(parent.c_str(), W_OK) != 0)
        throw InputError(path, "cannot be written: the directory " + parent.string() + " is not writable");
}

} // namespace eiko
