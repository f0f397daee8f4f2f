// SPDX-License-Identifier: BSD-3-Clause
#include "app/calibration/torquecalibrate.h"

#include "app/reports/report.h"

#include "core/anatomy/filebytes.h"
#include "core/procedure/anchormedium.h"
#include "core/files/pathcheck.h"
#include "core/format.h"

#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>

#include <algorithm>
#include <cmath>


namespace coil::app {

namespace {

Result<std::string> readCalibrationFile(const QString &path)
{
    // The checks every reader makes: no directory, FIFO or device, not empty, not huge.
    return anatomy::readFileBytes(localPath(path), kMaxTorqueCalibrationFileBytes);
}

QJsonObject figuresJson(const TorqueFitFigures &f)
{
    QJsonObject o{{QStringLiteral("pairs"), qint64(f.pairs)},
                  {QStringLiteral("rmsErrorNmm"), f.rmsErrorNmm},
                  {QStringLiteral("maxErrorNmm"), f.maxErrorNmm},
                  {QStringLiteral("percentErrorPairs"), qint64(f.percentErrorPairs)}};
    // No pair at or above the floor: there is no percentage, and a report holds no NaN.
    o.insert(QStringLiteral("meanAbsPercentError"),
             std::isfinite(f.meanAbsPercentError) ? QJsonValue(f.meanAbsPercentError) : QJsonValue());
    return o;
}

} // namespace

Result<std::vector<CalibrationPair>> readTorquePairsFile(const QString &path)
{
    auto bytes = readCalibrationFile(path);
    if (!bytes)
        return Error{bytes.error()};
    auto pairs = parseTorquePairsCsv(bytes.value());
    if (!pairs) {
        std::string message = path.toStdString() + ": " + pairs.error();
        if (pairs.error().find("'timeS,") != std::string::npos)
            message += " (a time-stamped log goes with its partner: calibrate torque COUNTS_LOG.csv "
                       "REFERENCE_LOG.csv)";
        return Error{message};
    }
    return pairs;
}

Result<AlignedTorquePairs> readTorqueLogs(const QString &countsPath, const QString &referencePath)
{
    auto countsBytes = readCalibrationFile(countsPath);
    if (!countsBytes)
        return Error{countsBytes.error()};
    auto counts = parseCountsLogCsv(countsBytes.value());
    if (!counts)
        return Error{countsPath.toStdString() + ": " + counts.error()};
    auto referenceBytes = readCalibrationFile(referencePath);
    if (!referenceBytes)
        return Error{referenceBytes.error()};
    auto reference = parseReferenceLogCsv(referenceBytes.value());
    if (!reference)
        return Error{referencePath.toStdString() + ": " + reference.error()};
    auto aligned = alignTorqueLogs(counts.value(), reference.value());
    if (!aligned)
        return Error{countsPath.toStdString() + " and " + referencePath.toStdString() + ": " + aligned.error()};
    return aligned;
}

Result<SteadyHold> readReferenceHold(const QString &path)
{
    auto bytes = readCalibrationFile(path);
    if (!bytes)
        return Error{bytes.error()};
    auto log = parseReferenceLogCsv(bytes.value());
    if (!log)
        return Error{path.toStdString() + ": " + log.error()};
    std::vector<double> values;
    values.reserve(log.value().size());
    for (const TimedValue &v : log.value())
        values.push_back(v.value);
    auto hold = steadyHold(std::move(values), kMaxReferenceHoldSpreadNmm, kMinReferenceOutlierNmm);
    if (!hold)
        return Error{path.toStdString() + ": " + hold.error()};
    return hold;
}

Result<TorqueCalibrationOutcome> calibrateTorque(const devices::BenchProfile &profile,
                                                 std::vector<CalibrationPair> pairs, int degree,
                                                 const std::string &source)
{
    std::vector<CalibrationPair> stored = reduceCalibrationPairs(pairs, devices::kMaxProfileTorquePairs);
    // Fitted to what the profile stores: the map the loop will use, not a near relative.
    auto fitted = TorqueCalibration::fit(stored, degree);
    if (!fitted)
        return Error{source + ": " + fitted.error()};
    TorqueCalibrationOutcome outcome(std::move(fitted).value());
    const TorqueCalibration &c = outcome.calibration;
    outcome.pairs = std::move(pairs);
    outcome.profilePairs = std::move(stored);
    outcome.figures = evaluateTorqueCalibration(c, outcome.pairs);

    const double atMin = c.torqueNmm(c.minCounts());
    const double atMax = c.torqueNmm(c.maxCounts());
    outcome.rangeFromNmm = std::min(atMin, atMax);
    outcome.rangeToNmm = std::max(atMin, atMax);
    outcome.preloadNmm = mediumPreset(AnchorMedium::Tissue).preloadNmm;
    if (!(outcome.rangeFromNmm <= outcome.preloadNmm && outcome.preloadNmm <= outcome.rangeToNmm))
        return Error{format("{}: the calibrated range {} to {} N·mm ({} to {} counts) does not cover the tissue "
                            "preload {} N·mm: add pairs that reach past it",
                            source, outcome.rangeFromNmm, outcome.rangeToNmm, c.minCounts(), c.maxCounts(),
                            outcome.preloadNmm)};
    const double lowestPeakNmm = mediumPreset(AnchorMedium::EF30).expectedPeakNmm;
    if (outcome.rangeFromNmm > lowestPeakNmm)
        outcome.warnings.push_back(format("the calibrated range starts at {} N·mm, above the EF30 deployment peak "
                                          "{} N·mm: lower torques are extrapolated",
                                          outcome.rangeFromNmm, lowestPeakNmm));

    if (!profile.torqueCalibration.pairs.empty()) {
        // The profile loaded, so its own pairs fit.
        if (auto old = TorqueCalibration::fit(profile.torqueCalibration.pairs, profile.torqueCalibration.degree)) {
            outcome.before = evaluateTorqueCalibration(old.value(), outcome.pairs);
            outcome.beforeDegree = old.value().degree();
            outcome.beforePairs = old.value().pairCount();
        }
    }

    QJsonObject section = QJsonDocument::fromJson(profile.sourceJson).object().value(QStringLiteral("torqueCalibration")).toObject();
    QJsonArray storedJson;
    for (const CalibrationPair &p : outcome.profilePairs)
        storedJson.append(QJsonArray{p.hallCounts, p.torqueNmm});
    section.insert(QStringLiteral("degree"), c.degree());
    section.insert(QStringLiteral("pairsCountsNmm"), storedJson);
    auto updated = devices::withSections(profile.sourceJson, QJsonObject{{QStringLiteral("torqueCalibration"), section}},
                                         profile.source);
    if (!updated)
        return Error{updated.error()};
    outcome.profileJson = std::move(updated).value();
    return outcome;
}

QJsonObject torqueCalibrationReport(const TorqueCalibrationOutcome &o)
{
    const TorqueCalibration &c = o.calibration;
    QJsonObject report = figuresJson(o.figures);
    report.insert(QStringLiteral("degree"), c.degree());
    report.insert(QStringLiteral("profilePairs"), qint64(o.profilePairs.size()));
    report.insert(QStringLiteral("minCounts"), c.minCounts());
    report.insert(QStringLiteral("maxCounts"), c.maxCounts());
    report.insert(QStringLiteral("rangeFromNmm"), o.rangeFromNmm);
    report.insert(QStringLiteral("rangeToNmm"), o.rangeToNmm);
    report.insert(QStringLiteral("preloadNmm"), o.preloadNmm);
    QJsonArray coefficients;
    for (Eigen::Index k = 0; k < c.normalizedCoefficients().size(); ++k)
        coefficients.append(c.normalizedCoefficients()(k));
    report.insert(QStringLiteral("normalizedCoefficientsNmm"), coefficients);
    // The fit on the pairs the profile stores (the same pairs when there are few enough).
    report.insert(QStringLiteral("fitRmsErrorNmm"), c.rmsErrorNmm());
    report.insert(QStringLiteral("fitMaxErrorNmm"), c.maxErrorNmm());
    if (o.before) {
        QJsonObject before = figuresJson(*o.before);
        before.insert(QStringLiteral("degree"), o.beforeDegree);
        before.insert(QStringLiteral("profilePairs"), qint64(o.beforePairs));
        report.insert(QStringLiteral("before"), before);
    } else {
        report.insert(QStringLiteral("before"), QJsonValue());
    }
    QJsonArray warnings;
    for (const auto &w : o.warnings)
        warnings.append(QString::fromStdString(w));
    report.insert(QStringLiteral("warnings"), warnings);
    return report;
}

Result<std::unique_ptr<TorqueCalibrationOutputs>> TorqueCalibrationOutputs::prepare(const QString &outPath,
                                                                                    const QString &profilePath,
                                                                                    const QString &reportPath,
                                                                                    const QStringList &otherInputs)
{
    if (outPath.isEmpty())
        return Error{"no output profile given (--out NEW.json): the input profile is never overwritten"};
    const std::string out = localPath(outPath);
    if (!profilePath.startsWith(QLatin1Char(':')) && files::sameFile(out, localPath(profilePath)))
        return Error{format("{}: is the input profile {}: write the calibrated profile to a new file",
                            outPath.toStdString(), profilePath.toStdString())};
    for (const QString &input : otherInputs)
        if (files::sameFile(out, localPath(input)))
            return Error{format("{}: is the input {}: write the calibrated profile to a new file",
                                outPath.toStdString(), input.toStdString())};
    if (!reportPath.isEmpty()) {
        const std::string report = localPath(reportPath);
        if (report == out || files::sameFile(report, out))
            return Error{format("{}: is both the report and the new profile", reportPath.toStdString())};
        QStringList inputs = otherInputs;
        if (!profilePath.startsWith(QLatin1Char(':')))
            inputs.prepend(profilePath);
        for (const QString &input : inputs)
            if (files::sameFile(report, localPath(input)))
                return Error{format("{}: is the input {}: write the report to a new file", reportPath.toStdString(),
                                    input.toStdString())};
    }
    std::unique_ptr<TorqueCalibrationOutputs> outputs(new TorqueCalibrationOutputs);
    auto profile = outputs->m_batch.addFile(out);
    if (!profile)
        return Error{profile.error()};
    outputs->m_profile = profile.value();
    if (!reportPath.isEmpty()) {
        auto report = outputs->m_batch.addFile(localPath(reportPath));
        if (!report)
            return Error{report.error()};
        outputs->m_report = report.value();
    }
    return outputs;
}

Status TorqueCalibrationOutputs::commit(const TorqueCalibrationOutcome &outcome)
{
    if (Status s = appendOutput(m_batch, m_profile, outcome.profileJson); !s)
        return s;
    if (m_report) {
        if (Status s = appendReport(m_batch, *m_report, torqueCalibrationReport(outcome)); !s)
            return s;
    }
    return m_batch.commit();
}

Result<TorqueCalibrationOutcome> calibrateTorqueAndSave(const devices::BenchProfile &profile,
                                                        const QString &profilePath,
                                                        std::vector<CalibrationPair> pairs, int degree,
                                                        const std::string &source, const QString &outPath,
                                                        const QString &reportPath)
{
    auto outputs = TorqueCalibrationOutputs::prepare(outPath, profilePath, reportPath);
    if (!outputs)
        return Error{outputs.error()};
    auto outcome = calibrateTorque(profile, std::move(pairs), degree, source);
    if (!outcome)
        return outcome;
    if (Status s = outputs.value()->commit(outcome.value()); !s)
        return Error{s.error()};
    return outcome;
}

} // namespace coil::app
