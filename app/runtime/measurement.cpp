// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/measurement.h"

#include "core/files/outputbatch.h"
#include "core/vision/calibrationfile.h"
#include "core/vision/overlay.h"
#include "core/vision/platephoto.h"
#include "core/vision/targetsfile.h"

#include <QFile>
#include <QFileInfo>
#include <QJsonArray>

#include <opencv2/imgcodecs.hpp>

namespace coil::app {

namespace {

QJsonArray pair(const cv::Point2d &p)
{
    return QJsonArray{p.x, p.y};
}

} // namespace

Result<MeasureResult> measurePhoto(const MeasureRequest &request, vision::MeasureDiagnostics *diagnostics)
{
    if (diagnostics)
        *diagnostics = {};
    vision::MeasureOptions options;
    options.markerSideMm = request.markerSideMm;
    if (!request.targetsPath.isEmpty()) {
        auto plan = vision::readTargetsFile(request.targetsPath.toStdString());
        if (!plan)
            return Error{plan.error()};
        options.planTargetsMm = plan.value().targetsMm;
        if (plan.value().anchorsPerTarget) {
            options.matching = vision::MatchRule::OptimalAssignment;
            options.anchorsPerTarget = *plan.value().anchorsPerTarget;
            options.plannedAnchorCount =
                static_cast<int>(plan.value().targetsMm.size()) * *plan.value().anchorsPerTarget;
        }
    }
    if (!request.calibrationPath.isEmpty()) {
        auto calibration = vision::readCalibrationFile(request.calibrationPath.toStdString());
        if (!calibration)
            return Error{calibration.error()};
        options.calibration = calibration.value();
    }
    auto photo = vision::readPlatePhoto(request.imagePath.toStdString());
    if (!photo)
        return Error{photo.error()};
    auto measured = vision::measureImplants(photo.value(), options, diagnostics);
    if (!measured)
        return Error{request.imagePath.toStdString() + ": " + measured.error()};
    auto overlay = vision::drawImplantOverlay(photo.value(), measured.value());
    if (!overlay)
        return Error{request.imagePath.toStdString() + ": " + overlay.error()};
    return MeasureResult{std::move(measured).value(), std::move(overlay).value()};
}

namespace {

const char *searchName(vision::CandidateDiagnostic::Search s)
{
    switch (s) {
    case vision::CandidateDiagnostic::Search::Head: return "head";
    case vision::CandidateDiagnostic::Search::Bore: return "bore";
    case vision::CandidateDiagnostic::Search::Dot: return "dot";
    }
    return "head";
}

QJsonObject stageCounts(const vision::StageCounts &c)
{
    return QJsonObject{{QStringLiteral("regions"), c.regions},
                       {QStringLiteral("candidates"), c.candidates},
                       {QStringLiteral("roundEdge"), c.roundEdge},
                       {QStringLiteral("standOut"), c.contrast},
                       {QStringLiteral("found"), c.found}};
}

} // namespace

QJsonObject diagnosticsSummary(const vision::MeasureDiagnostics &d)
{
    QJsonObject o{{QStringLiteral("markerFound"), d.markerFound},
                  {QStringLiteral("summary"), QString::fromStdString(d.summary())}};
    if (!d.markerFound)
        return o;
    o.insert(QStringLiteral("markerSidePx"), d.markerSidePx);
    o.insert(QStringLiteral("markerEdgeResidualPx"), d.markerEdgeResidualPx);
    o.insert(QStringLiteral("topViewMmPerPx"), d.topViewMmPerPx);
    o.insert(QStringLiteral("topViewOriginMm"), pair(d.topViewOriginMm));
    o.insert(QStringLiteral("plateNoiseLevels"), d.plateNoiseLevels);
    o.insert(QStringLiteral("heads"), stageCounts(d.heads));
    if (d.dotsSearched)
        o.insert(QStringLiteral("dots"), stageCounts(d.dots));
    return o;
}

QJsonObject candidatesReport(const vision::MeasureDiagnostics &d)
{
    QJsonArray candidates;
    int rejected = 0;
    for (const auto &c : d.candidates) {
        QJsonObject o{{QStringLiteral("search"), QLatin1String(searchName(c.search))},
                      {QStringLiteral("centrePx"), pair(c.centreViewPx)},
                      {QStringLiteral("centreMm"), pair(c.centreMm)},
                      {QStringLiteral("areaMm2"), c.areaMm2},
                      {QStringLiteral("contrastLevels"), c.contrastLevels},
                      {QStringLiteral("accepted"), c.accepted}};
        if (!c.accepted) {
            o.insert(QStringLiteral("reason"), QString::fromStdString(c.reason));
            o.insert(QStringLiteral("rejectedBy"), c.rejectedBySearch ? QStringLiteral("search") : QStringLiteral("fit"));
            ++rejected;
        }
        candidates.append(o);
    }
    QJsonObject o = diagnosticsSummary(d);
    o.insert(QStringLiteral("note"), QStringLiteral("centrePx is in topview.png"));
    o.insert(QStringLiteral("rejectedCount"), rejected);
    o.insert(QStringLiteral("candidates"), candidates);
    return o;
}

DiagnosticImages diagnosticImages(const vision::MeasureDiagnostics &d)
{
    const vision::MeasureOptions defaults;
    return {d.topView, vision::drawCandidateMap(d, defaults.anchorHeadDiameterMm, defaults.targetDotDiameterMm)};
}

QJsonObject measurementReport(const MeasureRequest &request, const vision::ImplantMeasurement &m,
                              const vision::MeasureDiagnostics *diagnostics)
{
    QJsonArray anchors, targets, errors, unmatchedAnchors, unmatchedTargets, corners;
    for (std::size_t i = 0; i < m.anchors.size(); ++i) {
        const auto &a = m.anchors[i];
        QJsonObject anchor{{QStringLiteral("centrePx"), pair(a.centrePx)}, {QStringLiteral("centreMm"), pair(a.centreMm)}};
        if (i < m.anchorConfidence.size()) {
            const auto &c = m.anchorConfidence[i];
            QJsonArray reasons;
            for (const auto &r : c.reasons)
                reasons.append(QString::fromStdString(r));
            anchor.insert(QStringLiteral("fitResidualPx"), c.fitResidualPx);
            anchor.insert(QStringLiteral("fitResidualMm"), c.fitResidualMm);
            anchor.insert(QStringLiteral("contrastLevels"), c.contrastLevels);
            anchor.insert(QStringLiteral("contrastSigmas"), c.contrastSigmas);
            anchor.insert(QStringLiteral("rimBelowPlateLevels"), c.rimBelowPlateLevels);
            anchor.insert(QStringLiteral("edgeInlierFraction"), c.edgeInlierFraction);
            anchor.insert(QStringLiteral("boreFound"), c.boreFound);
            anchor.insert(QStringLiteral("frameSigmaMm"), c.frameSigmaMm);
            anchor.insert(QStringLiteral("lensShiftMm"), c.lensShiftMm);
            anchor.insert(QStringLiteral("uncertain"), c.uncertain);
            anchor.insert(QStringLiteral("uncertainReasons"), reasons);
        }
        anchors.append(anchor);
    }
    QJsonArray warnings;
    for (const auto &w : m.warnings)
        warnings.append(QString::fromStdString(w));
    for (const auto &t : m.targets)
        targets.append(QJsonObject{{QStringLiteral("centrePx"), pair(t.centrePx)}, {QStringLiteral("centreMm"), pair(t.centreMm)}});
    for (const auto &e : m.errors)
        errors.append(QJsonObject{{QStringLiteral("anchor"), e.anchorIndex + 1},
                                  {QStringLiteral("target"), e.targetIndex + 1},
                                  {QStringLiteral("errorMm"), e.errorMm},
                                  {QStringLiteral("uncertain"), e.uncertain},
                                  {QStringLiteral("anchorPx"), pair(e.anchorPx)},
                                  {QStringLiteral("anchorMm"), pair(e.anchorMm)},
                                  {QStringLiteral("targetPx"), pair(e.targetPx)},
                                  {QStringLiteral("targetMm"), pair(e.targetMm)}});
    for (int i : m.unmatchedAnchors)
        unmatchedAnchors.append(i + 1);
    for (int i : m.unmatchedTargets)
        unmatchedTargets.append(i + 1);
    for (const auto &c : m.markerCornersPx)
        corners.append(pair(c));
    QJsonObject report{{QStringLiteral("image"), request.imagePath},
                       {QStringLiteral("markerSideMm"), request.markerSideMm},
                       {QStringLiteral("targetsFromPlan"), m.targetsFromPlan},
                       {QStringLiteral("calibrated"), !request.calibrationPath.isEmpty()},
                       {QStringLiteral("markerCornersPx"), corners},
                       {QStringLiteral("anchors"), anchors},
                       {QStringLiteral("targets"), targets},
                       {QStringLiteral("errors"), errors},
                       {QStringLiteral("unmatchedAnchors"), unmatchedAnchors},
                       {QStringLiteral("unmatchedTargets"), unmatchedTargets},
                       {QStringLiteral("meanErrorMm"), m.meanErrorMm},
                       {QStringLiteral("medianErrorMm"), m.medianErrorMm},
                       {QStringLiteral("minErrorMm"), m.minErrorMm},
                       {QStringLiteral("maxErrorMm"), m.maxErrorMm},
                       {QStringLiteral("certainAnchors"), m.certainCount},
                       {QStringLiteral("uncertainAnchors"), m.uncertainCount},
                       {QStringLiteral("plannedAnchors"), m.plannedAnchorCount},
                       {QStringLiteral("warnings"), warnings}};
    if (m.lensBend)
        report.insert(QStringLiteral("lensBend"), *m.lensBend);
    if (diagnostics)
        report.insert(QStringLiteral("diagnostics"), diagnosticsSummary(*diagnostics));
    return report;
}

Status checkOverlayName(const QString &path)
{
    const QString suffix = QFileInfo(path).suffix().toLower();
    if (suffix != QLatin1String("png") && suffix != QLatin1String("jpg") && suffix != QLatin1String("jpeg"))
        return Error{path.toStdString() + ": the overlay is written as .png or .jpg"};
    return {};
}

Result<std::vector<uchar>> encodeOverlay(const QString &path, const cv::Mat &overlay)
{
    if (Status s = checkOverlayName(path); !s)
        return Error{s.error()};
    // Encoded in memory, then written by core/files: imwrite() would write in place and say
    // nothing of a full disk.
    std::vector<uchar> bytes;
    bool encoded = false;
    try {
        encoded = cv::imencode(QStringLiteral(".%1").arg(QFileInfo(path).suffix().toLower()).toStdString(), overlay, bytes);
    } catch (const cv::Exception &) {
        encoded = false;
    }
    if (!encoded)
        return Error{path.toStdString() + ": cannot encode the overlay"};
    return bytes;
}

Status writeOverlay(const QString &path, const cv::Mat &overlay)
{
    auto bytes = encodeOverlay(path, overlay);
    if (!bytes)
        return Error{bytes.error()};
    return files::writeFileAtomically(QFile::encodeName(path).toStdString(),
                                      std::string_view(reinterpret_cast<const char *>(bytes.value().data()),
                                                       bytes.value().size()));
}

} // namespace coil::app
