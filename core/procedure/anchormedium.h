// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/result.h"

#include <string_view>

namespace coil {

/// What an anchor is implanted into: the paper's two simulators.
enum class AnchorMedium {
    EF30,   ///< Ecoflex 00-30 silicone, the in-vitro simulator
    Tissue, ///< porcine tricuspid valve annulus, the ex-vivo simulator
};

/// "ef30" or "tissue", as profiles, reports and the command line spell them.
const char *toString(AnchorMedium medium);

/// Parses "ef30" or "tissue" (any letter case); the message names the word it got.
Result<AnchorMedium> parseAnchorMedium(std::string_view text);

/// The paper's torque figures for one medium (Anchor Characterization).
struct MediumPreset {
    /// Loading target: the anchor is screwed into the driver until this torque, N·mm.
    double preloadNmm = 0.0;
    /// Mean deployment torque, N·mm: the peak reached when the anchor head meets the
    /// surface, just before the dual thread self-releases.
    double expectedPeakNmm = 0.0;
    /// Normal force pressing the coil on the medium during deployment, N (the paper
    /// lowered the driver until 0.5 N "to ensure consistent puncture").
    double contactForceN = 0.5;
};

/// EF30: preload 2.5 N·mm, peak 1.23 N·mm; tissue: preload 4.2 N·mm, peak 2.55 N·mm.
MediumPreset mediumPreset(AnchorMedium medium);

} // namespace coil
