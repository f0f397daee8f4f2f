// SPDX-License-Identifier: BSD-3-Clause
#include "sweepplot.h"

#include "plotaxes.h"

#include <QPainter>
#include <QPainterPath>

#include <array>

namespace coil::ui {

namespace {

const std::array<QColor, 4> kGroupColours{plot::kBlue, plot::kVermilion, plot::kGreen, plot::kPurple};

/// The pressure a group sweeps: all together, their mean; chamber i alone, its own.
double sweptKPa(const BenchObservation &o)
{
    return o.group >= 1 && o.group <= 3 ? o.pressuresKPa(o.group - 1) : o.pressuresKPa.mean();
}

} // namespace

SweepPlot::SweepPlot(QWidget *parent) : QWidget(parent)
{
    setMinimumSize(360, 220);
    setObjectName(QStringLiteral("sweepPlot"));
}

void SweepPlot::setMaxKPa(double kPa)
{
    m_maxKPa = kPa;
    update();
}

void SweepPlot::setObservations(const std::vector<BenchObservation> &observations)
{
    m_observations = observations;
    update();
}

std::vector<std::vector<QPointF>> SweepPlot::points() const
{
    std::vector<std::vector<QPointF>> out(4);
    std::array<const BenchObservation *, 4> first{};
    for (const BenchObservation &o : m_observations) {
        if (o.group < 0 || o.group > 3)
            continue;
        if (!first[o.group])
            first[o.group] = &o;
        out[o.group].push_back({sweptKPa(o), (o.tipTrackerMm - first[o.group]->tipTrackerMm).norm()});
    }
    return out;
}

void SweepPlot::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), Qt::white);
    QFont font = p.font();
    font.setPixelSize(12);
    p.setFont(font);
    const auto groups = points();
    double yMax = 1.0;
    for (const auto &g : groups)
        for (const QPointF &q : g)
            yMax = std::max(yMax, q.y());
    plot::Axes a;
    a.frame = QRectF(rect()).adjusted(64, 30, -14, -42);
    a.x1 = m_maxKPa;
    a.y1 = yMax;
    const double xStep = plot::roundOut(a.x0, a.x1, 6);
    const double yStep = plot::roundOut(a.y0, a.y1, 5);
    plot::drawAxes(p, a, xStep, yStep, tr("swept pressure (kPa)"), tr("tip displacement (mm)"));

    // The legend, across the top.
    const QString names[] = {tr("all chambers"), tr("chamber 1"), tr("chamber 2"), tr("chamber 3")};
    p.setRenderHint(QPainter::Antialiasing);
    double x = a.frame.left();
    for (int g = 0; g < 4; ++g) {
        p.setPen(QPen(kGroupColours[g], 1.4));
        p.setBrush(kGroupColours[g]);
        p.drawEllipse(QPointF(x + 6, 14), 3.5, 3.5);
        p.setPen(Qt::black);
        const int w = p.fontMetrics().horizontalAdvance(names[g]);
        p.drawText(QRectF(x + 14, 4, w + 4, 20), Qt::AlignLeft | Qt::AlignVCenter, names[g]);
        x += w + 34;
    }

    p.save();
    p.setClipRect(a.frame.adjusted(-4, -4, 4, 4));
    std::array<std::size_t, 4> seen{};
    for (const BenchObservation &o : m_observations) {
        if (o.group < 0 || o.group > 3)
            continue;
        const QPointF here = a.at(groups[o.group][seen[o.group]].x(), groups[o.group][seen[o.group]].y());
        if (seen[o.group] > 0) {
            const QPointF &prev = groups[o.group][seen[o.group] - 1];
            p.setPen(QPen(kGroupColours[o.group], 1.2));
            p.drawLine(a.at(prev.x(), prev.y()), here);
        }
        ++seen[o.group];
        p.setPen(QPen(kGroupColours[o.group], 1.4));
        p.setBrush(o.rising ? QBrush(kGroupColours[o.group]) : QBrush(Qt::white));
        p.drawEllipse(here, 3.4, 3.4);
    }
    p.restore();
}

} // namespace coil::ui
