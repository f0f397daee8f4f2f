// SPDX-License-Identifier: BSD-3-Clause
#include "core/procedure/torquepairs.h"

#include "core/csvfields.h"
#include "core/format.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace coil {

namespace {

enum class Parsed { Number, OutOfRange, NotANumber };

Parsed parseDouble(std::string_view field, double &value)
{
    if (!field.empty() && field.front() == '+')
        field.remove_prefix(1);
    if (field.empty())
        return Parsed::NotANumber;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), value);
    if (end != field.data() + field.size())
        return Parsed::NotANumber;
    if (ec == std::errc::result_out_of_range)
        return Parsed::OutOfRange;
    return ec == std::errc() ? Parsed::Number : Parsed::NotANumber;
}

bool equalsIgnoringCase(std::string_view a, std::string_view b)
{
    return a.size() == b.size()
           && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
                  return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
              });
}

/// One column of a two-column file: its name (as a header spells it), unit word for
/// messages and the largest magnitude it may hold.
struct Column {
    const char *name;
    const char *unit;
    double limit;
};

constexpr Column kCounts{"counts", "counts", kMaxCalibrationCounts};
constexpr Column kTorque{"torqueNmm", "N·mm", kMaxCalibrationTorqueNmm};
constexpr Column kTime{"timeS", "s", kMaxCalibrationTimeS};

struct Row {
    double a = 0.0;
    double b = 0.0;
    std::size_t line = 0;
};

/// Rows of two numbers, the columns `a` and `b` of `what` (for messages).
Result<std::vector<Row>> parseTwoColumns(std::string_view text, std::size_t maxRows,
                                                               const Column &a, const Column &b,
                                                               const char *what)
{
    const Column columns[2] = {a, b};
    const std::string expected = std::string(a.name) + "," + b.name;
    std::vector<Row> rows;
    bool headerAllowed = true;
    CsvLines lines(text);
    while (lines.next()) {
        const std::size_t lineNumber = lines.lineNumber();
        const std::string_view line = lines.line();
        const auto &fields = lines.fields();
        if (headerAllowed) {
            headerAllowed = false;
            // A header is a line with no number in it; a row with a mistyped number is an
            // error below, not a header.
            bool anyNumber = false;
            for (const auto &f : fields) {
                double v = 0.0;
                anyNumber = anyNumber || parseDouble(f, v) != Parsed::NotANumber;
            }
            if (!anyNumber) {
                if (fields.size() == 2 && equalsIgnoringCase(fields[0], a.name) && equalsIgnoringCase(fields[1], b.name))
                    continue;
                return Error{format("line {}: the header {} does not name the columns {} of {}", lineNumber,
                                    quote(line, '\''), expected, what)};
            }
        }
        if (rows.size() == maxRows)
            return Error{format("line {}: more than {} rows, the most a calibration file may hold", lineNumber,
                                maxRows)};
        if (fields.size() != 2)
            return Error{format("line {}: expected 2 fields {}, found {}", lineNumber, expected, fields.size())};
        double values[2] = {0.0, 0.0};
        for (int i = 0; i < 2; ++i) {
            const Column &c = columns[i];
            switch (parseDouble(fields[std::size_t(i)], values[i])) {
            case Parsed::NotANumber:
                return Error{format("line {}: {} is {}, not a number", lineNumber, c.name,
                                    quote(fields[std::size_t(i)], '\''))};
            case Parsed::OutOfRange:
                return Error{format("line {}: {} is {}, beyond ±{} {}", lineNumber, c.name,
                                    quote(fields[std::size_t(i)], '\''), c.limit, c.unit)};
            case Parsed::Number:
                break;
            }
            if (!std::isfinite(values[i]))
                return Error{format("line {}: {} is {}, not a finite number", lineNumber, c.name,
                                    quote(fields[std::size_t(i)], '\''))};
            if (std::abs(values[i]) > c.limit)
                return Error{format("line {}: {} is {}, beyond ±{} {}", lineNumber, c.name,
                                    quote(fields[std::size_t(i)], '\''), c.limit, c.unit)};
        }
        rows.push_back({values[0], values[1], lineNumber});
    }
    if (rows.empty())
        return Error{format("no rows (expected {} of {})", expected, what)};
    return rows;
}

Result<std::vector<TimedValue>> parseLog(std::string_view text, std::size_t maxRows, const Column &value,
                                         const char *what)
{
    auto rows = parseTwoColumns(text, maxRows, kTime, value, what);
    if (!rows)
        return Error{rows.error()};
    std::vector<TimedValue> log;
    log.reserve(rows.value().size());
    for (const Row &row : rows.value()) {
        if (!log.empty() && !(row.a > log.back().timeS))
            return Error{format("line {}: timeS is {} s, not after the row before's {} s: a log's time must "
                                "increase",
                                row.line, row.a, log.back().timeS)};
        log.push_back({row.a, row.b});
    }
    return log;
}

double median(std::vector<double> v)
{
    const auto mid = v.begin() + std::ptrdiff_t(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    if (v.size() % 2 == 1)
        return *mid;
    const double upper = *mid;
    return 0.5 * (upper + *std::max_element(v.begin(), mid));
}

/// Which counts samples are spikes: far from the median of the five around them.
std::vector<bool> countsSpikes(const std::vector<TimedValue> &counts)
{
    const std::size_t n = counts.size();
    std::vector<bool> spike(n, false);
    if (n < 5)
        return spike;
    std::vector<double> residual(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t from = std::min(i >= 2 ? i - 2 : 0, n - 5);
        std::vector<double> window;
        for (std::size_t k = from; k < from + 5; ++k)
            window.push_back(counts[k].value);
        residual[i] = counts[i].value - median(window);
    }
    std::vector<double> magnitudes;
    for (double r : residual)
        magnitudes.push_back(std::abs(r));
    const double sigma = std::max(0.5, 1.4826 * median(magnitudes));
    const double limit = std::max(3.0, 8.0 * sigma);
    for (std::size_t i = 0; i < n; ++i)
        spike[i] = std::abs(residual[i]) > limit;
    return spike;
}

} // namespace

Result<std::vector<CalibrationPair>> parseTorquePairsCsv(std::string_view text, std::size_t maxRows)
{
    auto rows = parseTwoColumns(text, maxRows, kCounts, kTorque, "calibration pairs");
    if (!rows)
        return Error{rows.error()};
    std::vector<CalibrationPair> pairs;
    pairs.reserve(rows.value().size());
    for (const Row &row : rows.value())
        pairs.push_back({row.a, row.b});
    return pairs;
}

Result<std::vector<TimedValue>> parseCountsLogCsv(std::string_view text, std::size_t maxRows)
{
    return parseLog(text, maxRows, kCounts, "a counts log");
}

Result<std::vector<TimedValue>> parseReferenceLogCsv(std::string_view text, std::size_t maxRows)
{
    return parseLog(text, maxRows, kTorque, "a reference log");
}

Result<AlignedTorquePairs> alignTorqueLogs(const std::vector<TimedValue> &counts,
                                           const std::vector<TimedValue> &reference)
{
    if (counts.empty() || reference.empty())
        return Error{"a log has no samples"};
    AlignedTorquePairs aligned;
    aligned.countsSamples = counts.size();
    const double from = reference.front().timeS;
    const double to = reference.back().timeS;
    const std::vector<bool> spikes = countsSpikes(counts);
    std::size_t k = 0; // reference[k].timeS <= t < reference[k + 1].timeS
    for (std::size_t i = 0; i < counts.size(); ++i) {
        const TimedValue &c = counts[i];
        if (c.timeS < from || c.timeS > to) {
            ++aligned.outsideReferenceSpan;
            continue;
        }
        if (spikes[i]) {
            ++aligned.spikesLeftOut;
            continue;
        }
        while (k + 1 < reference.size() && reference[k + 1].timeS <= c.timeS)
            ++k;
        double torque = reference[k].value;
        if (k + 1 < reference.size()) {
            const TimedValue &r0 = reference[k];
            const TimedValue &r1 = reference[k + 1];
            const double w = (c.timeS - r0.timeS) / (r1.timeS - r0.timeS);
            torque = r0.value + w * (r1.value - r0.value);
        }
        if (aligned.pairs.empty())
            aligned.fromS = c.timeS;
        aligned.toS = c.timeS;
        aligned.pairs.push_back({c.value, torque});
    }
    if (aligned.pairs.empty())
        return Error{format("the logs do not overlap in time: the counts from {} to {} s, the reference from {} to "
                            "{} s",
                            counts.front().timeS, counts.back().timeS, from, to)};
    return aligned;
}

TorqueFitFigures evaluateTorqueCalibration(const TorqueCalibration &calibration,
                                           const std::vector<CalibrationPair> &pairs, double percentErrorFloorNmm)
{
    TorqueFitFigures f;
    f.pairs = pairs.size();
    double sumSquares = 0.0;
    double sumPercent = 0.0;
    for (const CalibrationPair &p : pairs) {
        const double error = std::abs(calibration.torqueNmm(p.hallCounts) - p.torqueNmm);
        sumSquares += error * error;
        f.maxErrorNmm = std::max(f.maxErrorNmm, error);
        if (std::abs(p.torqueNmm) >= percentErrorFloorNmm && p.torqueNmm != 0.0) {
            sumPercent += 100.0 * error / std::abs(p.torqueNmm);
            ++f.percentErrorPairs;
        }
    }
    f.rmsErrorNmm = pairs.empty() ? 0.0 : std::sqrt(sumSquares / double(pairs.size()));
    f.meanAbsPercentError = f.percentErrorPairs > 0 ? sumPercent / double(f.percentErrorPairs)
                                                    : std::numeric_limits<double>::quiet_NaN();
    return f;
}

Result<SteadyHold> steadyHold(std::vector<double> values, double maxStdDev, double minOutlier)
{
    if (values.size() < 3)
        return Error{format("{} readings in the hold: at least 3 are needed", values.size())};
    for (double v : values)
        if (!std::isfinite(v))
            return Error{format("a reading of the hold is {}, not a finite number", v)};
    const double centre = median(values);
    std::vector<double> deviations;
    for (double v : values)
        deviations.push_back(std::abs(v - centre));
    const double limit = std::max(minOutlier, 8.0 * 1.4826 * median(deviations));
    SteadyHold hold;
    double sum = 0.0;
    double sumSquares = 0.0;
    for (double v : values) {
        if (std::abs(v - centre) > limit) {
            ++hold.outliers;
            continue;
        }
        ++hold.readings;
        sum += v;
        sumSquares += v * v;
    }
    hold.mean = sum / double(hold.readings);
    hold.stdDev = std::sqrt(std::max(0.0, sumSquares / double(hold.readings) - hold.mean * hold.mean));
    if (!(hold.stdDev <= maxStdDev))
        return Error{format("the hold was not steady: its readings spread by {} (standard deviation), more than {}",
                            fixed(hold.stdDev, 2), maxStdDev)};
    return hold;
}

std::vector<CalibrationPair> reduceCalibrationPairs(std::vector<CalibrationPair> pairs, std::size_t maxPairs)
{
    if (pairs.size() <= maxPairs || maxPairs == 0)
        return pairs;
    std::stable_sort(pairs.begin(), pairs.end(),
                     [](const CalibrationPair &x, const CalibrationPair &y) { return x.hallCounts < y.hallCounts; });
    std::vector<CalibrationPair> reduced;
    reduced.reserve(maxPairs);
    const std::size_t n = pairs.size();
    for (std::size_t g = 0; g < maxPairs; ++g) {
        const std::size_t begin = g * n / maxPairs;
        const std::size_t end = (g + 1) * n / maxPairs;
        double counts = 0.0;
        double torque = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
            counts += pairs[i].hallCounts;
            torque += pairs[i].torqueNmm;
        }
        const double m = double(end - begin);
        reduced.push_back({counts / m, torque / m});
    }
    return reduced;
}

} // namespace coil
