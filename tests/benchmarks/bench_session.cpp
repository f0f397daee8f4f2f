// SPDX-License-Identifier: BSD-3-Clause
// Session files: how fast the recorder takes samples, how fast an hour-long session opens
// and how fast it scrubs (a sample looked up at a random time, as the timeline does).
#include "app/runtime/sessionrecorder.h"

#include "devices/session/sessionfile.h"

#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFileInfo>
#include <QTemporaryDir>

#include <random>

using namespace coil;
using namespace coil::app;

namespace {

/// A tick as the console records it at 1 kHz: telemetry new every 10 ticks (100 Hz), the
/// tracker's two tools every 25 (40 Hz), the pressures and the estimate moving every tick:
/// a new state in every tick, the worst case for schema 2 (a console's changes in 10–20 %).
devices::TickRecord tick(std::int64_t n)
{
    devices::TickRecord r;
    LoopSample &s = r.sample;
    s.time = Timestamp(n * 1'000'000);
    s.mode = LoopMode::Auto;
    s.setpointKPa = Eigen::Vector3d(20.0, 30.0, 40.0) + Eigen::Vector3d::Constant(1e-3 * double(n % 1000));
    s.measuredKPa = s.setpointKPa * 0.99;
    s.volumeUl = s.setpointKPa * 12.0;
    s.tipValid = true;
    s.tipMm = {1.0, 2.0, 40.0 + 1e-4 * double(n % 977)};
    s.estimatedTipMm = s.tipMm;
    s.goalIndex = std::size_t(n / 70 % 500);
    s.goalCount = 500;
    s.haveGoal = true;
    s.plateValid = true;
    s.plateToBase.translation() = Eigen::Vector3d(0.0, 0.0, 44.0 + 4.0 * std::sin(double(n) * 6.283e-3));
    s.targetsMm = {{12, 0, 44}, {-6, 10.4, 44}, {-6, -10.4, 44}};
    s.projectedTargetsMm = {{12, 0, 38}, {-6, 10.4, 38}, {-6, -10.4, 38}};
    devices::PressureTelemetry t;
    t.time = Timestamp(n / 10 * 10'000'000);
    t.sequence = std::uint64_t(n / 10);
    r.readings.telemetry = t;
    devices::ToolPose tip;
    tip.time = Timestamp(n / 25 * 25'000'000);
    tip.frame = std::uint32_t(n / 25);
    tip.status = devices::PoseStatus::Valid;
    r.readings.poses = {{"Tip", tip}, {"Plate", tip}};
    r.readings.states = {{"pressure", {devices::DeviceState::Streaming, ""}}};
    r.truth = devices::GroundTruth{s.tipMm, 0.0};
    return r;
}

/// Samples queued from one thread as fast as it can and written by the recorder thread:
/// the figure is samples per second end to end (queued, written, committed).
void BM_RecordSamples(benchmark::State &state)
{
    const std::int64_t count = state.range(0);
    std::vector<devices::TickRecord> ticks;
    for (std::int64_t n = 0; n < count; ++n)
        ticks.push_back(tick(n));
    for (auto _ : state) {
        QTemporaryDir dir;
        auto recorder = SessionRecorder::start(dir.filePath(QStringLiteral("b.coilsession")), {});
        for (const auto &t : ticks)
            recorder.value()->record(t);
        if (Status s = recorder.value()->flush(); !s)
            state.SkipWithError(s.error().c_str());
        state.counters["written"] = double(recorder.value()->stats().samplesWritten);
        state.counters["maxBatchMs"] = recorder.value()->stats().maxBatchMs;
        state.counters["bytesPerSample"] =
            double(QFileInfo(dir.filePath(QStringLiteral("b.coilsession"))).size()
                   + QFileInfo(dir.filePath(QStringLiteral("b.coilsession-wal"))).size())
            / double(count);
    }
    state.counters["samplesPerS"] = benchmark::Counter(double(count) * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RecordSamples)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

/// An hour at 1 kHz, made once (it takes a minute and 2 GB) in the system's temp folder.
QString hourSession()
{
    const QString path = QDir::temp().filePath(QStringLiteral("coilpilot-bench-hour-2.coilsession"));
    if (QFileInfo::exists(path))
        return path;
    auto writer = devices::SessionWriter::create(path, {});
    std::vector<devices::TickRecord> batch;
    for (std::int64_t n = 0; n < 3'600'000; ++n) {
        batch.push_back(tick(n));
        if (batch.size() == 10000) {
            (void)writer.value()->append(batch, {{batch.front().sample.time, "message", Severity::Info, "bench", "ten seconds", {}}});
            batch.clear();
        }
    }
    (void)writer.value()->append(batch, {});
    return path;
}

void BM_OpenHourSession(benchmark::State &state)
{
    const QString path = hourSession();
    for (auto _ : state) {
        auto reader = devices::SessionReader::open(path);
        if (!reader)
            state.SkipWithError(reader.error().c_str());
        benchmark::DoNotOptimize(reader.value()->lastTime());
        state.counters["events"] = double(reader.value()->events().size());
        state.counters["hours"] = seconds(reader.value()->lastTime()) / 3600.0;
    }
    state.counters["fileMB"] = double(QFileInfo(path).size()) / 1e6;
}
BENCHMARK(BM_OpenHourSession)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_ScrubHourSession(benchmark::State &state)
{
    auto reader = devices::SessionReader::open(hourSession());
    std::mt19937_64 random(1);
    std::uniform_int_distribution<std::int64_t> at(0, 3'600'000'000'000LL);
    for (auto _ : state) {
        auto tick = reader.value()->sampleAt(Timestamp(at(random)));
        benchmark::DoNotOptimize(tick.value().sample.tipMm);
    }
}
BENCHMARK(BM_ScrubHourSession)->Unit(benchmark::kMicrosecond);

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
