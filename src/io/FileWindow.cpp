// eikomesh — a bounded forward window over a file (see FileWindow.h).
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "io/FileWindow.h"

#include "common/Error.h"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace eiko {

FileWindow::FileWindow(const std::string& path) : path_(path), in_(path, std::ios::binary)
{
    if (!in_) throw InputError(path, "cannot open");
    std::error_code ec;
    const std::uintmax_t n = std::filesystem::file_size(path, ec);
    sizeKnown_ = !ec;
    size_ = ec ? 0 : n;
    // The file and a little, so that the first fill meets its end.
    cap_ = sizeKnown_ ? static_cast<std::size_t>(std::min<std::uintmax_t>(kMaxBytes, size_ + 128)) : kMaxBytes;
    buf_.reset(new char[cap_]);
}

std::size_t FileWindow::refill(std::size_t n)
{
    const std::size_t keep = len_ - pos_;
    std::memmove(buf_.get(), buf_.get() + pos_, keep);
    consumed_ += pos_;
    pos_ = 0;
    len_ = keep;
    fill();
    if (len_ < n && !eof_) { // more than the window holds: a larger one
        const std::size_t cap = std::max(n, 2 * cap_);
        std::unique_ptr<char[]> b(new char[cap]);
        std::memcpy(b.get(), buf_.get(), len_);
        buf_ = std::move(b);
        cap_ = cap;
        fill();
    }
    return len_;
}

void FileWindow::fill()
{
    while (len_ < cap_ && !eof_) {
        in_.read(buf_.get() + len_, static_cast<std::streamsize>(cap_ - len_));
        len_ += static_cast<std::size_t>(in_.gcount());
        if (in_.bad()) throw InputError(path_, "read error at byte " + std::to_string(consumed_ + len_));
        if (!in_) eof_ = true;
    }
}

} // namespace eiko
