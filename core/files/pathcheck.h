// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What a path is, said in words a message can carry, before anything opens it. Every reader
// entry point (landmarks, meshes, photos, plans, bench profiles, sessions) asks here, so a
// directory, a FIFO, /dev/zero or a symlink loop reads the same everywhere.

#include "core/result.h"

#include <optional>
#include <string>

namespace coil::files {

/// Why `path` is not a regular file this process can read, in a few words for a message:
/// "no such file", "is a directory", "is a FIFO, not a file", "is a device, not a file",
/// "is a socket, not a file", "symlink loop", "is a symlink to a missing file",
/// "permission denied", …; nullopt when it is a readable regular file (or a symlink to
/// one). Looks with stat(2) and access(2) only: it never opens the path, so a FIFO cannot
/// block it.
std::optional<std::string> whyNotReadableFile(const std::string &path);

/// whyNotReadableFile as a Status: the error is "PATH: why".
Status checkReadableRegularFile(const std::string &path);

/// `a` and `b` name one existing file, however spelt: `./`, `..`, a symlink or a hard link
/// (the same device and inode, by stat(2)). For refusing to write over an input.
bool sameFile(const std::string &a, const std::string &b);

/// Strerror-style words for `errnum` in lower case ("no space left on device",
/// "read-only file system").
std::string errorText(int errnum);

} // namespace coil::files
