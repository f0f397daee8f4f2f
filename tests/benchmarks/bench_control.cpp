// SPDX-License-Identifier: BSD-3-Clause
// The control loop (resources/guide/performance.md). Built by the dev and release presets, not run by ctest:
//   build/release/tests/benchmarks/bench_control --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// --load N runs N busy threads beside it (a bench PC running Slicer and a browser too);
// COILPILOT_REALTIME=off runs the loop without real-time scheduling:
//   build/release/tests/benchmarks/bench_control --load 4 --benchmark_filter=RealTime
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
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

using namespace coil;
using namespace coil::app;
using namespace std::chrono_literals;

namespace {

int g_load = 0; ///< busy threads beside the loop (--load N)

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
        // Five windows of a second each: the worst of them, and the misses over all.
        double rate = 1e9, lateP50 = 0.0, lateP99 = 0.0, lateMax = 0.0;
        std::uint64_t missed = 0;
        for (int second = 0; second < 5; ++second) {
            QThread::msleep(1000);
            const LoopTiming t = control.loop()->timing();
            rate = std::min(rate, t.rateHz);
            lateP50 = std::max(lateP50, t.deadlines.lateP50Us);
            lateP99 = std::max(lateP99, t.deadlines.lateP99Us);
            lateMax = std::max(lateMax, t.deadlines.lateMaxUs);
            missed = t.deadlines.missedTotal;
            if (second == 4 && !t.realtime.fifo)
                state.SetLabel(t.realtime.describe());
        }
        QMetaObject::invokeMethod(control.loop(), &ControlLoop::stop, Qt::BlockingQueuedConnection);
        state.counters["rateHz"] = rate;
        state.counters["lateP50us"] = lateP50;
        state.counters["lateP99us"] = lateP99;
        state.counters["lateMaxus"] = lateMax;
        state.counters["missed"] = double(missed);
        state.counters["load"] = double(g_load);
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
    // --load N (ours, taken out before the benchmark library reads the rest)
    for (int i = 1; i < argc; ++i) {
        if (std::strcmp(argv[i], "--load") == 0 && i + 1 < argc) {
            g_load = std::max(0, std::atoi(argv[i + 1]));
            for (int j = i; j + 2 <= argc; ++j)
                argv[j] = argv[j + 2];
            argc -= 2;
            break;
        }
    }
    std::atomic<bool> stop{false};
    std::vector<std::thread> load;
    for (int i = 0; i < g_load; ++i)
        load.emplace_back([&stop] {
            volatile std::uint64_t spin = 0;
            while (!stop.load(std::memory_order_relaxed))
                spin = spin + 1;
        });
    QCoreApplication app(argc, argv); // the real-time loop's thread needs Qt's event machinery
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    stop.store(true);
    for (std::thread &t : load)
        t.join();
    return 0;
}
