// SPDX-License-Identifier: BSD-3-Clause
// The report's figures (ui/figures/figure.h), checked by their pixels: a series is drawn where
// layout() says its points are and nowhere outside its frame, in the PNG and in the SVG as
// QSvgRenderer draws it; equal aspect keeps circles round; 400,000 points decimate without
// losing a spike; non-finite points break a line; a long legend wraps rather than being cut;
// and the actuator calibration's figure, now drawn by it, still renders.
#include "ui/figures/calibrationplot.h"
#include "ui/figures/figure.h"
#include "ui/figures/figurestyle.h"

#include <QElapsedTimer>
#include <QJsonArray>
#include <QPainter>
#include <QSvgRenderer>
#include <QXmlStreamReader>
#include <QtTest>

#include <cmath>
#include <limits>
#include <numbers>

using namespace coil::ui;
using figure::Figure;
using figure::Panel;
using figure::Series;

Q_DECLARE_METATYPE(coil::ui::figure::Panel)

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

Figure onePanel(Panel panel, QSize size = { 600, 400 })
{
    Figure fig;
    fig.name = QStringLiteral("test");
    fig.title = QStringLiteral("A test figure");
    fig.size = size;
    fig.panels.push_back(std::move(panel));
    return fig;
}

Series line(const QColor &colour, std::vector<QPointF> points,
            Series::Kind kind = Series::Kind::Line)
{
    Series s;
    s.colour = colour;
    s.kind = kind;
    s.points = std::move(points);
    return s;
}

/// The figure as the PNG decodes, or as QSvgRenderer draws its SVG, at the figure's size.
QImage render(const Figure &fig, const QString &format)
{
    QImage image;
    if (format == QLatin1String("png")) {
        const auto bytes = figure::png(fig);
        if (!bytes.ok() || !image.loadFromData(bytes.value(), "PNG"))
            qWarning() << "no PNG:" << (bytes.ok() ? "it does not decode" : bytes.error().c_str());
        return image.convertToFormat(QImage::Format_RGB32);
    }
    const auto bytes = figure::svg(fig);
    if (!bytes.ok())
        return image;
    QSvgRenderer renderer(bytes.value());
    if (!renderer.isValid())
        return image;
    image = QImage(fig.size, QImage::Format_RGB32);
    image.fill(Qt::white);
    QPainter painter(&image);
    renderer.render(&painter);
    return image;
}

bool near(QRgb pixel, const QColor &colour, int tolerance)
{
    return std::abs(qRed(pixel) - colour.red()) <= tolerance
        && std::abs(qGreen(pixel) - colour.green()) <= tolerance
        && std::abs(qBlue(pixel) - colour.blue()) <= tolerance;
}

/// Whether a pixel within `radius` of `at` has about `colour`.
bool colourNear(const QImage &image, QPointF at, const QColor &colour, int radius = 1,
                int tolerance = 48)
{
    const int cx = int(std::floor(at.x()));
    const int cy = int(std::floor(at.y()));
    for (int y = cy - radius; y <= cy + radius; ++y)
        for (int x = cx - radius; x <= cx + radius; ++x)
            if (image.rect().contains(x, y) && near(image.pixel(x, y), colour, tolerance))
                return true;
    return false;
}

/// How many pixels have about `colour` more than `margin` pixels outside `frame`.
int countOutside(const QImage &image, const QRectF &frame, const QColor &colour, int margin = 2)
{
    const QRectF keep = frame.adjusted(-margin, -margin, margin, margin);
    int count = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (!keep.contains(x + 0.5, y + 0.5) && near(image.pixel(x, y), colour, 60))
                ++count;
    return count;
}

/// The bounding box of the pixels with about `colour`.
QRect boxOf(const QImage &image, const QColor &colour)
{
    QRect box;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            if (near(image.pixel(x, y), colour, 40))
                box = box.united(QRect(x, y, 1, 1));
    return box;
}

/// A flat line of `count` points over [0, count / 100] s with one spike of 10 at its middle.
std::vector<QPointF> spiked(int count)
{
    std::vector<QPointF> points;
    points.reserve(std::size_t(count));
    for (int i = 0; i < count; ++i)
        points.emplace_back(i * 0.01, i == count / 2 ? 10.0 : 0.0);
    return points;
}

} // namespace

class TestFigure : public QObject {
    Q_OBJECT
private slots:
    void aLineIsWhereLayoutSaysAndNotOutsideItsFrame_data()
    {
        QTest::addColumn<QString>("format");
        QTest::newRow("png") << QStringLiteral("png");
        QTest::newRow("svg") << QStringLiteral("svg");
    }

    void aLineIsWhereLayoutSaysAndNotOutsideItsFrame()
    {
        QFETCH(QString, format);
        // GIVEN a line that leaves its fixed ranges at the top and at the right
        Panel panel;
        panel.title = QStringLiteral("clipped");
        panel.xTitle = QStringLiteral("time (s)");
        panel.yTitle = QStringLiteral("force (N)");
        panel.series.push_back(line(
            style::kVermilion, { { 0, 0 }, { 2, 3.5 }, { 4, 1 }, { 6, 5 }, { 8, 2 }, { 10, 3 } }));
        panel.xMax = 7.0;
        panel.yMax = 4.0;
        const Figure fig = onePanel(panel);
        const auto layouts = figure::layout(fig);
        QCOMPARE(layouts.size(), std::size_t(1));
        const figure::PanelLayout &axes = layouts[0];
        QCOMPARE(axes.x1, 7.0);
        QCOMPARE(axes.y1, 4.0);
        QCOMPARE(axes.x0, 0.0);
        QCOMPARE(axes.y0, 0.0);
        // WHEN it is drawn
        const QImage image = render(fig, format);
        QCOMPARE(image.size(), fig.size);
        // THEN its colour is at its points and between them, inside the frame only
        for (const QPointF p : { QPointF(0.2, 0.35), QPointF(2, 3.5), QPointF(1, 1.75),
                                 QPointF(4, 1), QPointF(3, 2.25) })
            QVERIFY2(colourNear(image, axes.toPixel(p.x(), p.y()), style::kVermilion),
                     qPrintable(QStringLiteral("(%1, %2)").arg(p.x()).arg(p.y())));
        QCOMPARE(countOutside(image, axes.frame, style::kVermilion), 0);
        // and not in the frame where the line is not
        QVERIFY(!colourNear(image, axes.toPixel(1, 3), style::kVermilion, 2));
    }

    void equalAspectMakesACircleRound_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::newRow("wide") << QSize(900, 400);
        QTest::newRow("tall") << QSize(400, 900);
    }

    void equalAspectMakesACircleRound()
    {
        QFETCH(QSize, size);
        Panel panel;
        panel.xTitle = QStringLiteral("x (mm)");
        panel.yTitle = QStringLiteral("y (mm)");
        panel.xMin = -10.0;
        panel.xMax = 10.0;
        panel.yMin = -3.0;
        panel.yMax = 3.0;
        panel.equalAspect = true;
        panel.circles.push_back({ QPointF(1, 0.5), 2.5, style::kBlue, false });
        const Figure fig = onePanel(panel, size);
        const figure::PanelLayout axes = figure::layout(fig)[0];
        const double xPerUnit = axes.frame.width() / (axes.x1 - axes.x0);
        const double yPerUnit = axes.frame.height() / (axes.y1 - axes.y0);
        QVERIFY2(std::abs(xPerUnit / yPerUnit - 1.0) < 1e-9,
                 qPrintable(QStringLiteral("%1 %2").arg(xPerUnit).arg(yPerUnit)));
        // Both requested ranges still show.
        QVERIFY(axes.x0 <= -10.0 && axes.x1 >= 10.0 && axes.y0 <= -3.0 && axes.y1 >= 3.0);
        const QImage image = render(fig, QStringLiteral("png"));
        const QRect box = boxOf(image, style::kBlue);
        QVERIFY(!box.isEmpty());
        QVERIFY2(std::abs(box.width() - box.height()) <= 2,
                 qPrintable(QStringLiteral("%1 × %2").arg(box.width()).arg(box.height())));
        QVERIFY(std::abs(box.width() - 2 * 2.5 * xPerUnit) <= 3.0);
        for (const QPointF p :
             { QPointF(3.5, 0.5), QPointF(-1.5, 0.5), QPointF(1, 3), QPointF(1, -2) })
            QVERIFY(colourNear(image, axes.toPixel(p.x(), p.y()), style::kBlue));
    }

    void decimationKeepsWhatShows_data()
    {
        QTest::addColumn<int>("kind");
        QTest::newRow("line") << int(Series::Kind::Line);
        QTest::newRow("steps") << int(Series::Kind::Steps);
        QTest::newRow("points") << int(Series::Kind::Points);
    }

    void decimationKeepsWhatShows()
    {
        QFETCH(int, kind);
        // GIVEN 400,000 flat points with one spike in the middle (over an hour at 100 Hz)
        Panel panel;
        panel.xTitle = QStringLiteral("time (s)");
        panel.yTitle = QStringLiteral("force (N)");
        panel.yMin = -1.0; // the flat line off the frame's edge
        panel.series.push_back(line(style::kGreen, spiked(400000), Series::Kind(kind)));
        const std::vector<QPointF> copy = panel.series[0].points;
        const Figure fig = onePanel(panel, { 1200, 480 });
        const figure::PanelLayout axes = figure::layout(fig)[0];
        // WHEN it is drawn
        QElapsedTimer timer;
        timer.start();
        const auto pngBytes = figure::png(fig);
        const qint64 pngMs = timer.restart();
        const auto svgBytes = figure::svg(fig);
        const qint64 svgMs = timer.elapsed();
        QVERIFY(pngBytes.ok() && svgBytes.ok());
        qInfo("400,000 points: PNG %lld ms, SVG %lld ms (%lld kB)", pngMs, svgMs,
              qint64(svgBytes.value().size() / 1024));
        // THEN the spike's top shows, and the flat line along its length
        QImage image;
        QVERIFY(image.loadFromData(pngBytes.value(), "PNG"));
        QVERIFY(colourNear(image, axes.toPixel(2000.0, 10.0), style::kGreen));
        for (int i = 0; i < 400000; i += 9973)
            QVERIFY2(colourNear(image, axes.toPixel(copy[std::size_t(i)].x(), 0.0), style::kGreen),
                     qPrintable(QString::number(i)));
        if (Series::Kind(kind) != Series::Kind::Points)
            QVERIFY(
                colourNear(image, axes.toPixel(2000.0, 5.0), style::kGreen)); // the spike's flank
        QVERIFY(QSvgRenderer(svgBytes.value()).isValid());
        // and the caller's numbers are untouched
        QVERIFY(fig.panels[0].series[0].points == copy);
        // The SVG is decimated too: far fewer than a vertex per point.
        QVERIFY2(svgBytes.value().size() < 2'000'000,
                 qPrintable(QString::number(svgBytes.value().size())));
    }

    void decimationOfAPathInXY()
    {
        // GIVEN a tip's path in the top view, 400,000 points spiralling out 25 times
        Panel panel;
        panel.equalAspect = true;
        panel.xTitle = QStringLiteral("x (mm)");
        panel.yTitle = QStringLiteral("y (mm)");
        panel.xMin = panel.yMin = -12.0;
        panel.xMax = panel.yMax = 12.0;
        std::vector<QPointF> path;
        for (int i = 0; i < 400000; ++i) {
            const double angle = 2.0 * std::numbers::pi * 25.0 * i / 400000.0;
            const double radius = 3.0 + 7.0 * i / 400000.0;
            path.emplace_back(radius * std::cos(angle), radius * std::sin(angle));
        }
        panel.series.push_back(line(style::kOrange, path));
        const Figure fig = onePanel(panel, { 600, 600 });
        const figure::PanelLayout axes = figure::layout(fig)[0];
        // WHEN it is drawn
        QElapsedTimer timer;
        timer.start();
        const QImage image = render(fig, QStringLiteral("png"));
        const qint64 pngMs = timer.restart();
        const auto svgBytes = figure::svg(fig);
        qInfo("a 400,000-point path: PNG %lld ms, SVG %lld ms (%lld kB)", pngMs, timer.elapsed(),
              qint64(svgBytes.value().size() / 1024));
        // THEN every part of it shows, and the middle it never reaches stays clear
        for (std::size_t i = 0; i < path.size(); i += 997)
            QVERIFY2(colourNear(image, axes.toPixel(path[i].x(), path[i].y()), style::kOrange),
                     qPrintable(QString::number(i)));
        QVERIFY(!colourNear(image, axes.toPixel(0, 0), style::kOrange, 3));
        QVERIFY(QSvgRenderer(svgBytes.value()).isValid());
    }

    void aReportsWorthRendersInTime()
    {
        // GIVEN one figure as a one-hour session's report has it: four panels, three series
        // of 360,000 points each (a line, steps and a noisy line)
        Figure fig;
        fig.title = QStringLiteral("session");
        fig.columns = 2;
        fig.size = { 1200, 800 };
        for (int p = 0; p < 4; ++p) {
            Panel panel;
            panel.title = QStringLiteral("panel %1").arg(p);
            panel.xTitle = QStringLiteral("time (s)");
            panel.yTitle = QStringLiteral("pressure (kPa)");
            std::vector<QPointF> smooth, steps, noisy;
            for (int i = 0; i < 360000; ++i) {
                const double t = i * 0.01;
                smooth.emplace_back(t, 20.0 + 10.0 * std::sin(t / 60.0));
                steps.emplace_back(t, 5.0 * std::floor(t / 300.0));
                noisy.emplace_back(t, 30.0 + std::sin(i * 12.9898) * 3.0);
            }
            panel.series.push_back(line(style::chamberColour(0), smooth));
            panel.series.push_back(line(style::chamberColour(1), steps, Series::Kind::Steps));
            panel.series.push_back(line(style::chamberColour(2), noisy));
            panel.series[0].label = QStringLiteral("measured");
            panel.series[1].label = QStringLiteral("set point");
            panel.series[2].label = QStringLiteral("noise");
            fig.panels.push_back(std::move(panel));
        }
        // WHEN it is rendered as PNG and SVG
        QElapsedTimer timer;
        timer.start();
        const auto pngBytes = figure::png(fig);
        const qint64 pngMs = timer.restart();
        const auto svgBytes = figure::svg(fig);
        const qint64 svgMs = timer.elapsed();
        QVERIFY(pngBytes.ok() && svgBytes.ok());
        qInfo("4 panels × 3 series × 360,000 points: PNG %lld ms, SVG %lld ms (%lld kB)", pngMs,
              svgMs, qint64(svgBytes.value().size() / 1024));
        // THEN both decode (the time is bench_report's to measure, not a test's)
        QImage decoded;
        QVERIFY(decoded.loadFromData(pngBytes.value(), "PNG"));
        QVERIFY(QSvgRenderer(svgBytes.value()).isValid());
    }

    void nonFinitePointsBreakTheLine()
    {
        Panel panel;
        panel.series.push_back(line(
            style::kPurple,
            { { 0, 0 }, { 1, 1 }, { kNaN, kNaN }, { 2, 0 }, { 3, 1 }, { kInf, 5 }, { 4, -kInf } }));
        panel.series.push_back(
            line(style::kSky, { { kNaN, 1 }, { 0.5, kInf } }, Series::Kind::Steps));
        panel.series.push_back(
            line(style::kSky, { { kNaN, 1 }, { kInf, kNaN } }, Series::Kind::Points));
        const Figure fig = onePanel(panel);
        const figure::PanelLayout axes = figure::layout(fig)[0];
        // The range is the finite points'.
        QCOMPARE(axes.x0, 0.0);
        QCOMPARE(axes.x1, 3.0);
        QCOMPARE(axes.y0, 0.0);
        QCOMPARE(axes.y1, 1.0);
        const QImage image = render(fig, QStringLiteral("png"));
        QVERIFY(!image.isNull());
        QVERIFY(colourNear(image, axes.toPixel(0.5, 0.5), style::kPurple));
        QVERIFY(colourNear(image, axes.toPixel(2.5, 0.5), style::kPurple));
        QVERIFY(!colourNear(image, axes.toPixel(1.5, 0.5), style::kPurple, 3));
        QVERIFY(QSvgRenderer(figure::svg(fig).value()).isValid());
    }

    void everyKindRendersAndDecodes()
    {
        Figure fig;
        fig.name = QStringLiteral("everything");
        fig.title = QStringLiteral("Everything");
        fig.caption = QStringLiteral("not drawn");
        fig.columns = 2;
        fig.size = { 1000, 700 };
        Panel a;
        a.title = QStringLiteral("lines");
        a.xTitle = QStringLiteral("time (s)");
        a.yTitle = QStringLiteral("force (N)");
        a.series.push_back(line(style::kBlue, { { 0, 1 }, { 1, 2 }, { 2, 1.5 } }));
        a.series.back().label = QStringLiteral("line");
        a.series.push_back(
            line(style::kOrange, { { 0, 0.5 }, { 1, 1 }, { 2, 0.2 } }, Series::Kind::Steps));
        a.series.back().dashed = true;
        a.series.back().label = QStringLiteral("steps");
        a.series.push_back(
            line(style::kGreen, { { 0.5, 1.2 }, { 1.5, 0.7 } }, Series::Kind::Points));
        a.series.back().label = QStringLiteral("points");
        a.rules.push_back({ Qt::Horizontal, 1.8, QStringLiteral("limit"), style::kLimit, true });
        a.rules.push_back({ Qt::Vertical, 1.0, QStringLiteral("contact"), style::kContact, false });
        a.spans.push_back({ 0.2, 0.9, QStringLiteral("mode A"), style::kYellow });
        a.flipX = true;
        Panel b;
        b.title = QStringLiteral("bars");
        b.xTitle = QStringLiteral("chamber");
        b.yTitle = QStringLiteral("error (mm)");
        b.bars.push_back({ 1.0, 2.0, 1.5, 2.6, style::kVermilion });
        b.bars.push_back({ 2.0, -1.0, -1.4, -0.5, style::kGreen });
        b.bars.push_back({ 3.0, 0.5, std::nullopt, 0.9, {} });
        b.flipY = true;
        Panel c;
        c.title = QStringLiteral("top view");
        c.equalAspect = true;
        c.circles.push_back({ QPointF(0, 0), 3.0, style::kError, true });
        c.series.push_back(line(style::kTrueTip, { { -2, -2 }, { 2, 2 } }));
        Panel d;
        d.title = QStringLiteral("photo");
        d.photo = QImage(320, 240, QImage::Format_RGB32);
        d.photo.fill(QColor(0x20, 0x80, 0x40));
        fig.panels = { a, b, c, d };

        const auto pngBytes = figure::png(fig);
        QVERIFY(pngBytes.ok());
        QImage image;
        QVERIFY(image.loadFromData(pngBytes.value()));
        QCOMPARE(image.size(), fig.size);
        const auto print = figure::png(fig, 2.0);
        QVERIFY(print.ok());
        QImage big;
        QVERIFY(big.loadFromData(print.value()));
        QCOMPARE(big.size(), fig.size * 2);

        const auto svgBytes = figure::svg(fig);
        QVERIFY(svgBytes.ok());
        QSvgRenderer renderer(svgBytes.value());
        QVERIFY(renderer.isValid());
        QCOMPARE(renderer.viewBox(), QRect(QPoint(0, 0), fig.size));
        QVERIFY(svgBytes.value().contains("<title>Everything</title>"));

        // The bars: coloured at their middles, the span a faint band.
        const auto layouts = figure::layout(fig);
        QCOMPARE(layouts.size(), std::size_t(4));
        QVERIFY(colourNear(image, layouts[1].toPixel(1.0, 1.0), style::kVermilion, 0, 2));
        QVERIFY(colourNear(image, layouts[1].toPixel(2.0, -0.3), style::kGreen, 0, 2));
        QVERIFY(
            colourNear(image, layouts[1].toPixel(3.0, 0.25), style::kBlue, 0, 2)); // the default
        // flipY: the negative bar above the positive one
        QVERIFY(layouts[1].toPixel(2.0, -1.0).y() < layouts[1].toPixel(1.0, 2.0).y());
        const QRgb band = image.pixel(layouts[0].toPixel(0.6, 0.1).toPoint());
        QVERIFY2(band != qRgb(255, 255, 255) && qBlue(band) > 180 && qRed(band) > 230,
                 qPrintable(QColor(band).name()));
        // The photo keeps its aspect and shows.
        const figure::PanelLayout &photo = layouts[3];
        QVERIFY(std::abs(photo.frame.width() / photo.frame.height() - 320.0 / 240.0) < 0.01);
        QVERIFY(colourNear(image, photo.toPixel(160, 120), QColor(0x20, 0x80, 0x40), 0, 2));
        QCOMPARE(photo.toPixel(0, 0), photo.frame.topLeft());

        // Refusals, as errors for a person.
        QVERIFY(!figure::png(fig, 0.0).ok());
        Figure empty = fig;
        empty.size = { 0, 0 };
        QVERIFY(!figure::png(empty).ok());
        QVERIFY(!figure::svg(empty).ok());
    }

    void flipsInvertTheAxes()
    {
        Panel panel;
        panel.series.push_back(line(style::kBlue, { { 0, 0 }, { 10, 5 } }));
        panel.flipX = true;
        panel.flipY = true;
        const figure::PanelLayout axes = figure::layout(onePanel(panel))[0];
        QCOMPARE(axes.toPixel(axes.x0, axes.y0), axes.frame.topRight());
        QCOMPARE(axes.toPixel(axes.x1, axes.y1), axes.frame.bottomLeft());
        panel.flipX = panel.flipY = false;
        const figure::PanelLayout plain = figure::layout(onePanel(panel))[0];
        QCOMPARE(plain.toPixel(plain.x0, plain.y0), plain.frame.bottomLeft());
    }

    void rangesComeFromTheContent_data()
    {
        QTest::addColumn<Panel>("panel");
        QTest::addColumn<double>("x0");
        QTest::addColumn<double>("x1");
        QTest::addColumn<double>("y0");
        QTest::addColumn<double>("y1");
        Panel p;
        p.series.push_back(line(style::kBlue, { { 0.3, -0.2 }, { 9.7, 4.1 } }));
        QTest::newRow("rounded out to whole ticks") << p << 0.0 << 10.0 << -1.0 << 5.0;
        p.xMin = 2.0;
        p.yMax = 4.1;
        QTest::newRow("fixed ends kept") << p << 2.0 << 10.0 << -1.0 << 4.1;
        p = {};
        QTest::newRow("empty") << p << 0.0 << 1.0 << 0.0 << 1.0;
        p.series.push_back(line(style::kBlue, { { 5, 5 }, { 5, 5 } }));
        QTest::newRow("one value: a unit about it") << p << 4.4 << 5.6 << 4.4 << 5.6;
        p = {};
        p.bars.push_back({ 1.0, 3.0, 2.0, 4.2, {} });
        p.bars.push_back({ 2.0, 1.0, {}, {}, {} });
        QTest::newRow("bars from 0, with their errors") << p << 0.5 << 2.5 << 0.0 << 5.0;
        p = {};
        p.circles.push_back({ QPointF(1, 1), 2.0, {}, false });
        QTest::newRow("circles with their radius") << p << -1.0 << 3.0 << -1.0 << 3.0;
        p = {};
        p.rules.push_back({ Qt::Vertical, 12.0, {}, {}, true });
        p.rules.push_back({ Qt::Horizontal, -3.0, {}, {}, true });
        p.spans.push_back({ 20.0, 30.0, {}, {} });
        QTest::newRow("rules and spans") << p << 10.0 << 30.0 << -3.6 << -2.4;
    }

    void rangesComeFromTheContent()
    {
        QFETCH(Panel, panel);
        QFETCH(double, x0);
        QFETCH(double, x1);
        QFETCH(double, y0);
        QFETCH(double, y1);
        const figure::PanelLayout axes = figure::layout(onePanel(panel))[0];
        QCOMPARE(axes.x0, x0);
        QCOMPARE(axes.x1, x1);
        QCOMPARE(axes.y0, y0);
        QCOMPARE(axes.y1, y1);
    }

    void tickNumbersAreCompact()
    {
        Panel panel;
        panel.series.push_back(line(style::kBlue, { { -1.0, -0.0001 }, { 1.0, 0.0004 } }));
        const auto bytes = figure::svg(onePanel(panel));
        QVERIFY(bytes.ok());
        const QByteArray &svg = bytes.value();
        for (const char *label :
             { ">-1<", ">-0.5<", ">0<", ">0.5<", ">1<", ">0.0004<", ">-0.0001<" })
            QVERIFY2(svg.contains(label), label);
        QVERIFY(!svg.contains(">-0<"));
        QVERIFY(!svg.contains(">0.0<"));
        QVERIFY(!svg.contains(">1.0<"));
    }

    void aLongLegendWrapsInsideItsFrame()
    {
        // GIVEN a narrow panel whose legend's labels are far wider than it
        Panel panel;
        panel.title = QStringLiteral("narrow");
        const QStringList words { QStringLiteral("alpha"),   QStringLiteral("bravo"),
                                  QStringLiteral("charlie"), QStringLiteral("delta"),
                                  QStringLiteral("echo"),    QStringLiteral("foxtrot"),
                                  QStringLiteral("golf"),    QStringLiteral("hotel"),
                                  QStringLiteral("india"),   QStringLiteral("juliett"),
                                  QStringLiteral("kilo"),    QStringLiteral("lima") };
        for (int s = 0; s < 3; ++s) {
            panel.series.push_back(
                line(style::chamberColour(s), { { 0, double(s) }, { 1, s + 1.0 } }));
            panel.series.back().label = words.mid(s * 4, 4).join(QLatin1Char(' '));
        }
        panel.series.push_back(line(style::kGrey, { { 0, 0 }, { 1, 0.5 } }));
        panel.series.back().label = QStringLiteral("Averyveryverylongwordwithnospacesatallinit");
        panel.series.push_back(line(style::kGrey, { { 0, 0 }, { 1, 0.2 } })); // not in the legend
        const Figure fig = onePanel(panel, { 260, 320 });
        const figure::PanelLayout axes = figure::layout(fig)[0];
        QVERIFY2(axes.frame.width() < 220, qPrintable(QString::number(axes.frame.width())));
        // WHEN it is drawn
        const auto bytes = figure::svg(fig);
        QVERIFY(bytes.ok());
        // THEN every word is there, none elided
        for (const QString &word : words)
            QVERIFY2(bytes.value().contains(word.toUtf8()), qPrintable(word));
        QVERIFY(!bytes.value().contains("\xE2\x80\xA6")); // …
        QString all;
        QXmlStreamReader xml(bytes.value());
        while (!xml.atEnd())
            if (xml.readNext() == QXmlStreamReader::Characters)
                all += xml.text();
        all.remove(QLatin1Char(' ')).remove(QLatin1Char('\n'));
        QVERIFY2(all.contains(QStringLiteral("Averyveryverylongwordwithnospacesatallinit")),
                 qPrintable(all));
        // and the legend stays inside the frame: nothing drawn just right of it
        const QImage image = render(fig, QStringLiteral("png"));
        for (int y = int(axes.frame.top()); y < int(axes.frame.bottom()); ++y)
            QCOMPARE(image.pixel(int(axes.frame.right()) + 2, y), qRgb(255, 255, 255));
    }

    void aLegendSitsInTheCornerAskedForWhereTheDataAreNot()
    {
        // GIVEN a line rising to the top right, and one falling to the bottom right
        for (const bool rising : { true, false }) {
            for (const bool below : { false, true }) {
                Panel panel;
                panel.series.push_back(line(style::kBlue, rising ? std::vector<QPointF> { { 0, 0 }, { 1, 1 } }
                                                                 : std::vector<QPointF> { { 0, 1 }, { 1, 0 } }));
                panel.series.back().label = QStringLiteral("the data");
                panel.legendBelow = below;
                const Figure fig = onePanel(panel, { 400, 300 });
                // WHEN it is laid out
                const QJsonObject p = figure::layoutJson(fig).value(QStringLiteral("panels")).toArray()[0].toObject();
                const QJsonArray b = p.value(QStringLiteral("legend")).toArray();
                QCOMPARE(b.size(), 4);
                const QRectF box(b[0].toDouble(), b[1].toDouble(), b[2].toDouble(), b[3].toDouble());
                const figure::PanelLayout axes = figure::layout(fig)[0];
                // THEN the legend is in the corner asked for when the line leaves it clear, in the
                // next clear one along the same edge when not; and never over the line
                const bool top = box.center().y() < axes.frame.center().y();
                const bool right = box.center().x() > axes.frame.center().x();
                QCOMPARE(top, !below);
                QCOMPARE(right, rising == below);
                for (int k = 0; k <= 200; ++k) {
                    const double x = k / 200.0;
                    const QPointF px = axes.toPixel(x, rising ? x : 1.0 - x);
                    QVERIFY2(!box.adjusted(-1, -1, 1, 1).contains(px), qPrintable(QStringLiteral("rising %1 below %2").arg(rising).arg(below)));
                }
            }
        }
    }

    void aFullPanelsLegendGoesOutsideAndStackedFramesLineUp()
    {
        // GIVEN three stacked panels, one filled by spans, with different y numbers
        Figure fig;
        fig.columns = 1;
        fig.size = { 900, 500 };
        Panel strip;
        strip.yNumbers = false;
        strip.spans.push_back({ 0.0, 10.0, QStringLiteral("all"), style::kBlue });
        strip.series.push_back(line(style::kBlue, {}));
        strip.series.back().label = QStringLiteral("a mode");
        Panel wide;
        wide.series.push_back(line(style::kBlack, { { 0, 0 }, { 10, 12345.0 } }));
        Panel narrow;
        narrow.series.push_back(line(style::kBlack, { { 0, 0 }, { 10, 1.0 } }));
        fig.panels = { strip, wide, narrow };
        // WHEN it is laid out
        const auto layouts = figure::layout(fig);
        const QJsonArray panels = figure::layoutJson(fig).value(QStringLiteral("panels")).toArray();
        // THEN the strip's legend is right of its frame, and every frame has the same left and right
        const QJsonArray b = panels[0].toObject().value(QStringLiteral("legend")).toArray();
        QCOMPARE(b.size(), 4);
        QVERIFY(b[0].toDouble() >= layouts[0].frame.right());
        for (const auto &l : layouts) {
            QCOMPARE(l.frame.left(), layouts[0].frame.left());
            QCOMPARE(l.frame.right(), layouts[0].frame.right());
        }
    }

    void aYTitleLongerThanItsStripIsWrittenLevelClearOfItsNeighbours()
    {
        // GIVEN thin strips stacked over a plot, one strip's title longer than the strip is
        // high (a German report's "Sicherheitsereignisse")
        Figure fig;
        fig.columns = 1;
        fig.size = { 900, 420 };
        Panel plot;
        plot.yTitle = QStringLiteral("Druck (kPa)");
        plot.heightShare = 2.5;
        plot.series.push_back(line(style::kBlack, { { 0, 0 }, { 10, 40.0 } }));
        fig.panels.clear();
        for (const QString &title : { QStringLiteral("Läufe"), QStringLiteral("Sicherheitsereignisse") }) {
            Panel strip;
            strip.yTitle = title;
            strip.yNumbers = false;
            strip.heightShare = 0.4;
            strip.spans.push_back({ 0.0, 10.0, QStringLiteral("1"), style::kBlue });
            fig.panels.push_back(strip);
        }
        fig.panels.push_back(plot);
        // WHEN it is laid out
        const QJsonArray panels = figure::layoutJson(fig).value(QStringLiteral("panels")).toArray();
        auto rect = [](const QJsonValue &v) {
            const QJsonArray a = v.toArray();
            return QRectF(a[0].toDouble(), a[1].toDouble(), a[2].toDouble(), a[3].toDouble());
        };
        // THEN every y title is left of its frame, within its own panel's height, and none
        // overlaps another; the long one is level (wider than high), the plot's turned
        std::vector<QRectF> titles;
        for (const QJsonValue &v : panels) {
            const QJsonObject p = v.toObject();
            const QRectF title = rect(p.value(QStringLiteral("yTitle"))), frame = rect(p.value(QStringLiteral("frame")));
            QVERIFY2(title.right() <= frame.left() + 0.5, qPrintable(p.value(QStringLiteral("title")).toString()));
            QVERIFY(title.left() >= 0.0);
            for (const QRectF &other : titles)
                QVERIFY(!title.intersects(other));
            titles.push_back(title);
        }
        QVERIFY(titles[1].width() > titles[1].height());
        QVERIFY(titles[2].height() > titles[2].width());
        QVERIFY(titles[1].top() >= rect(panels[0].toObject().value(QStringLiteral("frame"))).bottom());
    }

    void ruleLabelsStayClearOfTheData()
    {
        // GIVEN a steep curve with a median and a p95 line across it, as the trace's CDF has
        Panel panel;
        std::vector<QPointF> cdf;
        for (int k = 0; k <= 100; ++k)
            cdf.emplace_back(0.1 + 0.4 * std::pow(k / 100.0, 0.3), k / 100.0);
        panel.series.push_back(line(style::kBlue, cdf));
        panel.series.back().label = QStringLiteral("trace");
        panel.rules.push_back({ Qt::Vertical, 0.42, QStringLiteral("median 0.42"), style::kBlack });
        panel.rules.push_back({ Qt::Vertical, 0.48, QStringLiteral("p95 0.48"), style::kGrey });
        panel.rules.push_back({ Qt::Horizontal, 0.5, QStringLiteral("half"), style::kGrey });
        const Figure fig = onePanel(panel, { 500, 320 });
        // WHEN it is laid out
        const figure::PanelLayout axes = figure::layout(fig)[0];
        const QJsonObject p = figure::layoutJson(fig).value(QStringLiteral("panels")).toArray()[0].toObject();
        const QJsonArray labels = p.value(QStringLiteral("labels")).toArray();
        QCOMPARE(labels.size(), 3);
        std::vector<QRectF> boxes;
        for (const QJsonValue &v : labels) {
            const QJsonArray a = v.toArray();
            boxes.emplace_back(a[0].toDouble(), a[1].toDouble(), a[2].toDouble(), a[3].toDouble());
        }
        const QJsonArray l = p.value(QStringLiteral("legend")).toArray();
        boxes.emplace_back(l[0].toDouble(), l[1].toDouble(), l[2].toDouble(), l[3].toDouble());
        // THEN no label and no legend is over a point of the curve, or over another label
        for (std::size_t i = 0; i < boxes.size(); ++i) {
            QVERIFY(axes.frame.contains(boxes[i]));
            for (const QPointF &c : cdf)
                QVERIFY2(!boxes[i].contains(axes.toPixel(c.x(), c.y())), qPrintable(QString::number(i)));
            for (std::size_t j = i + 1; j < boxes.size(); ++j)
                QVERIFY(!boxes[i].intersects(boxes[j]));
        }
    }

    void layoutJsonIsLayout()
    {
        Figure fig;
        fig.columns = 2;
        fig.size = { 900, 700 };
        for (int i = 0; i < 3; ++i) {
            Panel p;
            p.title = QStringLiteral("panel %1").arg(i);
            p.series.push_back(line(style::kBlue, { { 0, 0 }, { 1.0 + i, 10.0 * i + 1 } }));
            p.flipX = i == 1;
            p.flipY = i == 2;
            fig.panels.push_back(p);
        }
        const auto layouts = figure::layout(fig);
        const QJsonArray panels = figure::layoutJson(fig).value(QStringLiteral("panels")).toArray();
        QCOMPARE(panels.size(), 3);
        for (int i = 0; i < 3; ++i) {
            const figure::PanelLayout &l = layouts[std::size_t(i)];
            const QJsonObject p = panels[i].toObject();
            QCOMPARE(p.value(QStringLiteral("title")).toString(), fig.panels[std::size_t(i)].title);
            const QJsonArray frame = p.value(QStringLiteral("frame")).toArray();
            QCOMPARE(QRectF(frame[0].toDouble(), frame[1].toDouble(), frame[2].toDouble(),
                            frame[3].toDouble()),
                     l.frame);
            QCOMPARE(p.value(QStringLiteral("x")).toArray()[0].toDouble(), l.x0);
            QCOMPARE(p.value(QStringLiteral("x")).toArray()[1].toDouble(), l.x1);
            QCOMPARE(p.value(QStringLiteral("y")).toArray()[0].toDouble(), l.y0);
            QCOMPARE(p.value(QStringLiteral("y")).toArray()[1].toDouble(), l.y1);
            QCOMPARE(p.value(QStringLiteral("flipX")).toBool(), l.flipX);
            QCOMPARE(p.value(QStringLiteral("flipY")).toBool(), l.flipY);
        }
        // Two columns: the third panel under the first, inside the figure.
        QVERIFY(layouts[2].frame.left() < layouts[1].frame.left());
        QVERIFY(layouts[2].frame.top() > layouts[0].frame.bottom());
        for (const auto &l : layouts)
            QVERIFY(QRectF(QPointF(0, 0), QSizeF(fig.size)).contains(l.frame));
    }

    void theActuatorPlotStillRenders()
    {
        ActuatorPlot plot;
        plot.title = QStringLiteral("actuator");
        for (int i = 0; i < 3; ++i) {
            ChamberPanel &c = plot.chambers[std::size_t(i)];
            for (int k = 0; k <= 12; ++k) {
                c.measured.push_back({ 5.0 * k, 0.4 * k + 0.1 * i, true });
                c.measured.push_back({ 5.0 * k, 0.4 * k + 0.3, false });
            }
            c.before = [](double kPa) { return 0.35 * kPa / 5.0; };
            c.after = [i](double kPa) { return (0.4 + 0.01 * i) * kPa / 5.0; };
        }
        // The figure for a report's page: three chamber panels from 0 kPa and 0 mm.
        const Figure fig = actuatorPlotFigure(plot);
        QCOMPARE(fig.size, actuatorPlotSize());
        QCOMPARE(fig.panels.size(), std::size_t(3));
        for (const figure::PanelLayout &axes : figure::layout(fig)) {
            QCOMPARE(axes.x0, 0.0);
            QCOMPARE(axes.x1, 60.0);
            QCOMPARE(axes.y0, 0.0);
        }
        // A pump that overshot the sweep's top a little: the axis ends at the next 5 kPa, not
        // at the next whole tick (80).
        ActuatorPlot overshot = plot;
        overshot.chambers[0].measured.push_back({ 60.3, 4.9, true });
        overshot.chambers[1].measured.push_back({ 0.0, -0.2, false }); // and a stack a little short
        const auto overshotAxes = figure::layout(actuatorPlotFigure(overshot));
        QCOMPARE(overshotAxes[0].x1, 65.0);
        QCOMPARE(overshotAxes[1].x1, 60.0);
        QCOMPARE(overshotAxes[0].y0, 0.0);
        QCOMPARE(overshotAxes[1].y0, -1.0);
        const auto png = renderActuatorPlot(plot, QStringLiteral("png"));
        QVERIFY(png.ok());
        QImage image;
        QVERIFY(image.loadFromData(png.value()));
        QCOMPARE(image.size(), actuatorPlotSize());
        int vermilion = 0;
        for (int y = 0; y < image.height(); ++y)
            for (int x = 0; x < image.width(); ++x)
                vermilion += image.pixel(x, y) == style::kVermilion.rgb();
        QVERIFY2(vermilion > 300, qPrintable(QString::number(vermilion)));
        const auto svg = renderActuatorPlot(plot, QStringLiteral("svg"));
        QVERIFY(svg.ok());
        QVERIFY(QSvgRenderer(svg.value()).isValid());
        for (const char *text :
             { "Chamber 1", "Chamber 3", "pressure (kPa)", "displacement (mm)", "model after" })
            QVERIFY2(svg.value().contains(text), text);
        const auto gif = renderActuatorPlot(plot, QStringLiteral("gif"));
        QVERIFY(!gif.ok());
        QVERIFY(
            QString::fromStdString(gif.error()).contains(QStringLiteral("a plot is .png or .svg")));
        // paintActuatorPlot draws the same figure into a painter of the caller's.
        QImage painted(actuatorPlotSize(), QImage::Format_RGB32);
        painted.fill(Qt::black);
        QPainter painter(&painted);
        paintActuatorPlot(painter, plot);
        painter.end();
        QCOMPARE(painted, image);
    }
};

QTEST_MAIN(TestFigure)
#include "tst_figure.moc"
