// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// What the calibration wizards' small plots share: nice tick steps and a framed pair of axes
// with their titles and units, drawn with QPainter on white (as ui/figures/calibrationplot.cpp).

#include "ui/figures/figurestyle.h"

#include <QColor>
#include <QPainter>
#include <QRectF>
#include <QString>

#include <algorithm>
#include <cmath>

namespace coil::ui::plot {

// The figures' one palette (ui/figures/figurestyle.h).
inline const QColor kBlue = style::kBlue;
inline const QColor kOrange = style::kOrange;
inline const QColor kVermilion = style::kVermilion;
inline const QColor kGreen = style::kGreen;
inline const QColor kPurple = style::kPurple;
inline const QColor kSky = style::kSky;
inline const QColor kGrey = style::kGrey;

/// A tick step of 1, 2 or 5 × 10^k giving about `count` ticks over `span` (the figures'
/// too: ui/figures/figure.cpp).
inline double niceStep(double span, int count)
{
    const double raw = std::max(span, 1e-300) / std::max(count, 1);
    const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (raw <= m * magnitude * (1.0 + 1e-9))
            return m * magnitude;
    return 10.0 * magnitude;
}

/// The data range [lo, hi] on `frame`, x and y; maps values to the widget.
struct Axes {
    QRectF frame;
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    QPointF at(double x, double y) const
    {
        return {frame.left() + frame.width() * (x - x0) / (x1 - x0), frame.bottom() - frame.height() * (y - y0) / (y1 - y0)};
    }
};

/// Rounds [lo, hi] out to whole ticks; returns the step.
inline double roundOut(double &lo, double &hi, int ticks)
{
    if (!(hi > lo))
        hi = lo + 1.0;
    const double step = niceStep(hi - lo, ticks);
    lo = std::floor(lo / step + 1e-9) * step;
    hi = std::ceil(hi / step - 1e-9) * step;
    return step;
}

/// White ground, grid, frame, tick labels and the axes' titles (units in them).
inline void drawAxes(QPainter &p, const Axes &a, double xStep, double yStep, const QString &xTitle,
                     const QString &yTitle)
{
    p.setPen(QPen(QColor(0xDD, 0xDD, 0xDD), 1.0));
    for (double x = a.x0; x <= a.x1 + 1e-9; x += xStep)
        p.drawLine(a.at(x, a.y0), a.at(x, a.y1));
    for (double y = a.y0; y <= a.y1 + 1e-9; y += yStep)
        p.drawLine(a.at(a.x0, y), a.at(a.x1, y));
    p.setPen(QPen(Qt::black, 1.0));
    p.setBrush(Qt::NoBrush);
    p.drawRect(a.frame);
    for (double x = a.x0; x <= a.x1 + 1e-9; x += xStep)
        p.drawText(QRectF(a.at(x, a.y0) + QPointF(-30, 3), QSizeF(60, 16)), Qt::AlignHCenter | Qt::AlignTop,
                   QString::number(std::abs(x) < 1e-9 ? 0.0 : x, 'g', 4));
    for (double y = a.y0; y <= a.y1 + 1e-9; y += yStep)
        p.drawText(QRectF(a.at(a.x0, y) + QPointF(-48, -8), QSizeF(44, 16)), Qt::AlignRight | Qt::AlignVCenter,
                   QString::number(std::abs(y) < 1e-9 ? 0.0 : y, 'g', 4));
    p.drawText(QRectF(a.frame.left(), a.frame.bottom() + 18, a.frame.width(), 18), Qt::AlignHCenter, xTitle);
    p.save();
    p.translate(a.frame.left() - 50, a.frame.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-a.frame.height() / 2, -16, a.frame.height(), 18), Qt::AlignHCenter, yTitle);
    p.restore();
}

} // namespace coil::ui::plot
