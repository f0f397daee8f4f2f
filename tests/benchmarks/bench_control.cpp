// SPDX-License-Identifier: BSD-3-Clause
// The control loop (resources/guide/performance.md). Built by the dev and release presets, not run by ctest:
//   build/release/tests/benchmarks/bench_control --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "app/runtime/controlengine.h"
#include "app/runtime/controlloop.h"
#include "app/runtime/sessionrecorder.h"
#include "app/runtime/landmarkfile.h"

#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"

#include <benchmark/benchmark.h>

#include <QCoreApplication>
#include <QTemporaryDir>
#include <QThread>
#include <QTimer>

#include <algorithm>
#include <chrono>

using namespace coil;
using namespace coil::app;
using namespace std::chrono_literals;

namespace {

devices::BenchProfile profile()
{
    return devices::loadBenchProfile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json")).value();
}

std::vector<Eigen::Vector3d> samplePath()
{
    return fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500)
        .value()
        .pathMm;
}

double percentile(std::vector<double> v, double q)
{
    std::sort(v.begin(), v.end());
    return v[std::size_t(q * double(v.size() - 1))];
}

/// The whole 500-point trace of `coilpilot trace`, in virtual time: wall time per run.
void BM_Trace500(benchmark::State &state)
{
    const auto p = profile();
    const auto path = samplePath();
    std::size_t seed = 1;
    double virtualS = 0.0;
    for (auto _ : state) {
        auto engine = ControlEngine::create(devices::DeviceRegistry::instance().create(p, seed++).value(), p,
                                            nullptr, nullptr)
                          .value();
        devices::Timestamp now{};
        (void)engine->connect(now);
        (void)engine->setPath(path);
        while (!engine->sample().tipValid) {
            now += 1ms;
            engine->tick(now);
        }
        (void)engine->startTrace();
        while (!engine->traceFinished() && (engine->mode() == LoopMode::Auto || engine->awaitingTracker())) {
            now += 1ms;
            engine->tick(now);
        }
        virtualS = devices::seconds(now);
        if (engine->goalsReached() != path.size())
            state.SkipWithError("the trace did not reach every goal");
    }
    state.counters["virtualS"] = virtualS;
}
BENCHMARK(BM_Trace500)->Unit(benchmark::kMillisecond);

/// One control tick while tracing (engine, safety checks, planner on tracker frames,
/// and the simulated devices' physics): the distribution over 60 s of virtual time.
void BM_ControlTick(benchmark::State &state)
{
    const auto p = profile();
    auto engine = ControlEngine::create(devices::DeviceRegistry::instance().create(p, 3).value(), p, nullptr,
                                        nullptr)
                      .value();
    devices::Timestamp now{};
    (void)engine->connect(now);
    (void)engine->setPath(samplePath());
    for (int i = 0; i < 300; ++i)
        engine->tick(now += 1ms);
    (void)engine->startTrace();
    std::vector<double> micros;
    micros.reserve(1 << 20);
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        engine->tick(now += 1ms);
        micros.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
        if (engine->traceFinished()) {
            state.PauseTiming();
            (void)engine->startTrace();
            state.ResumeTiming();
        }
    }
    state.counters["p50us"] = percentile(micros, 0.5);
    state.counters["p99us"] = percentile(micros, 0.99);
    state.counters["maxus"] = percentile(micros, 1.0);
}
BENCHMARK(BM_ControlTick)->Iterations(60000);

/// The real-time loop on its own thread at 1 kHz for 5 s, tracing, recorded to `recorder`
/// when given: the work of each tick as the loop measures it (into the counters), and the
/// number of ticks.
std::size_t runRealTimeLoop(benchmark::State &state, SessionRecorder *recorder)
{
    std::vector<double> micros;
    micros.reserve(10000);
    {
        ControlThread control(profile(), 9);
        control.loop()->setSampleSink([&](const LoopSample &s) { micros.push_back(s.tickMicros); });
        control.loop()->setRecorder(recorder);
        control.start();
        QThread::msleep(300);
        const auto path = samplePath();
        QMetaObject::invokeMethod(control.loop(), [&] { control.loop()->setPath(path); }, Qt::BlockingQueuedConnection);
        QMetaObject::invokeMethod(control.loop(), &ControlLoop::startTrace, Qt::BlockingQueuedConnection);
        QThread::msleep(5000);
        const LoopTiming timing = control.loop()->timing();
        QMetaObject::invokeMethod(control.loop(), &ControlLoop::stop, Qt::BlockingQueuedConnection);
        state.counters["rateHz"] = timing.rateHz;
    }
    state.counters["p50us"] = percentile(micros, 0.5);
    state.counters["p99us"] = percentile(micros, 0.99);
    state.counters["maxus"] = percentile(micros, 1.0);
    return micros.size();
}

void BM_RealTimeLoop(benchmark::State &state)
{
    for (auto _ : state)
        runRealTimeLoop(state, nullptr);
}
BENCHMARK(BM_RealTimeLoop)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

/// The same with the session recorded, as the console does: the loop's timing with the
/// recorder thread beside it, and every tick written (none lost).
void BM_RealTimeLoopRecording(benchmark::State &state)
{
    for (auto _ : state) {
        QTemporaryDir dir;
        auto recorder = SessionRecorder::start(dir.filePath(QStringLiteral("bench.coilsession")),
                                               sessionInfo(profile(), QString(), "bench", false, 9, 40.0));
        if (!recorder) {
            state.SkipWithError(recorder.error().c_str());
            return;
        }
        const std::size_t ticks = runRealTimeLoop(state, recorder.value().get());
        if (Status s = recorder.value()->flush(); !s) {
            state.SkipWithError(s.error().c_str());
            return;
        }
        const RecorderStats stats = recorder.value()->stats();
        state.counters["ticks"] = double(ticks);
        state.counters["written"] = double(stats.samplesWritten);
        state.counters["lost"] = double(ticks) - double(stats.samplesWritten);
        state.counters["maxBatchMs"] = stats.maxBatchMs;
        state.counters["maxBacklog"] = double(stats.maxBacklog);
    }
}
BENCHMARK(BM_RealTimeLoopRecording)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv); // the real-time loop's thread needs Qt's event machinery
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
