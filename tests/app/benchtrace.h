// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Traces on simulated benches that are not the profile's: the plant drawn per chamber over
// what real balloons show, the tracker over what real trackers do, and annuli drawn over the
// reachable workspace. Shared by the tracker-rate tests, the randomised bench test and
// bench_tracking, so that the benchmark measures what the tests check.

#include "devices/benchprofile.h"

#include <Eigen/Core>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace coil::testing {

/// The profile shipped in resources/profiles/sim.json.
devices::BenchProfile defaultProfile();

/// What a bench's plant and tracker are, off the profile's model.
struct BenchDraw {
    std::array<double, 3> openEndCorrectionScale{1.0, 1.0, 1.0}; ///< plant c_i / nominal c_i
    std::array<double, 3> deflatedLengthScale{1.0, 1.0, 1.0};    ///< plant ℓ0,i / nominal ℓ0,i
    double chamberOffsetScale = 1.0;                             ///< plant d / nominal d
    double stictionBelowKPa = 5.0;
    double stictionExponent = 2.5;
    double bandPlayMm = 2.0;  ///< the stack's play in the stiction band
    double playMm = 0.15;     ///< and above it
    double lagS = 0.03;       ///< the stack follows its pressure this fast
    double rateHz = 40.0;
    double latencyMs = 25.0;
    double noiseMm = 0.3;
    double dropProbability = 0.01;
    std::uint64_t seed = 1;   ///< the simulator's noise
    /// The band as the bench's calibration gave it to the controller's model (0: none).
    std::array<double, 3> modelStictionBelowKPa{0.0, 0.0, 0.0};
    std::array<double, 3> modelStictionExponent{1.0, 1.0, 1.0};
    std::array<double, 3> modelPlayMm{0.0, 0.0, 0.0};
    std::array<double, 3> modelStictionPlayMm{0.0, 0.0, 0.0};
    bool adaptation = true; ///< the controller's model adapts online (planner.adaptation)
    /// The bench as one line that names every value, to re-run a failure.
    std::string describe() const;
    /// `profile` with this plant and tracker; the tracker timeout raised to latency + two
    /// frame periods (one frame dropped) + 25 ms where the default would not do, as a bench's profile must.
    devices::BenchProfile applyTo(devices::BenchProfile profile) const;
};

/// The profile's own bench (as sim.json gives it).
BenchDraw profileBench(const devices::BenchProfile &profile);
/// Every value drawn over the range of issue 35: c 0.75–1.25 and ℓ0 and d ±15 % per
/// chamber, a stiction band of 3–10 kPa, play 0.05–0.3 mm, tracker 20–60 Hz, latency up
/// to 75 ms, noise up to 0.6 mm, drops up to 10 %. The band is given to the controller's
/// model as a calibration measures it: each chamber's pressure within ±15 % of the plant's,
/// its exponent within ±0.4.
BenchDraw randomBench(std::mt19937_64 &rng);

struct Annulus {
    std::vector<Eigen::Vector3d> landmarksMm;
    std::vector<Eigen::Vector3d> pathMm;
    std::string describe() const; ///< the landmarks, to re-run a failure
};
/// A closed curve through 10–24 landmarks: an ellipse of 16–40 mm across (aspect 0.7–1),
/// a saddle up to 6 mm high, tilted up to 15°, anywhere in the workspace that both the
/// nominal model and `plant` reach with every chamber below `ceilingKPa` (low ones, where
/// chambers are in the stiction band, included). Empty if 400 draws find none.
Annulus randomAnnulus(std::mt19937_64 &rng, const devices::BenchProfile &profile, const BenchDraw &plant,
                      double ceilingKPa, int pathPoints = 500);
/// The plate moved out of the annulus' way (the randomised benches trace free space).
void plateOutOfTheWay(devices::BenchProfile &profile);

struct TraceResult {
    std::size_t reached = 0;
    std::size_t skipped = 0;
    bool finished = false;
    bool refused = false;    ///< the path was refused before the trace (refusal says why)
    std::string refusal;
    std::vector<std::string> warnings; ///< every warning or error the loop posted
    double medianMm = std::nan("");
    double p95Mm = std::nan("");
    double maxMm = std::nan("");
    double virtualS = 0.0;   ///< virtual time from the start of the trace to its end
    /// From the first goal reached on: how far the true tip ever was from the path's nearest
    /// point (sampled every 10 ms), and the highest set point the loop sent.
    double maxOffPathMm = 0.0;
    double maxSetpointKPa = 0.0;
    std::string describe() const;
};
/// Traces `path` as `coilpilot trace` does (1 ms ticks, virtual time); the error of each goal
/// reached is |true tip − goal|, the simulator's ground truth.
TraceResult trace(const devices::BenchProfile &profile, const std::vector<Eigen::Vector3d> &path,
                  std::uint64_t seed);

} // namespace coil::testing
