// SPDX-License-Identifier: BSD-3-Clause
#include "replaycommand.h"

#include "commandline.h"

#include "app/reports/outputdevice.h"
#include "app/reports/report.h"
#include "app/runtime/sessionjson.h"
#include "app/reports/sessionreport.h"

#include "devices/benchprofile.h"
#include "devices/session/sessionfile.h"

#include <QCommandLineParser>
#include <QJsonArray>
#include <QTextStream>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

namespace coil::app {

namespace {

constexpr const char *kCommand = "replay";

QString csvField(const QString &v)
{
    if (!v.contains(QLatin1Char(',')) && !v.contains(QLatin1Char('"')) && !v.contains(QLatin1Char('\n')))
        return v;
    QString quoted = v;
    quoted.replace(QLatin1String("\""), QLatin1String("\"\""));
    return QLatin1Char('"') + quoted + QLatin1Char('"');
}

const char *plusStatus(devices::PoseStatus status)
{
    switch (status) {
    case devices::PoseStatus::Valid: return "OK";
    case devices::PoseStatus::Missing: return "MISSING";
    case devices::PoseStatus::OutOfVolume: return "OUT_OF_VOLUME";
    case devices::PoseStatus::Disabled: return "INVALID";
    }
    return "INVALID";
}

QString matrixText(const Eigen::Matrix4d &m)
{
    QString s;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            s += (s.isEmpty() ? QString() : QStringLiteral(" ")) + QString::number(m(i, j), 'g', 12);
    return s;
}

} // namespace

Result<SessionCsvOutputs> addSessionCsv(files::OutputBatch &batch, const QString &dir)
{
    auto folder = batch.addFolder(localPath(dir));
    if (!folder)
        return Error{folder.error()};
    SessionCsvOutputs csv;
    for (const std::string &table : devices::SessionReader::tableNames()) {
        auto file = batch.addFileIn(folder.value(), table + ".csv");
        if (!file)
            return Error{file.error()};
        csv.files.push_back(file.value());
    }
    return csv;
}

Status writeSessionCsv(devices::SessionReader &session, files::OutputBatch &batch, const SessionCsvOutputs &csv)
{
    const auto &tables = devices::SessionReader::tableNames();
    for (std::size_t t = 0; t < tables.size() && t < csv.files.size(); ++t) {
        OutputDevice file(batch, csv.files[t]);
        QTextStream out(&file);
        auto line = [&](const std::vector<QString> &fields) {
            for (std::size_t i = 0; i < fields.size(); ++i)
                out << (i ? "," : "") << csvField(fields[i]);
            out << '\n';
        };
        if (Status s = session.forEachRow(tables[t], line, line); !s)
            return s;
        out.flush();
        if (!file.error().empty())
            return Error{file.error()};
        if (out.status() != QTextStream::Ok)
            return Error{batch.path(csv.files[t]) + ": cannot write"};
    }
    return {};
}

Result<files::OutputBatch::Id> addSessionSequence(files::OutputBatch &batch, const QString &path)
{
    const bool nrrd = path.endsWith(QLatin1String(".nrrd"), Qt::CaseInsensitive);
    const bool mha = path.endsWith(QLatin1String(".mha"), Qt::CaseInsensitive);
    if (!nrrd && !mha)
        return Error{path.toStdString() + ": a sequence file is .seq.nrrd, .igs.nrrd or .seq.mha"};
    return addOutput(batch, path);
}

Status writeSessionSequence(devices::SessionReader &session, files::OutputBatch &batch, files::OutputBatch::Id sequence)
{
    const std::string &name = batch.path(sequence);
    const bool nrrd = QString::fromStdString(name).endsWith(QLatin1String(".nrrd"), Qt::CaseInsensitive);
    auto profile = devices::parseBenchProfile(QByteArray::fromStdString(session.info().profileJson),
                                              session.path().toStdString() + ": meta.profile");
    if (!profile)
        return Error{profile.error()};
    const Eigen::Matrix4d trackerToBase = profile.value().trackerToBase.matrix();

    // One frame per tracker update: every tool's newest pose at the tick it arrived.
    struct Frame {
        Timestamp time{};
        std::map<std::string, devices::ToolPose> poses;
    };
    std::vector<Frame> frames;
    std::map<std::string, devices::ToolPose> current;
    Status read = session.forEachPose([&](Timestamp t, const std::string &tool, const devices::ToolPose &pose) {
        current[tool] = pose;
        if (frames.empty() || frames.back().time != t)
            frames.push_back({t, {}});
        frames.back().poses = current;
    });
    if (!read)
        return read;
    if (frames.empty())
        return Error{session.path().toStdString() + ": the session has no tracker frames to export"};

    OutputDevice file(batch, sequence);
    QTextStream out(&file);
    const QString n = QString::number(frames.size());
    if (nrrd) {
        // SlicerIGSIO's NRRD sequence layout: no pixels (sizes 0 0 N), frame fields ":=".
        out << "NRRD0004\n"
            << "# Complete NRRD file format specification at:\n"
            << "# http://teem.sourceforge.net/nrrd/format.html\n"
            << "dimension: 3\nencoding: raw\nendian: little\nkinds: domain domain list\n"
            << "sizes: 0 0 " << n << "\nspace dimension: 2\nspace directions: (1,0) (0,1) none\n"
            << "space origin: (0,0)\ntype: uint8\n";
    } else {
        out << "ObjectType = Image\nNDims = 3\nAnatomicalOrientation = RAI\nBinaryData = True\n"
            << "BinaryDataByteOrderMSB = False\nCenterOfRotation = 0 0 0\nCompressedData = False\n"
            << "DimSize = 0 0 " << n << "\nElementNumberOfChannels = 1\nElementSpacing = 1 1 1\n"
            << "ElementType = MET_UCHAR\nOffset = 0 0 0\nTransformMatrix = 1 0 0 0 1 0 0 0 1\n";
    }
    const QString separator = nrrd ? QStringLiteral(":=") : QStringLiteral(" = ");
    const Timestamp t0 = frames.front().time;
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const QString prefix = QStringLiteral("Seq_Frame%1_").arg(i, 4, 10, QLatin1Char('0'));
        auto field = [&](const QString &key, const QString &value) { out << prefix << key << separator << value << '\n'; };
        field(QStringLiteral("FrameNumber"), QString::number(i));
        auto sample = session.sampleAt(frames[i].time);
        if (!sample)
            return Error{sample.error()};
        Eigen::Matrix4d goal = Eigen::Matrix4d::Identity();
        goal.block<3, 1>(0, 3) = sample.value().sample.goalMm;
        field(QStringLiteral("GoalToBaseTransform"), matrixText(goal));
        field(QStringLiteral("GoalToBaseTransformStatus"),
              sample.value().sample.haveGoal ? QStringLiteral("OK") : QStringLiteral("INVALID"));
        for (const auto &[tool, pose] : frames[i].poses) {
            Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
            // Not valid: identity, as PLUS writes it, since Slicer loads every matrix.
            if (pose.valid()) {
                m.block<3, 3>(0, 0) = pose.orientation.normalized().toRotationMatrix();
                m.block<3, 1>(0, 3) = pose.positionMm;
            }
            const QString key = QString::fromStdString(tool) + QStringLiteral("ToTrackerTransform");
            field(key, matrixText(m));
            field(key + QStringLiteral("Status"), QString::fromLatin1(plusStatus(pose.status)));
        }
        field(QStringLiteral("Timestamp"), QString::number(seconds(frames[i].time - t0), 'f', 4));
        field(QStringLiteral("TrackerToBaseTransform"), matrixText(trackerToBase));
        field(QStringLiteral("TrackerToBaseTransformStatus"), QStringLiteral("OK"));
    }
    if (nrrd)
        out << '\n';
    else
        out << "ElementDataFile = LOCAL\n";
    out.flush();
    if (!file.error().empty())
        return Error{file.error()};
    if (out.status() != QTextStream::Ok)
        return Error{name + ": cannot write"};
    return {};
}

CommandSpec replaySpec()
{
    return {QStringLiteral("replay"), QStringLiteral("SESSION"),
            QStringLiteral("Reads a recorded session and reports it: its runs and figures, CSV streams, a sequence for 3D Slicer."),
            QList<QCommandLineOption>{option::report(),
                 QCommandLineOption(QStringLiteral("csv"), QStringLiteral("A CSV file per stream, in this folder."), QStringLiteral("DIR")),
                 QCommandLineOption(QStringLiteral("sequence"), QStringLiteral("A sequence file for 3D Slicer (.seq.nrrd, .igs.nrrd, .seq.mha)."), QStringLiteral("OUT"))}};
}

int runReplayCommand(const QStringList &arguments, QTextStream &out, QTextStream &err)
{
    QCommandLineParser parser;
    const CommandSpec spec = replaySpec();
    const QCommandLineOption &reportOption = spec.option(QStringLiteral("report"));
    const QCommandLineOption &csvOption = spec.option(QStringLiteral("csv"));
    const QCommandLineOption &sequenceOption = spec.option(QStringLiteral("sequence"));
    parser.addOptions(spec.options);
    if (!parser.parse(QStringList{QStringLiteral("replay")} + arguments))
        return badInput(err, kCommand, parseErrorText(parser, arguments));
    if (parser.positionalArguments().size() != 1)
        return badInput(err, kCommand, QStringLiteral("expected one SESSION file"));

    // Every output is checked before the session is read, and all are written together at
    // the end: a failure (a full disk, a folder given as the sequence) leaves none of them.
    files::OutputBatch outputs;
    std::optional<files::OutputBatch::Id> reportOutput, sequenceOutput;
    std::optional<SessionCsvOutputs> csvOutputs;
    if (parser.isSet(reportOption)) {
        auto added = addOutput(outputs, parser.value(reportOption));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        reportOutput = added.value();
    }
    if (parser.isSet(csvOption)) {
        auto added = addSessionCsv(outputs, parser.value(csvOption));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        csvOutputs = std::move(added).value();
    }
    if (parser.isSet(sequenceOption)) {
        auto added = addSessionSequence(outputs, parser.value(sequenceOption));
        if (!added)
            return badInput(err, kCommand, QString::fromStdString(added.error()));
        sequenceOutput = added.value();
    }
    if (Status s = addInputs(outputs, {parser.positionalArguments().front()}); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    auto opened = devices::SessionReader::open(parser.positionalArguments().front());
    if (!opened)
        return badInput(err, kCommand, QString::fromStdString(opened.error()));
    devices::SessionReader &session = *opened.value();
    if (Status s = session.check(); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));
    auto report = sessionReport(session);
    if (!report)
        return badInput(err, kCommand, QString::fromStdString(report.error()));
    if (reportOutput)
        if (Status s = appendReport(outputs, *reportOutput, report.value()); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    if (csvOutputs)
        if (Status s = writeSessionCsv(session, outputs, *csvOutputs); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    if (sequenceOutput) {
        if (parser.value(sequenceOption).endsWith(QLatin1String(".seq.nrrd"), Qt::CaseInsensitive))
            err << "coilpilot replay: note: 3D Slicer opens .seq.nrrd as a volume sequence; for these transforms "
                   "use .igs.nrrd (SlicerIGSIO) or .seq.mha (same content)"
                << Qt::endl;
        if (Status s = writeSessionSequence(session, outputs, *sequenceOutput); !s)
            return badInput(err, kCommand, QString::fromStdString(s.error()));
    }
    if (Status s = outputs.commit(); !s)
        return badInput(err, kCommand, QString::fromStdString(s.error()));

    const QJsonObject &r = report.value();
    QString summary = QStringLiteral("replay: %1 session, %2 samples over %3 s")
                          .arg(r.value(QLatin1String("command")).toString())
                          .arg(r.value(QLatin1String("samples")).toInteger())
                          .arg(r.value(QLatin1String("durationS")).toDouble(), 0, 'f', 1);
    if (r.value(QLatin1String("trace")).isObject()) {
        const QJsonObject t = r.value(QLatin1String("trace")).toObject();
        summary += QStringLiteral("; trace %1 of %2 goals reached, median error %3 mm")
                       .arg(t.value(QLatin1String("goalsReached")).toInteger())
                       .arg(t.value(QLatin1String("goals")).toInteger())
                       .arg(t.value(QLatin1String("medianErrorMm")).toDouble(), 0, 'f', 3);
    }
    if (r.value(QLatin1String("implant")).isObject()) {
        const QJsonObject i = r.value(QLatin1String("implant")).toObject();
        summary += QStringLiteral("; %1 anchors, mean error %2 mm, max force %3 N")
                       .arg(i.value(QLatin1String("anchorsImplanted")).toInteger())
                       .arg(i.value(QLatin1String("meanErrorMm")).toDouble(), 0, 'f', 2)
                       .arg(i.value(QLatin1String("maxContactForceN")).toDouble(), 0, 'f', 2);
    }
    summary += QStringLiteral("; %1 safety events").arg(r.value(QLatin1String("safetyEvents")).toArray().size());
    out << summary << Qt::endl;
    if (session.info().closed == false)
        err << "coilpilot replay: note: the recording was cut short (its recorder never closed it: a crash, a kill "
               "or a power cut); it ends at "
            << QString::number(devices::seconds(session.lastTime()), 'f', 1) << " s" << Qt::endl;
    return 0;
}

} // namespace coil::app
