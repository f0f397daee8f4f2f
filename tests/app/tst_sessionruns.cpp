// SPDX-License-Identifier: BSD-3-Clause
// A console session is a sequence of runs (issue 30): a session driven as an operator
// drives the console — a trace stopped by an E-stop, a start refused in E-stop, a second
// trace at a stand-off, a go-to-target left by the keyboard, a tracker calibration, a photo
// measured, a last trace cut short by the end of the recording — is divided into its runs,
// each with its own figures, exactly those the loop gave live over that run; and the
// report gives each its own section and the whole session its timeline.

#include "app/calibration/calibrationrun.h"
#include "app/reports/experimentreport.h"
#include "app/reports/sessionreport.h"
#include "app/reports/sessionruns.h"
#include "app/reports/tracefigures.h"
#include "app/runtime/controlengine.h"
#include "app/runtime/landmarkfile.h"
#include "app/runtime/sessionjson.h"
#include "app/runtime/sessionrecorder.h"
#include "devices/benchprofile.h"
#include "devices/deviceregistry.h"
#include "devices/session/sessionfile.h"
#include "devices/sim/simbench.h"

#include <QFile>
#include <QGuiApplication>
#include <QJsonArray>
#include <QJsonDocument>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QXmlStreamReader>

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <future>
#include <set>
#include <tuple>

using namespace coil;
using namespace coil::app;
using namespace std::chrono_literals;
using devices::Timestamp;

namespace {

const QString kAnnulus = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");
const QString kProfile = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json");

/// What the script knows of each run as it drove it: the figures of the trace over the
/// ticks it ran, as the loop published them.
struct LiveRun {
    std::string kind;
    TraceFigures figures;
};

/// Records a console-like session on the simulated bench, driving the engine as the
/// console's loop does (1 ms ticks of virtual time). Returns the live figures per trace.
std::vector<LiveRun> recordConsoleSession(const QString &file, std::vector<Eigen::Vector3d> *pathOut, bool quitAtEnd = false)
{
    auto profile = devices::loadBenchProfile(kProfile);
    EXPECT_TRUE(profile);
    auto fitted = fitLandmarkFile(kAnnulus, 60);
    EXPECT_TRUE(fitted);
    *pathOut = fitted.value().pathMm;
    auto bench = devices::DeviceRegistry::instance().create(profile.value(), 4);
    EXPECT_TRUE(bench);
    devices::SimBench *sim = bench.value().sim.get();
    auto recorder = SessionRecorder::start(
        file, sessionInfo(profile.value(), kProfile, "console", true, 4, bench.value().tracker->nominalRateHz()));
    EXPECT_TRUE(recorder) << (recorder ? "" : recorder.error());

    std::vector<LiveRun> live;
    LiveRun *open = nullptr;
    auto engine = ControlEngine::create(std::move(bench).value(), profile.value(), {}, [&](const LoopSample &s) {
        if (open)
            open->figures.add(s, devices::GroundTruth{sim->trueToolTipBaseMm(), sim->contactForceN()});
    });
    EXPECT_TRUE(engine) << (engine ? "" : engine.error());
    ControlEngine &loop = *engine.value();
    loop.setRecorder(recorder.value().get());
    Timestamp now{};
    auto tickFor = [&](Timestamp span, const std::function<bool()> &until = {}) {
        const Timestamp end = now + span;
        while (now < end && !(until && until())) {
            now += 1ms;
            loop.tick(now);
        }
    };
    EXPECT_TRUE(loop.connect(now));
    EXPECT_TRUE(loop.setPath(fitted.value().pathMm, fitted.value().landmarksMm));
    tickFor(5s, [&] { return loop.sample().tipValid && loop.tissue().valid; });

    // Run 1: a trace, E-stopped after 15 goals.
    live.push_back({"trace", {}});
    open = &live.back();
    EXPECT_TRUE(loop.startTrace());
    tickFor(60s, [&] { return open->figures.reached() >= 15; });
    loop.requestEmergencyStop();
    tickFor(300ms);
    open = nullptr;
    // Refused in E-stop: no run.
    EXPECT_FALSE(loop.startTrace());
    tickFor(300ms);
    EXPECT_TRUE(loop.resetEmergencyStop());
    tickFor(500ms);

    // Run 2: the whole path, at a stand-off of 1 mm.
    EXPECT_TRUE(loop.setStandOffMm(1.0));
    live.push_back({"trace", {}});
    open = &live.back();
    EXPECT_TRUE(loop.startTrace());
    tickFor(2s);
    EXPECT_FALSE(loop.startTrace()); // F5 again while it traces: refused, the same run goes on
    tickFor(120s, [&] { return loop.traceFinished(); });
    EXPECT_TRUE(loop.traceFinished());
    tickFor(200ms);
    open = nullptr;

    // Run 3: to target 2, then the keyboard.
    EXPECT_TRUE(loop.goToTarget(1));
    tickFor(4s);
    if (loop.mode() != LoopMode::Manual) { // at the target, the loop hands over to the keyboard itself
        EXPECT_TRUE(loop.enterManual());
    }
    tickFor(500ms);
    loop.leaveManual();
    tickFor(500ms);

    // Run 4: a tracker calibration, noted as the console's loop notes it.
    {
        const CalibrationSetup setup = trackerCalibrationSetup(profile.value(), 6);
        CalibrationRun run(setup.plan, profile.value(), setup.timing, setup.enough, setup.kind);
        loop.note({{}, "run", Severity::Info, "start", "tracker calibration: 6 poses", {}});
        while (!run.finished() && now < 600s) {
            now += 1ms;
            loop.tick(now);
            run.tick(loop, now);
        }
        EXPECT_TRUE(run.done()) << run.failure();
        loop.note({{}, "run", Severity::Info, "end", "tracker calibration done", {}});
        EXPECT_TRUE(loop.ventChambers());
        tickFor(2s);
    }

    // Run 5: a photo measured.
    loop.note({{}, "measurement", Severity::Info, "photo", "/nowhere/plate.jpg",
               R"({"errors": [], "meanErrorMm": 0.4, "maxErrorMm": 0.6})"});
    tickFor(100ms);

    // Run 6: a trace the recording ends in the middle of.
    EXPECT_TRUE(loop.setStandOffMm(0.0));
    live.push_back({"trace", {}});
    open = &live.back();
    EXPECT_TRUE(loop.startTrace());
    tickFor(60s, [&] { return open->figures.reached() >= 10; });
    open = nullptr;
    EXPECT_TRUE(recorder.value()->flush());
    if (quitAtEnd) {
        // Quit with the bench live, as the console records it: the run ends there.
        loop.note({{}, "quit", Severity::Info, "quit", "quit with the bench live, in AUTO: stopping and venting", {}});
        tickFor(500ms);
        EXPECT_TRUE(recorder.value()->flush());
    }
    return live;
}

std::vector<std::string> kindsOf(const std::vector<SessionRun> &runs)
{
    std::vector<std::string> kinds;
    for (const SessionRun &r : runs)
        kinds.push_back(toString(r.kind));
    return kinds;
}

} // namespace

TEST(SessionRuns, AConsoleSessionIsItsRunsEachWithItsOwnFiguresExactly)
{
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("console.coilsession"));
    std::vector<Eigen::Vector3d> path;
    const std::vector<LiveRun> live = recordConsoleSession(file, &path);
    ASSERT_EQ(live.size(), 3u);

    auto session = devices::SessionReader::open(file);
    ASSERT_TRUE(session) << session.error();
    auto runs = sessionRuns(*session.value());
    ASSERT_TRUE(runs) << runs.error();
    const std::vector<std::string> kinds = kindsOf(runs.value());
    EXPECT_EQ(kinds, (std::vector<std::string>{"trace", "trace", "go-to-target", "calibration", "measurement", "trace"}));
    ASSERT_EQ(runs.value().size(), 6u);
    const std::vector<SessionRun> &r = runs.value();
    EXPECT_EQ(r[0].ending, "E-stop");
    EXPECT_EQ(r[1].ending, "the path done");
    EXPECT_EQ(r[2].ending, "manual control");
    EXPECT_EQ(r[2].label, "target 2");
    EXPECT_EQ(r[3].ending, "tracker calibration done");
    EXPECT_TRUE(r[3].finished);
    EXPECT_FALSE(r[5].finished);
    EXPECT_EQ(r[5].ending, "the session ended");
    for (std::size_t k = 0; k + 1 < r.size(); ++k)
        if (r[k].kind != SessionRun::Kind::Measurement && r[k + 1].kind != SessionRun::Kind::Measurement) {
            EXPECT_LE(r[k].end, r[k + 1].start) << "runs " << k + 1 << " and " << k + 2 << " overlap";
        }

    // The changes of mode and procedure SQLite finds are those of the walk over every sample.
    std::vector<std::tuple<Timestamp, LoopMode, ProcedureState>> all, changes;
    ASSERT_TRUE(session.value()->forEachSample({"mode", "procedure"}, [&](const LoopSample &s, const auto &) {
        if (all.empty() || std::get<1>(all.back()) != s.mode || std::get<2>(all.back()) != s.procedureState)
            all.emplace_back(s.time, s.mode, s.procedureState);
        return true;
    }));
    ASSERT_TRUE(session.value()->forEachChange({"mode", "procedure"}, [&](const LoopSample &s, const auto &) {
        changes.emplace_back(s.time, s.mode, s.procedureState);
        return true;
    }));
    EXPECT_EQ(changes, all);
    EXPECT_GT(changes.size(), 8u);

    auto report = sessionReport(*session.value());
    // To look at it as a user would: SESSIONRUNS_KEEP=FILE keeps a copy.
    if (const QString keep = qEnvironmentVariable("SESSIONRUNS_KEEP"); !keep.isEmpty())
        QFile::copy(file, keep);
    ASSERT_TRUE(report) << report.error();
    const QJsonArray runsJson = report.value().value(QLatin1String("runs")).toArray();
    ASSERT_EQ(runsJson.size(), 6);
    // Each trace's figures are the loop's own over that trace, not the traces pooled.
    const std::vector<int> traces{0, 1, 5};
    for (std::size_t i = 0; i < traces.size(); ++i) {
        const QJsonObject trace = runsJson[traces[i]].toObject().value(QLatin1String("trace")).toObject();
        ASSERT_FALSE(trace.isEmpty()) << "run " << traces[i] + 1;
        const std::vector<Eigen::Vector3d> traced = [&] {
            // The stand-off path for run 2; the annulus itself for 1 and 6.
            std::vector<Eigen::Vector3d> p;
            for (const devices::SessionEvent &e : session.value()->events())
                if (e.kind == "path" && e.time <= r[std::size_t(traces[i])].end)
                    p = pointsFromJson(e.data);
            return p;
        }();
        const QJsonObject expected = live[i].figures.json(traced);
        EXPECT_EQ(trace.value(QLatin1String("goalsReached")), expected.value(QLatin1String("goalsReached"))) << i;
        EXPECT_EQ(trace.value(QLatin1String("goalsSkipped")), expected.value(QLatin1String("goalsSkipped"))) << i;
        EXPECT_EQ(trace.value(QLatin1String("medianErrorMm")), expected.value(QLatin1String("medianErrorMm"))) << i;
        EXPECT_EQ(trace.value(QLatin1String("maxErrorMm")), expected.value(QLatin1String("maxErrorMm"))) << i;
    }
    EXPECT_EQ(runsJson[0].toObject().value(QLatin1String("trace")).toObject().value(QLatin1String("goalsReached")).toInt(), 15);
    EXPECT_EQ(runsJson[1].toObject().value(QLatin1String("trace")).toObject().value(QLatin1String("goalsReached")).toInt()
                  + runsJson[1].toObject().value(QLatin1String("trace")).toObject().value(QLatin1String("goalsSkipped")).toInt(),
              60);
    EXPECT_LT(runsJson[2].toObject().value(QLatin1String("finalErrorMm")).toDouble(), 1.0);
    EXPECT_TRUE(runsJson[3].toObject().value(QLatin1String("calibration")).isObject());
    // The top level: the last trace, as a session of one run reports it; the whole session covered.
    EXPECT_EQ(report.value().value(QLatin1String("trace")).toObject(), runsJson[5].toObject().value(QLatin1String("trace")).toObject());
    EXPECT_NEAR(report.value().value(QLatin1String("durationS")).toDouble(),
                devices::seconds(session.value()->lastTime() - session.value()->firstTime()), 1e-9);
    EXPECT_GT(report.value().value(QLatin1String("secondsPerMode")).toObject().value(QLatin1String("E-STOP")).toDouble(), 0.5);

    // The report: a timeline of the whole session and a section per run.
    ReportRequest request;
    request.sessions = {file};
    request.softwareVersion = QStringLiteral("test");
    auto made = makeReport(request);
    ASSERT_TRUE(made) << made.error();
    std::map<QString, int> figureRuns;
    for (const QJsonValue &v : made.value().json.value(QLatin1String("sessions")).toArray()[0].toObject().value(QLatin1String("figures")).toArray())
        figureRuns[v.toObject().value(QLatin1String("name")).toString()] = v.toObject().value(QLatin1String("run")).toInt();
    EXPECT_EQ(figureRuns.count(QStringLiteral("timeline")), 1u);
    for (int k : {1, 2, 6})
        EXPECT_EQ(figureRuns[QStringLiteral("run%1-trace-path").arg(k)], k);
    EXPECT_EQ(figureRuns[QStringLiteral("run4-calibration-tracker")] + figureRuns.count(QStringLiteral("run4-calibration-tracker")), 5u);
    QString html;
    for (const ReportFile &f : made.value().files)
        if (f.name == "report.html")
            html = QString::fromUtf8(f.bytes);
    for (int k = 1; k <= 6; ++k)
        EXPECT_TRUE(html.contains(QStringLiteral("Run %1: ").arg(k))) << k;
    EXPECT_TRUE(html.contains(QStringLiteral("The traces compared")));

    // The same report in German and in Spanish, made at once on two threads (as two consoles'
    // Export report would be): each wholly in its own language, the data the same as in English.
    auto inLanguage = [&](const QString &language) {
        ReportRequest r = request;
        r.language = language;
        return makeReport(r);
    };
    auto german = std::async(std::launch::async, inLanguage, QStringLiteral("de"));
    auto spanish = std::async(std::launch::async, inLanguage, QStringLiteral("es"));
    const auto de = german.get(), es = spanish.get();
    ASSERT_TRUE(de) << de.error();
    ASSERT_TRUE(es) << es.error();
    auto page = [](const Report &r) {
        for (const ReportFile &f : r.files)
            if (f.name == "report.html")
                return QString::fromUtf8(f.bytes);
        return QString();
    };
    const QString deHtml = page(de.value()), esHtml = page(es.value());
    for (int k = 1; k <= 6; ++k) {
        EXPECT_TRUE(deHtml.contains(QStringLiteral("Lauf %1: ").arg(k))) << k;
        EXPECT_TRUE(esHtml.contains(QStringLiteral("Ejecución %1: ").arg(k))) << k;
    }
    EXPECT_TRUE(deHtml.contains(QStringLiteral("Die Bahnfahrten im Vergleich")));
    EXPECT_TRUE(esHtml.contains(QStringLiteral("Las trayectorias comparadas")));
    EXPECT_TRUE(deHtml.contains(QStringLiteral("Not-Aus"))); // the first trace's ending
    for (const QString &foreign : {QStringLiteral("Run 1: "), QStringLiteral("Ejecución"), QStringLiteral("the path done")})
        EXPECT_FALSE(deHtml.contains(foreign)) << foreign.toStdString();
    for (const QString &foreign : {QStringLiteral("Run 1: "), QStringLiteral("Lauf 1"), QStringLiteral("the path done")})
        EXPECT_FALSE(esHtml.contains(foreign)) << foreign.toStdString();
    const auto sessionOf = [](const Report &r) { return r.json.value(QLatin1String("sessions")).toArray()[0].toObject(); };
    for (const Report *r : {&de.value(), &es.value()})
        EXPECT_EQ(sessionOf(*r).value(QLatin1String("report")), sessionOf(made.value()).value(QLatin1String("report")));
    // A language CoilPilot does not speak is refused, by name.
    const auto french = inLanguage(QStringLiteral("fr"));
    ASSERT_FALSE(french);
    EXPECT_NE(french.error().find("'fr'"), std::string::npos) << french.error();
}

TEST(SessionRuns, TheAnchorProcedureIsOneRunWithItsOwnNavigation)
{
    // GIVEN a console session written as the recorder writes one: a trace, then the anchor
    // procedure over two anchors (its go-to-targets and manual contact within it), an E-stop
    // that aborts a second procedure, and nothing after
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("procedure.coilsession"));
    {
        devices::SessionInfo info;
        info.command = "console";
        auto writer = devices::SessionWriter::create(file, info);
        ASSERT_TRUE(writer) << writer.error();
        std::vector<devices::TickRecord> ticks;
        std::vector<devices::SessionEvent> events;
        auto at = [](int ms) { return Timestamp(std::int64_t(ms) * 1'000'000); };
        // (from ms, mode, procedure state) held until the next
        const std::vector<std::tuple<int, LoopMode, ProcedureState>> phases{
            {0, LoopMode::Idle, ProcedureState::Ready},        {1000, LoopMode::Auto, ProcedureState::Ready},
            {3000, LoopMode::Idle, ProcedureState::Planned},   {4000, LoopMode::Idle, ProcedureState::Load},
            {5000, LoopMode::Auto, ProcedureState::Navigate},  {6000, LoopMode::Manual, ProcedureState::Contact},
            {7000, LoopMode::Idle, ProcedureState::Implant},   {8000, LoopMode::Idle, ProcedureState::Verify},
            {9000, LoopMode::Idle, ProcedureState::Load},      {10000, LoopMode::Auto, ProcedureState::Navigate},
            {11000, LoopMode::Manual, ProcedureState::Contact}, {12000, LoopMode::Idle, ProcedureState::Done},
            {13000, LoopMode::Idle, ProcedureState::Load},     {14000, LoopMode::EStop, ProcedureState::SafeHold},
            {15000, LoopMode::EStop, ProcedureState::SafeHold}};
        for (std::size_t k = 0; k + 1 < phases.size(); ++k)
            for (int ms = std::get<0>(phases[k]); ms < std::get<0>(phases[k + 1]); ++ms) {
                devices::TickRecord r;
                r.sample.time = at(ms);
                r.sample.mode = std::get<1>(phases[k]);
                r.sample.procedureState = std::get<2>(phases[k]);
                ticks.push_back(r);
            }
        events.push_back({at(1000), "command", Severity::Info, "start-trace", "", ""});
        for (int ms : {4000, 9000, 13000})
            events.push_back({at(ms), "transition", Severity::Info, "Load", "", ""});
        for (int ms : {5000, 10000}) // the procedure's navigation: not runs of their own
            events.push_back({at(ms), "command", Severity::Info, "go-to-target", "target 1", ""});
        events.push_back({at(12000), "transition", Severity::Info, "Done", "", ""});
        events.push_back({at(14000), "transition", Severity::Info, "SafeHold", "", ""});
        ASSERT_TRUE(writer.value()->append(ticks, events));
    }
    auto session = devices::SessionReader::open(file);
    ASSERT_TRUE(session) << session.error();
    // WHEN it is divided into runs
    auto runs = sessionRuns(*session.value());
    ASSERT_TRUE(runs) << runs.error();
    // THEN the trace, the procedure from its first loading to Done, and the aborted one
    const std::vector<std::string> kinds = kindsOf(runs.value());
    EXPECT_EQ(kinds, (std::vector<std::string>{"trace", "implant", "implant"}));
    ASSERT_EQ(runs.value().size(), 3u);
    const std::vector<SessionRun> &r = runs.value();
    EXPECT_EQ(r[0].end, Timestamp(3'000'000'000));
    EXPECT_EQ(r[1].start, Timestamp(4'000'000'000));
    EXPECT_EQ(r[1].end, Timestamp(12'000'000'000));
    EXPECT_EQ(r[1].ending, "every anchor implanted");
    EXPECT_EQ(r[2].ending, "SAFE HOLD (the procedure aborted)");
    // and the list counts the same from the events alone
    EXPECT_EQ(runsBegun(*session.value()), 3u);
}

TEST(SessionRuns, TheReportPrintsOnA4InReadableTypeWithHeadingsKeptWithTheirContent)
{
    QTemporaryDir dir;
    const QString file = dir.filePath(QStringLiteral("console.coilsession"));
    std::vector<Eigen::Vector3d> path;
    recordConsoleSession(file, &path, true);
    {
        // A quit ends the run it finds, named.
        auto session = devices::SessionReader::open(file);
        ASSERT_TRUE(session) << session.error();
        auto runs = sessionRuns(*session.value());
        ASSERT_TRUE(runs) << runs.error();
        ASSERT_EQ(runs.value().size(), 6u);
        EXPECT_EQ(runs.value().back().ending, "quit with the bench live, in AUTO: stopping and venting");
        EXPECT_TRUE(runs.value().back().finished);
    }
    ReportRequest request;
    request.sessions = {file};
    request.pdf = true;
    request.softwareVersion = QStringLiteral("test");
    auto made = makeReport(request);
    ASSERT_TRUE(made) << made.error();
    const QString folder = dir.filePath(QStringLiteral("report"));
    ASSERT_TRUE(writeReport(folder, made.value()));
    // Read back as a PDF viewer reads it (poppler's pdftotext): every word's box on its page.
    QProcess text;
    text.start(QStringLiteral("pdftotext"), {QStringLiteral("-bbox-layout"), folder + QStringLiteral("/report.pdf"), QStringLiteral("-")});
    ASSERT_TRUE(text.waitForFinished(60000)) << "pdftotext (poppler-utils) did not run";
    ASSERT_EQ(text.exitCode(), 0) << text.readAllStandardError().toStdString();
    QXmlStreamReader xml(text.readAllStandardOutput());
    int pages = 0, words = 0;
    double smallest = 1e9, left = 1e9, right = 0.0;
    QStringList lastLines; // each page's last line
    QString line;
    std::set<QString> all;
    while (!xml.atEnd()) {
        xml.readNext();
        if (xml.isStartElement() && xml.name() == QLatin1String("page")) {
            ++pages;
            EXPECT_NEAR(xml.attributes().value(QLatin1String("width")).toDouble(), 595.0, 1.0); // A4, in points
            EXPECT_NEAR(xml.attributes().value(QLatin1String("height")).toDouble(), 842.0, 1.0);
            lastLines << QString();
        } else if (xml.isStartElement() && xml.name() == QLatin1String("line")) {
            line.clear();
        } else if (xml.isEndElement() && xml.name() == QLatin1String("line")) {
            lastLines.back() = line.trimmed();
        } else if (xml.isStartElement() && xml.name() == QLatin1String("word")) {
            const auto a = xml.attributes();
            // Qt's printer draws the next page's first line below this page's text area too,
            // clipped away; pdftotext reads it. What starts in the bottom margin is not on the page.
            if (a.value(QLatin1String("yMin")).toDouble() >= 842.0 - 51.0 - 0.5) {
                xml.skipCurrentElement();
                continue;
            }
            const double x0 = a.value(QLatin1String("xMin")).toDouble(), x1 = a.value(QLatin1String("xMax")).toDouble();
            smallest = std::min(smallest, a.value(QLatin1String("yMax")).toDouble() - a.value(QLatin1String("yMin")).toDouble());
            left = std::min(left, x0);
            right = std::max(right, x1);
            const QString w = xml.readElementText();
            line += w + QLatin1Char(' ');
            all.insert(w);
            ++words;
        }
    }
    ASSERT_FALSE(xml.hasError()) << xml.errorString().toStdString();
    EXPECT_GE(pages, 4);
    EXPECT_GT(words, 300);
    // Nothing smaller than 9 pt type (a 9 pt line's box is 10.6 pt high in DejaVu Sans).
    EXPECT_GE(smallest, 10.5);
    // Normal margins: 18 mm (51 pt) either side, the text within them.
    EXPECT_GE(left, 50.0);
    EXPECT_LE(right, 595.0 - 50.0);
    // No page ends with a heading.
    for (int p = 0; p < lastLines.size(); ++p) {
        const QString &last = lastLines[p];
        EXPECT_FALSE(QRegularExpression(QStringLiteral("^Run \\d+: ")).match(last).hasMatch()
                     || last == QLatin1String("Runs") || last == QLatin1String("The traces compared")
                     || last == QLatin1String("Safety events"))
            << "page " << p + 1 << " ends with the heading \"" << last.toStdString() << "\"";
    }
    // Table cells break between words, never inside one.
    for (const char *word : {"console.coilsession", "how", "ended", "reached", "skipped", "calibration", "go-to-target"})
        EXPECT_TRUE(all.count(QString::fromLatin1(word))) << word;
}

int main(int argc, char **argv)
{
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
