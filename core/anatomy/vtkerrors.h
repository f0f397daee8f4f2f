// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Internal to the anatomy target. VTK reports a reader's trouble as text sent to its output
// window (from the reader, its executive, or helper objects such as the XML parser), not as
// return values. While a VtkMessages is alive, every VTK error and warning raised on its
// thread is collected there instead of printed, so that it becomes our message, and a file
// VTK could only partly read is refused rather than returned half-read.

#include <string>

namespace coil::anatomy::detail {

class VtkMessages {
public:
    VtkMessages();
    ~VtkMessages();
    VtkMessages(const VtkMessages &) = delete;
    VtkMessages &operator=(const VtkMessages &) = delete;

    void add(bool isError, const std::string &text);

    bool hasError() const { return !m_error.empty(); }
    bool hasWarning() const { return !m_warning.empty(); }
    /// The first error, else the first warning, shortened to the part a person can act on.
    const std::string &first() const { return m_error.empty() ? m_warning : m_error; }

private:
    VtkMessages *m_outer = nullptr;
    std::string m_error;
    std::string m_warning;
};

} // namespace coil::anatomy::detail
