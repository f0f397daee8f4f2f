// SPDX-License-Identifier: BSD-3-Clause
// coilpilot report end to end: sessions recorded by the commands a lab runs, the report
// made as a user makes it, and everything it wrote read back as a browser, an image viewer
// and a script would.

#include "clirun.h"

#include "devices/session/sessionfile.h"

#include <QBuffer>
#include <QFile>
#include <QDir>
#include <QFileInfo>
#include <QLocale>
#include <QProcessEnvironment>
#include <QRegularExpression>
#include <QGuiApplication>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSqlDatabase>
#include <QSqlQuery>
#include <QSvgRenderer>
#include <QTemporaryDir>
#include <QXmlStreamReader>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

using namespace coil;
using clitest::runCoilpilot;

namespace {

const QString kAnnulus = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv");
const QString kProfile = QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json");

QString q(const char *text)
{
    return QString::fromUtf8(text);
}

QJsonObject readJson(const QString &path)
{
    QFile f(path);
    EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
    return QJsonDocument::fromJson(f.readAll()).object();
}

QByteArray readBytes(const QString &path)
{
    QFile f(path);
    EXPECT_TRUE(f.open(QIODevice::ReadOnly)) << path.toStdString();
    return f.readAll();
}

/// A trace of the sample annulus, recorded.
QString recordTrace(const QTemporaryDir &dir, const char *name, int points, int seed)
{
    const QString session = dir.filePath(q(name));
    const auto run = runCoilpilot({q("trace"), kAnnulus, q("--points"), QString::number(points), q("--seed"),
                                   QString::number(seed), q("--session"), session});
    EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
    return session;
}

/// replay --report of `session`, read back.
QJsonObject replayReport(const QTemporaryDir &dir, const QString &session)
{
    const QString out = dir.filePath(q("replay-") + QFileInfo(session).completeBaseName() + q(".json"));
    const auto run = runCoilpilot({q("replay"), session, q("--report"), out});
    EXPECT_EQ(run.exitCode, 0) << run.err.toStdString();
    return readJson(out);
}

struct Written {
    QJsonObject json;
    std::map<QString, QJsonObject> figures; ///< by name
};

/// Reads a report folder as its users would, checking as it goes: the page parses, every
/// inlined image decodes, every figure's PNG and SVG decode at their sizes.
Written readReport(const QString &folder)
{
    Written w;
    w.json = readJson(folder + q("/report.json"));
    const double scale = w.json.value(q("pngScale")).toDouble();
    EXPECT_EQ(scale, 2.0);
    std::vector<QJsonObject> all;
    for (const QJsonValue &s : w.json.value(q("sessions")).toArray())
        for (const QJsonValue &f : s.toObject().value(q("figures")).toArray())
            all.push_back(f.toObject());
    for (const QJsonValue &f : w.json.value(q("comparison")).toObject().value(q("figures")).toArray())
        all.push_back(f.toObject());
    for (const QJsonObject &f : all) {
        const QString name = f.value(q("name")).toString();
        w.figures[name] = f;
        const QJsonArray size = f.value(q("size")).toArray();
        QImage png;
        EXPECT_TRUE(png.loadFromData(readBytes(folder + q("/") + name + q(".png")), "PNG")) << name.toStdString();
        EXPECT_EQ(png.width(), int(size[0].toInt() * scale)) << name.toStdString();
        EXPECT_EQ(png.height(), int(size[1].toInt() * scale)) << name.toStdString();
        QSvgRenderer svg(readBytes(folder + q("/") + name + q(".svg")));
        EXPECT_TRUE(svg.isValid()) << name.toStdString();
    }

    if (w.json.value(q("format")).toString() == q("html")) {
        // The page: well-formed (XHTML), every image inlined and decoding, nothing fetched.
        QXmlStreamReader xml(readBytes(folder + q("/report.html")));
        int images = 0;
        while (!xml.atEnd()) {
            xml.readNext();
            if (xml.isStartElement() && xml.name() == q("img")) {
                ++images;
                const QString src = xml.attributes().value(q("src")).toString();
                EXPECT_TRUE(src.startsWith(q("data:image/png;base64,"))) << src.left(60).toStdString();
                QImage inlined;
                EXPECT_TRUE(inlined.loadFromData(QByteArray::fromBase64(src.mid(22).toLatin1()), "PNG"));
            }
            if (xml.isStartElement())
                for (const auto &a : xml.attributes())
                    EXPECT_FALSE(a.value().startsWith(q("http"))) << a.value().toString().toStdString();
        }
        EXPECT_FALSE(xml.hasError()) << xml.errorString().toStdString() << " at line " << xml.lineNumber();
        EXPECT_EQ(images, int(all.size()));
    }
    return w;
}

/// Where a data point is drawn in a figure's PNG, from its layout in report.json (not from
/// the drawing code).
QPointF pixelOf(const QJsonObject &figure, int panel, double x, double y, double scale = 2.0)
{
    const QJsonObject p = figure.value(q("layout")).toObject().value(q("panels")).toArray()[panel].toObject();
    const QJsonArray frame = p.value(q("frame")).toArray();
    const QJsonArray xs = p.value(q("x")).toArray(), ys = p.value(q("y")).toArray();
    double u = (x - xs[0].toDouble()) / (xs[1].toDouble() - xs[0].toDouble());
    double v = (y - ys[0].toDouble()) / (ys[1].toDouble() - ys[0].toDouble());
    if (p.value(q("flipX")).toBool())
        u = 1.0 - u;
    if (p.value(q("flipY")).toBool())
        v = 1.0 - v;
    return {scale * (frame[0].toDouble() + u * frame[2].toDouble()),
            scale * (frame[1].toDouble() + (1.0 - v) * frame[3].toDouble())};
}

bool near(QColor a, QColor b, int tolerance)
{
    return std::abs(a.red() - b.red()) <= tolerance && std::abs(a.green() - b.green()) <= tolerance
           && std::abs(a.blue() - b.blue()) <= tolerance;
}

/// Some pixel within `radius` of `at` has `colour`.
bool colourAround(const QImage &image, QPointF at, int radius, QColor colour, int tolerance = 24)
{
    for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
            const QPoint p(int(std::lround(at.x())) + dx, int(std::lround(at.y())) + dy);
            if (image.rect().contains(p) && near(image.pixelColor(p), colour, tolerance))
                return true;
        }
    return false;
}

QImage figurePng(const QString &folder, const QString &name)
{
    QImage image;
    EXPECT_TRUE(image.load(folder + q("/") + name + q(".png")));
    return image.convertToFormat(QImage::Format_RGB32);
}

/// The path the session traced, from its path event.
std::vector<Eigen::Vector3d> tracedPath(const QString &session)
{
    auto reader = devices::SessionReader::open(session);
    EXPECT_TRUE(reader) << (reader ? "" : reader.error());
    std::vector<Eigen::Vector3d> path;
    for (const auto &e : reader.value()->events())
        if (e.kind == "path") {
            path.clear();
            const QJsonArray a = QJsonDocument::fromJson(QByteArray::fromStdString(e.data)).array();
            for (const QJsonValue &p : a)
                path.emplace_back(p[0].toDouble(), p[1].toDouble(), p[2].toDouble());
        }
    return path;
}

const QColor kPathGrey(0x99, 0x99, 0x99);      // ui/figures/figurestyle.h: kPath
const QColor kTrueTipBlue(0x00, 0x72, 0xB2);   // kTrueTip
const QColor kLimitVermilion(0xD5, 0x5E, 0x00); // kLimit
const QColor kBlack(0x00, 0x00, 0x00);

} // namespace

TEST(Report, OfARecordedTraceHasItsFiguresAndReplaysNumbersExactly)
{
    QTemporaryDir dir;
    const QString session = recordTrace(dir, "trace.coilsession", 200, 3);
    const QString folder = dir.filePath(q("out"));
    const auto run = runCoilpilot({q("report"), session, q("--out"), folder});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    EXPECT_TRUE(run.out.startsWith(q("report: 1 session, "))) << run.out.toStdString();

    const Written w = readReport(folder);
    for (const char *name : {"trace-path", "trace-error", "trace-cdf", "timeline"})
        EXPECT_TRUE(w.figures.count(q(name))) << name;
    // The numbers are replay --report's, all of them.
    const QJsonObject s = w.json.value(q("sessions")).toArray()[0].toObject();
    EXPECT_EQ(s.value(q("report")).toObject(), replayReport(dir, session));
    // The header: the profile's name, the seed, the file's hash.
    const QJsonObject header = s.value(q("header")).toObject();
    EXPECT_EQ(header.value(q("seed")).toString(), q("3"));
    EXPECT_FALSE(header.value(q("profileName")).toString().isEmpty());
    EXPECT_EQ(header.value(q("blake2b256")).toString().size(), 64);
    const QJsonObject trace = s.value(q("report")).toObject().value(q("trace")).toObject();
    EXPECT_EQ(w.figures.at(q("trace-cdf")).value(q("numbers")).toObject().value(q("medianErrorMm")),
              trace.value(q("medianErrorMm")));

    // The path's colour where the path is, in the top and the side view, and not far from it.
    const std::vector<Eigen::Vector3d> path = tracedPath(session);
    ASSERT_EQ(path.size(), 200u);
    const QImage image = figurePng(folder, q("trace-path"));
    const QJsonObject &figure = w.figures.at(q("trace-path"));
    for (auto [panel, a, b] : {std::tuple{0, 0, 1}, std::tuple{1, 0, 2}}) {
        int found = 0, blue = 0;
        for (const Eigen::Vector3d &p : path) {
            const QPointF px = pixelOf(figure, panel, p[a], p[b]);
            found += colourAround(image, px, 4, kPathGrey);
            blue += colourAround(image, px, 30, kTrueTipBlue);
        }
        EXPECT_GE(found, 180) << "panel " << panel;
        EXPECT_GE(blue, 180) << "panel " << panel;
    }
    // Away from the path (the panel's corner, inside its frame), no path.
    const QJsonArray frame = figure.value(q("layout")).toObject().value(q("panels")).toArray()[0].toObject().value(q("frame")).toArray();
    EXPECT_FALSE(colourAround(image, QPointF(2 * frame[0].toDouble() + 12, 2 * (frame[1].toDouble() + frame[3].toDouble()) - 12),
                              6, kPathGrey, 10));
}

/// The legend's and the labels' boxes of a figure's panel, from its layout in report.json, at
/// the PNG's scale.
std::vector<QRectF> textBoxes(const QJsonObject &figure, int panel, double scale = 2.0)
{
    const QJsonObject p = figure.value(q("layout")).toObject().value(q("panels")).toArray()[panel].toObject();
    std::vector<QJsonArray> boxes;
    if (p.value(q("legend")).isArray())
        boxes.push_back(p.value(q("legend")).toArray());
    for (const QJsonValue &v : p.value(q("labels")).toArray())
        boxes.push_back(v.toArray());
    std::vector<QRectF> out;
    for (const QJsonArray &b : boxes)
        out.emplace_back(scale * b[0].toDouble(), scale * b[1].toDouble(), scale * b[2].toDouble(), scale * b[3].toDouble());
    return out;
}

TEST(Report, NoLegendOrLabelSitsOnThePlottedData)
{
    QTemporaryDir dir;
    const QString session = recordTrace(dir, "trace.coilsession", 300, 5);
    const QString folder = dir.filePath(q("out"));
    ASSERT_EQ(runCoilpilot({q("report"), session, q("--out"), folder}).exitCode, 0);
    const Written w = readReport(folder);
    // Every figure: its boxes inside it, none over another.
    for (const auto &[name, figure] : w.figures) {
        const QJsonArray size = figure.value(q("size")).toArray();
        const QRectF whole(0, 0, 2.0 * size[0].toDouble(), 2.0 * size[1].toDouble());
        const int panels = int(figure.value(q("layout")).toObject().value(q("panels")).toArray().size());
        for (int p = 0; p < panels; ++p) {
            const std::vector<QRectF> boxes = textBoxes(figure, p);
            for (std::size_t i = 0; i < boxes.size(); ++i) {
                EXPECT_TRUE(whole.contains(boxes[i])) << name.toStdString();
                for (std::size_t j = i + 1; j < boxes.size(); ++j)
                    EXPECT_FALSE(boxes[i].intersects(boxes[j])) << name.toStdString() << " panel " << p;
            }
        }
    }
    // The plotted points of the error figures, from their numbers: none under a box.
    const QJsonObject &error = w.figures.at(q("trace-error"));
    const QJsonArray perGoal = error.value(q("numbers")).toObject().value(q("errorMmPerGoal")).toArray();
    ASSERT_EQ(perGoal.size(), 300);
    std::vector<double> sorted;
    int checked = 0;
    for (qsizetype k = 0; k < perGoal.size(); ++k) {
        if (!perGoal[k].isDouble())
            continue;
        sorted.push_back(perGoal[k].toDouble());
        const QPointF px = pixelOf(error, 0, double(k + 1), perGoal[k].toDouble());
        for (const QRectF &box : textBoxes(error, 0))
            EXPECT_FALSE(box.contains(px)) << "goal " << k + 1 << " under a box";
        ++checked;
    }
    EXPECT_GT(checked, 290);
    std::sort(sorted.begin(), sorted.end());
    const QJsonObject &cdf = w.figures.at(q("trace-cdf"));
    const std::vector<QRectF> cdfBoxes = textBoxes(cdf, 0);
    EXPECT_GE(cdfBoxes.size(), 3u); // median, p95, max
    for (std::size_t k = 0; k < sorted.size(); ++k) {
        const QPointF px = pixelOf(cdf, 0, sorted[k], 100.0 * double(k + 1) / double(sorted.size()));
        for (const QRectF &box : cdfBoxes)
            EXPECT_FALSE(box.contains(px)) << "the CDF's point " << k + 1 << " under a box";
    }
}

TEST(Report, OfARecordedImplantRunHasItsFigures)
{
    QTemporaryDir dir;
    const QString session = dir.filePath(q("implant.coilsession"));
    const auto implant = runCoilpilot({q("implant"), q("--anchors"), q("3"), q("--seed"), q("5"), q("--session"), session});
    ASSERT_EQ(implant.exitCode, 0) << implant.err.toStdString();
    const QString folder = dir.filePath(q("out"));
    const auto run = runCoilpilot({q("report"), session, q("--out"), folder});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();

    const Written w = readReport(folder);
    for (const char *name : {"implant-anchors", "implant-errors", "implant-torque", "implant-force", "timeline"})
        EXPECT_TRUE(w.figures.count(q(name))) << name;
    const QJsonObject s = w.json.value(q("sessions")).toArray()[0].toObject();
    EXPECT_EQ(s.value(q("report")).toObject(), replayReport(dir, session));

    // The 5.5 N line across the force figure, at its height.
    const QJsonObject &force = w.figures.at(q("implant-force"));
    const QImage forcePng = figurePng(folder, q("implant-force"));
    const QJsonArray xs = force.value(q("layout")).toObject().value(q("panels")).toArray()[0].toObject().value(q("x")).toArray();
    for (double u : {0.1, 0.3, 0.5}) { // (the legend is at the right)
        const double t = xs[0].toDouble() + u * (xs[1].toDouble() - xs[0].toDouble());
        EXPECT_TRUE(colourAround(forcePng, pixelOf(force, 0, t, 5.5), 2, kLimitVermilion)) << u;
    }
    // Each anchor's torque panel, and the targets where the anchors figure says they are.
    const QJsonArray torque = w.figures.at(q("implant-torque")).value(q("numbers")).toObject().value(q("anchors")).toArray();
    EXPECT_EQ(torque.size(), 3);
    for (const QJsonValue &a : torque) {
        // Loaded to the preload first, released after it.
        const QJsonObject anchor = a.toObject();
        EXPECT_GT(anchor.value(q("torquePeakNmm")).toDouble(), 0.0);
        ASSERT_TRUE(anchor.value(q("preloadReachedAtS")).isDouble());
        ASSERT_TRUE(anchor.value(q("releaseAtS")).isDouble());
        EXPECT_GT(anchor.value(q("releaseAtS")).toDouble(), anchor.value(q("preloadReachedAtS")).toDouble());
    }
    const QJsonObject &anchors = w.figures.at(q("implant-anchors"));
    const QImage anchorsPng = figurePng(folder, q("implant-anchors"));
    const QJsonArray placed = anchors.value(q("numbers")).toObject().value(q("anchors")).toArray();
    ASSERT_EQ(placed.size(), 3);
    for (const QJsonValue &a : placed) {
        const QJsonArray at = a.toObject().value(q("anchorPlateMm")).toArray();
        EXPECT_TRUE(colourAround(anchorsPng, pixelOf(anchors, 0, at[0].toDouble(), at[1].toDouble()), 3, kTrueTipBlue));
    }
    EXPECT_EQ(s.value(q("report")).toObject().value(q("implant")).toObject().value(q("anchorsImplanted")).toInt(), 3);
}

TEST(Report, OfACalibrationDrawsFig3cWithTheRunsOwnFit)
{
    QTemporaryDir dir;
    const QString session = dir.filePath(q("actuator.coilsession"));
    const QString calibrated = dir.filePath(q("calibration.json"));
    const auto calibrate = runCoilpilot({q("calibrate"), q("actuator"), q("--session"), session, q("--report"), calibrated,
                                         q("--out"), dir.filePath(q("new.json"))});
    ASSERT_EQ(calibrate.exitCode, 0) << calibrate.err.toStdString();
    const QString folder = dir.filePath(q("out"));
    const auto run = runCoilpilot({q("report"), session, q("--out"), folder});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const Written w = readReport(folder);
    EXPECT_TRUE(w.figures.count(q("calibration-actuator")));
    EXPECT_TRUE(w.figures.count(q("calibration-residuals")));
    const QJsonObject report = w.json.value(q("sessions")).toArray()[0].toObject().value(q("report")).toObject();
    EXPECT_EQ(report, replayReport(dir, session));
    // The session alone gives the calibration's figures again, exactly as the run gave them.
    const QJsonObject fromRun = readJson(calibrated);
    const QJsonObject fromSession = report.value(q("calibration")).toObject();
    EXPECT_EQ(fromSession.value(q("kind")).toString(), q("actuator"));
    EXPECT_EQ(fromSession.value(q("after")), fromRun.value(q("after")));
    EXPECT_EQ(fromSession.value(q("before")), fromRun.value(q("before")));
}

TEST(Report, OfATrackerCalibrationShowsEachPose)
{
    QTemporaryDir dir;
    const QString session = dir.filePath(q("tracker.coilsession"));
    const QString calibrated = dir.filePath(q("calibration.json"));
    const auto calibrate = runCoilpilot({q("calibrate"), q("tracker"), q("--poses"), q("8"), q("--session"), session,
                                         q("--report"), calibrated, q("--out"), dir.filePath(q("new.json"))});
    ASSERT_EQ(calibrate.exitCode, 0) << calibrate.err.toStdString();
    const QString folder = dir.filePath(q("out"));
    ASSERT_EQ(runCoilpilot({q("report"), session, q("--out"), folder}).exitCode, 0);
    const Written w = readReport(folder);
    ASSERT_TRUE(w.figures.count(q("calibration-tracker")));
    const QJsonObject numbers = w.figures.at(q("calibration-tracker")).value(q("numbers")).toObject();
    EXPECT_EQ(numbers.value(q("freMm")), readJson(calibrated).value(q("freMm")));
    EXPECT_EQ(numbers.value(q("residualMmPerPose")).toArray().size(), 8);
}

TEST(Report, OfAPhotoMeasurementShowsTheOverlayAndTheTable)
{
    QTemporaryDir dir;
    const QString photo = dir.filePath(q("plate.png"));
    ASSERT_EQ(runCoilpilot({q("implant"), q("--anchors"), q("3"), q("--photo"), photo}).exitCode, 0);
    const QString measured = dir.filePath(q("measure.json"));
    const auto measure = runCoilpilot({q("measure"), photo, q("--targets"), dir.filePath(q("plate.targets.json")),
                                       q("--report"), measured});
    ASSERT_EQ(measure.exitCode, 0) << measure.err.toStdString();

    // A console session in which the photo was measured (as File → Measure implants records it).
    const QString session = dir.filePath(q("console.coilsession"));
    {
        devices::SessionInfo info;
        info.command = "console";
        info.profileSource = ":/profiles/sim.json"; // the built-in profile, as the console records it
        info.profileJson = readBytes(kProfile).toStdString();
        auto writer = devices::SessionWriter::create(session, info);
        ASSERT_TRUE(writer) << writer.error();
        std::vector<devices::TickRecord> ticks(3);
        for (int i = 0; i < 3; ++i)
            ticks[std::size_t(i)].sample.time = std::chrono::milliseconds(i);
        ASSERT_TRUE(writer.value()->append(ticks, {{std::chrono::milliseconds(2), "measurement", Severity::Info, "photo",
                                                    photo.toStdString(), readBytes(measured).toStdString()}}));
    }
    const QString folder = dir.filePath(q("out"));
    ASSERT_EQ(runCoilpilot({q("report"), session, q("--out"), folder}).exitCode, 0);
    const Written w = readReport(folder);
    ASSERT_TRUE(w.figures.count(q("measure-1")));
    const QJsonObject numbers = w.figures.at(q("measure-1")).value(q("numbers")).toObject();
    EXPECT_TRUE(numbers.value(q("photoFound")).toBool());
    EXPECT_EQ(numbers.value(q("errors")).toArray().size(), 3);
    EXPECT_EQ(numbers.value(q("errors")), readJson(measured).value(q("errors")));
    // The photo panel holds the photo: its middle is not the white ground.
    const QImage image = figurePng(folder, q("measure-1"));
    const QJsonArray frame = w.figures.at(q("measure-1")).value(q("layout")).toObject().value(q("panels")).toArray()[0]
                                 .toObject().value(q("frame")).toArray();
    const QPointF middle(2 * (frame[0].toDouble() + frame[2].toDouble() / 2), 2 * (frame[1].toDouble() + frame[3].toDouble() / 2));
    EXPECT_FALSE(near(image.pixelColor(middle.toPoint()), Qt::white, 3));
    EXPECT_TRUE(readBytes(folder + q("/report.html")).contains("<th>anchor</th><th>target</th>"));
    // The profile by its name and where it came from, not as a resource path.
    EXPECT_TRUE(readBytes(folder + q("/report.html")).contains("Simulated bench (built in: sim.json)"));

    // The photo gone: the report says so and still shows the millimetres.
    ASSERT_TRUE(QFile::remove(photo));
    const QString again = dir.filePath(q("again"));
    ASSERT_EQ(runCoilpilot({q("report"), session, q("--out"), again}).exitCode, 0);
    EXPECT_FALSE(readReport(again).figures.at(q("measure-1")).value(q("numbers")).toObject().value(q("photoFound")).toBool());
}

TEST(Report, SeveralSessionsAreCompared)
{
    QTemporaryDir dir;
    const QString a = recordTrace(dir, "a.coilsession", 200, 1);
    const QString b = recordTrace(dir, "b.coilsession", 200, 2);
    const QString folder = dir.filePath(q("out"));
    const auto run = runCoilpilot({q("report"), a, b, q("--out"), folder});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const Written w = readReport(folder);
    EXPECT_TRUE(w.figures.count(q("s1-trace-path")));
    EXPECT_TRUE(w.figures.count(q("s2-trace-path")));
    ASSERT_TRUE(w.figures.count(q("comparison-trace-error")));
    const QJsonArray table = w.json.value(q("comparison")).toObject().value(q("table")).toArray();
    ASSERT_EQ(table.size(), 2);
    EXPECT_EQ(table[0].toObject().value(q("seed")).toString(), q("1"));
    EXPECT_EQ(table[1].toObject().value(q("seed")).toString(), q("2"));
    const QJsonArray sessions = w.json.value(q("sessions")).toArray();
    EXPECT_EQ(table[1].toObject().value(q("medianErrorMm")),
              sessions[1].toObject().value(q("report")).toObject().value(q("trace")).toObject().value(q("medianErrorMm")));
    EXPECT_EQ(sessions[1].toObject().value(q("report")).toObject(), replayReport(dir, b));
}

TEST(Report, PdfPrintsThePage)
{
    QTemporaryDir dir;
    const QString session = recordTrace(dir, "trace.coilsession", 200, 1);
    const QString folder = dir.filePath(q("out"));
    const auto run = runCoilpilot({q("report"), session, q("--out"), folder, q("--format"), q("pdf")});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const QByteArray pdf = readBytes(folder + q("/report.pdf"));
    EXPECT_TRUE(pdf.startsWith("%PDF-"));
    EXPECT_GT(pdf.size(), 20000);
    EXPECT_FALSE(QFileInfo::exists(folder + q("/report.html")));
    EXPECT_EQ(readReport(folder).json.value(q("format")).toString(), q("pdf"));
}

// Issue 30: the report is written in the console's language (its saved choice unless
// --language names one), its numbers in that language's format; report.json's data stay
// English and C whatever the language, and a language CoilPilot does not speak is refused.
TEST(Report, IsWrittenInTheConsolesLanguageItsDataInNone)
{
    QTemporaryDir dir;
    const QString session = recordTrace(dir, "trace.coilsession", 200, 1);
    // The console's settings, as View → Language leaves them: Spanish. A system in German.
    ASSERT_TRUE(QDir(dir.path()).mkpath(q("config/CoilPilot")));
    QFile settings(dir.filePath(q("config/CoilPilot/CoilPilot.conf")));
    ASSERT_TRUE(settings.open(QIODevice::WriteOnly));
    settings.write("[General]\nlanguage=es\n");
    settings.close();
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(q("XDG_CONFIG_HOME"), dir.filePath(q("config")));
    env.insert(q("LANG"), q("de_DE.UTF-8"));
    env.remove(q("LC_ALL"));
    env.remove(q("LANGUAGE"));
    auto report = [&](const QString &out, const QStringList &extra) {
        return runCoilpilot(QStringList{q("report"), session, q("--out"), dir.filePath(out)} + extra, 300000, env);
    };
    struct Language {
        QString folder;
        QStringList arguments;
        QString lang, heading, run;
        QLocale locale;
    };
    const std::vector<Language> languages = {
        {q("saved"), {}, q("es"), q("Informe de experimento de CoilPilot"), q("Ejecución 1: "), QLocale(QLocale::Spanish)},
        {q("de"), {q("--language"), q("de")}, q("de"), q("CoilPilot-Versuchsbericht"), q("Lauf 1: "), QLocale(QLocale::German)},
        {q("en"), {q("--language"), q("en")}, q("en"), q("CoilPilot experiment report"), q("Run 1: "), QLocale::c()},
    };
    std::vector<Written> written;
    for (const Language &l : languages) {
        const auto run = report(l.folder, l.arguments);
        ASSERT_EQ(run.exitCode, 0) << l.folder.toStdString() << ": " << run.err.toStdString();
        written.push_back(readReport(dir.filePath(l.folder)));
        const QString html = QString::fromUtf8(readBytes(dir.filePath(l.folder) + q("/report.html")));
        EXPECT_TRUE(html.contains(q("lang=\"%1\"").arg(l.lang))) << l.folder.toStdString();
        EXPECT_TRUE(html.contains(l.heading)) << l.folder.toStdString();
        EXPECT_TRUE(html.contains(l.run)) << l.folder.toStdString();
        for (const Language &other : languages) {
            if (other.lang != l.lang) {
                EXPECT_FALSE(html.contains(other.heading)) << l.folder.toStdString() << " has " << other.heading.toStdString();
            }
        }
        // The median in the summary, as the language writes it, and nowhere as another would.
        const double median = written.back().json.value(q("sessions")).toArray()[0].toObject().value(q("report")).toObject()
                                  .value(q("trace")).toObject().value(q("medianErrorMm")).toDouble();
        const QString ours = l.locale.toString(median, 'f', 3), c = QString::number(median, 'f', 3);
        EXPECT_TRUE(html.contains(ours + q(" mm"))) << l.folder.toStdString() << ": " << ours.toStdString();
        if (ours != c) {
            EXPECT_FALSE(html.contains(c)) << l.folder.toStdString() << ": " << c.toStdString();
        }
        // The figures' ticks: 0,1 in German and Spanish, 0.1 in English.
        const QString svg = QString::fromUtf8(readBytes(dir.filePath(l.folder) + q("/trace-cdf.svg")));
        const QRegularExpression comma(q(">\\d+,\\d+<")), point(q(">\\d+\\.\\d+<"));
        EXPECT_EQ(svg.contains(comma), l.lang != q("en")) << l.folder.toStdString();
        EXPECT_EQ(svg.contains(point), l.lang == q("en")) << l.folder.toStdString();
    }
    // The data are the same in every language: replay --report's, and every figure's numbers.
    for (std::size_t k = 1; k < written.size(); ++k) {
        const QJsonObject a = written[0].json.value(q("sessions")).toArray()[0].toObject();
        const QJsonObject b = written[k].json.value(q("sessions")).toArray()[0].toObject();
        EXPECT_EQ(a.value(q("report")), b.value(q("report")));
        ASSERT_EQ(written[0].figures.size(), written[k].figures.size());
        for (const auto &[name, figure] : written[0].figures)
            EXPECT_EQ(figure.value(q("numbers")), written[k].figures.at(name).value(q("numbers"))) << name.toStdString();
    }
    EXPECT_NE(written[0].figures.at(q("trace-cdf")).value(q("title")), written[2].figures.at(q("trace-cdf")).value(q("title")));
    // Without a saved choice: the system's language (German here).
    env.insert(q("XDG_CONFIG_HOME"), dir.filePath(q("empty-config")));
    ASSERT_EQ(report(q("system"), {}).exitCode, 0);
    EXPECT_TRUE(readBytes(dir.filePath(q("system/report.html"))).contains("lang=\"de\""));

    // A language CoilPilot does not speak: refused, named, nothing written.
    const auto french = report(q("fr"), {q("--language"), q("fr")});
    EXPECT_EQ(french.exitCode, 2);
    EXPECT_TRUE(french.err.contains(q("--language 'fr'"))) << french.err.toStdString();
    EXPECT_TRUE(french.err.contains(q("en, de, es"))) << french.err.toStdString();
    EXPECT_FALSE(QFileInfo::exists(dir.filePath(q("fr"))));
}

// Issue 28: a file name with control characters made report.html ill-formed.
TEST(Report, AFileNameWithControlCharactersLeavesThePageWellFormed)
{
    QTemporaryDir dir;
    const QString session = recordTrace(dir, "bell\x07tab\x01.coilsession", 200, 1);
    const QString folder = dir.filePath(q("out"));
    const auto run = runCoilpilot({q("report"), session, q("--out"), folder});
    ASSERT_EQ(run.exitCode, 0) << run.err.toStdString();
    const QByteArray html = readBytes(folder + q("/report.html"));
    EXPECT_FALSE(html.contains('\x07') || html.contains('\x01'));
    EXPECT_TRUE(QString::fromUtf8(html).contains(QStringLiteral("bell\uFFFDtab\uFFFD.coilsession")));
    readReport(folder); // parses as XHTML, every figure decodes
}

TEST(Report, ADamagedOrForeignSessionGetsExitTwoAndNoFolder)
{
    QTemporaryDir dir;
    const QString good = recordTrace(dir, "good.coilsession", 200, 1);
    const QByteArray bytes = readBytes(good);

    const QString truncated = dir.filePath(q("truncated.coilsession"));
    {
        QFile f(truncated);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write(bytes.left(bytes.size() / 2));
    }
    const QString text = dir.filePath(q("notes.coilsession"));
    {
        QFile f(text);
        ASSERT_TRUE(f.open(QIODevice::WriteOnly));
        f.write("time,x,y,z\n0,1,2,3\n");
    }
    const QString foreign = dir.filePath(q("foreign.coilsession"));
    {
        QSqlDatabase db = QSqlDatabase::addDatabase(q("QSQLITE"), q("foreign"));
        db.setDatabaseName(foreign);
        ASSERT_TRUE(db.open());
        QSqlQuery(db).exec(q("CREATE TABLE notes(id INTEGER PRIMARY KEY, text TEXT)"));
        db.close();
    }
    QSqlDatabase::removeDatabase(q("foreign"));

    struct Case {
        QStringList sessions;
        QString named;
    };
    for (const Case &c : {Case{{truncated}, truncated}, Case{{text}, text}, Case{{foreign}, foreign},
                          Case{{dir.filePath(q("missing.coilsession"))}, q("missing.coilsession")},
                          Case{{good, truncated}, truncated}, Case{{dir.path()}, dir.path()}}) {
        const QString folder = dir.filePath(q("out"));
        const auto run = runCoilpilot(QStringList{q("report")} + c.sessions + QStringList{q("--out"), folder});
        EXPECT_EQ(run.exitCode, 2) << c.named.toStdString() << ": " << run.err.toStdString();
        EXPECT_TRUE(run.err.contains(c.named)) << run.err.toStdString();
        EXPECT_TRUE(run.err.contains(q("no report written"))) << run.err.toStdString();
        EXPECT_FALSE(QFileInfo::exists(folder)) << c.named.toStdString();
    }
    // Options refused by name, before any work.
    const auto format = runCoilpilot({q("report"), good, q("--format"), q("docx")});
    EXPECT_EQ(format.exitCode, 2);
    EXPECT_TRUE(format.err.contains(q("--format 'docx' is not html or pdf"))) << format.err.toStdString();
    const auto none = runCoilpilot({q("report")});
    EXPECT_EQ(none.exitCode, 2);
    const auto device = runCoilpilot({q("report"), good, q("--out"), q("/dev/null")});
    EXPECT_EQ(device.exitCode, 2) << device.err.toStdString();
}

int main(int argc, char **argv)
{
    if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) // also when ctest lists the tests
        qputenv("QT_QPA_PLATFORM", "offscreen");
    QGuiApplication app(argc, argv);
    testing::InitGoogleTest(&argc, argv);
    return RUN_ALL_TESTS();
}
