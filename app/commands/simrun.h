// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What the headless runs on the simulated bench share (trace, implant, calibrate actuator
// and tracker): the options of a headless run on the
// simulated bench, their checks, the bench and the run's recording, and the vent at the end.

#include "app/runtime/sessionrecorder.h"

#include "core/loopstate.h"
#include "core/result.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"

#include <QCommandLineOption>

#include <memory>

class QCommandLineParser;

namespace coil::app {

class ControlEngine;

/// --profile P, --seed S, --report R.json, --session OUT.coilsession.
struct SimRunOptions {
    SimRunOptions();
    QCommandLineOption profile;
    QCommandLineOption seed;
    QCommandLineOption report;
    QCommandLineOption session;
    QList<QCommandLineOption> all() const { return {profile, seed, report, session}; }
};

/// The profile and the seed, checked: every device of the profile must be simulated. The
/// error names the option or the profile's field, and `command`.
struct SimRunInput {
    devices::BenchProfile profile;
    QString profileSource;
    std::uint64_t seed = 0;
};
Result<SimRunInput> readSimRun(const QCommandLineParser &parser, const SimRunOptions &options, const char *command);

/// The bench of `input` and, with --session, the run's recorder (virtual clock).
struct SimRunBench {
    devices::Bench bench;
    std::unique_ptr<SessionRecorder> recorder; ///< declared after bench: outlives nothing it needs
};
Result<SimRunBench> makeSimRunBench(const SimRunInput &input, const QCommandLineParser &parser,
                                    const SimRunOptions &options, const char *command);

/// Removes the run's recording (after its outputs could not be written: all or none). The
/// loop stops recording first; the file was made by this run (a session is never written
/// over another), so nothing of anyone else's goes.
void discardRecording(SimRunBench &run, ControlEngine &loop);

/// Vents every chamber (ticking 1 ms of virtual time, at most 10 s), then shuts the bench
/// down. Returns the time reached.
Timestamp ventAndShutDown(ControlEngine &loop, Timestamp now);

} // namespace coil::app
