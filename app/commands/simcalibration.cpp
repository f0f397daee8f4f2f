// SPDX-License-Identifier: BSD-3-Clause
#include "simcalibration.h"

#include "app/runtime/controlengine.h"

#include "core/files/pathcheck.h"
#include "core/format.h"

#include <QCommandLineParser>
#include <QElapsedTimer>
#include <QFile>
#include <QTextStream>

#include <atomic>
#include <chrono>
#include <csignal>

namespace coil::app {

namespace {

std::atomic<bool> g_stopRequested{false};

extern "C" void requestStop(int)
{
    g_stopRequested.store(true);
}

/// SIGINT, SIGTERM and SIGHUP (the terminal closed) set the stop flag while it lives; the
/// previous handlers come back after.
class StopSignals {
public:
    StopSignals()
    {
        g_stopRequested.store(false);
        m_int = std::signal(SIGINT, requestStop);
        m_term = std::signal(SIGTERM, requestStop);
        m_hup = std::signal(SIGHUP, requestStop);
    }
    ~StopSignals()
    {
        std::signal(SIGINT, m_int);
        std::signal(SIGTERM, m_term);
        std::signal(SIGHUP, m_hup);
    }
    StopSignals(const StopSignals &) = delete;
    StopSignals &operator=(const StopSignals &) = delete;

private:
    void (*m_int)(int) = nullptr;
    void (*m_term)(int) = nullptr;
    void (*m_hup)(int) = nullptr;
};

} // namespace

Result<SimCalibration> runCalibrationOnSim(const SimRunInput &input, const QCommandLineParser &parser,
                                           const SimRunOptions &options, const char *command,
                                           const CalibrationSetup &setup, QTextStream &err,
                                           const std::function<void(const CalibrationRun &)> &afterTick)
{
    auto bench = makeSimRunBench(input, parser, options, command);
    if (!bench)
        return Error{bench.error()};
    SessionRecorder *recorder = bench.value().recorder.get();
    auto engine = ControlEngine::create(
        std::move(bench.value().bench), input.profile,
        [&](const LoopMessage &m) {
            if (m.severity != Severity::Info)
                err << "coilpilot " << command << ": " << QString::fromStdString(m.text) << Qt::endl;
        },
        {});
    if (!engine)
        return Error{engine.error()};
    ControlEngine &loop = *engine.value();
    loop.setRecorder(recorder);
    loop.note({{}, "run", Severity::Info, "start", std::string(command), {}});

    using namespace std::chrono;
    constexpr nanoseconds kTick = milliseconds(1);
    nanoseconds now{};
    if (Status s = loop.connect(now); !s)
        return Error{s.error()};
    const StopSignals stopOnSignals;
    QElapsedTimer wall;
    wall.start();
    CalibrationRun run(setup.plan, input.profile, setup.timing, setup.enough, setup.kind);
    // Generous: every hold at its longest.
    const nanoseconds limit = hours(1);
    while (!run.finished() && now < limit) {
        if (g_stopRequested.load())
            loop.requestEmergencyStop();
        now += kTick;
        loop.tick(now);
        run.tick(loop, now);
        if (afterTick)
            afterTick(run);
    }
    SimCalibration out{run.observations(), run.plan(), run.notes(), run.clearanceChecked(), run.benchTimeS(),
                       double(wall.nsecsElapsed()) * 1e-9};
    const bool stopped = loop.mode() == LoopMode::EStop;
    loop.note({{}, "run", Severity::Info, "end", std::string(command) + (run.done() ? " done" : " failed"), {}});
    ventAndShutDown(loop, now);
    if (recorder) {
        if (Status s = recorder->flush(); !s)
            return Error{s.error()};
    }
    if (!run.done()) {
        std::string why = run.finished() ? run.failure() : "the run did not finish within an hour of bench time";
        if (stopped)
            why = "stopped by the E-stop: " + why;
        return Error{why + (recorder ? "; the session " + recorder->path().toStdString() + " keeps what was done" : "")};
    }
    return out;
}

Result<QString> newProfilePath(const QCommandLineParser &parser, const QCommandLineOption &out,
                               const QString &profileSource)
{
    if (!parser.isSet(out) || parser.value(out).isEmpty())
        return Error{"--out NEW.json is required: the calibrated profile is written there, never over the input"};
    const QString path = parser.value(out);
    if (files::sameFile(QFile::encodeName(path).toStdString(), QFile::encodeName(profileSource).toStdString()))
        return Error{"--out " + quote(path.toStdString()) + " is the input profile: write the calibration to a new file"};
    return path;
}

} // namespace coil::app
