// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Calibrating the torque handle against a reference sensor: the fit, its checks, the new
// profile and the report. One path for `coilpilot calibrate torque` and the console's
// File → Calibrate → Torque… wizard.

#include "core/files/outputbatch.h"
#include "core/result.h"
#include "core/procedure/torquecalibration.h"
#include "core/procedure/torquepairs.h"
#include "devices/benchprofile.h"

#include <QByteArray>
#include <QJsonObject>
#include <QString>
#include <QStringList>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace coil::app {

/// The most bytes a pairs file or a log is read up to (100 000 rows of 160 characters).
inline constexpr std::uintmax_t kMaxTorqueCalibrationFileBytes = 16u << 20;

/// A `counts,torqueNmm` file, read and parsed (core/procedure/torquepairs.h); the error names the file,
/// the line and the value. A directory, FIFO or device is refused before it is opened.
Result<std::vector<CalibrationPair>> readTorquePairsFile(const QString &path);
/// The handle's counts log (`timeS,counts`) and the reference's (`timeS,torqueNmm`),
/// read, parsed and aligned by time; the error names the file.
Result<AlignedTorquePairs> readTorqueLogs(const QString &countsPath, const QString &referencePath);

/// A steady hold of the reference sensor may spread this much (its noise is about
/// 0.01 N·mm); a reading farther than 8 robust SDs and this from the median is a spike.
inline constexpr double kMaxReferenceHoldSpreadNmm = 0.1;
inline constexpr double kMinReferenceOutlierNmm = 0.05;

/// A reference log (`timeS,torqueNmm`, core/procedure/torquepairs.h) recorded over one steady hold,
/// reduced to its mean (steadyHold: spikes left out, a hold that was not steady refused);
/// the error names the file.
Result<SteadyHold> readReferenceHold(const QString &path);

/// What calibrating the handle gives: the fit the new profile holds, its figures, and the
/// input profile's calibration on the same pairs.
struct TorqueCalibrationOutcome {
    explicit TorqueCalibrationOutcome(TorqueCalibration fitted) : calibration(std::move(fitted)) {}

    std::vector<CalibrationPair> pairs;        ///< all of them, as given
    /// What the profile stores (devices::kMaxProfileTorquePairs at most: group means of
    /// the pairs in order of counts when there are more); the calibration is fitted to
    /// them, exactly as the profile will load it.
    std::vector<CalibrationPair> profilePairs;
    TorqueCalibration calibration;
    TorqueFitFigures figures;                  ///< the calibration on all the pairs
    double rangeFromNmm = 0.0;                 ///< the calibration at its counts range's ends,
    double rangeToNmm = 0.0;                   ///< in increasing order
    double preloadNmm = 0.0;                   ///< the tissue preload the range covers
    /// The input profile's calibration on the same pairs; empty when it had none (the
    /// handle's own estimate was in use).
    std::optional<TorqueFitFigures> before;
    int beforeDegree = 0;
    std::size_t beforePairs = 0;
    std::vector<std::string> warnings;
    QByteArray profileJson;                    ///< the new profile: only torqueCalibration changed
};

/// Fits `pairs` with TorqueCalibration::fit at `degree` and checks what a handle needs:
/// monotonic over the range (the fit's own check) and a range that covers the tissue
/// preload (core/procedure/anchormedium.h). The new profile is `profile` with its torqueCalibration
/// replaced (devices::withSections). Errors start with `source` (the pairs' file).
Result<TorqueCalibrationOutcome> calibrateTorque(const devices::BenchProfile &profile,
                                                 std::vector<CalibrationPair> pairs, int degree,
                                                 const std::string &source);

/// The report: field names as TorqueCalibration's, units in the names, the figures before
/// and after.
QJsonObject torqueCalibrationReport(const TorqueCalibrationOutcome &outcome);

/// The new profile and the report, checked before the work and written together or not
/// at all (temporary files beside them, renamed).
class TorqueCalibrationOutputs {
public:
    /// Refuses an `out` that is the input profile's file under any spelling (a symlink, a
    /// hard link, "./", ".."), a report that is the profile, the new profile or one of
    /// `otherInputs` (the pairs' files), and outputs that cannot be written. `reportPath`
    /// may be empty.
    static Result<std::unique_ptr<TorqueCalibrationOutputs>> prepare(const QString &outPath,
                                                                     const QString &profilePath,
                                                                     const QString &reportPath = {},
                                                                     const QStringList &otherInputs = {});
    /// Writes both; once only.
    Status commit(const TorqueCalibrationOutcome &outcome);

private:
    TorqueCalibrationOutputs() = default;
    files::OutputBatch m_batch;
    files::OutputBatch::Id m_profile = 0;
    std::optional<files::OutputBatch::Id> m_report;
};

/// The whole of saving a calibration, as the wizard does it: prepare, calibrate, commit.
Result<TorqueCalibrationOutcome> calibrateTorqueAndSave(const devices::BenchProfile &profile,
                                                        const QString &profilePath,
                                                        std::vector<CalibrationPair> pairs, int degree,
                                                        const std::string &source, const QString &outPath,
                                                        const QString &reportPath = {});

} // namespace coil::app
