// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"
#include "core/vision/implantmeasurement.h"
#include "core/vision/measurediagnostics.h"
#include "core/vision/measureoptions.h"

#include <QJsonObject>
#include <QString>

#include <opencv2/core.hpp>

#include <vector>

namespace coil::app {

/// What `coilpilot measure` and the Measure dialog ask for.
struct MeasureRequest {
    QString imagePath;
    double markerSideMm = 20.0;
    QString targetsPath;     ///< plan targets (JSON), empty: the photo's dots
    QString calibrationPath; ///< camera calibration (JSON), empty: none
};

/// A measured photo and its overlay (numbered matches drawn).
struct MeasureResult {
    vision::ImplantMeasurement measurement;
    cv::Mat overlay; ///< BGR
};

/// Reads the plan and calibration files, then the photo, and measures it. Errors name the
/// file and what is wrong; nothing is made up (no marker, no anchors: an error).
/// `diagnostics`, when given, receives what the measurement found on its way, whether it
/// succeeded or not (empty when no photo was read).
Result<MeasureResult> measurePhoto(const MeasureRequest &request, vision::MeasureDiagnostics *diagnostics = nullptr);

/// The diagnostics' figures for the report and the debug folder: the marker, the plate's
/// noise, the heads' and dots' counts through the tests and the summary line.
QJsonObject diagnosticsSummary(const vision::MeasureDiagnostics &d);
/// Every candidate with its position (top view px and plate mm), size, contrast, search and
/// verdict: the debug folder's candidates.json.
QJsonObject candidatesReport(const vision::MeasureDiagnostics &d);
/// The debug images: the top view (grey) and the candidate map (BGR; green accepted, red
/// rejected after the search, grey rejected by it).
struct DiagnosticImages {
    cv::Mat topView;
    cv::Mat candidateMap;
};
DiagnosticImages diagnosticImages(const vision::MeasureDiagnostics &d);

/// The report: every field of the measurement, units in the names; with diagnostics, what
/// was found on the way ("diagnostics", diagnosticsSummary).
QJsonObject measurementReport(const MeasureRequest &request, const vision::ImplantMeasurement &m,
                              const vision::MeasureDiagnostics *diagnostics = nullptr);

/// An overlay's name must end in .png or .jpg: the error names it.
Status checkOverlayName(const QString &path);
/// The image encoded as its name's suffix says (.png, .jpg), for an OutputBatch.
Result<std::vector<uchar>> encodeOverlay(const QString &path, const cv::Mat &overlay);
/// Writes an image (.png or .jpg) whole or not at all (files::writeFileAtomically); the
/// error names it.
Status writeOverlay(const QString &path, const cv::Mat &overlay);

} // namespace coil::app
