// SPDX-License-Identifier: BSD-3-Clause
#include "outputbatch.h"

#include "pathcheck.h"

#include <atomic>
#include <cassert>
#include <charconv>
#include <cerrno>
#include <filesystem>
#include <optional>
#include <random>

#include <csignal>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace coil::files {

namespace fs = std::filesystem;

namespace {

enum class Kind {
    File,        ///< a regular file (or a new one): a temporary file renamed over it
    Stream,      ///< a character device or a pipe: written in place at commit
    Folder,      ///< a folder of outputs
    InNewFolder, ///< a file in a folder that commit() makes: written in the temporary folder
};

std::string folderOf(const std::string &path)
{
    const fs::path parent = fs::path(path).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

std::string nameOf(const std::string &path)
{
    return fs::path(path).filename().string();
}

/// A temporary output's name ends ".coilpilot-PID-xxxxxx": whose it is, so that the next
/// write beside it can take away what a killed process left.
constexpr std::string_view kTemporaryMark = ".coilpilot-";

std::string randomSuffix()
{
    static thread_local std::mt19937_64 random{std::random_device{}()};
    static constexpr char kDigits[] = "0123456789abcdefghijklmnopqrstuvwxyz";
    std::string s(6, '0');
    for (char &c : s)
        c = kDigits[random() % 36];
    return std::string(kTemporaryMark.substr(1)) + std::to_string(::getpid()) + "-" + s;
}

/// The temporary files and folders of this process's batches, for a signal handler to take
/// away (removeTemporaryOutputs): pointers to their paths, set and cleared by the batches.
constexpr std::size_t kMaxTemporaries = 512;
std::atomic<const char *> g_temporaries[kMaxTemporaries];

void track(const std::string &path)
{
    for (auto &slot : g_temporaries) {
        const char *expected = nullptr;
        if (slot.compare_exchange_strong(expected, path.c_str()))
            return;
    }
}

/// Forgets `path` (placed, removed, or about to change) and clears it.
void untrack(std::string &path)
{
    if (path.empty())
        return;
    for (auto &slot : g_temporaries) {
        const char *expected = path.c_str();
        if (slot.compare_exchange_strong(expected, nullptr))
            break;
    }
    path.clear();
}

/// Takes away, beside `folder/name`, the temporary outputs of processes that are gone (a
/// kill -9, a crash, a power cut).
void removeLeftovers(const std::string &folder, const std::string &name)
{
    const std::string prefix = "." + name + std::string(kTemporaryMark);
    std::error_code ec;
    for (const auto &entry : fs::directory_iterator(folder, ec)) {
        const std::string file = entry.path().filename().string();
        if (file.compare(0, prefix.size(), prefix) != 0)
            continue;
        const std::size_t dash = file.find('-', prefix.size());
        if (dash == std::string::npos)
            continue;
        long pid = 0;
        const auto [end, parsed] = std::from_chars(file.data() + prefix.size(), file.data() + dash, pid);
        if (parsed != std::errc{} || end != file.data() + dash || pid <= 0)
            continue;
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH)
            continue; // its writer is alive (or not ours to ask): not a leftover
        fs::remove_all(entry.path(), ec);
    }
}

/// The path with every symlink of its last part followed (the folders are left to the
/// kernel); an error for a loop.
Result<std::string> followLinks(const std::string &path)
{
    std::string p = path;
    for (int hops = 0; hops < 40; ++hops) {
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0 || !S_ISLNK(st.st_mode))
            return p;
        std::error_code ec;
        const fs::path target = fs::read_symlink(p, ec);
        if (ec)
            return p;
        p = target.is_absolute() ? target.string() : (fs::path(folderOf(p)) / target).string();
    }
    return Error{"symlink loop"};
}

/// Why files cannot be made in `dir`; nullopt when they can.
std::optional<std::string> whyNotWritableFolder(const std::string &dir)
{
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0) {
        switch (errno) {
        case ENOENT:
        case ENOTDIR: return "the folder " + dir + " does not exist";
        case ELOOP: return "symlink loop in " + dir;
        default: return dir + ": " + errorText(errno);
        }
    }
    if (!S_ISDIR(st.st_mode))
        return dir + " is not a folder";
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
        if (errno == EROFS)
            return "the folder " + dir + " is on a read-only file system";
        if (errno == EACCES)
            return "the folder " + dir + " is read-only (permission denied)";
        return dir + ": " + errorText(errno);
    }
    return std::nullopt;
}

const char *notAFile(mode_t mode)
{
    if (S_ISDIR(mode))
        return "is a directory";
    if (S_ISBLK(mode))
        return "is a block device, not a file";
    if (S_ISSOCK(mode))
        return "is a socket, not a file";
    return "is not a regular file";
}

Status writeAll(int fd, std::string_view bytes, const std::string &path)
{
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd, bytes.data(), bytes.size());
        if (n < 0) {
            if (errno == EINTR)
                continue;
            return Error{path + ": cannot write: " + errorText(errno)};
        }
        bytes.remove_prefix(std::size_t(n));
    }
    return {};
}

void syncFolder(const std::string &dir)
{
    // Makes the rename durable; a file system that cannot sync a folder (EINVAL) is not an
    // error: the data itself was synced before the rename.
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        ::fsync(fd);
        ::close(fd);
    }
}

} // namespace

struct OutputBatch::Output {
    Kind kind = Kind::File;
    std::string path;      ///< as given, for messages
    std::string target;    ///< where the bytes go (symlinks followed)
    std::string temp;      ///< File: the temporary file; Folder: the temporary folder
    bool existed = false;  ///< File, Folder: the target was there when added
    mode_t mode = 0;       ///< File replaced: its permission bits, kept
    int fd = -1;
    std::string buffer;    ///< Stream: the bytes for commit()
    Id folder = 0;         ///< InNewFolder: its folder
    bool placed = false;   ///< commit(): renamed into place
    std::string backup;    ///< commit(): a hard link to the file that was replaced
    std::string error;     ///< the first failure; the output takes no more bytes

    Output() = default;
    Output(const Output &) = delete;
    Output &operator=(const Output &) = delete;
    ~Output()
    {
        untrack(temp);
        untrack(backup);
    }
};

OutputBatch::OutputBatch() = default;

OutputBatch::~OutputBatch()
{
    if (!m_done)
        discard();
}

const std::string &OutputBatch::path(Id output) const
{
    return m_outputs.at(output)->path;
}

Status OutputBatch::addInput(const std::string &path)
{
    struct stat st {};
    if (path.empty() || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
        return {};
    m_inputs.push_back({path, std::uint64_t(st.st_dev), std::uint64_t(st.st_ino)});
    for (const auto &o : m_outputs)
        if (o->kind == Kind::File && o->existed)
            if (std::string why = whyAnInput(o->target); !why.empty())
                return Error{o->path + ": cannot write: " + why};
    return {};
}

std::string OutputBatch::whyAnInput(const std::string &target) const
{
    struct stat st {};
    if (::stat(target.c_str(), &st) != 0)
        return {};
    for (const Input &in : m_inputs)
        if (in.device == std::uint64_t(st.st_dev) && in.inode == std::uint64_t(st.st_ino))
            return "it is the input " + in.path + " (the same file): give the output another name";
    return {};
}

Result<OutputBatch::Id> OutputBatch::addFile(const std::string &path)
{
    const std::string prefix = path + ": cannot write: ";
    if (path.empty())
        return Error{"cannot write: no file name given"};
    auto o = std::make_unique<Output>();
    o->path = path;
    struct stat st {};
    // A device or a pipe, however it is reached: /dev/stdout into a pipe is a link to
    // "pipe:[N]", which only the kernel can follow; open() will.
    if (::stat(path.c_str(), &st) == 0 && (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode))) {
        o->kind = Kind::Stream;
        o->target = path;
        for (const auto &other : m_outputs)
            if (other->kind == Kind::Stream && other->target == o->target)
                return Error{prefix + "the same file is given for two outputs"};
        m_outputs.push_back(std::move(o));
        return m_outputs.size() - 1;
    }
    auto followed = followLinks(path);
    if (!followed)
        return Error{prefix + followed.error()};
    o->target = followed.value();
    removeLeftovers(folderOf(o->target), nameOf(o->target));
    if (::lstat(o->target.c_str(), &st) == 0) {
        if (S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode)) {
            o->kind = Kind::Stream;
        } else if (S_ISREG(st.st_mode)) {
            if (std::string why = whyAnInput(o->target); !why.empty())
                return Error{prefix + why};
            o->existed = true;
            o->mode = st.st_mode & 07777;
            if (::access(o->target.c_str(), W_OK) != 0)
                return Error{prefix + (errno == EROFS ? "read-only file system" : "the file is read-only (permission denied)")};
        } else {
            return Error{prefix + notAFile(st.st_mode)};
        }
    } else if (errno == ENOTDIR) {
        return Error{prefix + "a part of the path is not a folder"};
    } else if (errno != ENOENT) {
        return Error{prefix + errorText(errno)};
    }
    if (o->kind == Kind::File)
        if (auto why = whyNotWritableFolder(folderOf(o->target)))
            return Error{prefix + *why};
    for (const auto &other : m_outputs)
        if ((other->kind == Kind::File || other->kind == Kind::Stream) && other->target == o->target)
            return Error{prefix + "the same file is given for two outputs"};
    m_outputs.push_back(std::move(o));
    return m_outputs.size() - 1;
}

Result<OutputBatch::Id> OutputBatch::addFolder(const std::string &dir)
{
    const std::string prefix = dir + ": cannot write: ";
    if (dir.empty())
        return Error{"cannot write: no folder name given"};
    auto followed = followLinks(dir);
    if (!followed)
        return Error{prefix + followed.error()};
    auto o = std::make_unique<Output>();
    o->kind = Kind::Folder;
    o->path = dir;
    // "out/" names the folder "out".
    o->target = fs::path(followed.value()).lexically_normal().string();
    while (o->target.size() > 1 && o->target.back() == '/')
        o->target.pop_back();
    struct stat st {};
    if (::stat(o->target.c_str(), &st) == 0) {
        if (!S_ISDIR(st.st_mode))
            return Error{prefix + (S_ISREG(st.st_mode) ? "is a file, not a folder" : "is not a folder")};
        o->existed = true;
        if (auto why = whyNotWritableFolder(o->target))
            return Error{prefix + *why};
    } else if (errno == ENOENT) {
        if (auto why = whyNotWritableFolder(folderOf(o->target)))
            return Error{prefix + *why};
        removeLeftovers(folderOf(o->target), nameOf(o->target));
    } else {
        return Error{prefix + (errno == ELOOP ? std::string("symlink loop") : errorText(errno))};
    }
    m_outputs.push_back(std::move(o));
    return m_outputs.size() - 1;
}

Result<OutputBatch::Id> OutputBatch::addFileIn(Id folder, const std::string &name)
{
    const Output &f = *m_outputs.at(folder);
    assert(f.kind == Kind::Folder);
    const std::string shown = (fs::path(f.path) / name).string();
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
        return Error{shown + ": cannot write: not a file name"};
    if (f.existed) {
        auto id = addFile((fs::path(f.target) / name).string());
        if (!id)
            return Error{shown + id.error().substr(id.error().find(": cannot write: "))};
        m_outputs.back()->path = shown;
        return id;
    }
    for (const auto &other : m_outputs)
        if (other->kind == Kind::InNewFolder && other->folder == folder && other->target == name)
            return Error{shown + ": cannot write: the same file is given for two outputs"};
    auto o = std::make_unique<Output>();
    o->kind = Kind::InNewFolder;
    o->path = shown;
    o->target = name; // made in the folder's temporary folder
    o->folder = folder;
    m_outputs.push_back(std::move(o));
    return m_outputs.size() - 1;
}

Status OutputBatch::open(Output &o)
{
    if (o.fd >= 0)
        return {};
    std::string folder = folderOf(o.target);
    std::string name = nameOf(o.target);
    if (o.kind == Kind::InNewFolder) {
        Output &f = *m_outputs.at(o.folder);
        if (f.temp.empty()) {
            for (int attempt = 0; attempt < 100 && f.temp.empty(); ++attempt) {
                const std::string temp = folderOf(f.target) + "/." + nameOf(f.target) + "." + randomSuffix();
                if (::mkdir(temp.c_str(), 0777) == 0) {
                    f.temp = temp;
                    track(f.temp);
                }
                else if (errno != EEXIST)
                    return Error{f.path + ": cannot write: " + errorText(errno)};
            }
            if (f.temp.empty())
                return Error{f.path + ": cannot write: no free temporary name"};
        }
        o.temp = f.temp + "/" + o.target;
        o.fd = ::open(o.temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (o.fd < 0) {
            o.temp.clear();
            return Error{o.path + ": cannot write: " + errorText(errno)};
        }
        track(o.temp);
        return {};
    }
    for (int attempt = 0; attempt < 100; ++attempt) {
        const std::string temp = folder + "/." + name + "." + randomSuffix();
        o.fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (o.fd >= 0) {
            o.temp = temp;
            track(o.temp);
            if (o.existed)
                ::fchmod(o.fd, o.mode);
            return {};
        }
        if (errno != EEXIST)
            return Error{o.path + ": cannot write: " + errorText(errno)};
    }
    return Error{o.path + ": cannot write: no free temporary name"};
}

Status OutputBatch::append(Id file, std::string_view bytes)
{
    Output &o = *m_outputs.at(file);
    assert(o.kind != Kind::Folder && !m_done);
    if (!o.error.empty())
        return Error{o.error};
    if (o.kind == Kind::Stream) {
        o.buffer.append(bytes);
        return {};
    }
    Status s = open(o);
    if (s)
        s = writeAll(o.fd, bytes, o.path);
    if (!s)
        o.error = s.error();
    return s;
}

Status OutputBatch::placeOne(Output &o)
{
    const std::string prefix = o.path + ": cannot write: ";
    struct stat st {};
    const bool present = ::lstat(o.target.c_str(), &st) == 0;
    if (o.kind == Kind::Folder) {
        // Made while the work ran: someone else's folder is not replaced.
        if (present)
            return Error{prefix + "it appeared while the work ran; nothing was written"};
    } else if (present) {
        // Checked when added; looked at again, so that a device node or a folder that took
        // the name meanwhile is never renamed over.
        if (!S_ISREG(st.st_mode))
            return Error{prefix + notAFile(st.st_mode)};
        for (int attempt = 0; attempt < 100 && o.backup.empty(); ++attempt) {
            const std::string backup = folderOf(o.target) + "/." + nameOf(o.target) + "." + randomSuffix() + ".old";
            if (::link(o.target.c_str(), backup.c_str()) == 0) {
                o.backup = backup;
                track(o.backup);
            }
            else if (errno != EEXIST)
                break; // no hard links here: the replace is still atomic, only not undoable
        }
    }
    if (::rename(o.temp.c_str(), o.target.c_str()) != 0) {
        const int e = errno;
        if (!o.backup.empty()) {
            ::unlink(o.backup.c_str());
            untrack(o.backup);
        }
        return Error{prefix + errorText(e)};
    }
    untrack(o.temp); // it is the output now: a signal must not take it away
    if (o.kind == Kind::Folder)
        for (auto &p : m_outputs)
            if (p->kind == Kind::InNewFolder && &*m_outputs[p->folder] == &o)
                untrack(p->temp);
    o.placed = true;
    return {};
}

Status OutputBatch::commit()
{
    assert(!m_done);
    auto fail = [&](Status s) {
        rollBack();
        discard();
        m_done = true;
        return s;
    };
    // Every byte on the disk before anything is renamed: a full disk shows here, at
    // write(), fsync() or close(), and leaves the old files as they were.
    for (auto &p : m_outputs) {
        Output &o = *p;
        if (o.kind != Kind::File && o.kind != Kind::InNewFolder)
            continue;
        if (!o.error.empty())
            return fail(Error{o.error});
        if (Status s = open(o); !s)
            return fail(s);
        if (::fsync(o.fd) != 0)
            return fail(Error{o.path + ": cannot write: " + errorText(errno)});
        const int fd = o.fd;
        o.fd = -1;
        if (::close(fd) != 0)
            return fail(Error{o.path + ": cannot write: " + errorText(errno)});
    }
    for (auto &p : m_outputs)
        if (p->kind == Kind::Folder && !p->existed && !p->temp.empty())
            syncFolder(p->temp);

    std::vector<std::string> folders;
    for (auto &p : m_outputs) {
        Output &o = *p;
        if (o.kind == Kind::Folder && (o.existed || o.temp.empty()))
            continue; // an existing folder, or a new one nothing was written to
        if (o.kind != Kind::File && o.kind != Kind::Folder)
            continue;
        if (Status s = placeOne(o); !s)
            return fail(s);
        folders.push_back(folderOf(o.target));
    }
    for (const std::string &folder : folders)
        syncFolder(folder);

    for (auto &p : m_outputs) {
        Output &o = *p;
        if (o.kind != Kind::Stream)
            continue;
        // O_NONBLOCK: a FIFO with no reader is refused at once instead of waiting for one.
        const int fd = ::open(o.target.c_str(), O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
        if (fd < 0)
            return fail(Error{o.path + ": cannot write: "
                              + (errno == ENXIO ? std::string("is a FIFO with no reader") : errorText(errno))});
        ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
        Status s = writeAll(fd, o.buffer, o.path);
        if (s && ::close(fd) != 0)
            s = Error{o.path + ": cannot write: " + errorText(errno)};
        else if (!s)
            ::close(fd);
        if (!s)
            return fail(s);
    }
    for (auto &p : m_outputs)
        if (!p->backup.empty()) {
            ::unlink(p->backup.c_str());
            untrack(p->backup);
        }
    m_done = true;
    return {};
}

void removeTemporaryOutputs() noexcept
{
    // Files first (those in a temporary folder among them), then the folders, now empty.
    for (auto &slot : g_temporaries)
        if (const char *path = slot.load())
            ::unlink(path);
    for (auto &slot : g_temporaries)
        if (const char *path = slot.load())
            ::rmdir(path);
}

void OutputBatch::rollBack()
{
    for (auto it = m_outputs.rbegin(); it != m_outputs.rend(); ++it) {
        Output &o = **it;
        if (!o.placed)
            continue;
        if (o.kind == Kind::Folder) {
            for (auto &p : m_outputs)
                if (p->kind == Kind::InNewFolder && &*m_outputs[p->folder] == &o)
                    ::unlink((o.target + "/" + p->target).c_str());
            ::rmdir(o.target.c_str());
        } else if (!o.backup.empty()) {
            ::rename(o.backup.c_str(), o.target.c_str());
            untrack(o.backup);
        } else {
            ::unlink(o.target.c_str());
        }
        o.placed = false;
    }
}

void OutputBatch::discard()
{
    for (auto &p : m_outputs) {
        Output &o = *p;
        if (o.fd >= 0) {
            ::close(o.fd);
            o.fd = -1;
        }
        if ((o.kind == Kind::File || o.kind == Kind::InNewFolder) && !o.temp.empty()) {
            ::unlink(o.temp.c_str());
            untrack(o.temp);
        }
        if (!o.backup.empty()) {
            ::unlink(o.backup.c_str());
            untrack(o.backup);
        }
    }
    for (auto &p : m_outputs)
        if (p->kind == Kind::Folder && !p->temp.empty() && !p->placed) {
            ::rmdir(p->temp.c_str());
            untrack(p->temp);
        }
}

Status writeFileAtomically(const std::string &path, std::string_view bytes)
{
    OutputBatch batch;
    auto id = batch.addFile(path);
    if (!id)
        return Error{id.error()};
    if (Status s = batch.append(id.value(), bytes); !s)
        return s;
    return batch.commit();
}

} // namespace coil::files
