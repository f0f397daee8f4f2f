// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The actuator calibration's figure, the paper's Fig. 3c: per chamber, the measured
// displacement against its pressure (up and down, so the hysteresis shows) with the model
// before and after the fit. Drawn with QPainter, to PNG or SVG; needs a QGuiApplication
// (the offscreen platform will do).

#include "core/result.h"

#include <QByteArray>
#include <QString>

#include <array>
#include <functional>
#include <vector>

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

struct ActuatorPlot {
    std::array<ChamberPanel, 3> chambers;
    double maxKPa = 60.0;
    double stictionBelowKPa = 5.0;
    QString title;
};

/// The figure as PNG or SVG bytes, by `format` ("png" or "svg").
Result<QByteArray> renderActuatorPlot(const ActuatorPlot &plot, const QString &format);

} // namespace coil::ui
