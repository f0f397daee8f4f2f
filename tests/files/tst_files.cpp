// SPDX-License-Identifier: BSD-3-Clause
// core/files: what a path is, and outputs written all together or not at all — on full
// disks, device nodes, FIFOs, folders where a file was meant.
#include "core/files/outputbatch.h"
#include "core/files/pathcheck.h"

#include "smalldisk.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <csignal>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using coil::Status;
using coil::files::OutputBatch;
using coil::files::whyNotReadableFile;
using coil::files::writeFileAtomically;

namespace {

class TempDir {
public:
    TempDir()
    {
        char name[] = "/tmp/coilpilot-files-XXXXXX";
        m_path = ::mkdtemp(name);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(m_path, ec);
    }
    std::string operator/(const std::string &name) const { return m_path + "/" + name; }
    const std::string &path() const { return m_path; }
    std::vector<std::string> entries() const;

private:
    std::string m_path;
};

/// Every entry of the folder, hidden ones too, by name.
std::vector<std::string> entries(const std::string &dir)
{
    std::vector<std::string> names;
    for (const auto &e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

std::vector<std::string> TempDir::entries() const
{
    return ::entries(m_path);
}

std::string readAll(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void writeText(const std::string &path, const std::string &text)
{
    std::ofstream(path, std::ios::binary) << text;
}

bool contains(const std::string &text, const std::string &part)
{
    return text.find(part) != std::string::npos;
}

} // namespace

TEST(PathCheck, SaysWhatAPathIsInsteadOfNoSuchFile)
{
    TempDir dir;
    writeText(dir / "file.json", "{}");
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    fs::create_symlink(dir / "loop-b", dir / "loop-a");
    fs::create_symlink(dir / "loop-a", dir / "loop-b");
    fs::create_symlink(dir / "gone", dir / "dangling");
    fs::create_directory(dir / "folder");

    EXPECT_EQ(whyNotReadableFile(dir / "file.json"), std::nullopt);
    EXPECT_EQ(whyNotReadableFile(dir / "none"), "no such file");
    EXPECT_EQ(whyNotReadableFile(dir / "folder"), "is a directory");
    EXPECT_EQ(whyNotReadableFile(dir / "fifo"), "is a FIFO, not a file"); // and it did not block
    EXPECT_EQ(whyNotReadableFile("/dev/zero"), "is a device, not a file");
    EXPECT_EQ(whyNotReadableFile(dir / "loop-a"), "symlink loop");
    EXPECT_EQ(whyNotReadableFile(dir / "dangling"), "is a symlink to a missing file");
    EXPECT_EQ(whyNotReadableFile(dir / "file.json/x"), "no such file (a part of the path is not a folder)");
    EXPECT_EQ(coil::files::checkReadableRegularFile(dir / "folder").error(), dir / "folder" + ": is a directory");
}

TEST(OutputBatch, ReplacesAFileWholeAndKeepsItsPermissions)
{
    TempDir dir;
    const std::string path = dir / "report.json";
    writeText(path, "old");
    ::chmod(path.c_str(), 0640);
    ASSERT_TRUE(writeFileAtomically(path, "new report").ok());
    EXPECT_EQ(readAll(path), "new report");
    struct stat st {};
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 07777, 0640u);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"report.json"}); // no temporary left
}

TEST(OutputBatch, NeverWritesOverAnInputHoweverItIsReached)
{
    TempDir dir;
    writeText(dir / "landmarks.csv", "the input");
    fs::create_symlink("landmarks.csv", dir / "link.csv");
    ASSERT_EQ(::link((dir / "landmarks.csv").c_str(), (dir / "hard.csv").c_str()), 0);
    for (const std::string &out : {dir / "landmarks.csv", dir / "link.csv", dir / "hard.csv", dir / "./landmarks.csv"}) {
        SCOPED_TRACE(out);
        // The input first, then the output…
        coil::files::OutputBatch batch;
        ASSERT_TRUE(batch.addInput(dir / "landmarks.csv").ok());
        auto added = batch.addFile(out);
        ASSERT_FALSE(added.ok());
        EXPECT_NE(added.error().find(out + ": cannot write: it is the input " + (dir / "landmarks.csv")), std::string::npos)
            << added.error();
        // …or the output first: refused all the same.
        coil::files::OutputBatch reversed;
        ASSERT_TRUE(reversed.addFile(out).ok());
        const Status input = reversed.addInput(dir / "link.csv");
        ASSERT_FALSE(input.ok());
        EXPECT_NE(input.error().find("(the same file)"), std::string::npos) << input.error();
    }
    EXPECT_EQ(readAll(dir / "landmarks.csv"), "the input");
    // Another file, and an input that is not a file (a resource), are no obstacle.
    coil::files::OutputBatch other;
    ASSERT_TRUE(other.addInput(dir / "landmarks.csv").ok());
    ASSERT_TRUE(other.addInput(":/profiles/sim.json").ok());
    EXPECT_TRUE(other.addFile(dir / "path.csv").ok());
}

TEST(OutputBatch, WhatAKilledWriterLeftIsTakenAwayByTheNextBesideIt)
{
    // Issue 28: kill -9 (or SIGTERM) during `report` or `replay --csv` left hidden
    // .OUT.xxxxxx folders and files that nothing ever cleaned.
    TempDir dir;
    const pid_t dead = ::fork();
    if (dead == 0)
        ::_exit(0);
    ASSERT_GT(dead, 0);
    ASSERT_EQ(::waitpid(dead, nullptr, 0), dead);
    const std::string deadFile = dir / (".out.csv.coilpilot-" + std::to_string(dead) + "-a1b2c3");
    const std::string deadFolder = dir / (".report.coilpilot-" + std::to_string(dead) + "-d4e5f6");
    const std::string alive = dir / (".out.csv.coilpilot-" + std::to_string(::getpid()) + "-g7h8i9");
    writeText(deadFile, "half");
    fs::create_directory(deadFolder);
    writeText(deadFolder + "/report.json", "half");
    writeText(alive, "another batch of this process, at work");
    writeText(dir / ".out.csv.mine", "not ours");
    OutputBatch batch;
    ASSERT_TRUE(batch.addFile(dir / "out.csv").ok());
    ASSERT_TRUE(batch.addFolder(dir / "report").ok());
    EXPECT_FALSE(fs::exists(deadFile));
    EXPECT_FALSE(fs::exists(deadFolder));
    EXPECT_TRUE(fs::exists(alive));
    EXPECT_TRUE(fs::exists(dir / ".out.csv.mine"));
}

TEST(OutputBatch, ASignalTakesAwayTheTemporariesBeforeTheProcessGoes)
{
    TempDir dir;
    const pid_t child = ::fork();
    if (child == 0) {
        OutputBatch batch;
        auto file = batch.addFile(dir / "out.csv");
        auto folder = batch.addFolder(dir / "tables");
        if (!file || !folder)
            ::_exit(3);
        auto table = batch.addFileIn(folder.value(), "samples.csv");
        if (!table || !batch.append(file.value(), "x,y\n") || !batch.append(table.value(), "t\n"))
            ::_exit(4);
        std::signal(SIGTERM, [](int s) {
            coil::files::removeTemporaryOutputs();
            std::signal(s, SIG_DFL);
            std::raise(s);
        });
        std::raise(SIGTERM);
        ::_exit(5);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), SIGTERM);
    EXPECT_EQ(dir.entries(), std::vector<std::string>{});
}

TEST(OutputBatch, FollowsASymlinkAndKeepsIt)
{
    TempDir dir;
    writeText(dir / "real.csv", "old");
    fs::create_symlink("real.csv", dir / "link.csv");
    ASSERT_TRUE(writeFileAtomically(dir / "link.csv", "new").ok());
    EXPECT_TRUE(fs::is_symlink(dir / "link.csv"));
    EXPECT_EQ(readAll(dir / "real.csv"), "new");
}

TEST(OutputBatch, RefusesFoldersMissingFoldersAndLoopsBeforeAnyWork)
{
    TempDir dir;
    fs::create_directory(dir / "folder");
    fs::create_symlink(dir / "b", dir / "a");
    fs::create_symlink(dir / "a", dir / "b");
    writeText(dir / "plain", "x");
    OutputBatch batch;
    auto folder = batch.addFile(dir / "folder");
    ASSERT_FALSE(folder.ok());
    EXPECT_EQ(folder.error(), dir / "folder" + ": cannot write: is a directory");
    auto missing = batch.addFile(dir / "none/out.json");
    ASSERT_FALSE(missing.ok());
    EXPECT_EQ(missing.error(), dir / "none/out.json" + ": cannot write: the folder " + dir / "none" + " does not exist");
    auto loop = batch.addFile(dir / "a");
    ASSERT_FALSE(loop.ok());
    EXPECT_EQ(loop.error(), dir / "a" + ": cannot write: symlink loop");
    auto underFile = batch.addFile(dir / "plain/out.json");
    ASSERT_FALSE(underFile.ok());
    EXPECT_TRUE(contains(underFile.error(), "not a folder")) << underFile.error();
    auto csvIntoFile = batch.addFolder(dir / "plain");
    ASSERT_FALSE(csvIntoFile.ok());
    EXPECT_EQ(csvIntoFile.error(), dir / "plain" + ": cannot write: is a file, not a folder");
    auto twice = batch.addFile(dir / "r.json");
    ASSERT_TRUE(twice.ok());
    EXPECT_FALSE(batch.addFile(dir / "r.json").ok());
}

TEST(OutputBatch, NeverRenamesOverADeviceNode)
{
    // As root, a temporary file in /dev renamed over /dev/full would replace the device.
    // A character device is written in place: /dev/full says the disk is full.
    struct stat before {};
    ASSERT_EQ(::stat("/dev/full", &before), 0);
    const Status s = writeFileAtomically("/dev/full", std::string(100, 'x'));
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error(), "/dev/full: cannot write: no space left on device");
    struct stat after {};
    ASSERT_EQ(::stat("/dev/full", &after), 0);
    EXPECT_TRUE(S_ISCHR(after.st_mode));
    EXPECT_EQ(after.st_rdev, before.st_rdev);
    EXPECT_EQ(after.st_ino, before.st_ino);
    EXPECT_TRUE(writeFileAtomically("/dev/null", "discarded").ok());
}

TEST(OutputBatch, AFifoWithNoReaderIsAnErrorNotAWait)
{
    TempDir dir;
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0600), 0);
    const auto start = std::chrono::steady_clock::now();
    const Status s = writeFileAtomically(dir / "fifo", "x");
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error(), dir / "fifo" + ": cannot write: is a FIFO with no reader");
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
}

TEST(OutputBatch, OneFailedCommitTakesBackTheOthers)
{
    // GIVEN a report that replaces an old one, a new CSV and a third output that fails
    TempDir dir;
    writeText(dir / "report.json", "old report");
    OutputBatch batch;
    auto report = batch.addFile(dir / "report.json");
    auto csv = batch.addFile(dir / "path.csv");
    auto full = batch.addFile("/dev/full");
    ASSERT_TRUE(report.ok() && csv.ok() && full.ok());
    ASSERT_TRUE(batch.append(report.value(), "new report").ok());
    ASSERT_TRUE(batch.append(csv.value(), "1,2,3\n").ok());
    ASSERT_TRUE(batch.append(full.value(), "x").ok());
    // WHEN it commits THEN it fails and nothing changed: the old report is back, no CSV,
    // no temporary or backup file
    const Status s = batch.commit();
    ASSERT_FALSE(s.ok());
    EXPECT_TRUE(contains(s.error(), "/dev/full: cannot write: no space left on device")) << s.error();
    EXPECT_EQ(readAll(dir / "report.json"), "old report");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"report.json"});
}

TEST(OutputBatch, ANewFolderAppearsWholeAtCommit)
{
    TempDir dir;
    OutputBatch batch;
    auto folder = batch.addFolder(dir / "csv");
    ASSERT_TRUE(folder.ok());
    auto samples = batch.addFileIn(folder.value(), "samples.csv");
    auto events = batch.addFileIn(folder.value(), "events.csv");
    ASSERT_TRUE(samples.ok() && events.ok());
    ASSERT_TRUE(batch.append(samples.value(), "t\n1\n").ok());
    EXPECT_FALSE(fs::exists(dir / "csv")); // not before the commit
    ASSERT_TRUE(batch.commit().ok());
    EXPECT_EQ(readAll(dir / "csv/samples.csv"), "t\n1\n");
    EXPECT_EQ(readAll(dir / "csv/events.csv"), "");
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"csv"});
}

TEST(OutputBatch, AFailedCommitRemovesTheNewFolder)
{
    TempDir dir;
    OutputBatch batch;
    auto folder = batch.addFolder(dir / "csv");
    ASSERT_TRUE(folder.ok());
    auto samples = batch.addFileIn(folder.value(), "samples.csv");
    auto full = batch.addFile("/dev/full");
    ASSERT_TRUE(samples.ok() && full.ok());
    ASSERT_TRUE(batch.append(samples.value(), "t\n").ok());
    ASSERT_TRUE(batch.append(full.value(), "x").ok());
    EXPECT_FALSE(batch.commit().ok());
    EXPECT_TRUE(dir.entries().empty());
}

TEST(OutputBatch, AnUncommittedBatchLeavesNothing)
{
    TempDir dir;
    fs::create_directory(dir / "existing");
    {
        OutputBatch batch;
        auto a = batch.addFile(dir / "a.json");
        auto folder = batch.addFolder(dir / "existing");
        auto newFolder = batch.addFolder(dir / "new");
        ASSERT_TRUE(a.ok() && folder.ok() && newFolder.ok());
        auto b = batch.addFileIn(folder.value(), "b.csv");
        auto c = batch.addFileIn(newFolder.value(), "c.csv");
        ASSERT_TRUE(b.ok() && c.ok());
        ASSERT_TRUE(batch.append(a.value(), "a").ok());
        ASSERT_TRUE(batch.append(b.value(), "b").ok());
        ASSERT_TRUE(batch.append(c.value(), "c").ok());
    }
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"existing"});
    EXPECT_TRUE(fs::is_empty(dir / "existing"));
}

TEST(OutputBatch, AFullDiskLeavesTheOldFileAndNoPart)
{
    coil::testsupport::SmallDisk disk;
    if (!disk.mounted())
        GTEST_SKIP() << "SKIPPED, the full-disk case is not tested: " << disk.why();
    const std::string path = disk / "path.csv";
    writeText(path, "old");
    const Status s = writeFileAtomically(path, std::string(64 * 1024, 'x'));
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error(), path + ": cannot write: no space left on device");
    EXPECT_EQ(readAll(path), "old");
    EXPECT_EQ(entries(disk.path()), std::vector<std::string>{"path.csv"});
    // A new file on the full disk: none at all.
    const Status fresh = writeFileAtomically(disk / "new.csv", std::string(64 * 1024, 'x'));
    EXPECT_FALSE(fresh.ok());
    EXPECT_EQ(entries(disk.path()), std::vector<std::string>{"path.csv"});
}
