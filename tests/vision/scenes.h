// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// Seeded plate scenes for the measurement tests and the benchmark: layouts like the paper's
// protocol and others, photographed under varied, imperfect conditions.

#include "core/vision/syntheticplatephoto.h"

#include <string>
#include <vector>

namespace coil::vision::testing {

/// A scene and what a measurement of it must find.
struct TruthScene {
    SyntheticPlateScene scene;
    std::string layout;
    /// Per anchor, the target it was aimed at (-1: a stray anchor far from every target).
    std::vector<int> intendedTarget;
    /// Whether the measurement takes the targets from the plan (the dots may be covered).
    bool targetsFromPlan = false;
};

/// Scene number `seed` (>= 1). Odd seeds take the targets from the plan and have errors of
/// 0.3-3 mm; even seeds find the dots in the photo, which needs each dot mostly visible
/// (errors of 1.2-3 mm) and has one dot partly covered by a strip. Layouts cycle through
/// the paper's (3 targets 12 mm from a centre, 3 anchors each), one anchor on each of 6
/// scattered targets, and a ring of 5 targets with one stray anchor.
TruthScene makeTruthScene(int seed, cv::Size imageSize = {1600, 1200});

/// Renders a scene, redrawing its anchors (new sub-seeds) until the occluding strip, if any,
/// leaves every head clear.
SyntheticPlatePhoto renderTruthScene(TruthScene &truth);

} // namespace coil::vision::testing
