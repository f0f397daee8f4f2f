// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/loopstate.h"
#include "core/result.h"

#include <cstddef>
#include <string>
#include <vector>

namespace coil::devices {
class SessionReader;
}

namespace coil::app {

/// One run of a session: what the operator (or a headless command) set going, from the
/// moment it began to the moment it ended.
struct SessionRun {
    enum class Kind {
        Trace,         ///< the closed loop along the path
        GoToTarget,    ///< the closed loop to one projected target
        Implant,       ///< the anchor procedure, from the first anchor's loading to Done or SafeHold
        Calibration,   ///< a bench calibration (actuator, tracker)
        TorqueCapture, ///< a torque hold captured for the handle's calibration
        Measurement,   ///< a photo measured (an instant)
    };
    Kind kind = Kind::Trace;
    std::string label;  ///< "target 3", "actuator calibration: 38 holds", the photo's name
    Timestamp start{};
    Timestamp end{};
    std::string ending; ///< how it ended: "the path done", "E-stop", "the session ended", …
    bool finished = true; ///< false: the session ended with the run still going
    std::size_t event = 0; ///< the index in the session's events of the event that began it
};
const char *toString(SessionRun::Kind kind);

/// The runs of `session`, in the order they began. A headless command's session (trace,
/// implant, calibrate) is one run, from its first sample to its "run end" event (or its
/// last sample). Any other (the console's) is divided by its commands, its "run" events and
/// its samples' modes and procedure states: a trace or go-to-target runs from its command
/// while the loop is in Auto or Hold, to Idle, Manual, E-stop or SafeHold, or to the next
/// run; the anchor procedure from the first anchor's loading to Done, SafeHold or back to
/// Planned (the go-to-targets and manual work within it are its own); a calibration from
/// its "run start" to its "run end". A quit ends the run it finds. A trace or go-to-target the loop never entered (it was
/// refused) is no run, and one asked for where the loop refuses it (in Auto, E-stop or
/// SafeHold, during a calibration or the procedure) ends nothing. Trace, go-to-target, implant and calibration runs never overlap;
/// torque captures and measurements may lie within them. The error names the file.
Result<std::vector<SessionRun>> sessionRuns(devices::SessionReader &session);

/// The runs begun in `session`, counted from its events alone (no sample is read: quick for
/// a list of sessions): each trace, go-to-target, calibration, torque capture and measurement
/// asked for, and each anchor procedure that began loading. A trace refused at once is
/// counted here, not by sessionRuns().
std::size_t runsBegun(const devices::SessionReader &session);

/// A session recorded by a headless command (`trace`, `implant`, `calibrate …`): one run.
bool isHeadlessSession(const std::string &command);

} // namespace coil::app
