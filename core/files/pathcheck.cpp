// SPDX-License-Identifier: BSD-3-Clause
#include "pathcheck.h"

#include <cctype>
#include <cerrno>
#include <system_error>

#include <sys/stat.h>
#include <unistd.h>

namespace coil::files {

std::string errorText(int errnum)
{
    std::string text = std::generic_category().message(errnum);
    if (!text.empty())
        text[0] = char(std::tolower(static_cast<unsigned char>(text[0])));
    return text;
}

std::optional<std::string> whyNotReadableFile(const std::string &path)
{
    if (path.empty())
        return "no file name given";
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        const int e = errno;
        struct stat link {};
        switch (e) {
        case ENOENT:
            if (::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode))
                return std::string("is a symlink to a missing file");
            return std::string("no such file");
        case ENOTDIR:
            return std::string("no such file (a part of the path is not a folder)");
        case ELOOP:
            return std::string("symlink loop");
        case EACCES:
            return std::string("permission denied (a folder on the way cannot be entered)");
        default:
            return errorText(e);
        }
    }
    if (S_ISDIR(st.st_mode))
        return std::string("is a directory");
    if (S_ISFIFO(st.st_mode))
        return std::string("is a FIFO, not a file");
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))
        return std::string("is a device, not a file");
    if (S_ISSOCK(st.st_mode))
        return std::string("is a socket, not a file");
    if (!S_ISREG(st.st_mode))
        return std::string("is not a regular file");
    if (::access(path.c_str(), R_OK) != 0)
        return errno == EACCES ? std::string("permission denied") : errorText(errno);
    return std::nullopt;
}

Status checkReadableRegularFile(const std::string &path)
{
    if (auto why = whyNotReadableFile(path))
        return Error{path + ": " + *why};
    return {};
}

bool sameFile(const std::string &a, const std::string &b)
{
    struct stat sa {}, sb {};
    return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev
           && sa.st_ino == sb.st_ino;
}

} // namespace coil::files
