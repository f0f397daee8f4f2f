// SPDX-License-Identifier: BSD-3-Clause
#include "jsonfile.h"

#include "core/files/pathcheck.h"
#include "core/format.h"

#include <fstream>
#include <sstream>

namespace coil::vision {

Result<json::Value> readJsonFile(const std::string &path)
{
    // stat first: a folder or a FIFO given as a plan or a calibration is named, never read.
    if (auto why = files::whyNotReadableFile(path))
        return Error{format("{}: {}", path, *why)};
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{format("{}: cannot open the file for reading", path)};
    std::ostringstream bytes;
    bytes << in.rdbuf();
    if (in.bad())
        return Error{format("{}: reading the file failed", path)};
    auto value = json::parse(bytes.str());
    if (!value)
        return Error{format("{}: {}", path, value.error())};
    return value;
}

} // namespace coil::vision
