// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/tipmap.h"

#include "ui/figures/plotaxes.h"

#include <QFontMetricsF>
#include <QLineF>
#include <QPainter>

#include <algorithm>
#include <limits>
#include <vector>

namespace coil::ui {

TipMap::TipMap(QWidget *parent) : QWidget(parent)
{
    setMinimumSize(300, 240);
    setObjectName(QStringLiteral("tipMap"));
}

void TipMap::setTips(const std::vector<Eigen::Vector3d> &plannedMm, const std::vector<Eigen::Vector3d> &modelMm,
                     const std::vector<Eigen::Vector3d> &trackedMm)
{
    m_planned = plannedMm;
    m_model = modelMm;
    m_tracked = trackedMm;
    update();
}

void TipMap::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), Qt::white);
    QFont font = p.font();
    font.setPixelSize(12);
    p.setFont(font);
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    for (const auto *set : {&m_planned, &m_model, &m_tracked})
        for (const Eigen::Vector3d &v : *set) {
            if (!v.allFinite())
                continue;
            x0 = std::min(x0, v.x());
            x1 = std::max(x1, v.x());
            y0 = std::min(y0, v.y());
            y1 = std::max(y1, v.y());
        }
    if (!std::isfinite(x0)) {
        x0 = y0 = -10.0;
        x1 = y1 = 10.0;
    }
    // Equal scales: the wider span sets both, centred.
    QRectF frame = QRectF(rect()).adjusted(64, 30, -14, -42);
    const double span = std::max({x1 - x0, y1 - y0, 2.0}) * 1.1;
    const double perMm = std::min(frame.width(), frame.height()) / span;
    const double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
    plot::Axes a;
    a.x0 = cx - frame.width() / perMm / 2;
    a.x1 = cx + frame.width() / perMm / 2;
    a.y0 = cy - frame.height() / perMm / 2;
    a.y1 = cy + frame.height() / perMm / 2;
    const double step = plot::niceStep(span, 5);
    // Grid lines on whole steps: the frame is kept, the labels start at the first step inside.
    a.frame = frame;
    p.setPen(QPen(QColor(0xDD, 0xDD, 0xDD), 1.0));
    for (double x = std::ceil(a.x0 / step) * step; x <= a.x1; x += step)
        p.drawLine(a.at(x, a.y0), a.at(x, a.y1));
    for (double y = std::ceil(a.y0 / step) * step; y <= a.y1; y += step)
        p.drawLine(a.at(a.x0, y), a.at(a.x1, y));
    p.setPen(QPen(Qt::black, 1.0));
    p.drawRect(frame);
    for (double x = std::ceil(a.x0 / step) * step; x <= a.x1; x += step)
        p.drawText(QRectF(a.at(x, a.y0) + QPointF(-30, 3), QSizeF(60, 16)), Qt::AlignHCenter | Qt::AlignTop,
                   QString::number(std::abs(x) < 1e-9 ? 0.0 : x, 'g', 4));
    for (double y = std::ceil(a.y0 / step) * step; y <= a.y1; y += step)
        p.drawText(QRectF(a.at(a.x0, y) + QPointF(-48, -8), QSizeF(44, 16)), Qt::AlignRight | Qt::AlignVCenter,
                   QString::number(std::abs(y) < 1e-9 ? 0.0 : y, 'g', 4));
    p.drawText(QRectF(frame.left(), frame.bottom() + 18, frame.width(), 18), Qt::AlignHCenter, tr("x in the base frame (mm)"));
    p.save();
    p.translate(frame.left() - 50, frame.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-frame.height() / 2, -16, frame.height(), 18), Qt::AlignHCenter, tr("y (mm)"));
    p.restore();

    // The legend, across the top.
    p.setRenderHint(QPainter::Antialiasing);
    struct Entry {
        QString text;
        QColor colour;
        bool filled;
    };
    const Entry entries[] = {{tr("planned (model)"), plot::kGrey, false},
                             {tr("model tip"), plot::kBlue, false},
                             {tr("tracked tip"), plot::kVermilion, true}};
    // In a smaller font where the three do not fit the width (German's "getrackte Spitze" ran off it).
    p.save();
    const auto legendWidth = [&] {
        int total = 0;
        for (const Entry &e : entries)
            total += p.fontMetrics().horizontalAdvance(e.text) + 34;
        return total;
    };
    for (QFont f = p.font(); legendWidth() > width() - frame.left() && f.pointSizeF() > 6.5;) {
        f.setPointSizeF(f.pointSizeF() - 0.5);
        p.setFont(f);
    }
    double lx = frame.left();
    for (const Entry &e : entries) {
        p.setPen(QPen(e.colour, 1.6));
        p.setBrush(e.filled ? QBrush(e.colour) : QBrush(Qt::white));
        p.drawEllipse(QPointF(lx + 6, 14), 4.0, 4.0);
        p.setPen(Qt::black);
        const int w = p.fontMetrics().horizontalAdvance(e.text);
        p.drawText(QRectF(lx + 14, 4, w + 4, 20), Qt::AlignLeft | Qt::AlignVCenter, e.text);
        lx += w + 34;
    }
    p.restore();

    p.setClipRect(frame);
    auto at = [&](const Eigen::Vector3d &v) { return a.at(v.x(), v.y()); };
    p.setPen(QPen(plot::kGrey, 1.2));
    p.setBrush(Qt::NoBrush);
    for (const Eigen::Vector3d &v : m_planned)
        if (v.allFinite())
            p.drawEllipse(at(v), 3.0, 3.0);
    const std::size_t poses = std::min(m_model.size(), m_tracked.size());
    auto drawn = [&](std::size_t k) { return m_model[k].allFinite() && m_tracked[k].allFinite(); };
    std::vector<QRectF> taken; // the tips' markers, then each number placed
    for (std::size_t k = 0; k < poses; ++k) {
        if (!drawn(k))
            continue;
        p.setPen(QPen(Qt::black, 1.0));
        p.drawLine(at(m_model[k]), at(m_tracked[k]));
        p.setPen(QPen(plot::kBlue, 1.8));
        p.setBrush(Qt::white);
        p.drawEllipse(at(m_model[k]), 4.5, 4.5);
        p.setPen(QPen(plot::kVermilion, 1.4));
        p.setBrush(plot::kVermilion);
        p.drawEllipse(at(m_tracked[k]), 3.2, 3.2);
        for (const QPointF &c : {at(m_model[k]), at(m_tracked[k])})
            taken.emplace_back(c - QPointF(5, 5), QSizeF(10, 10));
    }
    // The pose numbers after every marker, each where it covers no marker and no number placed before it:
    // poses close together (the centre pose is taken twice) had theirs drawn over one another. Beside the
    // tracked tip first, in eight directions; then further out, joined to the tip by a line. A number with
    // no room even there is left out: its row in the table still names the pose.
    const QFontMetricsF metrics(p.font());
    const QPointF directions[] = {{1, -1}, {1, 0}, {1, 1}, {-1, -1}, {-1, 0}, {-1, 1}, {0, -1}, {0, 1}};
    for (std::size_t k = 0; k < poses; ++k) {
        if (!drawn(k))
            continue;
        const QString text = QString::number(k + 1);
        const QPointF tip = at(m_tracked[k]);
        QRectF label(QPointF(), QSizeF(metrics.horizontalAdvance(text) + 2, metrics.height()));
        const double reach = [&] { // how far out from the tip the number went; 0: it found no room
            for (double r : {6.0, 16.0, 28.0})
                for (const QPointF &d : directions) {
                    label.moveCenter(tip + QPointF(d.x() * (r + label.width() / 2), d.y() * (r + label.height() / 2)));
                    if (frame.contains(label)
                        && std::none_of(taken.begin(), taken.end(),
                                        [&](const QRectF &t) { return t.intersects(label); }))
                        return r;
                }
            return 0.0;
        }();
        if (reach <= 0)
            continue;
        if (reach > 6.0) {
            QLineF leader(tip, QPointF(std::clamp(tip.x(), label.left(), label.right()),
                                       std::clamp(tip.y(), label.top(), label.bottom())));
            leader.setP1(leader.pointAt(5.0 / leader.length())); // from the marker's edge
            p.setPen(QPen(plot::kGrey, 0.8));
            p.drawLine(leader);
        }
        p.setPen(Qt::black);
        p.drawText(label, Qt::AlignCenter, text);
        taken.push_back(label);
    }
}

} // namespace coil::ui
