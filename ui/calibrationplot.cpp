// SPDX-License-Identifier: BSD-3-Clause
#include "calibrationplot.h"

#include <QBuffer>
#include <QImage>
#include <QPainter>
#include <QPainterPath>
#include <QSvgGenerator>

#include <algorithm>
#include <cmath>

namespace coil::ui {

namespace {

// Okabe–Ito: told apart with every common colour-vision deficiency.
const QColor kRising(0x00, 0x72, 0xB2);  // blue
const QColor kFalling(0xE6, 0x9F, 0x00); // orange
const QColor kBefore(0x99, 0x99, 0x99);  // grey
const QColor kAfter(0xD5, 0x5E, 0x00);   // vermilion
const QColor kBand(0xF0, 0xE4, 0x42, 60); // yellow, faint

constexpr int kWidth = 1500;
constexpr int kHeight = 520;

/// A tick step of 1, 2 or 5 × 10^k giving about `count` ticks over `span`.
double niceStep(double span, int count)
{
    const double raw = span / std::max(count, 1);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (raw <= m * magnitude)
            return m * magnitude;
    return 10.0 * magnitude;
}

void drawPanel(QPainter &p, const QRectF &area, int chamber, const ChamberPanel &panel, const ActuatorPlot &plot)
{
    const QRectF frame = area.adjusted(62, 34, -12, -46);
    double yMax = 1.0;
    for (const auto &m : panel.measured)
        yMax = std::max(yMax, m.displacementMm);
    for (double kPa = 0.0; kPa <= plot.maxKPa; kPa += plot.maxKPa / 50.0) {
        if (panel.before)
            yMax = std::max(yMax, panel.before(kPa));
        if (panel.after)
            yMax = std::max(yMax, panel.after(kPa));
    }
    const double yStep = niceStep(yMax, 6);
    yMax = std::ceil(yMax / yStep) * yStep;
    const double xStep = niceStep(plot.maxKPa, 6);
    const double xMax = std::ceil(plot.maxKPa / xStep) * xStep;
    auto at = [&](double kPa, double mm) {
        return QPointF(frame.left() + frame.width() * kPa / xMax, frame.bottom() - frame.height() * mm / yMax);
    };

    p.fillRect(QRectF(at(0.0, yMax), at(std::min(plot.stictionBelowKPa, xMax), 0.0)), kBand);
    QFont font = p.font();
    font.setPixelSize(13);
    p.setFont(font);
    p.setPen(QPen(QColor(0xDD, 0xDD, 0xDD), 1.0));
    for (double x = 0.0; x <= xMax + 1e-9; x += xStep)
        p.drawLine(at(x, 0.0), at(x, yMax));
    for (double y = 0.0; y <= yMax + 1e-9; y += yStep)
        p.drawLine(at(0.0, y), at(xMax, y));
    p.setPen(QPen(Qt::black, 1.2));
    p.drawRect(frame);
    for (double x = 0.0; x <= xMax + 1e-9; x += xStep)
        p.drawText(QRectF(at(x, 0.0) + QPointF(-30, 4), QSizeF(60, 18)), Qt::AlignHCenter | Qt::AlignTop,
                   QString::number(x, 'g', 4));
    for (double y = 0.0; y <= yMax + 1e-9; y += yStep)
        p.drawText(QRectF(at(0.0, y) + QPointF(-58, -9), QSizeF(52, 18)), Qt::AlignRight | Qt::AlignVCenter,
                   QString::number(y, 'g', 4));
    p.drawText(QRectF(frame.left(), frame.bottom() + 22, frame.width(), 20), Qt::AlignHCenter,
               QStringLiteral("chamber %1 pressure (kPa)").arg(chamber + 1));
    p.save();
    p.translate(area.left() + 14, frame.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-frame.height() / 2, -10, frame.height(), 20), Qt::AlignHCenter,
               QStringLiteral("displacement (mm)"));
    p.restore();
    font.setBold(true);
    p.setFont(font);
    p.drawText(QRectF(frame.left(), area.top() + 8, frame.width(), 20), Qt::AlignHCenter,
               QStringLiteral("Chamber %1").arg(chamber + 1));
    font.setBold(false);
    p.setFont(font);

    p.save();
    p.setClipRect(frame);
    p.setRenderHint(QPainter::Antialiasing);
    auto curve = [&](const std::function<double(double)> &f, const QColor &colour, Qt::PenStyle style) {
        if (!f)
            return;
        QPainterPath path;
        for (int i = 0; i <= 200; ++i) {
            const double kPa = plot.maxKPa * i / 200.0;
            i == 0 ? path.moveTo(at(kPa, f(kPa))) : path.lineTo(at(kPa, f(kPa)));
        }
        p.setPen(QPen(colour, 2.2, style));
        p.setBrush(Qt::NoBrush);
        p.drawPath(path);
    };
    curve(panel.before, kBefore, Qt::DashLine);
    curve(panel.after, kAfter, Qt::SolidLine);
    for (const auto &m : panel.measured) {
        const QColor colour = m.rising ? kRising : kFalling;
        p.setPen(QPen(colour, 1.4));
        p.setBrush(m.rising ? QBrush(colour) : QBrush(Qt::white));
        p.drawEllipse(at(m.pressureKPa, m.displacementMm), 3.4, 3.4);
    }
    p.restore();
}

void drawLegend(QPainter &p, const QRectF &area)
{
    struct Entry {
        QString text;
        QColor colour;
        bool point;
        bool filled;
        Qt::PenStyle style;
    };
    const Entry entries[] = {
        {QStringLiteral("measured, rising"), kRising, true, true, Qt::SolidLine},
        {QStringLiteral("measured, falling"), kFalling, true, false, Qt::SolidLine},
        {QStringLiteral("model before"), kBefore, false, false, Qt::DashLine},
        {QStringLiteral("model after"), kAfter, false, false, Qt::SolidLine},
        {QStringLiteral("stiction band"), kBand, false, false, Qt::NoPen},
    };
    QFont font = p.font();
    font.setPixelSize(13);
    p.setFont(font);
    double x = area.left();
    for (const Entry &e : entries) {
        const QPointF mid(x + 14, area.center().y());
        p.setRenderHint(QPainter::Antialiasing);
        if (e.point) {
            p.setPen(QPen(e.colour, 1.4));
            p.setBrush(e.filled ? QBrush(e.colour) : QBrush(Qt::white));
            p.drawEllipse(mid, 3.4, 3.4);
        } else if (e.style == Qt::NoPen) {
            p.fillRect(QRectF(mid - QPointF(12, 7), QSizeF(24, 14)), e.colour);
        } else {
            p.setPen(QPen(e.colour, 2.2, e.style));
            p.drawLine(mid - QPointF(12, 0), mid + QPointF(12, 0));
        }
        p.setPen(Qt::black);
        const QRectF text(x + 32, area.top(), 170, area.height());
        p.drawText(text, Qt::AlignLeft | Qt::AlignVCenter, e.text);
        x += 34 + p.fontMetrics().horizontalAdvance(e.text) + 24;
    }
}

void draw(QPainter &p, const ActuatorPlot &plot)
{
    p.fillRect(QRect(0, 0, kWidth, kHeight), Qt::white);
    QFont font(QStringLiteral("DejaVu Sans"));
    font.setPixelSize(15);
    font.setBold(true);
    p.setFont(font);
    p.setPen(Qt::black);
    p.drawText(QRectF(0, 6, kWidth, 22), Qt::AlignHCenter, plot.title);
    font.setBold(false);
    p.setFont(font);
    const double panelWidth = kWidth / 3.0;
    for (int i = 0; i < 3; ++i)
        drawPanel(p, QRectF(i * panelWidth, 26, panelWidth, kHeight - 70), i, plot.chambers[i], plot);
    drawLegend(p, QRectF(70, kHeight - 38, kWidth - 80, 30));
}

} // namespace

QSize actuatorPlotSize()
{
    return {kWidth, kHeight};
}

void paintActuatorPlot(QPainter &painter, const ActuatorPlot &plot)
{
    draw(painter, plot);
}

Result<QByteArray> renderActuatorPlot(const ActuatorPlot &plot, const QString &format)
{
    QByteArray bytes;
    QBuffer buffer(&bytes);
    buffer.open(QIODevice::WriteOnly);
    if (format == QLatin1String("svg")) {
        QSvgGenerator svg;
        svg.setOutputDevice(&buffer);
        svg.setSize(QSize(kWidth, kHeight));
        svg.setViewBox(QRect(0, 0, kWidth, kHeight));
        svg.setTitle(plot.title);
        QPainter painter(&svg);
        draw(painter, plot);
        painter.end();
        return bytes;
    }
    if (format != QLatin1String("png"))
        return Error{"a plot is .png or .svg, not ." + format.toStdString()};
    QImage image(kWidth, kHeight, QImage::Format_RGB32);
    QPainter painter(&image);
    draw(painter, plot);
    painter.end();
    if (!image.save(&buffer, "PNG"))
        return Error{"the plot could not be encoded as PNG"};
    return bytes;
}

} // namespace coil::ui
