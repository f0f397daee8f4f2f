// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// A figure for a report or a paper: one or more panels of axes (titles with units on every
// axis), each with lines, points, steps, reference lines, circles, bars and spans, or a
// photo. Plain values in, pixels or SVG out; one style for every figure (ui/figures/figurestyle.h).
// Drawing decimates what would not show (more points than pixels); the figure's numbers
// are the caller's and never change. Needs a QGuiApplication (the offscreen platform will do).

#include "core/result.h"

#include <QByteArray>
#include <QColor>
#include <QImage>
#include <QJsonObject>
#include <QLocale>
#include <QPointF>
#include <QRectF>
#include <QSize>
#include <QString>

#include <optional>
#include <vector>

class QPainter;

namespace coil::ui::figure {

struct Series {
    enum class Kind {
        Line,   ///< joined in the order given
        Points, ///< a marker at each point
        Steps,  ///< held from each point to the next (set points, modes)
    };
    QString label;              ///< in the legend; empty: not in the legend
    QColor colour;
    Kind kind = Kind::Line;
    bool dashed = false;
    double widthPx = 1.6;       ///< a line's width, a marker's diameter is 3× this
    std::vector<QPointF> points; ///< in data units; non-finite points break a line
};

/// A reference line across the panel at x (vertical) or y (horizontal), labelled.
struct Rule {
    Qt::Orientation orientation = Qt::Vertical;
    double at = 0.0;
    QString label;
    QColor colour;
    bool dashed = true;
};

/// A circle in data units (an error circle about a target).
struct Circle {
    QPointF centre;
    double radius = 1.0;
    QColor colour;
    bool dashed = false;
};

/// A bar from 0 to `value` at x, with an optional error range [low, high].
struct Bar {
    double x = 0.0;
    double value = 0.0;
    std::optional<double> low, high;
    QColor colour;
};

/// A band across the panel from x0 to x1 (a mode, a contact), labelled inside if it fits.
struct Span {
    double x0 = 0.0;
    double x1 = 0.0;
    QString label;
    QColor colour;
};

struct Panel {
    QString title;
    QString xTitle; ///< with the unit: "time (s)"
    QString yTitle;
    std::vector<Series> series;
    std::vector<Rule> rules;
    std::vector<Circle> circles;
    std::vector<Bar> bars;
    std::vector<Span> spans;
    /// Fixed ranges; otherwise from the content, rounded out to whole ticks.
    std::optional<double> xMin, xMax, yMin, yMax;
    bool equalAspect = false; ///< one mm is as long across as up (top and side views)
    bool flipX = false, flipY = false;
    bool xNumbers = true;     ///< false: x ticks without numbers (a panel stacked over another with the same time axis)
    bool xIntegers = false;   ///< x ticks at whole numbers only (anchors, goals: things counted)
    bool yNumbers = true;     ///< false: no y ticks or grid (a strip of spans: the mode over time)
    double heightShare = 1.0; ///< in a figure of one column: its height against the others' (a strip of spans 0.5)
    bool legendBelow = false; ///< the legend in the frame's bottom-right corner, not its top-right (data that rise to the right)
    QImage photo;             ///< a photo panel: the image fills the panel, no axes
};

struct Figure {
    QString name;  ///< the file stem: "trace-path" → trace-path.png, trace-path.svg
    QString title; ///< above the panels
    QString caption; ///< for the report's page, not drawn
    std::vector<Panel> panels;
    int columns = 0; ///< panels per row; 0: all in one row
    QSize size{1200, 480}; ///< the PNG's pixels and the SVG's size
    QLocale locale = QLocale::c(); ///< the ticks' number format (a German report's "0,5")
};

/// Where a panel's axes ended up in the figure's pixels, and its data ranges: what a test
/// needs to find a known point, and what report.json records. x0 < x1 and y0 < y1 always;
/// flipX, flipY say which way they run. A photo panel's frame is where its image went and
/// its ranges are the image's pixels (0..width, 0..height, flipY: rows run down).
struct PanelLayout {
    QRectF frame; ///< the plot area, in figure pixels
    double x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    bool flipX = false, flipY = false;
    QPointF toPixel(double x, double y) const;
};

/// The layout of every panel, as paint() uses it.
std::vector<PanelLayout> layout(const Figure &figure);

/// Paints the figure over (0, 0)–figure.size.
void paint(QPainter &painter, const Figure &figure);

/// The figure as PNG (at `scale` × size, for print) or SVG bytes.
Result<QByteArray> png(const Figure &figure, double scale = 1.0);
Result<QByteArray> svg(const Figure &figure);

/// The layout as JSON: per panel its frame in pixels and its ranges, and the boxes of its
/// legend, its rules' labels and its y title (where each is drawn, in pixels).
QJsonObject layoutJson(const Figure &figure);

} // namespace coil::ui::figure
