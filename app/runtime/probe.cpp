// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/probe.h"

#include "app/runtime/controlengine.h"
#include "devices/deviceregistry.h"

#include "core/format.h"

#include <QCoreApplication>

#include <algorithm>
#include <cmath>
#include <map>

#include <pthread.h>
#include <sched.h>

namespace coil::app {

namespace {

using namespace devices;

/// One device under probe, and how to count what it delivers.
struct Counting {
    DeviceProbe result;
    Device *device = nullptr;
    std::uint64_t items = 0;
    Timestamp lastItem{}; ///< when `items` last grew
    std::map<std::string, std::uint32_t> lastFrame; ///< tracker: per tool
    std::uint64_t lastSequence = 0;
    Timestamp lastStage{};
    std::map<std::string, PoseStatus> lastStatus; ///< tracker: each tool's status when last polled
};

void count(Counting &c, const Bench &bench)
{
    const std::string &role = c.result.role;
    if (role == "pressure") {
        const auto t = bench.pressure->telemetry();
        if (t.sequence != c.lastSequence) {
            c.items += t.sequence - c.lastSequence;
            c.lastSequence = t.sequence;
        }
    } else if (role == "tracker") {
        // A frame is a new frame number on any tool that is seen: frames in which every tool
        // is missing or out of the volume track nothing.
        bool fresh = false;
        for (const std::string &tool : bench.tracker->tools()) {
            const ToolPose pose = bench.tracker->latest(tool);
            if (pose.valid() && pose.frame != c.lastFrame[tool]) {
                fresh = true;
                c.lastFrame[tool] = pose.frame;
            }
        }
        c.items += fresh ? 1 : 0;
        // What each tool was last: the reason a tracker that streams gives 0 frames/s.
        for (const std::string &tool : bench.tracker->tools())
            c.lastStatus[tool] = bench.tracker->latest(tool).status;
    } else if (role == "torque") {
        c.items += bench.torque->takeSamples().size();
    } else if (role == "stage") {
        const StagePose pose = bench.stage->latest();
        if (pose.valid && pose.time != c.lastStage) {
            ++c.items;
            c.lastStage = pose.time;
        }
    }
}

} // namespace

std::vector<DeviceProbe> probeBench(Bench &bench, double seconds, double heartbeatPeriodMs, ProbeLoop *loop)
{
    std::vector<Counting> counting;
    for (const auto &[role, device] : std::initializer_list<std::pair<const char *, Device *>>{
             {"pressure", bench.pressure.get()}, {"tracker", bench.tracker.get()},
             {"torque", bench.torque.get()}, {"stage", bench.stage.get()}}) {
        if (!device)
            continue;
        Counting c;
        c.device = device;
        c.result.role = role;
        c.result.name = device->name();
        c.result.unit = c.result.role == "pressure" ? "telemetry frames"
                        : c.result.role == "tracker" ? "frames"
                        : c.result.role == "torque"  ? "samples"
                                                     : "poses";
        if (Status s = device->connect(); !s)
            c.result.connectError = s.error();
        else
            device->start();
        counting.push_back(std::move(c));
    }

    // The calling thread keeps the loop's time: its scheduling is given back at the end.
    int policy = SCHED_OTHER;
    sched_param param{};
    pthread_getschedparam(pthread_self(), &policy, &param);
    if (loop)
        loop->realtime = requestRealtime();
    constexpr std::int64_t kPeriodNs = 1'000'000;
    DeadlineMonitor monitor(kPeriodNs, seconds + 1.0); // one window: the whole probe
    std::int64_t worstGapNs = 0;
    const std::int64_t base = monotonicNs();
    std::int64_t deadline = kPeriodNs;
    std::int64_t previous = 0;
    std::uint32_t heartbeat = 0;
    Timestamp nextBeat{};
    const Timestamp end = std::chrono::duration_cast<Timestamp>(std::chrono::duration<double>(seconds));
    for (Timestamp now{}; now < end;) {
        if (bench.pressure && now >= nextBeat) {
            bench.pressure->sendHeartbeat(++heartbeat);
            nextBeat = now + std::chrono::milliseconds(50);
        }
        QCoreApplication::processEvents(); // sockets connect in the event loop, as on the control thread
        for (Counting &c : counting) {
            c.device->poll(now);
            const std::uint64_t before = c.items;
            count(c, bench);
            if (c.items != before)
                c.lastItem = now;
        }
        sleepUntilNs(base + deadline);
        const std::int64_t started = monotonicNs() - base;
        const std::int64_t missed = (started - deadline) / kPeriodNs;
        monitor.record(deadline, started, std::uint64_t(missed));
        worstGapNs = std::max(worstGapNs, started - previous);
        previous = started;
        deadline += (missed + 1) * kPeriodNs;
        now = Timestamp(started);
    }
    const Timestamp finished(monotonicNs() - base);
    if (loop) {
        monitor.finish(finished.count());
        loop->deadlines = monitor.figures();
        loop->worstGapMs = double(worstGapNs) * 1e-6;
        const double perS = double(loop->deadlines.missed) / std::max(loop->deadlines.windowS, 1e-9);
        if (loop->worstGapMs > heartbeatPeriodMs)
            loop->tooLate = format("{} ms between two ticks (the loop stops motion beyond the heartbeat's period, "
                                   "{} ms)",
                                   std::round(loop->worstGapMs * 10.0) / 10.0, heartbeatPeriodMs);
        else if (perS > double(ControlEngine::kMaxMissedTicksPerS))
            loop->tooLate = format("{} ticks missed a second (the loop stops motion beyond {})", std::round(perS),
                                   ControlEngine::kMaxMissedTicksPerS);
        pthread_setschedparam(pthread_self(), policy, &param);
    }
    const double elapsed = double(finished.count()) * 1e-9;
    // The last part of the probe, in which a device that streams must still deliver.
    const Timestamp tail = std::min(finished, std::max<Timestamp>(std::chrono::milliseconds(500), finished / 4));

    std::vector<DeviceProbe> out;
    for (Counting &c : counting) {
        c.result.state = c.device->state();
        c.result.faultReason = c.device->faultReason();
        c.result.health = c.device->linkHealth();
        c.result.ratePerS = double(c.items) / elapsed;
        if (c.result.connectError.empty() && c.items > 0) {
            if (c.result.health.disconnects > 0)
                c.result.stopped = format("its link went down {} time(s)", c.result.health.disconnects);
            if (finished - c.lastItem > tail)
                c.result.stopped += format("{}nothing for the last {} s", c.result.stopped.empty() ? "" : ", ",
                                           std::round(coil::seconds(finished - c.lastItem) * 10) / 10);
        }
        if (c.result.connectError.empty() && c.items == 0) {
            // Nothing delivered: say what was there instead.
            std::string unseen;
            for (const auto &[tool, status] : c.lastStatus)
                if (status != PoseStatus::Valid)
                    unseen += (unseen.empty() ? "" : ", ") + tool + " " + toString(status);
            c.result.silence = c.result.health.corrupt > 0
                                   ? format("every one of the {} messages it sent was damaged", c.result.health.corrupt)
                               : !unseen.empty() ? "no tool seen in any frame (" + unseen + ")"
                               : format("nothing received in {} s", std::round(elapsed * 10) / 10);
        }
        c.device->stop();
        c.device->disconnect();
        out.push_back(std::move(c.result));
    }
    return out;
}

QString describe(const ProbeLoop &loop)
{
    const DeadlineFigures &d = loop.deadlines;
    std::string text = format("loop {} Hz, ticks late by p50 {} / p99 {} / max {} ms, {} missed ({} a minute); {}",
                              std::round(d.rateHz), std::round(d.lateP50Us / 10.0) / 100.0,
                              std::round(d.lateP99Us / 10.0) / 100.0, std::round(d.lateMaxUs / 10.0) / 100.0, d.missed,
                              std::round(double(d.missed) * 60.0 / std::max(d.windowS, 1e-9)), loop.realtime.describe());
    if (!loop.tooLate.empty())
        text += "; too late for the bench: " + loop.tooLate;
    return QString::fromStdString(text);
}

QString describe(const DeviceProbe &p)
{
    QString line = QStringLiteral("%1 %2: ").arg(QString::fromStdString(p.role), -8).arg(QString::fromStdString(p.name));
    if (!p.connectError.empty())
        return line + QStringLiteral("not connected: ") + QString::fromStdString(p.connectError);
    line += QStringLiteral("%1, %2 %3/s, %4 corrupt, %5 lost, %6 refused")
                .arg(QString::fromLatin1(toString(p.state)))
                .arg(p.ratePerS, 0, 'f', 1)
                .arg(QString::fromStdString(p.unit))
                .arg(p.health.corrupt)
                .arg(p.health.lost)
                .arg(p.health.refused);
    if (p.health.unseen > 0)
        line += QStringLiteral(", %1 poses marked not seen by the sender").arg(p.health.unseen);
    if (!p.silence.empty())
        line += QStringLiteral("; ") + QString::fromStdString(p.silence);
    if (!p.stopped.empty())
        line += QStringLiteral("; stopped streaming: ") + QString::fromStdString(p.stopped);
    if (p.state == DeviceState::Fault)
        line += QStringLiteral(": ") + QString::fromStdString(p.faultReason);
    else if (!p.health.lastProblem.empty())
        line += QStringLiteral("; last: ") + QString::fromStdString(p.health.lastProblem);
    return line;
}

} // namespace coil::app
