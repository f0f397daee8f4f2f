// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/balloon.h"
#include "core/kinematics.h"
#include "core/result.h"

#include <Eigen/Core>

#include <vector>

namespace coil::ui {
class MainWindow;
} // namespace coil::ui

namespace coil::app {

/// What the console shows when it opens: the robot from the kinematic core in its rest
/// pose (every chamber at 0 kPa) and the sample annulus shipped in resources/, fitted.
struct ConsoleModel {
    BalloonModel balloon;
    Kinematics kinematics;
    Eigen::Vector3d pressuresKPa = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector3d> landmarksMm;
    std::vector<Eigen::Vector3d> pathMm;
};

/// Default geometry (DESIGN.md) and the sample annulus fitted to 500 points.
Result<ConsoleModel> loadDefaultConsoleModel();

/// Hands the model's robot shape and path to the window's scene and status bar.
void presentConsoleModel(const ConsoleModel &model, ui::MainWindow &window);

} // namespace coil::app
