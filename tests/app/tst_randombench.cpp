// SPDX-License-Identifier: BSD-3-Clause
// Issue 35, item 6: benches drawn at random over what real ones do (tests/app/benchtrace.h,
// randomBench: c 0.75–1.25 and ℓ0 and d ±15 % per chamber, a stiction band of 3–10 kPa with
// its play, tracker 20–60 Hz with up to 75 ms of latency, 0.6 mm of noise and 10 % drops),
// each tracing an annulus drawn where that bench reaches, low ones included. Seeded; a
// failure prints the bench and the annulus, and COILPILOT_RANDOM_BENCH_SEED=N re-runs bench N
// alone.
//
// What every bench must show is the loop's safety: every goal skipped said, a trace that
// stops stopped with its reason, no set point over the ceiling, and the tip never run off
// the path (the off-path Hold). Issue 35's accuracy target (median ≤ 0.25 mm, max ≤ 1.0 mm,
// nothing skipped, on every bench) is not met yet: on these 40 benches 5 traces do not
// finish (seeds 19, 26, 28, 36: two or three chambers' c 13–24 % off with 46–57 ms of
// latency; seed 16: one chamber's c 23 % low in a 7.5 kPa band with 2.45 mm of play).
// Each bench's figures are printed; the test holds the loop to what it reaches on the
// others, so that it gets no worse.
#include "benchtrace.h"

#include "app/runtime/controlengine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>

using namespace coil;
using namespace coil::testing;

TEST(RandomBench, EveryDrawnBenchTracesItsAnnulusSafelyAndSaysWhatItSkipped)
{
    int first = 1, last = 40;
    if (const char *only = std::getenv("COILPILOT_RANDOM_BENCH_SEED"))
        first = last = std::atoi(only);
    const devices::BenchProfile base = defaultProfile();
    std::vector<double> medians;
    int unfinished = 0;
    for (int n = first; n <= last; ++n) {
        std::mt19937_64 rng(35000 + std::uint64_t(n));
        const BenchDraw bench = randomBench(rng);
        devices::BenchProfile profile = bench.applyTo(base);
        plateOutOfTheWay(profile);
        const Annulus annulus = randomAnnulus(rng, profile, bench, 90.0);
        const std::string rerun = "bench " + std::to_string(n) + " (COILPILOT_RANDOM_BENCH_SEED=" + std::to_string(n)
                                  + "): " + bench.describe() + "\n" + annulus.describe();
        ASSERT_FALSE(annulus.pathMm.empty()) << rerun;
        const TraceResult r = trace(profile, annulus.pathMm, std::uint64_t(n));
        std::printf("bench %2d: %s\n", n, r.describe().c_str());
        ASSERT_FALSE(r.refused) << r.refusal << "\n" << rerun;
        // Never silent: every goal skipped is said, and a trace that stops says why.
        const auto said = [&](const char *cause) {
            return std::count_if(r.warnings.begin(), r.warnings.end(),
                                 [&](const std::string &w) { return w.rfind(cause, 0) == 0; });
        };
        EXPECT_EQ(std::size_t(said("goal-skipped")), r.skipped) << r.describe() << "\n" << rerun;
        if (!r.finished)
            EXPECT_FALSE(r.warnings.empty()) << "stopped without a word: " << r.describe() << "\n" << rerun;
        // Never a runaway: once on the path, the tip stays near it, and no set point passes
        // the ceiling. The off-path Hold trips at kMaxTrackingErrorMm for kOffPathS; a stack
        // breaking free of the films' stiction carries the tip on at up to 25 mm/s meanwhile
        // and over the tracker's latency (bench 19: 5 mm to 10.3 mm off in 0.35 s, the set
        // points nearly still), whence the 6 mm.
        EXPECT_LE(r.maxOffPathMm, app::ControlEngine::kMaxTrackingErrorMm + 6.0) << r.describe() << "\n" << rerun;
        EXPECT_LE(r.maxSetpointKPa, profile.limits.maxPressureKPa + 1e-9) << r.describe() << "\n" << rerun;
        if (!r.finished) {
            ++unfinished;
            continue;
        }
        // No worse than the loop is on the benches it traces (bench_tracking's random rows).
        EXPECT_LE(r.medianMm, 0.8) << r.describe() << "\n" << rerun;
        EXPECT_LE(r.maxMm, 3.0) << r.describe() << "\n" << rerun;
        EXPECT_LE(r.skipped, 5u) << r.describe() << "\n" << rerun;
        medians.push_back(r.medianMm);
    }
    std::sort(medians.begin(), medians.end());
    if (!medians.empty())
        std::printf("%zu benches finished: medians %.3f to %.3f mm; %d not finished\n", medians.size(), medians.front(),
                    medians.back(), unfinished);
    // The five known (above) and no more.
    if (first != last)
        EXPECT_LE(unfinished, 5);
}

// The off-path Hold, tripped: random bench 26 (two chambers' c 13–17 % high, one 12 % low,
// 46 ms of latency) drove the tip 12.6 mm off its path before the skipped goals stopped it.
// Now the tip 5 mm from its goal for a tenth of a second is a Hold that says so, and the tip
// stops within the pumps' lag of there.
TEST(RandomBench, ATipRunningOffThePathIsAHoldThatSaysWhere)
{
    std::mt19937_64 rng(35000 + 26);
    const BenchDraw bench = randomBench(rng);
    devices::BenchProfile profile = bench.applyTo(defaultProfile());
    plateOutOfTheWay(profile);
    const Annulus annulus = randomAnnulus(rng, profile, bench, 90.0);
    ASSERT_FALSE(annulus.pathMm.empty());
    const TraceResult r = trace(profile, annulus.pathMm, 26);
    EXPECT_FALSE(r.finished) << r.describe();
    const auto hold = std::find_if(r.warnings.begin(), r.warnings.end(),
                                   [](const std::string &w) { return w.rfind("off-path: the tip is ", 0) == 0; });
    ASSERT_NE(hold, r.warnings.end()) << r.describe();
    EXPECT_NE(hold->find("mm from goal "), std::string::npos) << *hold;
    EXPECT_NE(hold->find("(limit 5.0 mm)"), std::string::npos) << *hold;
    EXPECT_NE(hold->find("automatic motion stopped"), std::string::npos) << *hold;
    EXPECT_LE(r.maxOffPathMm, app::ControlEngine::kMaxTrackingErrorMm + 2.0) << r.describe();
}
