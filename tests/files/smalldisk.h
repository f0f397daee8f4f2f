// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A tmpfs of a few KiB mounted on a fresh folder: a disk that fills, or one made read-only,
// for the tests of what a full or read-only disk does. Mounting needs root (CI runs as
// root); where it is refused, mounted() is false and the test must skip, saying why.

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

#include <sys/mount.h>
#include <unistd.h>

namespace coil::testsupport {

class SmallDisk {
public:
    explicit SmallDisk(const char *size = "12k")
    {
        char name[] = "/tmp/coilpilot-disk-XXXXXX";
        if (::mkdtemp(name) == nullptr) {
            m_why = std::strerror(errno);
            return;
        }
        m_path = name;
        const std::string options = std::string("size=") + size + ",mode=0777";
        if (::mount("tmpfs", m_path.c_str(), "tmpfs", 0, options.c_str()) == 0)
            m_mounted = true;
        else
            m_why = std::string("mount -t tmpfs: ") + std::strerror(errno);
    }
    ~SmallDisk()
    {
        if (m_mounted)
            ::umount2(m_path.c_str(), MNT_DETACH);
        if (!m_path.empty()) {
            std::error_code ec;
            std::filesystem::remove_all(m_path, ec);
        }
    }
    SmallDisk(const SmallDisk &) = delete;
    SmallDisk &operator=(const SmallDisk &) = delete;

    bool mounted() const { return m_mounted; }
    /// Why it is not mounted, for the skip message.
    const std::string &why() const { return m_why; }
    const std::string &path() const { return m_path; }
    std::string operator/(const std::string &name) const { return m_path + "/" + name; }

    /// Makes the disk read-only: writes fail with EROFS, for root too.
    bool remountReadOnly()
    {
        return m_mounted && ::mount("tmpfs", m_path.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0;
    }

private:
    std::string m_path;
    std::string m_why;
    bool m_mounted = false;
};

} // namespace coil::testsupport
