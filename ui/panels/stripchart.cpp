// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/stripchart.h"

#include <QChart>
#include <QChartView>
#include <QEvent>
#include <QFont>
#include <QLegendMarker>
#include <QLineSeries>
#include <QLocale>
#include <QPen>
#include <QValueAxis>
#include <QVBoxLayout>

#include <cmath>
#include <limits>

namespace coil::ui {

StripChart::StripChart(const std::vector<SeriesSpec> &series, double yMin, double yMax, double windowS,
                       QWidget *parent)
    : QWidget(parent)
    , m_chart(new QChart)
    , m_x(new QValueAxis)
    , m_y(new QValueAxis)
    , m_windowS(windowS)
    , m_yMin(yMin)
    , m_yMax(yMax)
{
    m_chart->setTheme(QChart::ChartThemeDark);
    m_chart->setBackgroundBrush(QColor(0x16, 0x1a, 0x20));
    m_chart->setMargins(QMargins(4, 4, 4, 4));
    m_chart->legend()->setAlignment(Qt::AlignTop);
    m_chart->legend()->setLabelColor(QColor(0xe8, 0xed, 0xf2));
    m_chart->setLocalizeNumbers(true); // the y axis in the locale's format
    // Scrolling seconds since the start say nothing at a glance, and in a short dock Qt
    // Charts 6.4 elides the axis title to "...": no x labels or title; the window the chart
    // shows is its title instead ("last 15 s").
    m_x->setLabelsVisible(false);
    m_x->setTitleVisible(false);
    m_x->setRange(0.0, windowS);
    m_x->setLabelFormat(QStringLiteral("%.0f"));
    m_x->setTickCount(4);
    m_y->setTickCount(3);
    QFont small = m_x->labelsFont();
    small.setPointSize(8);
    m_x->setLabelsFont(small);
    m_y->setLabelsFont(small);
    m_x->setTitleFont(small);
    m_y->setTitleFont(small);
    m_chart->setTitleFont(small);
    m_chart->legend()->setFont(small); // three names in a third of 1024 px, in German too
    m_chart->setTitleBrush(QColor(0x9a, 0xa4, 0xb1));
    m_y->setRange(yMin, yMax);
    m_chart->addAxis(m_x, Qt::AlignBottom);
    m_chart->addAxis(m_y, Qt::AlignLeft);
    for (const SeriesSpec &spec : series) {
        auto *s = new QLineSeries;
        QPen pen(spec.color);
        pen.setWidthF(2.0);
        if (spec.dashed)
            pen.setStyle(Qt::DashLine);
        s->setPen(pen);
        m_chart->addSeries(s);
        s->attachAxis(m_x);
        s->attachAxis(m_y);
        for (QLegendMarker *marker : m_chart->legend()->markers(s))
            marker->setVisible(spec.inLegend);
        m_series.push_back(s);
    }
    auto *view = new QChartView(m_chart, this);
    view->setRenderHint(QPainter::Antialiasing);
    view->setMinimumHeight(120); // a 768 px screen's share
    auto *layout = new QVBoxLayout(this);
    layout->setContentsMargins(0, 0, 0, 0);
    layout->addWidget(view);
    retranslate();
}

void StripChart::setTexts(const QString &yTitle, const QStringList &seriesNames, const QString &note)
{
    m_note = note;
    retranslate();
    m_y->setTitleText(yTitle);
    for (std::size_t i = 0; i < m_series.size() && i < std::size_t(seriesNames.size()); ++i)
        m_series[i]->setName(seriesNames[qsizetype(i)]);
}

void StripChart::retranslate()
{
    m_chart->setLocale(QLocale());
    const QString window = tr("last %L1 s").arg(m_windowS, 0, 'f', 0);
    m_chart->setTitle(m_note.isEmpty() ? window : window + QStringLiteral(" · ") + m_note);
}

void StripChart::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange || event->type() == QEvent::LocaleChange)
        retranslate();
    QWidget::changeEvent(event);
}

void StripChart::addSample(double tS, const std::vector<double> &values)
{
    if (tS - m_lastAddedS < 1.0 / kMaxRateHz && tS >= m_lastAddedS)
        return;
    m_lastAddedS = tS;
    double top = m_yMax;
    for (std::size_t i = 0; i < m_series.size() && i < values.size(); ++i) {
        QLineSeries *s = m_series[i];
        if (std::isfinite(values[i]))
            s->append(tS, values[i]);
        // Points older than the window scroll out (a few at a time keeps it cheap).
        int old = 0;
        while (old < s->count() && s->at(old).x() < tS - m_windowS)
            ++old;
        if (old > 0)
            s->removePoints(0, old);
        for (const QPointF &p : s->points())
            top = std::max(top, p.y());
    }
    m_x->setRange(std::max(0.0, tS - m_windowS), std::max(m_windowS, tS));
    m_y->setRange(m_yMin, top > m_yMax ? top * 1.1 : m_yMax);
}

void StripChart::clear()
{
    for (QLineSeries *s : m_series)
        s->clear();
    m_lastAddedS = -1e9;
}

double StripChart::lastValue(int i) const
{
    const QLineSeries *s = m_series.at(std::size_t(i));
    return s->count() ? s->at(s->count() - 1).y() : std::numeric_limits<double>::quiet_NaN();
}

int StripChart::pointCount(int i) const
{
    return int(m_series.at(std::size_t(i))->count());
}

} // namespace coil::ui
