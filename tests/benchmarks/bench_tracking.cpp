// SPDX-License-Identifier: BSD-3-Clause
// Issue 35's matrix: the loop's tracking on benches whose plant is off the profile's model,
// cell by cell (resources/guide/performance.md). Built by the dev and release presets, not run by ctest:
//   build/release/tests/benchmarks/bench_tracking [annuli per cell, default 6]
// COILPILOT_TRACKING_CELLS=text runs only the cells whose names contain it;
// COILPILOT_TRACKING_VERBOSE=1 prints each trace's figures with its bench, and every warning
// the loop posted, on stderr.
// Each cell traces its own seeded annuli, with the offset filter and with the adaptation
// (planner.adaptation), the same annuli and benches for both (drawn where the cell's plant and the model both
// reach) with the plate out of the way; errors are the simulator's ground truth at each goal
// reached. The "random" rows draw the whole bench (tests/app/benchtrace.h, randomBench).
#include "../app/benchtrace.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

using namespace coil;
using namespace coil::testing;

namespace {

struct Cell {
    const char *name;
    std::function<BenchDraw(const BenchDraw &nominal, std::mt19937_64 &rng)> bench;
};

double at(std::vector<double> v, double q)
{
    if (v.empty())
        return std::nan("");
    std::sort(v.begin(), v.end());
    return v[std::size_t(q * double(v.size() - 1))];
}

} // namespace

int main(int argc, char **argv)
{
    const int annuli = argc > 1 ? std::max(1, std::atoi(argv[1])) : 6;
    const devices::BenchProfile base = defaultProfile();
    const BenchDraw nominal = profileBench(base);
    auto with = [](std::function<void(BenchDraw &)> f) {
        return [f](const BenchDraw &n, std::mt19937_64 &) {
            BenchDraw b = n;
            f(b);
            return b;
        };
    };
    const std::vector<Cell> cells{
        {"nominal", with([](BenchDraw &) {})},
        {"nominal, without the band in the model (before calibrate actuator)", with([](BenchDraw &b) {
             b.modelStictionBelowKPa = {0.0, 0.0, 0.0};
             b.modelStictionExponent = {1.0, 1.0, 1.0};
             b.modelPlayMm = {0.0, 0.0, 0.0};
             b.modelStictionPlayMm = {0.0, 0.0, 0.0};
         })},
        {"c x0.85, every chamber", with([](BenchDraw &b) { b.openEndCorrectionScale = {0.85, 0.85, 0.85}; })},
        {"c x1.15", with([](BenchDraw &b) { b.openEndCorrectionScale = {1.15, 1.15, 1.15}; })},
        {"c per chamber [0.85, 1.15, 1.0]", with([](BenchDraw &b) { b.openEndCorrectionScale = {0.85, 1.15, 1.0}; })},
        {"l0 x1.15", with([](BenchDraw &b) { b.deflatedLengthScale = {1.15, 1.15, 1.15}; })},
        {"stiction band 10 kPa", with([](BenchDraw &b) { b.stictionBelowKPa = 10.0; })},
        {"stiction band 10 kPa, in the model", with([](BenchDraw &b) {
             b.stictionBelowKPa = 10.0;
             b.modelStictionBelowKPa = {10.0, 10.0, 10.0};
             b.modelStictionExponent = {b.stictionExponent, b.stictionExponent, b.stictionExponent};
         })},
        {"c x1.15, 20 Hz, noise 0.6 mm", with([](BenchDraw &b) {
             b.openEndCorrectionScale = {1.15, 1.15, 1.15};
             b.rateHz = 20.0;
             b.noiseMm = 0.6;
         })},
        {"random benches (issue 35's ranges)", [](const BenchDraw &, std::mt19937_64 &rng) { return randomBench(rng); }},
    };
    std::printf("| bench | loop | median | p95 | max | skipped | unfinished | time to last goal |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (const Cell &cell : cells)
    for (const bool adapt : {false, true}) {
        // COILPILOT_TRACKING_CELLS=text: only the cells whose names contain it.
        if (const char *only = std::getenv("COILPILOT_TRACKING_CELLS"); only && !std::strstr(cell.name, only))
            continue;
        std::mt19937_64 rng(3500);
        std::vector<double> medians, p95s, maxes, times;
        std::size_t skipped = 0;
        int unfinished = 0;
        for (int i = 0; i < annuli; ++i) {
            BenchDraw bench = cell.bench(nominal, rng);
            bench.adaptation = adapt;
            devices::BenchProfile profile = bench.applyTo(base);
            plateOutOfTheWay(profile);
            const Annulus annulus = randomAnnulus(rng, profile, bench, 90.0);
            if (annulus.pathMm.empty())
                continue;
            const TraceResult r = trace(profile, annulus.pathMm, bench.seed + std::uint64_t(i));
            if (std::getenv("COILPILOT_TRACKING_VERBOSE")) {
                std::fprintf(stderr, "%s %s #%d: %s\n  %s\n", cell.name, adapt ? "adaptive" : "offset", i,
                             r.describe().c_str(), bench.describe().c_str());
                for (const std::string &w : r.warnings)
                    std::fprintf(stderr, "  %s\n", w.c_str());
            }
            skipped += r.skipped;
            if (!r.finished) {
                ++unfinished;
                continue;
            }
            medians.push_back(r.medianMm);
            p95s.push_back(r.p95Mm);
            maxes.push_back(r.maxMm);
            times.push_back(r.virtualS);
        }
        std::printf("| %s | %s | %.2f–%.2f | %.2f–%.2f | %.2f–%.2f | %zu | %d | %.0f–%.0f s |\n", cell.name, adapt ? "adaptive" : "offset filter",
                    at(medians, 0.0), at(medians, 1.0), at(p95s, 0.0), at(p95s, 1.0), at(maxes, 0.0), at(maxes, 1.0),
                    skipped, unfinished, at(times, 0.0), at(times, 1.0));
        std::fflush(stdout);
    }
    return 0;
}
