// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The torque handle's calibration data as files give it: `counts,torqueNmm` pairs, or two
// time-stamped logs (the handle's raw counts, `timeS,counts`, and the reference sensor's
// torque, `timeS,torqueNmm`) paired by time. And how well a calibration matches pairs.

#include "core/result.h"
#include "core/procedure/torquecalibration.h"

#include <cstddef>
#include <string_view>
#include <vector>

namespace coil {

/// The most rows a calibration file may hold: 100 s of a 1 kHz log, and far more pairs
/// than a calibration needs; memory stays bounded.
inline constexpr std::size_t kMaxTorqueCalibrationRows = 100000;
/// Values a calibration file may hold. Beyond them a field is a mistake (a unit, a column
/// swapped), not a measurement: a 24-bit ADC counts to 16.8 million, the paper's handle
/// reads up to a few N·mm, the Nano17 to 120 N·mm.
inline constexpr double kMaxCalibrationCounts = 1e8;
inline constexpr double kMaxCalibrationTorqueNmm = 1000.0;
inline constexpr double kMaxCalibrationTimeS = 1e10; ///< Unix time fits

/// One sample of a time-stamped log: the time and the value of its second column.
struct TimedValue {
    double timeS = 0.0;
    double value = 0.0;
};

/// Parses `counts,torqueNmm` rows: one pair a line, comma separated (blanks around fields
/// allowed), blank lines and lines starting with '#' ignored. A header line before the
/// first row is optional; when present it must name the two columns (`counts,torqueNmm`).
/// A message names the line and the value ("line 7: torqueNmm is 'abc', not a number");
/// the caller adds the file name. Refused: text, NaN, infinities, values beyond the
/// limits above, a wrong number of fields, no rows, more than `maxRows` rows.
Result<std::vector<CalibrationPair>> parseTorquePairsCsv(std::string_view text,
                                                         std::size_t maxRows = kMaxTorqueCalibrationRows);

/// Parses the handle's raw-counts log, `timeS,counts` rows (header optional, as above),
/// time strictly increasing.
Result<std::vector<TimedValue>> parseCountsLogCsv(std::string_view text,
                                                  std::size_t maxRows = kMaxTorqueCalibrationRows);
/// Parses the reference sensor's log, `timeS,torqueNmm` rows (header optional, as above),
/// time strictly increasing.
Result<std::vector<TimedValue>> parseReferenceLogCsv(std::string_view text,
                                                     std::size_t maxRows = kMaxTorqueCalibrationRows);

/// The pairs two logs give.
struct AlignedTorquePairs {
    std::vector<CalibrationPair> pairs; ///< one per counts sample inside the reference's span
    std::size_t countsSamples = 0;      ///< in the counts log
    std::size_t outsideReferenceSpan = 0; ///< counts samples before or after the reference
    /// Counts samples left out as spikes (a radio burst corrupting one ADC reading): far
    /// from the median of the five around them.
    std::size_t spikesLeftOut = 0;
    double fromS = 0.0;                 ///< the time the pairs span
    double toS = 0.0;
};

/// Pairs each counts sample inside the reference log's time span with the reference
/// torque interpolated linearly at its time (the logs need not share their clocks' ticks,
/// only the clock). A counts sample farther than 8 robust standard deviations (σ at least
/// 0.5 counts, so at least 4 counts) from the median of the five samples around it is a spike and left out. Refuses
/// logs that do not overlap in time, naming both spans.
Result<AlignedTorquePairs> alignTorqueLogs(const std::vector<TimedValue> &counts,
                                           const std::vector<TimedValue> &reference);

/// How well a calibration reproduces a set of pairs (its own, or others).
struct TorqueFitFigures {
    std::size_t pairs = 0;
    double rmsErrorNmm = 0.0;
    double maxErrorNmm = 0.0;
    /// As TorqueCalibration::meanAbsPercentError: over the pairs whose |reference| is at or
    /// above the floor; NaN when none is.
    double meanAbsPercentError = 0.0;
    std::size_t percentErrorPairs = 0;
};

/// `calibration` evaluated on `pairs` (outside its range: its linear extrapolation).
TorqueFitFigures evaluateTorqueCalibration(const TorqueCalibration &calibration,
                                           const std::vector<CalibrationPair> &pairs,
                                           double percentErrorFloorNmm
                                           = TorqueCalibration::defaultPercentErrorFloorNmm);

/// A steady hold's readings (the handle's counts, or the reference's torque) reduced to one
/// value: the mean, with outliers (spikes) left out.
struct SteadyHold {
    double mean = 0.0;
    double stdDev = 0.0;          ///< of the readings kept
    std::size_t readings = 0;     ///< kept
    std::size_t outliers = 0;     ///< left out
};

/// The mean of `values`, leaving out those farther than 8 robust standard deviations (and
/// `minOutlier`) from the median. Refuses fewer than 3 readings, and a hold that was not
/// steady: a standard deviation of the kept readings above `maxStdDev` (the message says
/// both).
Result<SteadyHold> steadyHold(std::vector<double> values, double maxStdDev, double minOutlier);

/// At most `maxPairs` pairs that stand for `pairs` in a least-squares fit: the pairs
/// themselves when there are few enough; else, in order of counts, `maxPairs` groups of
/// (nearly) equal size, each replaced by its mean counts and mean torque, so that every
/// group weighs the same as the pairs it replaces.
std::vector<CalibrationPair> reduceCalibrationPairs(std::vector<CalibrationPair> pairs, std::size_t maxPairs);

} // namespace coil
