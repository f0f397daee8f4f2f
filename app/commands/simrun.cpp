// SPDX-License-Identifier: BSD-3-Clause
#include "simrun.h"

#include "commandline.h"

#include "app/runtime/controlengine.h"

#include "core/format.h"

#include <QCommandLineParser>
#include <QFile>

namespace coil::app {

SimRunOptions::SimRunOptions()
    : profile(option::profile()), seed(option::seed()), report(option::report()), session(option::session())
{
}

Result<SimRunInput> readSimRun(const QCommandLineParser &parser, const SimRunOptions &options, const char *command)
{
    bool ok = false;
    const qulonglong seed = parser.value(options.seed).toULongLong(&ok);
    if (!ok)
        return Error{"--seed " + quote(parser.value(options.seed).toStdString(), '\'') + " is not a whole number"};
    auto profile = devices::loadBenchProfile(parser.value(options.profile));
    if (!profile)
        return Error{profile.error()};
    for (const auto &[role, spec] : profile.value().devices)
        if (spec.driver != "sim")
            return Error{std::string(command) + " runs on the simulated bench, but devices." + role + " is "
                         + quote(spec.driver)};
    return SimRunInput{std::move(profile).value(), parser.value(options.profile), seed};
}

Result<SimRunBench> makeSimRunBench(const SimRunInput &input, const QCommandLineParser &parser,
                                    const SimRunOptions &options, const char *command)
{
    auto bench = devices::DeviceRegistry::instance().create(input.profile, input.seed);
    if (!bench)
        return Error{bench.error()};
    SimRunBench run{std::move(bench).value(), nullptr};
    if (parser.isSet(options.session)) {
        auto started = SessionRecorder::start(parser.value(options.session),
                                              sessionInfo(input.profile, input.profileSource, command, true, input.seed,
                                                          run.bench.tracker->nominalRateHz()));
        if (!started)
            return Error{started.error()};
        run.recorder = std::move(started).value();
    }
    return run;
}

void discardRecording(SimRunBench &run, ControlEngine &loop)
{
    if (!run.recorder)
        return;
    loop.setRecorder(nullptr);
    const QString path = run.recorder->path();
    run.recorder.reset(); // writes what is queued and closes the file
    for (const char *suffix : {"", "-wal", "-shm"})
        QFile::remove(path + QLatin1String(suffix));
}

Timestamp ventAndShutDown(ControlEngine &loop, Timestamp now)
{
    constexpr Timestamp kTick = std::chrono::milliseconds(1);
    loop.startVent();
    for (const Timestamp limit = now + std::chrono::seconds(10); !loop.ventDone() && now < limit;) {
        now += kTick;
        loop.tick(now);
    }
    loop.shutdown();
    return now;
}

} // namespace coil::app
