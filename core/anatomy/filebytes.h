// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <cstdint>
#include <string>

namespace coil::anatomy {

/// The checks every reader makes before it reads: the file exists, is a regular, non-empty
/// file no larger than `maxBytes`, and opens. Errors name the file.
Status checkReadableFile(const std::string &path, std::uintmax_t maxBytes);

/// The whole file, after checkReadableFile. Errors name the file.
Result<std::string> readFileBytes(const std::string &path, std::uintmax_t maxBytes);

/// The file name's extension in lower case with its dot (".mrk.json", ".nii.gz" and
/// ".seq.nrrd" count as one), or "" when there is none.
std::string lowerExtension(const std::string &path);

/// "N bytes" below 1 KiB, else MiB to six significant digits ("1.17737 MiB"), for messages.
std::string describeBytes(std::uintmax_t bytes);

} // namespace coil::anatomy
