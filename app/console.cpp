// SPDX-License-Identifier: BSD-3-Clause
#include "console.h"

#include "landmarkfile.h"

#include "core/closedspline.h"
#include "ui/mainwindow.h"
#include "ui/scenecontroller.h"
#include "ui/sceneview.h"

namespace coil::app {

namespace {

constexpr int kPathPoints = 500;
constexpr int kBackboneSamples = 161; // 8 per balloon of a 20-balloon stack, and the ends

} // namespace

Result<ConsoleModel> loadDefaultConsoleModel()
{
    auto balloon = BalloonModel::create(BalloonParams{});
    if (!balloon)
        return Error{balloon.error()};
    auto kinematics = Kinematics::create(RobotGeometry{});
    if (!kinematics)
        return Error{kinematics.error()};
    auto fitted = fitLandmarkFile(QStringLiteral(":/landmarks/sample-annulus.csv"), kPathPoints);
    if (!fitted)
        return Error{fitted.error()};
    return ConsoleModel{balloon.value(), kinematics.value(), Eigen::Vector3d::Zero(),
                        std::move(fitted.value().landmarksMm), std::move(fitted.value().pathMm)};
}

void presentConsoleModel(const ConsoleModel &model, ui::MainWindow &window)
{
    Eigen::Vector3d lengths;
    for (int i = 0; i < 3; ++i)
        lengths(i) = model.balloon.lengthMmClamped(model.pressuresKPa(i));
    if (ui::SceneController *scene = window.sceneView()->scene()) {
        scene->setRobot(model.kinematics.shape(lengths, kBackboneSamples), model.pressuresKPa,
                        model.balloon.params().maxPressureKPa, model.balloon.params().balloonsPerStack);
        scene->setPath(model.pathMm, model.landmarksMm);
        window.sceneView()->frameScene();
    }
    const PathSpacing spacing = closedPathSpacing(model.pathMm);
    window.setBenchDescription(
        ui::MainWindow::tr("Robot model at rest (chambers at 0 kPa)  ·  sample annulus: %1 landmarks, "
                           "%2 path points, %3 mm")
            .arg(model.landmarksMm.size())
            .arg(model.pathMm.size())
            .arg(spacing.perimeterMm, 0, 'f', 1));
}

} // namespace coil::app
