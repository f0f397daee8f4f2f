// SPDX-License-Identifier: BSD-3-Clause
#include "app/calibration/benchcalibration.h"

#include "core/format.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QString>

#include <algorithm>
#include <cmath>

namespace coil::app {

namespace {

QJsonArray array3(const std::array<double, 3> &v)
{
    return QJsonArray{v[0], v[1], v[2]};
}

} // namespace

Result<ActuatorCalibration> calibrateActuator(const devices::BenchProfile &profile,
                                              const std::vector<BenchObservation> &holds)
{
    BenchFitOptions options;
    options.stictionBelowKPa = kStictionBelowKPa;
    auto fit = fitBench(profile.balloon, profile.geometry, profile.trackerToBase, holds, options);
    if (!fit)
        return Error{fit.error()};
    ActuatorCalibration c;
    c.fit = std::move(fit).value();
    c.before = actuatorConstants(profile.balloon, profile.geometry);
    c.balloon = profile.balloon;
    c.geometry = profile.geometry;
    applyActuatorConstants(c.fit.constants, c.balloon, c.geometry);
    // The band, from the sweep of all chambers together through it, with the constants just
    // fitted. A sweep without it (a plan of other holds) keeps the profile's band.
    if (auto band = fitStictionBand(profile.balloon, profile.geometry, c.fit, holds)) {
        c.band = std::move(band).value();
        c.balloon.stictionBelowKPa = c.band.belowKPa;
        c.balloon.stictionExponent = c.band.exponent;
        c.balloon.playMm = c.band.playMm;
        c.balloon.stictionPlayMm = c.band.bandPlayMm;
    }
    c.beforeFigures = actuatorFigures(profile.balloon, profile.geometry, profile.trackerToBase, holds, kStictionBelowKPa);
    c.afterFigures = actuatorFigures(c.balloon, c.geometry, c.fit.trackerToBase, holds, kStictionBelowKPa);
    // Where it matters, at the holds' tips: at the tracker's origin, some 200 mm away, a
    // rotation within the fit's noise (0.3°) alone moves the mounting by a millimetre.
    c.mountingOffset = poseDifference(c.fit.trackerToBase, profile.trackerToBase,
                                      meanTrackedTipMm(c.fit.trackerToBase, holds));
    // The rotation's error moves the holds' tips by about its angle times their distance
    // from the rotation's centre (their centroid): the translation's error is the bound.
    c.mountingLooksOff = (c.mountingOffset.translationMm > 1.0
                          && c.mountingOffset.translationMm > 3.0 * c.fit.translationSigmaMm)
                         || (c.mountingOffset.rotationDeg > 1.0 && c.mountingOffset.rotationDeg > 3.0 * c.fit.rotationSigmaDeg);
    c.undetermined = undeterminedConstants(c.fit);
    return c;
}

std::string undeterminedConstants(const BenchFit &fit)
{
    const ActuatorConstants &v = fit.constants;
    const ActuatorConstants &s = fit.constantsSigma;
    double cPercent = 0.0, l0Mm = 0.0;
    for (int i = 0; i < 3; ++i) {
        cPercent = std::max(cPercent, 100.0 * s.openEndCorrection[i] / v.openEndCorrection[i]);
        l0Mm = std::max(l0Mm, s.deflatedLengthMm[i]);
    }
    const double dPercent = 100.0 * s.chamberOffsetMm / v.chamberOffsetMm;
    std::vector<std::string> parts;
    auto check = [&](double sigma, double target, const char *name, const char *unit) {
        if (!(sigma <= kMaxSigmaOfTarget * target)) // NaN too
            parts.push_back(format("{} to ±{} {} (1σ; it must be within {} {})", name, std::round(sigma * 1000.0) / 1000.0,
                                   unit, target, unit));
    };
    check(cPercent, kTargetOpenEndCorrectionPercent, "c", "%");
    check(l0Mm, kTargetDeflatedLengthMm, "ℓ0", "mm");
    check(dPercent, kTargetChamberOffsetPercent, "d", "%");
    if (parts.empty())
        return {};
    std::string text = "the holds determine ";
    for (std::size_t k = 0; k < parts.size(); ++k)
        text += (k == 0 ? "" : k + 1 == parts.size() ? " and " : ", ") + parts[k];
    return text + ": sweep higher (the default sweep to 60 kPa determines ℓ0 to about ±0.05 mm) or hold longer; "
                  "nothing can be saved from this run";
}

double worstOf(const ActuatorFigures &figures, double ChamberErrorFigures::*field)
{
    double worst = 0.0;
    for (const ChamberErrorFigures &e : figures.chambers)
        worst = std::max(worst, e.*field);
    return worst;
}

QJsonObject figuresJson(const ActuatorConstants &constants, const ActuatorFigures &figures)
{
    QJsonArray chambers;
    for (const ChamberErrorFigures &e : figures.chambers)
        chambers.append(QJsonObject{{QStringLiteral("maxAboveMm"), e.maxAboveMm},
                                    {QStringLiteral("rmsAboveMm"), e.rmsAboveMm},
                                    {QStringLiteral("maxAbovePercent"), e.maxAbovePercent},
                                    {QStringLiteral("rmsAbovePercent"), e.rmsAbovePercent},
                                    {QStringLiteral("maxBelowMm"), e.maxBelowMm},
                                    {QStringLiteral("rmsBelowMm"), e.rmsBelowMm},
                                    {QStringLiteral("maxBelowPercent"), e.maxBelowPercent},
                                    {QStringLiteral("rmsBelowPercent"), e.rmsBelowPercent},
                                    {QStringLiteral("holdsAbove"), e.holdsAbove},
                                    {QStringLiteral("holdsBelow"), e.holdsBelow}});
    return {{QStringLiteral("openEndCorrection"), array3(constants.openEndCorrection)},
            {QStringLiteral("deflatedLengthMm"), array3(constants.deflatedLengthMm)},
            {QStringLiteral("chamberOffsetMm"), constants.chamberOffsetMm},
            {QStringLiteral("chambers"), chambers}};
}

ui::ActuatorPlot actuatorPlot(const devices::BenchProfile &profile, const ActuatorCalibration &calibration,
                              const std::vector<BenchObservation> &holds, double maxKPa)
{
    ui::ActuatorPlot plot;
    plot.maxKPa = maxKPa;
    plot.stictionBelowKPa = kStictionBelowKPa;
    plot.holds = int(holds.size());
    plot.title = QStringLiteral("Displacement against pressure per chamber: %1 holds, the model before and after the fit")
                     .arg(holds.size());
    const auto before = BalloonModel::create(profile.balloon);
    const auto after = BalloonModel::create(calibration.balloon);
    for (int i = 0; i < 3; ++i) {
        ui::ChamberPanel &panel = plot.chambers[i];
        for (std::size_t k = 0; k < holds.size() && k < calibration.afterFigures.measuredDisplacementMm.size(); ++k)
            panel.measured.push_back({holds[k].pressuresKPa(i), calibration.afterFigures.measuredDisplacementMm[k](i),
                                      holds[k].rising});
        if (before)
            panel.before = [m = before.value(), i](double kPa) { return m.lengthMmClamped(i, kPa) - m.minLengthMm(i); };
        if (after)
            panel.after = [m = after.value(), i](double kPa) { return m.lengthMmClamped(i, kPa) - m.minLengthMm(i); };
    }
    return plot;
}

QJsonObject stictionBandJson(const StictionBandFit &band)
{
    return QJsonObject{{QStringLiteral("holds"), band.holds},
                       {QStringLiteral("belowKPa"), array3(band.belowKPa)},
                       {QStringLiteral("exponent"), array3(band.exponent)},
                       {QStringLiteral("playMm"), array3(band.playMm)},
                       {QStringLiteral("bandPlayMm"), array3(band.bandPlayMm)},
                       {QStringLiteral("rmsMm"), array3(band.rmsMm)},
                       {QStringLiteral("rmsWithoutMm"), array3(band.rmsWithoutMm)}};
}

Result<QByteArray> withActuatorCalibration(const QByteArray &profileJson, const ActuatorCalibration &calibration,
                                           const std::string &source)
{
    const ActuatorConstants &constants = calibration.fit.constants;
    const QJsonObject root = QJsonDocument::fromJson(profileJson).object();
    QJsonObject balloon = root.value(QStringLiteral("balloon")).toObject();
    balloon.insert(QStringLiteral("openEndCorrection"), array3(constants.openEndCorrection));
    balloon.insert(QStringLiteral("deflatedLengthMm"), array3(constants.deflatedLengthMm));
    const BalloonParams &b = calibration.balloon;
    balloon.insert(QStringLiteral("stictionBelowKPa"), array3(b.stictionBelowKPa));
    balloon.insert(QStringLiteral("stictionExponent"), array3(b.stictionExponent));
    balloon.insert(QStringLiteral("playMm"), array3(b.playMm));
    balloon.insert(QStringLiteral("stictionPlayMm"), array3(b.stictionPlayMm));
    QJsonObject geometry = root.value(QStringLiteral("geometry")).toObject();
    geometry.insert(QStringLiteral("chamberOffsetMm"), constants.chamberOffsetMm);
    return devices::withSections(profileJson,
                                 {{QStringLiteral("balloon"), balloon}, {QStringLiteral("geometry"), geometry}}, source);
}

Result<QByteArray> withTrackerToBase(const QByteArray &profileJson, const Eigen::Isometry3d &trackerToBase,
                                     const std::string &source)
{
    return devices::withSections(profileJson,
                                 {{QStringLiteral("trackerToBase"), devices::rigidTransformJson(trackerToBase)}}, source);
}

Result<SessionCalibration> sessionCalibration(const devices::BenchProfile &profile, const std::string &holdsJson)
{
    auto recorded = holdsFromJson(holdsJson);
    if (!recorded)
        return Error{recorded.error()};
    SessionCalibration out{std::move(recorded).value(), {}, {}, {}};
    const std::vector<BenchObservation> &holds = out.recorded.holds;
    if (out.recorded.kind == "actuator") {
        auto fitted = calibrateActuator(profile, holds);
        if (fitted)
            out.actuator = std::move(fitted).value();
        else
            out.failure = fitted.error();
    } else {
        auto registered = registerTracker(profile.balloon, profile.geometry, profile.trackerToBase, holds);
        if (registered)
            out.tracker = std::move(registered).value();
        else
            out.failure = registered.error();
    }
    return out;
}

QJsonObject sessionCalibrationJson(const SessionCalibration &calibration)
{
    QJsonObject out{{QStringLiteral("kind"), QString::fromStdString(calibration.recorded.kind)},
                    {QStringLiteral("holds"), qint64(calibration.recorded.holds.size())}};
    if (!calibration.failure.empty())
        out.insert(QStringLiteral("failure"), QString::fromStdString(calibration.failure));
    if (const auto &a = calibration.actuator) {
        QJsonArray residuals;
        for (std::size_t k = 0; k < a->fit.residualsMm.size(); ++k)
            residuals.append(std::isfinite(a->fit.residualsMm[k]) ? QJsonValue(a->fit.residualsMm[k]) : QJsonValue());
        out.insert(QStringLiteral("stictionBelowKPa"), kStictionBelowKPa);
        out.insert(QStringLiteral("before"), figuresJson(a->before, a->beforeFigures));
        out.insert(QStringLiteral("after"), figuresJson(a->fit.constants, a->afterFigures));
        out.insert(QStringLiteral("fitRmsMm"), a->fit.rmsMm);
        out.insert(QStringLiteral("mountingOffsetMm"), a->mountingOffset.translationMm);
        out.insert(QStringLiteral("mountingOffsetDeg"), a->mountingOffset.rotationDeg);
        out.insert(QStringLiteral("residualMmPerHold"), residuals);
        out.insert(QStringLiteral("stictionBand"), stictionBandJson(a->band));
    }
    if (const auto &r = calibration.tracker) {
        QJsonArray residuals, tre;
        for (double v : r->residualsMm)
            residuals.append(std::isfinite(v) ? QJsonValue(v) : QJsonValue());
        for (double v : r->looTreMm)
            tre.append(std::isfinite(v) ? QJsonValue(v) : QJsonValue());
        out.insert(QStringLiteral("usedPoses"), r->usedPoses);
        out.insert(QStringLiteral("freMm"), r->freMm);
        out.insert(QStringLiteral("treMm"), r->treMm);
        out.insert(QStringLiteral("trackerToBase"), devices::rigidTransformJson(r->trackerToBase));
        out.insert(QStringLiteral("residualMmPerPose"), residuals);
        out.insert(QStringLiteral("leaveOneOutTreMmPerPose"), tre);
    }
    return out;
}

} // namespace coil::app
