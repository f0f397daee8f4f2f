// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace coil::files {

/// The files one command writes, put in place together or not at all.
///
/// Each output is checked when it is added, before the work that makes it: its folder
/// exists and can be written to, and it is not a directory, a block device or a socket.
/// What each kind of output becomes:
/// - a regular file, or a name that does not exist yet: written to a temporary file beside
///   it (".NAME.coilpilot-PID-xxxxxx"), synced, and renamed over it by commit(). A symlink is followed:
///   the file it points to is replaced, the link stays. Never a device node or a FIFO.
/// - a character device (/dev/null, a terminal, /dev/full) or a pipe (/dev/stdout into
///   `| jq`, a FIFO with a reader): written in place by commit(), since it cannot be
///   replaced and is what the user asked for. A FIFO with no reader is an error, never a
///   wait.
/// - a folder of outputs (a CSV per table): one that exists gets its files as above; one
///   that does not is made as a temporary folder beside it and renamed by commit().
///
/// commit() renames first, then writes the streams; if any step fails, the outputs already
/// in place are taken back (a new file or folder removed, a replaced file restored from a
/// hard link taken before the rename, where the file system has them) and the error names
/// the output and the cause ("no space left on device"). A batch not committed removes its
/// temporary files when it is destroyed.
///
/// Threads: one thread at a time.
class OutputBatch {
public:
    using Id = std::size_t;

    OutputBatch();
    ~OutputBatch();
    OutputBatch(const OutputBatch &) = delete;
    OutputBatch &operator=(const OutputBatch &) = delete;

    /// An input of the command: no output may be the same file, however it is reached
    /// (device and inode: through symlinks and hard links). Refused if an output already
    /// added is it; an input that does not exist (a resource, a name to be made) is no file
    /// to protect.
    Status addInput(const std::string &path);
    /// Checks `path` as an output file. The error is "PATH: cannot write: why".
    Result<Id> addFile(const std::string &path);
    /// Checks `dir` as a folder of outputs: an existing folder that can be written to, or a
    /// new one in such a folder. The error is "DIR: cannot write: why".
    Result<Id> addFolder(const std::string &dir);
    /// The file `name` in the folder `folder` (from addFolder), checked as addFile checks.
    Result<Id> addFileIn(Id folder, const std::string &name);

    /// Appends to an output file: to its temporary file at once (a stream's bytes wait for
    /// commit()). The error names the file and the cause.
    Status append(Id file, std::string_view bytes);

    /// Puts every output in place, or none (see above). An output never appended to is an
    /// empty file. Once only.
    Status commit();

    /// The path of an output as it was given (for messages).
    const std::string &path(Id output) const;

private:
    struct Output;
    Status open(Output &o);
    Status placeOne(Output &o);
    void rollBack();
    void discard();

    struct Input {
        std::string path;
        std::uint64_t device = 0;
        std::uint64_t inode = 0;
    };
    /// Why `target` (an output's file) may not be written: it is an input (empty: it may).
    std::string whyAnInput(const std::string &target) const;
    std::vector<std::unique_ptr<Output>> m_outputs;
    std::vector<Input> m_inputs;
    bool m_done = false;
};

/// Takes away every temporary file and folder of this process's batches, now: for a
/// signal handler (SIGTERM, SIGINT, SIGHUP) before the process goes. Async-signal-safe.
/// Those a kill -9 leaves are taken away by the next batch that writes beside them.
void removeTemporaryOutputs() noexcept;

/// One output file written whole or not at all: an OutputBatch of one.
Status writeFileAtomically(const std::string &path, std::string_view bytes);

} // namespace coil::files
