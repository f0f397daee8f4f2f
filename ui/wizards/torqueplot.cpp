// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/torqueplot.h"

#include "ui/figures/plotaxes.h"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace coil::ui {

TorquePlot::TorquePlot(QWidget *parent) : QWidget(parent)
{
    setMinimumSize(320, 220); // the wizard within a 1024 px screen, in German too
    setObjectName(QStringLiteral("torquePlot"));
}

void TorquePlot::setResult(const TorqueResultView &view)
{
    m_view = view;
    update();
}

void TorquePlot::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), Qt::white);
    QFont font = p.font();
    font.setPixelSize(12);
    p.setFont(font);

    // The range: the pairs, the curve and the preload; an empty plot shows a bench's usual span.
    double x0 = 1e300, x1 = -1e300, y0 = 0.0, y1 = m_view.preloadNmm * 1.2;
    auto include = [&](double x, double y) {
        x0 = std::min(x0, x);
        x1 = std::max(x1, x);
        y0 = std::min(y0, y);
        y1 = std::max(y1, y);
    };
    for (const auto &pair : m_view.pairs)
        include(pair.counts, pair.torqueNmm);
    for (const QPointF &q : m_view.curve)
        include(q.x(), q.y());
    if (x0 > x1) {
        x0 = 500.0;
        x1 = 600.0;
    }
    const double pad = std::max(0.05 * (x1 - x0), 2.0);
    plot::Axes a;
    a.frame = QRectF(rect()).adjusted(64, 30, -14, -42);
    a.x0 = x0 - pad;
    a.x1 = x1 + pad;
    a.y0 = y0;
    a.y1 = y1;
    const double xStep = plot::roundOut(a.x0, a.x1, 5);
    const double yStep = plot::roundOut(a.y0, a.y1, 5);
    plot::drawAxes(p, a, xStep, yStep, tr("Hall counts (ADC counts)"), tr("reference torque (N·mm)"));

    // The legend, across the top.
    p.setRenderHint(QPainter::Antialiasing);
    const QString names[] = {tr("captured pairs"), tr("fit, degree %1").arg(m_view.degree), tr("tissue preload")};
    const QColor colours[] = {plot::kBlue, plot::kVermilion, plot::kGrey};
    double x = a.frame.left();
    for (int k = 0; k < 3; ++k) {
        if (k == 0) {
            p.setPen(QPen(colours[k], 1.4));
            p.setBrush(colours[k]);
            p.drawEllipse(QPointF(x + 6, 14), 3.5, 3.5);
        } else {
            p.setPen(QPen(colours[k], 2.0, k == 2 ? Qt::DashLine : Qt::SolidLine));
            p.drawLine(QPointF(x, 14), QPointF(x + 12, 14));
        }
        p.setPen(Qt::black);
        const int w = p.fontMetrics().horizontalAdvance(names[k]);
        p.drawText(QRectF(x + 16, 4, w + 4, 20), Qt::AlignLeft | Qt::AlignVCenter, names[k]);
        x += w + 28;
    }

    p.save();
    p.setClipRect(a.frame.adjusted(-4, -4, 4, 4));
    p.setPen(QPen(plot::kGrey, 1.2, Qt::DashLine));
    p.drawLine(a.at(a.x0, m_view.preloadNmm), a.at(a.x1, m_view.preloadNmm));
    if (m_view.curve.size() >= 2) {
        QPainterPath path(a.at(m_view.curve.front().x(), m_view.curve.front().y()));
        for (const QPointF &q : m_view.curve)
            path.lineTo(a.at(q.x(), q.y()));
        p.setPen(QPen(plot::kVermilion, 2.0));
        p.setBrush(Qt::NoBrush);
        p.drawPath(path);
    }
    p.setPen(QPen(plot::kBlue, 1.4));
    p.setBrush(plot::kBlue);
    for (const auto &pair : m_view.pairs)
        p.drawEllipse(a.at(pair.counts, pair.torqueNmm), 3.6, 3.6);
    p.restore();
}

} // namespace coil::ui
