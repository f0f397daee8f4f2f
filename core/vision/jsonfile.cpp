// SPDX-License-Identifier: BSD-3-Clause
#include "jsonfile.h"

#include "core/files/pathcheck.h"
#include "core/format.h"

#include <filesystem>
#include <fstream>

namespace coil::vision {

Result<json::Value> readJsonFile(const std::string &path)
{
    // stat first: a folder or a FIFO given as a plan or a calibration is named, never read.
    if (auto why = files::whyNotReadableFile(path))
        return Error{format("{}: {}", path, *why)};
    // A plan or a calibration is a few kilobytes: one of gigabytes (or a sparse file) is not
    // one, and is refused before it is read, and never read past the limit.
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    auto tooLarge = [&](const std::string &what) {
        return Error{format("{}: is {}, larger than the {} KiB a plan or a calibration file holds", path, what,
                            kMaxJsonFileBytes / 1024)};
    };
    if (!ec && size > kMaxJsonFileBytes)
        return tooLarge(format("{} bytes", size));
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{format("{}: cannot open the file for reading", path)};
    std::string bytes(kMaxJsonFileBytes + 1, '\0');
    in.read(bytes.data(), std::streamsize(bytes.size()));
    if (in.bad())
        return Error{format("{}: reading the file failed", path)};
    bytes.resize(std::size_t(in.gcount()));
    if (bytes.size() > kMaxJsonFileBytes)
        return tooLarge("longer than its size said");
    auto value = json::parse(bytes);
    if (!value)
        return Error{format("{}: {}", path, value.error())};
    return value;
}

} // namespace coil::vision
