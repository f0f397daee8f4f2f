// SPDX-License-Identifier: BSD-3-Clause
// Issue 35, item 2: the films' stiction band in the controller's model. On a bench whose
// films stick below 10 kPa, annuli low enough to need chambers in the band skip goals with
// a model that has no band, and trace every goal with the band as a calibration gives it.
#include "benchtrace.h"

#include <gtest/gtest.h>

using namespace coil;
using namespace coil::testing;

TEST(StictionBand, InTheModelNoGoalIsSkippedWhereWithoutItGoalsAre)
{
    const devices::BenchProfile base = defaultProfile();
    BenchDraw bench = profileBench(base);
    bench.stictionBelowKPa = 10.0;
    // The band's own effect, on the offset filter: the adaptation (on by default) traces
    // these annuli without the band in the model too, and skips nothing either.
    bench.adaptation = false;
    // A model without the band or play (sim.json's has the 5 kPa band as calibrated).
    bench.modelStictionBelowKPa = {0.0, 0.0, 0.0};
    bench.modelPlayMm = bench.modelStictionPlayMm = {0.0, 0.0, 0.0};
    // The band as a calibration measures it: near the plant's, not the plant's.
    BenchDraw withBand = bench;
    withBand.modelStictionBelowKPa = {9.2, 10.5, 9.8};
    withBand.modelStictionExponent = {2.3, 2.8, 2.5};
    std::mt19937_64 rng(3500);
    std::size_t skippedWithout = 0;
    for (int i = 0; i < 4; ++i) {
        devices::BenchProfile profile = withBand.applyTo(base);
        plateOutOfTheWay(profile);
        const Annulus annulus = randomAnnulus(rng, profile, withBand, 90.0);
        ASSERT_FALSE(annulus.pathMm.empty());
        const TraceResult r = trace(profile, annulus.pathMm, 100 + std::uint64_t(i));
        EXPECT_TRUE(r.finished) << "annulus " << i + 1 << ": " << r.describe() << "\n" << annulus.describe();
        EXPECT_EQ(r.skipped, 0u) << "annulus " << i + 1 << ": " << r.describe() << "\n" << annulus.describe();
        EXPECT_LE(r.maxMm, 1.3) << "annulus " << i + 1 << ": " << r.describe();
        devices::BenchProfile without = bench.applyTo(base);
        plateOutOfTheWay(without);
        skippedWithout += trace(without, annulus.pathMm, 100 + std::uint64_t(i)).skipped;
    }
    // The same annuli without the band in the model: what the band is for.
    EXPECT_GT(skippedWithout, 0u);
}
