// SPDX-License-Identifier: BSD-3-Clause
#include "vtkerrors.h"

#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

#include <mutex>

namespace coil::anatomy::detail {

namespace {

thread_local VtkMessages *t_current = nullptr;

/// Routes VTK's messages to the thread's collector; without one they are dropped (the
/// console's message channel, not stderr, is where an operator looks).
class CapturingOutputWindow : public vtkOutputWindow {
public:
    static CapturingOutputWindow *New();
    vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow)

    void DisplayText(const char *) override {}
    void DisplayErrorText(const char *text) override { route(true, text); }
    void DisplayWarningText(const char *text) override { route(false, text); }
    void DisplayGenericWarningText(const char *text) override { route(false, text); }
    void DisplayDebugText(const char *) override {}

private:
    static void route(bool isError, const char *text)
    {
        if (t_current && text)
            t_current->add(isError, text);
    }
};

vtkStandardNewMacro(CapturingOutputWindow)

void installOnce()
{
    static std::once_flag once;
    std::call_once(once, [] {
        vtkSmartPointer<CapturingOutputWindow> window = vtkSmartPointer<CapturingOutputWindow>::New();
        vtkOutputWindow::SetInstance(window);
        // VTK 9 also logs each message to stderr itself; ours reach the operator as errors.
        vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    });
}

} // namespace

VtkMessages::VtkMessages() : m_outer(t_current)
{
    installOnce();
    t_current = this;
}

VtkMessages::~VtkMessages()
{
    t_current = m_outer;
}

void VtkMessages::add(bool isError, const std::string &text)
{
    std::string message = text;
    // "ERROR: In /path/file.cxx, line N\nvtkClass (0x...): what" -> "what"
    if (const auto at = message.find("): "); at != std::string::npos)
        message = message.substr(at + 3);
    while (!message.empty() && (message.back() == '\n' || message.back() == ' '))
        message.pop_back();
    std::string &slot = isError ? m_error : m_warning;
    if (slot.empty())
        slot = message;
}

} // namespace coil::anatomy::detail
