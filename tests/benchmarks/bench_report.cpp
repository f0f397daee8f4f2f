// SPDX-License-Identifier: BSD-3-Clause
// coilpilot report: a 500-goal trace as `coilpilot trace` records it, and a one-hour console
// session (3.6 M samples at 1 kHz, tracing lap after lap), each made into its report —
// read, figured, drawn (PNG and SVG), the page and report.json written.
#include "app/reports/experimentreport.h"
#include "app/commands/tracecommand.h"
#include "app/reports/sessionruns.h"

#include "devices/session/sessionfile.h"

#include <benchmark/benchmark.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QGuiApplication>
#include <QJsonArray>
#include <QJsonDocument>
#include <QTemporaryDir>
#include <QTextStream>

#include <cmath>

using namespace coil;
using namespace coil::app;

namespace {

constexpr int kGoals = 500;
constexpr double kRadiusMm = 12.0;

Eigen::Vector3d onPath(double u)
{
    const double a = 2.0 * M_PI * u;
    return {kRadiusMm * std::cos(a), kRadiusMm * std::sin(a), 40.0 + 2.0 * std::sin(3.0 * a)};
}

/// A tick of a console tracing at 1 kHz: a goal every 70 ms, lap after lap of a 500-goal
/// path, the tip following it with a little error, the pressures moving, the plate beating,
/// a touch now and then. What the loop holds between device frames holds still as it does in
/// a console's recording: the pressures change with the pump's telemetry (100 Hz), the set
/// points, the estimate and the plate with the tracker's frames (40 Hz).
devices::TickRecord tick(std::int64_t n)
{
    devices::TickRecord r;
    LoopSample &s = r.sample;
    s.time = Timestamp(n * 1'000'000);
    const double u = double(n) / (70.0 * kGoals);
    s.mode = (n / 600'000) % 6 == 5 ? LoopMode::Manual : LoopMode::Auto;
    const Eigen::Vector3d goal = onPath(std::floor(u * kGoals) / kGoals);
    const Eigen::Vector3d truth = onPath(u) + Eigen::Vector3d(0.05 * std::sin(double(n) * 1e-3), 0.0, 0.0);
    const std::int64_t frame = n / 25 * 25, telemetry = n / 10 * 10; // the tracker's and the pump's last
    const double uFrame = double(frame) / (70.0 * kGoals), uTelemetry = double(telemetry) / (70.0 * kGoals);
    s.setpointKPa = Eigen::Vector3d(20.0 + 8.0 * std::sin(2 * M_PI * uFrame), 30.0 + 8.0 * std::cos(2 * M_PI * uFrame), 25.0);
    s.measuredKPa = Eigen::Vector3d(20.0 + 8.0 * std::sin(2 * M_PI * uTelemetry), 30.0 + 8.0 * std::cos(2 * M_PI * uTelemetry), 25.0)
                    * 0.99;
    s.volumeUl = s.measuredKPa * 12.0;
    s.tipValid = true;
    s.tipMm = onPath(std::floor(double(n) / 25.0) * 25.0 / (70.0 * kGoals)); // the tracker at 40 Hz
    s.estimatedTipMm = onPath(uFrame) + Eigen::Vector3d(0.05 * std::sin(double(frame) * 1e-3), 0.0, 0.0);
    s.goalIndex = std::size_t(std::llround(std::floor(u * kGoals))) % kGoals;
    s.goalCount = kGoals;
    s.haveGoal = true;
    s.goalMm = goal;
    s.errorMm = (goal - s.estimatedTipMm).norm();
    if (n % 70 == 69)
        s.reachedGoal = long(s.goalIndex);
    s.plateValid = true;
    s.plateToBase.translation() = Eigen::Vector3d(0.0, 0.0, 44.0 + 4.0 * std::sin(double(frame) * 6.283e-3));
    s.targetsMm = {{12, 0, 44}, {-6, 10.4, 44}, {-6, -10.4, 44}};
    s.projectedTargetsMm = {{12, 0, 38}, {-6, 10.4, 38}, {-6, -10.4, 38}};
    const bool touching = n % 100'000 < 2'000;
    s.inContact = touching;
    s.contactForceEstimateN = touching ? 1.5 + std::sin(double(frame) * 6.283e-3) : 0.0;
    r.truth = devices::GroundTruth{truth, s.contactForceEstimateN};
    // What the devices reported, as the recorder stores it (when it changes): telemetry at
    // 100 Hz, the tracker's two tools at 40 Hz, the handle at 100 Hz.
    devices::PressureTelemetry t;
    t.time = Timestamp(n / 10 * 10'000'000);
    t.sequence = std::uint64_t(n / 10);
    for (int i = 0; i < 3; ++i)
        t.chambers[std::size_t(i)] = {s.measuredKPa[i] + 1e-3 * double(n / 10 % 7), s.setpointKPa[i], s.volumeUl[i]};
    r.readings.telemetry = t;
    devices::ToolPose tip;
    tip.time = Timestamp(n / 25 * 25'000'000);
    tip.frame = std::uint32_t(n / 25);
    tip.status = devices::PoseStatus::Valid;
    tip.positionMm = s.tipMm;
    devices::ToolPose plate = tip;
    plate.positionMm = s.plateToBase.translation();
    r.readings.poses = {{"Tip", tip}, {"Plate", plate}};
    if (n % 10 == 0)
        r.readings.torque = {devices::TorqueSample{Timestamp(n * 1'000'000), 0.1 * double(n % 13), int(n % 13), std::uint32_t(n / 10)}};
    r.readings.states = {{"pressure", {devices::DeviceState::Streaming, ""}}};
    return r;
}

QString pathJson()
{
    QJsonArray a;
    for (int k = 0; k < kGoals; ++k) {
        const Eigen::Vector3d p = onPath(double(k) / kGoals);
        a.append(QJsonArray{p.x(), p.y(), p.z()});
    }
    return QString::fromUtf8(QJsonDocument(a).toJson(QJsonDocument::Compact));
}

QByteArray profileJson()
{
    QFile f(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

/// An hour at 1 kHz, made once (a minute or two) in the system's temp folder.
QString hourSession()
{
    const QString path = QDir::temp().filePath(QStringLiteral("coilpilot-bench-report-hour-4.coilsession"));
    if (QFileInfo::exists(path))
        return path;
    devices::SessionInfo info;
    info.command = "console";
    info.profileSource = "resources/profiles/sim.json";
    info.profileJson = profileJson().toStdString();
    info.trackerRateHz = 40.0;
    auto writer = devices::SessionWriter::create(path, info);
    if (!writer)
        return {};
    std::vector<devices::TickRecord> batch;
    // The path, and the trace started as the console records it: one trace run, lap after lap.
    (void)writer.value()->append({}, {{Timestamp(0), "path", Severity::Info, "path", "500 goals", pathJson().toStdString()},
                                      {Timestamp(0), "command", Severity::Info, "start-trace", "", ""}});
    for (std::int64_t n = 0; n < 3'600'000; ++n) {
        batch.push_back(tick(n));
        if (batch.size() == 10000) {
            (void)writer.value()->append(batch, {});
            batch.clear();
        }
    }
    (void)writer.value()->append(batch, {});
    return path;
}

/// A 500-goal trace of the sample annulus, recorded by `coilpilot trace` itself.
QString traceSession(const QTemporaryDir &dir)
{
    const QString path = dir.filePath(QStringLiteral("trace.coilsession"));
    QString outText, errText;
    QTextStream out(&outText), err(&errText);
    runTraceCommand({QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"),
                     QStringLiteral("--session"), path},
                    out, err);
    return path;
}

void report(benchmark::State &state, const QString &session)
{
    QTemporaryDir out;
    int figures = 0;
    for (auto _ : state) {
        ReportRequest request;
        request.sessions = {session};
        request.softwareVersion = QStringLiteral("bench");
        auto made = makeReport(request);
        if (!made) {
            state.SkipWithError(made.error().c_str());
            return;
        }
        if (Status s = writeReport(out.filePath(QStringLiteral("report")), made.value()); !s) {
            state.SkipWithError(s.error().c_str());
            return;
        }
        figures = made.value().figures;
    }
    auto reader = devices::SessionReader::open(session);
    state.counters["figures"] = figures;
    state.counters["samples"] = reader ? double(seconds(reader.value()->lastTime()) * 1000.0) : 0.0;
}

void BM_Report500GoalTrace(benchmark::State &state)
{
    QTemporaryDir dir;
    report(state, traceSession(dir));
}
BENCHMARK(BM_Report500GoalTrace)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

void BM_ReportHourSession(benchmark::State &state)
{
    report(state, hourSession());
}
BENCHMARK(BM_ReportHourSession)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

/// The console session's runs found (sessionRuns: the walk over its modes and procedure
/// states that the report makes first).
void BM_SessionRunsHourSession(benchmark::State &state)
{
    auto reader = devices::SessionReader::open(hourSession());
    if (!reader) {
        state.SkipWithError(reader.error().c_str());
        return;
    }
    std::size_t runs = 0;
    for (auto _ : state) {
        auto found = sessionRuns(*reader.value());
        if (!found) {
            state.SkipWithError(found.error().c_str());
            return;
        }
        runs = found.value().size();
    }
    state.counters["runs"] = double(runs);
}
BENCHMARK(BM_SessionRunsHourSession)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

} // namespace

int main(int argc, char **argv)
{
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM"))
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
