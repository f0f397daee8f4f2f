// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/sweepplot.h"

#include "ui/figures/plotaxes.h"

#include <QPainter>
#include <QPainterPath>

#include <array>

namespace coil::ui {

namespace {

constexpr int kGroups = 7; ///< all together, each alone, each pair (app/calibration/calibrationrun.h)
const std::array<QColor, kGroups> kGroupColours{plot::kBlue,   plot::kVermilion, plot::kGreen, plot::kPurple,
                                                plot::kOrange, plot::kSky,       Qt::black};

/// The pressure a group sweeps: all together, their mean; chamber i alone, its own; a pair,
/// the mean of the two (the third holds the bias).
double sweptKPa(const BenchObservation &o)
{
    if (o.group >= 1 && o.group <= 3)
        return o.pressuresKPa(o.group - 1);
    if (o.group >= 4 && o.group <= 6)
        return (o.pressuresKPa.sum() - o.pressuresKPa(o.group - 4)) / 2.0;
    return o.pressuresKPa.mean();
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
    std::vector<std::vector<QPointF>> out(kGroups);
    std::array<const BenchObservation *, kGroups> first{};
    for (const BenchObservation &o : m_observations) {
        if (o.group < 0 || o.group >= kGroups)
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
    // The legend, across the top, in as many rows as it takes.
    const QString names[kGroups] = {tr("all chambers"), tr("chamber 1"),    tr("chamber 2"),   tr("chamber 3"),
                                    tr("chambers 2+3"), tr("chambers 1+3"), tr("chambers 1+2")};
    std::array<QPointF, kGroups> legendAt;
    double x = 64.0, y = 14.0;
    for (int g = 0; g < kGroups; ++g) {
        const int w = p.fontMetrics().horizontalAdvance(names[g]);
        if (x + w + 20 > width() - 14 && x > 64.0) {
            x = 64.0;
            y += 16.0;
        }
        legendAt[g] = QPointF(x, y);
        x += w + 34;
    }
    plot::Axes a;
    a.frame = QRectF(rect()).adjusted(64, y + 16, -14, -42);
    a.x1 = m_maxKPa;
    a.y1 = yMax;
    const double xStep = plot::roundOut(a.x0, a.x1, 6);
    const double yStep = plot::roundOut(a.y0, a.y1, 5);
    plot::drawAxes(p, a, xStep, yStep, tr("swept pressure (kPa)"), tr("tip displacement (mm)"));

    p.setRenderHint(QPainter::Antialiasing);
    for (int g = 0; g < kGroups; ++g) {
        const QPointF at = legendAt[g];
        p.setPen(QPen(kGroupColours[g], 1.4));
        p.setBrush(kGroupColours[g]);
        p.drawEllipse(at + QPointF(6, 0), 3.5, 3.5);
        p.setPen(Qt::black);
        const int w = p.fontMetrics().horizontalAdvance(names[g]);
        p.drawText(QRectF(at.x() + 14, at.y() - 10, w + 4, 20), Qt::AlignLeft | Qt::AlignVCenter, names[g]);
    }

    p.save();
    p.setClipRect(a.frame.adjusted(-4, -4, 4, 4));
    std::array<std::size_t, kGroups> seen{};
    for (const BenchObservation &o : m_observations) {
        if (o.group < 0 || o.group >= kGroups)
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
