// FileWindow (src/io/FileWindow.h), the bounded buffer under the VTU, MSH/SU2 and OpenFOAM readers: a
// file several windows long reads back byte for byte whatever the steps, the first refill is at the
// window's size, avail(n) past the window grows it, small files get small windows, an empty file has
// no bytes and an unopenable one is an InputError naming it.
// SPDX-License-Identifier: AGPL-3.0-or-later
#include "common/Error.h"
#include "io/FileWindow.h"
#include "mesh_io/ReadFile.h"
#include "mesh_io/ScratchDir.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <unistd.h>

namespace fs = std::filesystem;

namespace eiko {
namespace {

constexpr std::size_t kWindow = FileWindow::kMaxBytes;

fs::path tmpDir() { return test::scratchDir("file_window"); }

/// A file of n pseudo-random bytes (every byte value, '\0' and '\n' included); its path.
fs::path randomFile(const std::string& name, std::size_t n)
{
    std::mt19937 rng(12345);
    std::string s(n, '\0');
    for (char& c : s) c = static_cast<char>(rng() & 0xff);
    const fs::path p = tmpDir() / name;
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out.write(s.data(), static_cast<std::streamsize>(s.size()));
    return p;
}

/// A file more than two windows long, not a whole number of them.
const fs::path& bigFile()
{
    static const fs::path p = randomFile("big.bin", 2 * kWindow + 12345);
    return p;
}

TEST(FileWindow, ByteByByteReadsTheFile)
{
    const std::string full = test::readFile(bigFile());
    FileWindow w(bigFile().string());
    EXPECT_EQ(w.fileSize(), full.size());
    EXPECT_TRUE(w.sizeKnown());
    EXPECT_EQ(w.capacity(), kWindow);
    ASSERT_EQ(w.avail(1), kWindow) << "the first fill is a whole window: the first refill is at its size";
    std::string got;
    got.reserve(full.size());
    while (w.avail(1)) {
        got.push_back(*w.cur());
        w.consume(1);
    }
    EXPECT_EQ(w.offset(), full.size());
    EXPECT_EQ(w.left(), 0u);
    EXPECT_EQ(w.avail(64), 0u);
    EXPECT_EQ(w.capacity(), kWindow) << "reading byte by byte never grows the window";
    EXPECT_TRUE(got == full);
}

TEST(FileWindow, Avail64StepsReadTheFile)
{
    // steps of 1 to 64 bytes, each with at least 64 bytes (or the rest of the file) in the window
    const std::string full = test::readFile(bigFile());
    FileWindow w(bigFile().string());
    std::string got;
    got.reserve(full.size());
    for (std::size_t step = 0;; ++step) {
        const std::size_t n = w.avail(64);
        ASSERT_EQ(n, w.left());
        ASSERT_TRUE(n >= 64 || w.offset() + n == full.size()) << "only " << n << " bytes at " << w.offset();
        if (n == 0) break;
        const std::size_t k = std::min<std::size_t>(n, 1 + step % 64);
        got.append(w.cur(), k);
        w.consume(k);
        ASSERT_EQ(w.offset(), got.size());
    }
    EXPECT_LE(w.capacity(), kWindow);
    EXPECT_TRUE(got == full);
}

TEST(FileWindow, AvailLargerThanTheWindowGrowsIt)
{
    const std::string full = test::readFile(bigFile());
    FileWindow w(bigFile().string());
    w.avail(1);
    w.consume(1000); // the unread bytes move to the front on the refill
    const std::size_t n = kWindow + kWindow / 2;
    ASSERT_GE(w.avail(n), n);
    EXPECT_GE(w.capacity(), n);
    EXPECT_EQ(w.offset(), 1000u);
    EXPECT_TRUE(std::string(w.cur(), n) == full.substr(1000, n));
    // more than the rest of the file: the rest
    ASSERT_EQ(w.avail(4 * kWindow), full.size() - 1000);
    EXPECT_TRUE(std::string(w.cur(), w.left()) == full.substr(1000));
}

TEST(FileWindow, SmallFilesGetSmallWindows)
{
    const fs::path p = randomFile("small.bin", 1000);
    FileWindow w(p.string());
    EXPECT_GT(w.capacity(), 1000u);
    EXPECT_LE(w.capacity(), 1000u + 4096);
    EXPECT_EQ(w.avail(64), 1000u) << "the first fill reads the whole file";
    EXPECT_EQ(w.avail(5000), 1000u) << "past the end: what there is, no larger window";
    EXPECT_LE(w.capacity(), 1000u + 4096);
    EXPECT_TRUE(std::string(w.cur(), w.left()) == test::readFile(p));
}

TEST(FileWindow, EmptyFileHasNoBytes)
{
    const fs::path p = randomFile("empty.bin", 0);
    FileWindow w(p.string());
    EXPECT_EQ(w.fileSize(), 0u);
    EXPECT_TRUE(w.sizeKnown());
    EXPECT_EQ(w.avail(1), 0u);
    EXPECT_EQ(w.avail(64), 0u);
    EXPECT_EQ(w.left(), 0u);
    EXPECT_EQ(w.offset(), 0u);
}

TEST(FileWindow, UnopenableFileIsAnInputErrorNamingIt)
{
    const std::string p = (tmpDir() / "no such dir" / "missing.vtu").string();
    try {
        FileWindow w(p);
        FAIL() << "opened " << p;
    } catch (const InputError& e) {
        EXPECT_EQ(e.file, p);
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace eiko
