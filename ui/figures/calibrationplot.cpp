// SPDX-License-Identifier: BSD-3-Clause
#include "ui/figures/calibrationplot.h"

#include "ui/figures/figure.h"
#include "ui/figures/figurestyle.h"

#include <algorithm>
#include <cmath>

namespace coil::ui {

namespace {

constexpr int kWidth = 1500;
constexpr int kHeight = 520;
constexpr int kModelSamples = 200; // per curve, over 0..maxKPa
constexpr double kLinePx = 2.2; // the models' lines; the markers are 3× this across

QColor bandColour()
{
    QColor c = style::kYellow;
    c.setAlpha(60); // faint, over the grid and the points
    return c;
}

figure::Series measured(const ChamberPanel &chamber, bool rising)
{
    figure::Series s;
    s.kind = figure::Series::Kind::Points;
    s.colour = rising ? style::kBlue : style::kOrange;
    s.widthPx = kLinePx;
    for (const DisplacementPoint &m : chamber.measured)
        if (m.rising == rising)
            s.points.emplace_back(m.pressureKPa, m.displacementMm);
    return s;
}

figure::Series model(const std::function<double(double)> &displacementMm, double maxKPa,
                     const QColor &colour, bool dashed)
{
    figure::Series s;
    s.colour = colour;
    s.dashed = dashed;
    s.widthPx = kLinePx;
    if (displacementMm)
        for (int i = 0; i <= kModelSamples; ++i) {
            const double kPa = maxKPa * i / kModelSamples;
            s.points.emplace_back(kPa, displacementMm(kPa));
        }
    return s;
}

figure::Panel chamberPanel(int chamber, const ActuatorPlot &plot)
{
    const ChamberPanel &c = plot.chambers[std::size_t(chamber)];
    figure::Panel panel;
    panel.title = plot.text.chamber.arg(chamber + 1);
    panel.xTitle = plot.text.pressure;
    panel.yTitle = plot.text.displacement;
    panel.series
        = { measured(c, true), measured(c, false), model(c.before, plot.maxKPa, style::kGrey, true),
            model(c.after, plot.maxKPa, style::kVermilion, false) };
    panel.spans.push_back({ 0.0, plot.stictionBelowKPa, plot.text.stiction, bandColour() });
    // Displacement from the deflated length: the axis starts at 0 unless something dips below.
    // The pressure axis ends at the next 5 kPa past the sweep's top, not at the next whole
    // tick (80 kPa for a sweep to 60 whose pump overshot a little left a quarter of each panel
    // empty).
    double lowest = 0.0, highestKPa = plot.maxKPa;
    for (const figure::Series &s : panel.series)
        for (const QPointF &p : s.points) {
            lowest = std::min(lowest, p.y());
            highestKPa = std::max(highestKPa, p.x());
        }
    panel.xMin = 0.0;
    panel.xMax = std::ceil(highestKPa / 5.0) * 5.0;
    // A dip below (a stack a little shorter than its fitted ℓ0) moves it to the whole mm below
    // that, not to the next whole tick (−10 mm for a dip of a tenth).
    panel.yMin = std::floor(lowest);
    return panel;
}

} // namespace

figure::Figure actuatorPlotFigure(const ActuatorPlot &plot)
{
    figure::Figure fig;
    fig.name = QStringLiteral("actuator-calibration");
    fig.title = plot.title;
    fig.size = QSize(kWidth, kHeight);
    fig.columns = 3;
    for (int i = 0; i < 3; ++i)
        fig.panels.push_back(chamberPanel(i, plot));
    // One legend, in the first panel, says it for all three. The band gets an entry of its
    // own (a series with no points, drawn as a broad stroke of its colour): "stiction" rarely
    // fits inside a band a few kPa wide.
    // The curves rise to the right: the legend goes where they are not, bottom right.
    fig.panels.front().legendBelow = true;
    std::vector<figure::Series> &first = fig.panels.front().series;
    first[0].label = plot.text.rising;
    first[1].label = plot.text.falling;
    first[2].label = plot.text.before;
    first[3].label = plot.text.after;
    figure::Series band;
    band.label = plot.text.band;
    band.colour = bandColour();
    band.widthPx = 10.0;
    first.push_back(band);
    return fig;
}

QSize actuatorPlotSize()
{
    return { kWidth, kHeight };
}

void paintActuatorPlot(QPainter &painter, const ActuatorPlot &plot)
{
    figure::paint(painter, actuatorPlotFigure(plot));
}

Result<QByteArray> renderActuatorPlot(const ActuatorPlot &plot, const QString &format)
{
    if (format == QLatin1String("svg"))
        return figure::svg(actuatorPlotFigure(plot));
    if (format == QLatin1String("png"))
        return figure::png(actuatorPlotFigure(plot));
    return Error { "a plot is .png or .svg, not ." + format.toStdString() };
}

} // namespace coil::ui
