// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QColor>
#include <QString>
#include <QWidget>

#include <vector>

class QChart;
class QChartView;
class QLineSeries;
class QValueAxis;

namespace coil::ui {

/// A live chart of a few series over the last `windowS` seconds (Qt Charts). Samples are
/// thinned to at most kMaxRateHz (10 a second), so the GUI's cost does not grow with the loop's rate.
class StripChart : public QWidget {
    Q_OBJECT
public:
    struct SeriesSpec {
        QColor color;
        bool dashed = false;
        bool inLegend = true; ///< false: drawn, but not named in the legend
    };

    StripChart(const std::vector<SeriesSpec> &series, double yMin, double yMax, double windowS = 15.0,
               QWidget *parent = nullptr);

    /// The y axis's title (the unit) and the series' names, in the language in use.
    /// `note`, if any, follows the window in the chart's title ("last 15 s · dashed: set point").
    void setTexts(const QString &yTitle, const QStringList &seriesNames, const QString &note = {});

    /// One value per series at time tS (seconds); older points scroll out.
    void addSample(double tS, const std::vector<double> &values);
    void clear();

    int seriesCount() const { return int(m_series.size()); }
    /// The newest value shown of series i, for tests; NaN when empty.
    double lastValue(int i) const;
    int pointCount(int i) const;

protected:
    void changeEvent(QEvent *event) override;

private:
    void retranslate();

    std::vector<QLineSeries *> m_series;
    QChart *m_chart;
    QValueAxis *m_x;
    QValueAxis *m_y;
    double m_windowS;
    QString m_note;
    double m_yMin, m_yMax;
    double m_lastAddedS = -1e9;
    static constexpr double kMaxRateHz = 10.0;
};

} // namespace coil::ui
