// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The figures of an experiment report (app/reports/experimentreport.h), by what a session holds: a
// trace, an implant run, a calibration, a photo measurement, and what every session has
// (the pressures, the modes); and the figures comparing several sessions. Each comes with
// the numbers report.json gives for it, taken from the session's report (sessionReport) so
// that they are the same numbers. Drawn in the figures' one style (ui/figures/figurestyle.h).

#include "app/runtime/anchorprocedure.h"
#include "app/calibration/benchcalibration.h"
#include "app/runtime/loopdata.h"

#include "devices/benchprofile.h"
#include "devices/session/sessiondata.h"
#include "ui/figures/figure.h"

#include <QJsonObject>
#include <QString>

#include <memory>
#include <optional>
#include <vector>

namespace coil::app {

struct ReportFigure {
    ui::figure::Figure figure;
    QJsonObject numbers;
};

struct SampleSeriesData;

/// What the figures draw of the samples, gathered on the report's one walk over them and
/// thinned for drawing as it goes (per column of the figure's width the first, least,
/// greatest and last point; paths by distance): bounded memory over an hour. Never used for
/// a number.
class SampleSeries {
public:
    SampleSeries(double t0S, double t1S);
    ~SampleSeries();
    void add(const LoopSample &sample, const std::optional<devices::GroundTruth> &truth);
    SampleSeriesData &data() { return *m_data; }

private:
    std::unique_ptr<SampleSeriesData> m_data;
};

/// The figure files' names start with `prefix` ("s2-" for the second of several sessions).
/// `trace` is the report's "trace" object; `pathMm` the path traced.
std::vector<ReportFigure> traceFigures(const QString &prefix, const QJsonObject &trace,
                                       const std::vector<Eigen::Vector3d> &pathMm, SampleSeries &samples);
/// Every session's: its timeline — the runs, the loop's mode, the safety events and warnings,
/// and the chamber pressures, on one time axis. `report` is the whole report.
std::vector<ReportFigure> runFigures(const QString &prefix, const QJsonObject &report, SampleSeries &samples);
/// `implant` is the report's "implant" object; `targetsMm` the plate's targets in {S}.
std::vector<ReportFigure> implantFigures(const QString &prefix, const QJsonObject &implant,
                                         const std::vector<AnchorRecord> &anchors,
                                         const std::vector<Eigen::Vector3d> &targetsMm, SampleSeries &samples);
std::vector<ReportFigure> calibrationFigures(const QString &prefix, const devices::BenchProfile &profile,
                                             const SessionCalibration &calibration);
/// One per "measurement" event: the photo (when it is still there) with the matches drawn,
/// and the anchors against the targets in mm; its numbers hold the measurement's errors.
std::vector<ReportFigure> measureFigures(const QString &prefix, const std::vector<devices::SessionEvent> &events);
/// The error distributions of several sessions' reports overlaid (trace, anchors).
std::vector<ReportFigure> comparisonFigures(const std::vector<QJsonObject> &reports);

} // namespace coil::app
