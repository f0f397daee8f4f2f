// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The actuator calibration's figure, the paper's Fig. 3c: per chamber, the measured
// displacement against its pressure (up and down, so the hysteresis shows) with the model
// before and after the fit. Drawn with QPainter, to PNG or SVG; needs a QGuiApplication
// (the offscreen platform will do).

#include "core/result.h"
#include "ui/figures/figure.h"

#include <QByteArray>
#include <QSize>
#include <QString>

#include <array>
#include <functional>
#include <vector>

class QPainter;

namespace coil::ui {

struct DisplacementPoint {
    double pressureKPa = 0.0;
    double displacementMm = 0.0;
    bool rising = true;
};

struct ChamberPanel {
    std::vector<DisplacementPoint> measured;
    std::function<double(double kPa)> before; ///< the model's displacement before the fit
    std::function<double(double kPa)> after;  ///< and after
};

/// The figure's words: English, unless a report in another language gives its own.
struct ActuatorPlotText {
    QString chamber = QStringLiteral("Chamber %1");
    QString pressure = QStringLiteral("pressure (kPa)");
    QString displacement = QStringLiteral("tip displacement (mm)");
    QString rising = QStringLiteral("measured, rising");
    QString falling = QStringLiteral("measured, falling");
    QString before = QStringLiteral("model before");
    QString after = QStringLiteral("model after");
    QString stiction = QStringLiteral("stiction"); ///< in the band
    QString band = QStringLiteral("stiction band"); ///< its legend entry
};

struct ActuatorPlot {
    std::array<ChamberPanel, 3> chambers;
    double maxKPa = 60.0;
    double stictionBelowKPa = 5.0;
    QString title;
    int holds = 0; ///< the holds the measured points are
    ActuatorPlotText text;
};

/// The figure itself (ui/figures/figure.h), for a report's page.
figure::Figure actuatorPlotFigure(const ActuatorPlot &plot);

/// The figure's size in the painter's units (pixels of the PNG).
QSize actuatorPlotSize();
/// Paints the figure into `painter` over (0, 0)–actuatorPlotSize(): scale the painter to
/// draw it at another size (the wizard's result page does).
void paintActuatorPlot(QPainter &painter, const ActuatorPlot &plot);

/// The figure as PNG or SVG bytes, by `format` ("png" or "svg").
Result<QByteArray> renderActuatorPlot(const ActuatorPlot &plot, const QString &format);

} // namespace coil::ui
