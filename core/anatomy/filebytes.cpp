// SPDX-License-Identifier: BSD-3-Clause
#include "filebytes.h"

#include "core/files/pathcheck.h"
#include "core/format.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace coil::anatomy {

namespace fs = std::filesystem;

std::string describeBytes(std::uintmax_t bytes)
{
    if (bytes < 1024)
        return format("{} bytes", bytes);
    return format("{} MiB", double(bytes) / (1024.0 * 1024.0));
}

Status checkReadableFile(const std::string &path, std::uintmax_t maxBytes)
{
    if (auto why = files::whyNotReadableFile(path))
        return Error{path + ": " + *why};
    std::error_code ec;
    const auto size = fs::file_size(path, ec);
    if (ec)
        return Error{path + ": cannot read its size: " + ec.message()};
    if (size == 0)
        return Error{path + ": is empty"};
    if (size > maxBytes)
        return Error{format("{}: {} is too large (this kind of file is read up to {})", path,
                            describeBytes(size), describeBytes(maxBytes))};
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
        return Error{path + ": cannot open (permission denied?)"};
    return {};
}

Result<std::string> readFileBytes(const std::string &path, std::uintmax_t maxBytes)
{
    if (auto ok = checkReadableFile(path, maxBytes); !ok)
        return Error{ok.error()};
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad())
        return Error{path + ": read error"};
    return bytes;
}

std::string lowerExtension(const std::string &path)
{
    std::string name = fs::path(path).filename().string();
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    for (const char *twoPart : {".mrk.json", ".nii.gz", ".seq.nrrd"})
        if (name.size() > std::char_traits<char>::length(twoPart)
            && name.ends_with(twoPart))
            return twoPart;
    const auto dot = name.rfind('.');
    if (dot == std::string::npos || dot == 0)
        return {};
    return name.substr(dot);
}

} // namespace coil::anatomy
