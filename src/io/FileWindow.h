// eikomesh — a bounded forward window over a file: the buffer under the streaming readers (VTU,
// Gmsh MSH / SU2, OpenFOAM polyMesh), which tokenize what it holds.
// SPDX-License-Identifier: AGPL-3.0-or-later
#pragma once

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <memory>
#include <string>

namespace eiko {

/// A file read front to back through a window of at most kMaxBytes (4 MiB): a reader holds a bounded
/// buffer, never the whole file (issue #7: the VTU of a 100 M-cell mesh is ~12 GB). A smaller file gets a
/// window of its size and a little (4 MiB per small file would cost the fuzzers more than the reading),
/// so its first fill reads all of it. avail(n) moves the unread bytes to the front and reads on: a token
/// parsed with n bytes ahead (or the file's end) is never cut by a refill. Files larger than the window
/// are first refilled at exactly file offset kMaxBytes. Errors are InputErrors naming the file.
class FileWindow {
public:
    static constexpr std::size_t kMaxBytes = std::size_t(1) << 22;

    /// Opens `path` (nothing is read yet); InputError(path, "cannot open") when it cannot.
    explicit FileWindow(const std::string& path);

    /// The bytes from cur() in the window after making them at least n, fewer only at the end of the
    /// file. Refills; when n is more than the window holds it grows, at least doubling (so that reading
    /// on by a byte at a time, avail(left() + 1), stays linear). InputError on a read error.
    std::size_t avail(std::size_t n) { return len_ - pos_ >= n || eof_ ? len_ - pos_ : refill(n); }
    /// The next unread byte; left() of them are in the window.
    const char* cur() const { return buf_.get() + pos_; }
    std::size_t left() const { return len_ - pos_; }
    /// Moves past k (<= left()) bytes.
    void consume(std::size_t k) { pos_ += k; }
    /// The file offset of cur().
    std::uintmax_t offset() const { return consumed_ + pos_; }

    const std::string& path() const { return path_; }
    /// The file's size when opened, 0 when it has none (a pipe; sizeKnown() is false then).
    std::uintmax_t fileSize() const { return size_; }
    bool sizeKnown() const { return sizeKnown_; }
    /// How many entries of at least `minBytes` bytes each the rest of the file can hold, at most n: what
    /// a list of n is reserved for, so that a corrupt size is an error at its end, not an allocation.
    std::size_t plausible(std::size_t n, std::size_t minBytes) const
    {
        const std::uintmax_t at = offset();
        if (!sizeKnown_ || size_ < at) return n < (std::size_t(1) << 20) ? n : std::size_t(1) << 20;
        const std::uintmax_t fit = (size_ - at) / minBytes + 1;
        return fit < n ? static_cast<std::size_t>(fit) : n;
    }
    /// The window's bytes: kMaxBytes, less for a small file, more once avail() asked for more.
    std::size_t capacity() const { return cap_; }

private:
    std::size_t refill(std::size_t n);
    void fill();

    std::string path_;
    std::ifstream in_;
    std::uintmax_t size_ = 0, consumed_ = 0;
    bool sizeKnown_ = false, eof_ = false;
    std::size_t cap_ = 0, pos_ = 0, len_ = 0;
    std::unique_ptr<char[]> buf_; // uninitialized: only what is read is touched
};

} // namespace eiko
