// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/workspace.h"

#include "core/model/dls.h"

#include <algorithm>
#include <array>
#include <optional>

namespace coil {

IkSolution solveToolTip(const Kinematics &kinematics, const BalloonModel &balloon,
                        const Eigen::Vector3d &targetMm, const Eigen::Vector3d &startLengthsMm)
{
    return solveToolTip(kinematics, balloon.minLengthsMm(), balloon.maxLengthsMm(), targetMm, startLengthsMm);
}

IkSolution solveToolTip(const Kinematics &kinematics, const Eigen::Vector3d &lo, const Eigen::Vector3d &hi,
                        const Eigen::Vector3d &targetMm, const Eigen::Vector3d &startLengthsMm)
{
    DlsConfig config;
    config.maxStepMm = 2.0;
    IkSolution s{startLengthsMm.cwiseMax(lo).cwiseMin(hi), 0.0};
    Eigen::Vector3d tip;
    Eigen::Matrix3d jacobian;
    for (int i = 0; i < 200; ++i) {
        kinematics.toolTipWithJacobian(s.lengthsMm, tip, jacobian);
        const Eigen::Vector3d error = targetMm - tip;
        s.residualMm = error.norm();
        if (s.residualMm < 1e-6)
            break;
        const DlsStep step = dampedLeastSquaresStep(jacobian, error, s.lengthsMm, lo, hi, config);
        if (step.deltaMm.norm() < 1e-9)
            break; // held on the limits: this is as close as it gets
        s.lengthsMm += step.deltaMm;
    }
    s.residualMm = (targetMm - kinematics.toolTip(s.lengthsMm).positionMm).norm();
    return s;
}

std::vector<std::size_t> unreachablePoints(const Kinematics &kinematics, const BalloonModel &balloon,
                                           std::span<const Eigen::Vector3d> pointsMm,
                                           double toleranceMm)
{
    return unreachablePoints(kinematics, balloon.minLengthsMm(), balloon.maxLengthsMm(), pointsMm, toleranceMm);
}

std::vector<std::size_t> unreachablePoints(const Kinematics &kinematics, const Eigen::Vector3d &lo,
                                           const Eigen::Vector3d &hi, std::span<const Eigen::Vector3d> pointsMm,
                                           double toleranceMm)
{
    std::vector<std::size_t> out;
    const Eigen::Vector3d middle = 0.5 * (lo + hi);
    Eigen::Vector3d start = middle;
    for (std::size_t i = 0; i < pointsMm.size(); ++i) {
        IkSolution s = solveToolTip(kinematics, lo, hi, pointsMm[i], start);
        if (s.residualMm >= toleranceMm) // a bad start can strand the solver: try the middle
            s = solveToolTip(kinematics, lo, hi, pointsMm[i], middle);
        if (s.residualMm >= toleranceMm || !pointsMm[i].allFinite())
            out.push_back(i);
        else
            start = s.lengthsMm;
    }
    return out;
}

std::vector<BandStretch> stictionBandStretches(const Kinematics &kinematics, const BalloonModel &balloon,
                                               std::span<const Eigen::Vector3d> pointsMm, double atLeastKPa)
{
    std::vector<BandStretch> out;
    std::array<std::optional<BandStretch>, 3> open;
    Eigen::Vector3d start = 0.5 * (balloon.minLengthsMm() + balloon.maxLengthsMm());
    auto close = [&](int i) {
        if (open[std::size_t(i)])
            out.push_back(*open[std::size_t(i)]);
        open[std::size_t(i)].reset();
    };
    for (std::size_t k = 0; k < pointsMm.size(); ++k) {
        const IkSolution s = solveToolTip(kinematics, balloon, pointsMm[k], start);
        start = s.lengthsMm;
        const bool reached = s.residualMm <= 0.05;
        const Eigen::Vector3d p = balloon.pressuresKPaClamped(s.lengthsMm);
        for (int i = 0; i < 3; ++i) {
            const double band = balloon.stictionBandKPa(i, atLeastKPa);
            if (!reached || !(p(i) < band)) {
                close(i);
                continue;
            }
            auto &o = open[std::size_t(i)];
            if (!o)
                o = BandStretch{k, k, i, p(i), band};
            o->last = k;
            o->lowestKPa = std::min(o->lowestKPa, p(i));
        }
    }
    for (int i = 0; i < 3; ++i)
        close(i);
    std::sort(out.begin(), out.end(), [](const BandStretch &a, const BandStretch &b) {
        return a.first != b.first ? a.first < b.first : a.chamber < b.chamber;
    });
    return out;
}

} // namespace coil
