// SPDX-License-Identifier: BSD-3-Clause
#include "probecommand.h"

#include "report.h"

#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"

#include <QCommandLineParser>
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QJsonArray>
#include <QJsonObject>
#include <QTextStream>
#include <QThread>

#include <map>

namespace coil::app {

namespace {

using namespace devices;

int badInput(QTextStream &err, const QString &message)
{
    err << "coilpilot probe: " << message << Qt::endl;
    return 2;
}

/// One device under probe: what it delivered.
struct Probe {
    std::string role;
    Device *device = nullptr;
    std::string connectError;
    std::uint64_t items = 0;     ///< telemetry frames, tracker frames, torque samples, plate poses
    std::string unit;
    std::map<std::string, std::uint32_t> lastFrame; ///< tracker: per tool
    std::uint64_t lastSequence = 0;
    Timestamp lastStage{};
};

void count(Probe &p, const Bench &bench)
{
    if (p.role == "pressure") {
        const auto t = bench.pressure->telemetry();
        if (t.sequence != p.lastSequence) {
            p.items += t.sequence - p.lastSequence;
            p.lastSequence = t.sequence;
        }
    } else if (p.role == "tracker") {
        // A frame is a new frame number on any tool that is seen.
        bool fresh = false;
        for (const std::string &tool : bench.tracker->tools()) {
            const ToolPose pose = bench.tracker->latest(tool);
            if (pose.status != PoseStatus::Disabled && pose.frame != p.lastFrame[tool]) {
                fresh = true;
                p.lastFrame[tool] = pose.frame;
            }
        }
        p.items += fresh ? 1 : 0;
    } else if (p.role == "torque") {
        p.items += bench.torque->takeSamples().size();
    } else if (p.role == "stage") {
        const StagePose pose = bench.stage->latest();
        if (pose.valid && pose.time != p.lastStage) {
            ++p.items;
            p.lastStage = pose.time;
        }
    }
}

} // namespace

int runProbeCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const QCommandLineOption secondsOption(QStringLiteral("seconds"), QStringLiteral("How long to stream."),
                                           QStringLiteral("S"), QStringLiteral("3"));
    const QCommandLineOption reportOption(QStringLiteral("report"), QStringLiteral("Write the figures as JSON."),
                                          QStringLiteral("R.json"));
    parser.addOptions({secondsOption, reportOption});
    if (!parser.parse(QStringList{QStringLiteral("probe")} + arguments))
        return badInput(err, parser.errorText());
    if (parser.positionalArguments().size() != 1)
        return badInput(err, QStringLiteral("expected one bench PROFILE"));
    bool ok = false;
    const double seconds = parser.value(secondsOption).toDouble(&ok);
    if (!ok || seconds < 0.5 || seconds > 60.0)
        return badInput(err, QStringLiteral("--seconds '%1' is not a number from 0.5 to 60").arg(parser.value(secondsOption)));
    const QString profilePath = parser.positionalArguments().front();
    auto profile = loadBenchProfile(profilePath);
    if (!profile)
        return badInput(err, QString::fromStdString(profile.error()));
    auto created = DeviceRegistry::instance().create(profile.value(), 1);
    if (!created)
        return badInput(err, QString::fromStdString(created.error()));
    Bench bench = std::move(created).value();

    std::vector<Probe> probes;
    for (const auto &[role, device] : std::initializer_list<std::pair<const char *, Device *>>{
             {"pressure", bench.pressure.get()}, {"tracker", bench.tracker.get()},
             {"torque", bench.torque.get()}, {"stage", bench.stage.get()}}) {
        if (!device)
            continue;
        Probe p;
        p.role = role;
        p.device = device;
        p.unit = p.role == "pressure" ? "telemetry frames" : p.role == "tracker" ? "frames"
                 : p.role == "torque" ? "samples" : "poses";
        if (Status s = device->connect(); !s)
            p.connectError = s.error();
        else
            device->start();
        probes.push_back(std::move(p));
    }

    // Stream: every device polled each millisecond, the pump controller's watchdog fed.
    QElapsedTimer clock;
    clock.start();
    std::uint32_t heartbeat = 0;
    Timestamp nextBeat{};
    const Timestamp end = std::chrono::duration_cast<Timestamp>(std::chrono::duration<double>(seconds));
    for (Timestamp now{}; now < end; now = Timestamp(clock.nsecsElapsed())) {
        if (bench.pressure && now >= nextBeat) {
            bench.pressure->sendHeartbeat(++heartbeat);
            nextBeat = now + std::chrono::milliseconds(50);
        }
        QCoreApplication::processEvents(); // sockets connect in the event loop, as on the control thread
        for (Probe &p : probes) {
            p.device->poll(now);
            count(p, bench);
        }
        QThread::usleep(1000);
    }
    const double elapsed = double(clock.nsecsElapsed()) * 1e-9;

    int streaming = 0;
    QJsonArray report;
    for (Probe &p : probes) {
        const LinkHealth health = p.device->linkHealth();
        const double rate = double(p.items) / elapsed;
        const bool good = p.connectError.empty() && p.device->state() == DeviceState::Streaming && p.items > 0;
        streaming += good ? 1 : 0;
        QString line = QStringLiteral("probe: %1 %2: ").arg(QString::fromStdString(p.role), -8).arg(QString::fromStdString(p.device->name()));
        if (!p.connectError.empty()) {
            line += QStringLiteral("not connected: ") + QString::fromStdString(p.connectError);
        } else {
            line += QStringLiteral("%1, %2 %3/s, %4 corrupt, %5 lost, %6 refused")
                        .arg(QString::fromLatin1(toString(p.device->state())))
                        .arg(rate, 0, 'f', 1)
                        .arg(QString::fromStdString(p.unit))
                        .arg(health.corrupt)
                        .arg(health.lost)
                        .arg(health.refused);
            if (p.device->state() == DeviceState::Fault)
                line += QStringLiteral(": ") + QString::fromStdString(p.device->faultReason());
            else if (!health.lastProblem.empty())
                line += QStringLiteral("; last: ") + QString::fromStdString(health.lastProblem);
        }
        out << line << Qt::endl;
        report.append(QJsonObject{
            {QStringLiteral("role"), QString::fromStdString(p.role)},
            {QStringLiteral("name"), QString::fromStdString(p.device->name())},
            {QStringLiteral("state"), QString::fromLatin1(toString(p.device->state()))},
            {QStringLiteral("connectError"), QString::fromStdString(p.connectError)},
            {QStringLiteral("faultReason"), QString::fromStdString(p.device->faultReason())},
            {QStringLiteral("ratePerS"), rate},
            {QStringLiteral("unit"), QString::fromStdString(p.unit)},
            {QStringLiteral("corrupt"), double(health.corrupt)},
            {QStringLiteral("lost"), double(health.lost)},
            {QStringLiteral("refused"), double(health.refused)},
            {QStringLiteral("lastProblem"), QString::fromStdString(health.lastProblem)},
        });
        p.device->stop();
        p.device->disconnect();
    }
    out << QStringLiteral("probe: %1 of %2 devices streaming over %3 s").arg(streaming).arg(probes.size()).arg(elapsed, 0, 'f', 1)
        << Qt::endl;
    if (parser.isSet(reportOption)) {
        const QJsonObject json{{QStringLiteral("profile"), profilePath},
                               {QStringLiteral("seconds"), elapsed},
                               {QStringLiteral("devices"), report}};
        if (Status s = writeJsonReport(parser.value(reportOption), json); !s)
            return badInput(err, QString::fromStdString(s.error()));
    }
    return streaming == int(probes.size()) ? 0 : 1;
}

} // namespace coil::app
