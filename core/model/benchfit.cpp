// SPDX-License-Identifier: BSD-3-Clause
#include "core/model/benchfit.h"

#include "core/format.h"
#include "core/path/registration.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace coil {

namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Eigen::Matrix3d cross(const Eigen::Vector3d &v)
{
    Eigen::Matrix3d m;
    m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
    return m;
}

/// The model a set of constants makes, or the first constant that leaves the physical range.
struct Model {
    BalloonModel balloon;
    Kinematics kinematics;
};

Result<Model> makeModel(BalloonParams params, RobotGeometry geometry, const ActuatorConstants &constants)
{
    applyActuatorConstants(constants, params, geometry);
    auto balloon = BalloonModel::create(params);
    if (!balloon)
        return Error{balloon.error()};
    auto kinematics = Kinematics::create(geometry);
    if (!kinematics)
        return Error{kinematics.error()};
    return Model{balloon.value(), kinematics.value()};
}

/// Where a constant leaves the range a real stack has, or empty.
std::string outOfRange(const ActuatorConstants &k)
{
    for (int i = 0; i < 3; ++i) {
        if (!(k.openEndCorrection[i] > 0.0 && k.openEndCorrection[i] <= 1.0))
            return format("openEndCorrection of chamber {} came out {}, outside (0, 1]", i + 1,
                          k.openEndCorrection[i]);
        if (!(k.deflatedLengthMm[i] > 0.0))
            return format("deflatedLengthMm of chamber {} came out {} mm, not positive", i + 1,
                          k.deflatedLengthMm[i]);
    }
    if (!(k.chamberOffsetMm > 0.0))
        return format("chamberOffsetMm came out {} mm, not positive", k.chamberOffsetMm);
    return {};
}

const char *const kParameterNames[14] = {
    "openEndCorrection of chamber 1", "openEndCorrection of chamber 2", "openEndCorrection of chamber 3",
    "deflatedLengthMm of chamber 1",  "deflatedLengthMm of chamber 2",  "deflatedLengthMm of chamber 3",
    "chamberOffsetMm",
    "the mounting's rotation about x", "the mounting's rotation about y", "the mounting's rotation about z",
    "the mounting's translation along x", "the mounting's translation along y",
    "the mounting's translation along z", "playMm"};

/// The chambers' lengths at each hold through the stacks' play, and their derivatives by c_i,
/// ℓ0,i and h (each chamber's length depends on its own constants only).
struct PlayedLengths {
    Eigen::Vector3d lengthsMm;
    Eigen::Vector3d perOpenEndCorrection, perDeflatedLength, perPlay;
};

/// The play as a backlash of width h about the model's length ℓ_i(p_i), as the films stick
/// and slide: in hold order, a chamber whose pressure moved (by more than kPlayStillKPa) stays
/// at the length it had unless ℓ_i(p_i) moved more than h/2 past it, and is then dragged along
/// h/2 behind; a chamber whose pressure did not move keeps its place relative to its curve (so
/// that the hold-to-hold noise of a measured pressure cannot ratchet it). A hold in the
/// stiction band (or with no finite pressure) forgets it: the stack next comes up from below,
/// as it does first from deflated. A recorded overshoot (approachExtremeKPa) is passed through
/// on the way. The derivatives are carried along (forward mode).
std::vector<PlayedLengths> playedLengths(const BalloonModel &balloon, const ActuatorConstants &k, double playMm,
                                         const std::vector<BenchObservation> &holds, double stictionBelowKPa)
{
    std::vector<PlayedLengths> out(holds.size());
    // Per chamber: where the play last left it, and its offset from the curve then, with the
    // derivatives of both.
    PlayedLengths state;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero(), offsetPerC = offset, offsetPerL0 = offset, offsetPerH = offset;
    Eigen::Vector3d lastKPa = Eigen::Vector3d::Zero();
    std::array<bool, 3> known{};
    for (std::size_t h = 0; h < holds.size(); ++h) {
        for (int i = 0; i < 3; ++i) {
            const double p = holds[h].deflated ? 0.0 : holds[h].pressuresKPa(i);
            const double target = balloon.lengthMmClamped(i, std::isfinite(p) ? p : 0.0);
            const double perC = (target - k.deflatedLengthMm[i]) / k.openEndCorrection[i];
            PlayedLengths &o = out[h];
            if (!std::isfinite(p) || p < stictionBelowKPa) {
                known[i] = false;
                o.lengthsMm(i) = target;
                o.perOpenEndCorrection(i) = perC;
                o.perDeflatedLength(i) = 1.0;
                o.perPlay(i) = 0.0;
                continue;
            }
            if (known[i] && std::abs(p - lastKPa(i)) <= kPlayStillKPa) {
                o.lengthsMm(i) = target + offset(i);
                o.perOpenEndCorrection(i) = perC + offsetPerC(i);
                o.perDeflatedLength(i) = 1.0 + offsetPerL0(i);
                o.perPlay(i) = offsetPerH(i);
                continue;
            }
            // Through the overshoot first, if there was one, then to the hold.
            const double extreme = holds[h].approachExtremeKPa(i);
            const bool overshot = std::isfinite(extreme);
            for (int pass = overshot ? 0 : 1; pass < 2; ++pass) {
                const double t = pass == 0 ? balloon.lengthMmClamped(i, std::max(extreme, 0.0)) : target;
                const double tPerC = pass == 0 ? (t - k.deflatedLengthMm[i]) / k.openEndCorrection[i] : perC;
                const double lo = t - 0.5 * playMm, hi = t + 0.5 * playMm;
                if (!known[i] || state.lengthsMm(i) < lo || state.lengthsMm(i) > hi) {
                    const bool below = !known[i] || state.lengthsMm(i) < lo;
                    state.lengthsMm(i) = below ? lo : hi;
                    state.perOpenEndCorrection(i) = tPerC;
                    state.perDeflatedLength(i) = 1.0;
                    state.perPlay(i) = below ? -0.5 : 0.5;
                    known[i] = true;
                }
            }
            lastKPa(i) = p;
            offset(i) = state.lengthsMm(i) - target;
            offsetPerC(i) = state.perOpenEndCorrection(i) - perC;
            offsetPerL0(i) = state.perDeflatedLength(i) - 1.0;
            offsetPerH(i) = state.perPlay(i);
            o.lengthsMm(i) = state.lengthsMm(i);
            o.perOpenEndCorrection(i) = state.perOpenEndCorrection(i);
            o.perDeflatedLength(i) = state.perDeflatedLength(i);
            o.perPlay(i) = state.perPlay(i);
        }
    }
    return out;
}

/// The least-squares problem of fitBench: the parameters are scaled (benchfit.h's units) and,
/// for the mounting, an increment applied on the left about the centroid g of the tips in
/// {B}: q' = exp([δω]×)(q − g) + g + δt, so that the Jacobian of the mounting is exact at
/// every iterate and the rotation does not trade against the translation.
class Problem {
public:
    Problem(const BalloonParams &shared, const RobotGeometry &geometry, const ActuatorConstants &nominal,
            const std::vector<BenchObservation> &holds, std::vector<int> used, const BenchFitOptions &options)
        : m_shared(shared), m_geometry(geometry), m_nominal(nominal), m_holds(holds), m_used(std::move(used))
        , m_fitActuator(options.fitActuator), m_fitMounting(options.fitMounting)
        , m_stictionBelowKPa(options.stictionBelowKPa)
    {
        for (int j = 0; j < 13; ++j)
            if ((j < 7 && m_fitActuator) || (j >= 7 && m_fitMounting))
                m_parameters.push_back(j);
        if (options.fitPlay)
            m_parameters.push_back(13);
        // Each hold weighs as its mean's noise says: the tracker's noise over the frames it
        // averaged (relative to the holds' mean count; equal counts, equal weights).
        double meanFrames = 0.0;
        bool counted = true;
        for (int k : m_used) {
            meanFrames += m_holds[k].frames;
            counted = counted && m_holds[k].frames > 0;
        }
        meanFrames /= std::max<std::size_t>(m_used.size(), 1);
        for (int k : m_used)
            m_weights.push_back(counted ? std::sqrt(m_holds[k].frames / meanFrames) : 1.0);
    }

    int parameterCount() const { return int(m_parameters.size()); }
    int residualCount() const { return 3 * int(m_used.size()); }
    const char *name(int column) const { return kParameterNames[m_parameters[column]]; }

    void setCentroid(const Eigen::Isometry3d &trackerToBase)
    {
        m_centroid.setZero();
        for (int k : m_used)
            m_centroid += trackerToBase * m_holds[k].tipTrackerMm;
        m_centroid /= std::max<std::size_t>(m_used.size(), 1);
    }

    /// Residuals (model − tracked in {B}) and, if asked, the Jacobian in the scaled parameters.
    /// False if the constants make no model.
    bool evaluate(const ActuatorConstants &k, double playMm, const Eigen::Isometry3d &trackerToBase,
                  Eigen::VectorXd &r, Eigen::MatrixXd *jacobian) const
    {
        auto model = makeModel(m_shared, m_geometry, k);
        if (!model)
            return false;
        const BalloonModel &balloon = model.value().balloon;
        const Kinematics &kinematics = model.value().kinematics;
        const std::vector<PlayedLengths> played = playedLengths(balloon, k, playMm, m_holds, m_stictionBelowKPa);
        r.resize(residualCount());
        if (jacobian)
            jacobian->setZero(residualCount(), parameterCount());
        for (std::size_t row = 0; row < m_used.size(); ++row) {
            const BenchObservation &hold = m_holds[m_used[row]];
            const PlayedLengths &l = played[m_used[row]];
            const Eigen::Vector3d &lengths = l.lengthsMm;
            Eigen::Vector3d tip;
            Eigen::Matrix3d dTipDl;
            kinematics.toolTipWithJacobian(lengths, tip, dTipDl);
            const Eigen::Vector3d q = trackerToBase * hold.tipTrackerMm;
            const double w = m_weights[row];
            r.segment<3>(3 * row) = w * (tip - q);
            if (!jacobian)
                continue;
            // ∂ℓi/∂ci, ∂ℓi/∂ℓ0,i and ∂ℓi/∂h through the play (playedLengths); a common offset
            // d scales the bend, ω ∝ 1/d at a fixed s, which is the same as moving the lengths
            // about their mean: ∂tip/∂d = J (−(ℓ − s)/d).
            const double s = lengths.mean();
            for (int column = 0; column < parameterCount(); ++column) {
                const int j = m_parameters[column];
                Eigen::Vector3d d;
                if (j < 3)
                    d = dTipDl.col(j) * l.perOpenEndCorrection(j) * kOpenEndCorrectionUnit
                        * m_nominal.openEndCorrection[j];
                else if (j < 6)
                    d = dTipDl.col(j - 3) * l.perDeflatedLength(j - 3) * kDeflatedLengthUnitMm;
                else if (j == 6)
                    d = dTipDl * (-(lengths.array() - s).matrix() / k.chamberOffsetMm)
                        * kChamberOffsetUnit * m_nominal.chamberOffsetMm;
                else if (j < 10)
                    d = cross(q - m_centroid).col(j - 7) * (kRotationUnitDeg / kDegPerRad);
                else if (j < 13)
                    d = -Eigen::Vector3d::Unit(j - 10) * kTranslationUnitMm;
                else
                    d = dTipDl * l.perPlay * kPlayUnitMm;
                jacobian->block<3, 1>(3 * row, column) = w * d;
            }
        }
        return true;
    }

    /// The state after a step δ in the scaled parameters.
    void step(const Eigen::VectorXd &delta, ActuatorConstants &k, double &playMm, Eigen::Isometry3d &trackerToBase) const
    {
        Eigen::Vector3d rotation = Eigen::Vector3d::Zero(), translation = Eigen::Vector3d::Zero();
        for (int column = 0; column < parameterCount(); ++column) {
            const int j = m_parameters[column];
            const double x = delta(column);
            if (j < 3)
                k.openEndCorrection[j] += x * kOpenEndCorrectionUnit * m_nominal.openEndCorrection[j];
            else if (j < 6)
                k.deflatedLengthMm[j - 3] += x * kDeflatedLengthUnitMm;
            else if (j == 6)
                k.chamberOffsetMm += x * kChamberOffsetUnit * m_nominal.chamberOffsetMm;
            else if (j < 10)
                rotation(j - 7) = x * kRotationUnitDeg / kDegPerRad;
            else if (j < 13)
                translation(j - 10) = x * kTranslationUnitMm;
            else
                playMm += x * kPlayUnitMm;
        }
        if (!m_fitMounting)
            return;
        const double angle = rotation.norm();
        const Eigen::Matrix3d e = angle > 0.0 ? Eigen::AngleAxisd(angle, rotation / angle).toRotationMatrix()
                                              : Eigen::Matrix3d::Identity();
        Eigen::Isometry3d next = Eigen::Isometry3d::Identity();
        next.linear() = e * trackerToBase.linear();
        next.translation() = e * (trackerToBase.translation() - m_centroid) + m_centroid + translation;
        trackerToBase = next;
    }

    /// One standard error per scaled parameter's physical value.
    double unitOf(int column) const
    {
        const int j = m_parameters[column];
        if (j < 3)
            return kOpenEndCorrectionUnit * m_nominal.openEndCorrection[j];
        if (j < 6)
            return kDeflatedLengthUnitMm;
        if (j == 6)
            return kChamberOffsetUnit * m_nominal.chamberOffsetMm;
        if (j < 10)
            return kRotationUnitDeg;
        if (j < 13)
            return kTranslationUnitMm;
        return kPlayUnitMm;
    }
    int parameter(int column) const { return m_parameters[column]; }

private:
    const BalloonParams &m_shared;
    const RobotGeometry &m_geometry;
    ActuatorConstants m_nominal;
    const std::vector<BenchObservation> &m_holds;
    std::vector<int> m_used;
    std::vector<double> m_weights; ///< per used hold, √(frames / the used holds' mean frames)
    bool m_fitActuator, m_fitMounting;
    double m_stictionBelowKPa;
    std::vector<int> m_parameters; ///< which of the 14 (kParameterNames) are fitted, in order
    Eigen::Vector3d m_centroid = Eigen::Vector3d::Zero();
};

bool finite(const Eigen::Isometry3d &t)
{
    return t.matrix().allFinite();
}

/// Unconstrained inverse kinematics of the tool tip by Newton's method from `start`: the
/// chamber lengths a tracked tip says, beyond the model's limits if that is where it is.
bool lengthsFromTip(const Kinematics &kinematics, const Eigen::Vector3d &targetMm, Eigen::Vector3d &lengthsMm)
{
    Eigen::Vector3d tip;
    Eigen::Matrix3d jacobian;
    for (int i = 0; i < 60; ++i) {
        kinematics.toolTipWithJacobian(lengthsMm, tip, jacobian);
        const Eigen::Vector3d error = targetMm - tip;
        if (error.norm() < 1e-9)
            return true;
        const Eigen::FullPivLU<Eigen::Matrix3d> lu(jacobian);
        if (!lu.isInvertible())
            return false;
        Eigen::Vector3d delta = lu.solve(error);
        if (!delta.allFinite())
            return false;
        if (const double n = delta.cwiseAbs().maxCoeff(); n > 2.0)
            delta *= 2.0 / n; // the map is far from linear across large bends
        lengthsMm += delta;
        if (lengthsMm.minCoeff() <= 0.0)
            return false;
    }
    return (targetMm - kinematics.toolTip(lengthsMm).positionMm).norm() < 1e-6;
}

} // namespace

ActuatorConstants actuatorConstants(const BalloonParams &balloon, const RobotGeometry &geometry)
{
    ActuatorConstants k;
    k.openEndCorrection = balloon.openEndCorrection;
    k.deflatedLengthMm = balloon.deflatedLengthMm;
    k.chamberOffsetMm = (geometry.chamberOffsetMm[0] + geometry.chamberOffsetMm[1] + geometry.chamberOffsetMm[2]) / 3.0;
    return k;
}

void applyActuatorConstants(const ActuatorConstants &k, BalloonParams &balloon, RobotGeometry &geometry)
{
    balloon.openEndCorrection = k.openEndCorrection;
    balloon.deflatedLengthMm = k.deflatedLengthMm;
    geometry.chamberOffsetMm = {k.chamberOffsetMm, k.chamberOffsetMm, k.chamberOffsetMm};
}

Result<BenchFit> fitBench(const BalloonParams &nominal, const RobotGeometry &geometry,
                          const Eigen::Isometry3d &trackerToBase, const std::vector<BenchObservation> &holds,
                          const BenchFitOptions &options)
{
    if (!options.excluded.empty() && options.excluded.size() != holds.size())
        return Error{format("{} exclusion flags for {} holds", options.excluded.size(), holds.size())};
    if (!finite(trackerToBase))
        return Error{"trackerToBase has an entry that is not a finite number"};
    if (!std::isfinite(options.stictionBelowKPa))
        return Error{format("stictionBelowKPa must be a finite number, got {}", options.stictionBelowKPa)};
    const ActuatorConstants start = actuatorConstants(nominal, geometry);
    if (auto model = makeModel(nominal, geometry, start); !model)
        return Error{"nominal model: " + model.error()};

    BenchFit fit;
    fit.used.assign(holds.size(), false);
    std::vector<int> used;
    int excluded = 0, stiction = 0;
    for (std::size_t k = 0; k < holds.size(); ++k) {
        const BenchObservation &hold = holds[k];
        if (!options.excluded.empty() && options.excluded[k]) {
            ++excluded;
            continue;
        }
        if (!hold.pressuresKPa.allFinite())
            return Error{format("hold {}: pressuresKPa has a value that is not a finite number", k + 1)};
        if (!hold.tipTrackerMm.allFinite())
            return Error{format("hold {}: tipTrackerMm has a value that is not a finite number", k + 1)};
        if (!hold.deflated && hold.pressuresKPa.minCoeff() < options.stictionBelowKPa) {
            ++stiction;
            continue;
        }
        fit.used[k] = true;
        used.push_back(int(k));
    }
    fit.usedHolds = int(used.size());

    Problem problem(nominal, geometry, start, holds, used, options);
    const int n = problem.parameterCount();
    if (n == 0)
        return Error{"nothing to fit: fitActuator and fitMounting are both off"};
    const int needed = n / 3 + 1; // more coordinates than parameters
    if (fit.usedHolds < needed)
        return Error{format("{} holds are used ({} in all, {} excluded, {} with a chamber below {} kPa); "
                            "fitting {} parameters needs at least {}",
                            fit.usedHolds, holds.size(), excluded, stiction, options.stictionBelowKPa, n, needed)};

    ActuatorConstants k = start;
    Eigen::Isometry3d mounting = trackerToBase;
    problem.setCentroid(mounting);
    Eigen::VectorXd r, trial;
    Eigen::MatrixXd jacobian;
    double play = 0.0;
    problem.evaluate(k, play, mounting, r, &jacobian);

    // Whether the holds determine every parameter at all (before spending iterations on it):
    // the right singular vector of the smallest singular value names the worst one.
    {
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
        const Eigen::VectorXd sigma = svd.singularValues();
        if (!(sigma(0) > 0.0) || sigma(n - 1) < 1e-9 * sigma(0)) {
            int worst = 0;
            svd.matrixV().col(n - 1).cwiseAbs().maxCoeff(&worst);
            return Error{format("the {} holds used do not determine {}: add holds that move it "
                                "(each chamber alone and the chambers together, up and down)",
                                fit.usedHolds, problem.name(worst))};
        }
    }

    double cost = r.squaredNorm();
    double lambda = 1e-3;
    bool converged = false;
    int iteration = 0;
    while (iteration < options.maxIterations) {
        ++iteration;
        const Eigen::MatrixXd jtj = jacobian.transpose() * jacobian;
        const Eigen::VectorXd gradient = jacobian.transpose() * r;
        if (gradient.lpNorm<Eigen::Infinity>() <= 1e-12 * std::max(1.0, cost)) {
            converged = true;
            break;
        }
        bool accepted = false;
        Eigen::VectorXd delta;
        while (lambda < 1e12) {
            Eigen::MatrixXd a = jtj;
            // Marquardt's damping on the diagonal, with a floor so that a column the current
            // holds barely move cannot make the damped system singular.
            for (int i = 0; i < n; ++i)
                a(i, i) += lambda * std::max(jtj(i, i), 1e-6 * jtj.diagonal().maxCoeff());
            delta = a.ldlt().solve(-gradient);
            ActuatorConstants kTrial = k;
            double playTrial = play;
            Eigen::Isometry3d mountingTrial = mounting;
            if (delta.allFinite()) {
                problem.step(delta, kTrial, playTrial, mountingTrial);
                if (problem.evaluate(kTrial, playTrial, mountingTrial, trial, nullptr) && trial.squaredNorm() < cost) {
                    const double previous = cost;
                    k = kTrial;
                    play = playTrial;
                    mounting = mountingTrial;
                    cost = trial.squaredNorm();
                    lambda = std::max(lambda / 5.0, 1e-9);
                    accepted = true;
                    // Converged when the step is a millionth of the target accuracy, or the
                    // cost stops falling.
                    if (delta.lpNorm<Eigen::Infinity>() < 1e-6 || previous - cost <= 1e-14 * previous)
                        converged = true;
                    break;
                }
            }
            lambda *= 10.0;
        }
        if (!accepted) {
            // Not even a tiny steepest-descent step lowers the cost: at the minimum, to rounding.
            converged = true;
            break;
        }
        problem.evaluate(k, play, mounting, r, &jacobian);
        if (converged)
            break;
    }
    fit.iterations = iteration;
    if (!converged)
        return Error{format("the fit did not converge in {} iterations (RMS {} mm over {} holds)", iteration,
                            std::sqrt(cost / std::max(1, fit.usedHolds)), fit.usedHolds)};
    if (const std::string bad = outOfRange(k); !bad.empty())
        return Error{"the fit left the physical range: " + bad};

    // Identifiability and standard errors at the solution.
    {
        const Eigen::JacobiSVD<Eigen::MatrixXd> svd(jacobian, Eigen::ComputeThinV);
        const Eigen::VectorXd sigma = svd.singularValues();
        fit.conditionNumber = sigma(n - 1) > 0.0 ? sigma(0) / sigma(n - 1) : std::numeric_limits<double>::infinity();
        const int dof = problem.residualCount() - n;
        const double variance = dof > 0 ? r.squaredNorm() / dof : 0.0;
        Eigen::VectorXd inverseSigma2 = sigma.array().square().inverse().matrix();
        const Eigen::MatrixXd covariance = svd.matrixV() * inverseSigma2.asDiagonal() * svd.matrixV().transpose();
        for (int column = 0; column < n; ++column) {
            const double se = std::sqrt(variance * covariance(column, column)) * problem.unitOf(column);
            const int j = problem.parameter(column);
            if (j < 3)
                fit.constantsSigma.openEndCorrection[j] = se;
            else if (j < 6)
                fit.constantsSigma.deflatedLengthMm[j - 3] = se;
            else if (j == 6)
                fit.constantsSigma.chamberOffsetMm = se;
            else if (j < 10)
                fit.rotationSigmaDeg = std::max(fit.rotationSigmaDeg, se);
            else if (j < 13)
                fit.translationSigmaMm = std::max(fit.translationSigmaMm, se);
            else
                fit.playSigmaMm = se;
        }
    }

    fit.constants = k;
    fit.playMm = play;
    fit.trackerToBase = mounting;
    auto model = makeModel(nominal, geometry, k);
    const Kinematics &kinematics = model.value().kinematics;
    const std::vector<PlayedLengths> played
        = playedLengths(model.value().balloon, k, play, holds, options.stictionBelowKPa);
    double sum = 0.0;
    for (std::size_t i = 0; i < holds.size(); ++i) {
        const Eigen::Vector3d tip = kinematics.toolTip(played[i].lengthsMm).positionMm;
        const double e = (tip - mounting * holds[i].tipTrackerMm).norm();
        fit.residualsMm.push_back(e);
        if (fit.used[i])
            sum += e * e;
    }
    fit.rmsMm = std::sqrt(sum / fit.usedHolds);
    return fit;
}

Result<StictionBandFit> fitStictionBand(const BalloonParams &nominal, const RobotGeometry &geometry, const BenchFit &fit,
                                        const std::vector<BenchObservation> &holds, double upToKPa)
{
    auto model = makeModel(nominal, geometry, fit.constants);
    if (!model)
        return Error{model.error()};
    const BalloonModel &balloon = model.value().balloon;
    // Each band hold's chamber lengths from its tip, and which way the sweep was going.
    struct BandHold {
        Eigen::Vector3d kPa;
        Eigen::Vector3d lengthsMm;
        double way; ///< +1 rising (below the curve), −1 falling, 0 deflated (on it)
    };
    std::vector<BandHold> band;
    for (std::size_t k = 0; k < holds.size(); ++k) {
        const BenchObservation &o = holds[k];
        if (o.group != 0 || !(o.pressuresKPa.maxCoeff() < upToKPa))
            continue;
        Eigen::Vector3d lengths = balloon.lengthsMmClamped(o.pressuresKPa);
        if (!lengthsFromTip(model.value().kinematics, fit.trackerToBase * o.tipTrackerMm, lengths))
            return Error{format("stiction band: the tracked tip of hold {} is not one the kinematics reach", k + 1)};
        band.push_back({o.pressuresKPa, lengths, o.deflated ? 0.0 : o.rising ? 1.0 : -1.0});
    }
    if (band.size() < 4)
        return Error{format("stiction band: {} holds of all chambers together below {} kPa, 4 needed", band.size(), upToKPa)};

    StictionBandFit out;
    out.holds = int(band.size());
    for (int i = 0; i < 3; ++i) {
        const double above = fit.playMm;
        out.playMm[std::size_t(i)] = above;
        const double l0 = balloon.minLengthMm(i);
        const double perCbrt = (balloon.maxLengthMm(i) - l0) / std::cbrt(nominal.maxPressureKPa);
        // The residual of each hold for a band (ps, e), with the band's play B solved for in
        // closed form: r = −way/2 · (h (1 − depth) + B depth).
        auto cost = [&](double ps, double e, double &bandPlay) {
            double num = 0.0, den = 0.0;
            std::vector<double> r(band.size()), depth(band.size());
            for (std::size_t k = 0; k < band.size(); ++k) {
                const double p = std::max(band[k].kPa(i), 0.0);
                const double sigma = ps > 0.0 && p < ps ? ps * std::pow(p / ps, e) : p;
                depth[k] = ps > 0.0 ? std::clamp(1.0 - p / ps, 0.0, 1.0) : 0.0;
                r[k] = band[k].lengthsMm(i) - (l0 + perCbrt * std::cbrt(sigma)) + 0.5 * band[k].way * above * (1.0 - depth[k]);
                num += -0.5 * band[k].way * depth[k] * r[k];
                den += 0.25 * band[k].way * band[k].way * depth[k] * depth[k];
            }
            bandPlay = den > 0.0 ? std::clamp(num / den, above, 10.0) : above;
            double sum = 0.0;
            for (std::size_t k = 0; k < band.size(); ++k) {
                const double left = r[k] + 0.5 * band[k].way * depth[k] * bandPlay;
                sum += left * left;
            }
            return std::sqrt(sum / double(band.size()));
        };
        double none = 0.0;
        out.rmsWithoutMm[std::size_t(i)] = cost(0.0, 1.0, none);
        double best = out.rmsWithoutMm[std::size_t(i)], bestPs = 0.0, bestE = 1.0, bestPlay = above;
        // On a grid of 0.1 kPa and 0.05, counted in steps so that the values are the grid's.
        for (int kp = 15; kp <= 120; ++kp)
            for (int ke = 20; ke <= 100; ++ke) {
                const double ps = kp / 10.0, e = ke / 20.0;
                double play = 0.0;
                const double c = cost(ps, e, play);
                if (c < best) {
                    best = c;
                    bestPs = ps;
                    bestE = e;
                    bestPlay = play;
                }
            }
        if (bestE < 1.1 || best > 0.9 * out.rmsWithoutMm[std::size_t(i)]) {
            out.rmsMm[std::size_t(i)] = out.rmsWithoutMm[std::size_t(i)];
            out.bandPlayMm[std::size_t(i)] = above;
            continue;
        }
        out.belowKPa[std::size_t(i)] = bestPs;
        out.exponent[std::size_t(i)] = bestE;
        out.bandPlayMm[std::size_t(i)] = bestPlay;
        out.rmsMm[std::size_t(i)] = best;
    }
    return out;
}

ActuatorFigures actuatorFigures(const BalloonParams &balloonParams, const RobotGeometry &geometry,
                                const Eigen::Isometry3d &trackerToBase, const std::vector<BenchObservation> &holds,
                                double stictionBelowKPa)
{
    ActuatorFigures out;
    auto balloon = BalloonModel::create(balloonParams);
    auto kinematics = Kinematics::create(geometry);
    const Eigen::Vector3d nan = Eigen::Vector3d::Constant(kNaN);
    if (!balloon || !kinematics || !finite(trackerToBase)) {
        out.measuredDisplacementMm.assign(holds.size(), nan);
        out.modelDisplacementMm.assign(holds.size(), nan);
        return out;
    }
    const Eigen::Vector3d deflated = balloon.value().minLengthsMm();
    std::vector<Eigen::Vector3d> measuredLengths;
    for (const BenchObservation &hold : holds) {
        if (!hold.pressuresKPa.allFinite() || !hold.tipTrackerMm.allFinite()) {
            out.measuredDisplacementMm.push_back(nan);
            out.modelDisplacementMm.push_back(nan);
            measuredLengths.push_back(nan);
            continue;
        }
        const Eigen::Vector3d model = hold.deflated ? deflated : balloon.value().lengthsMmClamped(hold.pressuresKPa);
        Eigen::Vector3d measured = model;
        if (!lengthsFromTip(kinematics.value(), trackerToBase * hold.tipTrackerMm, measured))
            measured = nan;
        measuredLengths.push_back(measured);
        out.measuredDisplacementMm.push_back(measured - deflated);
        out.modelDisplacementMm.push_back(model - deflated);
    }
    for (int i = 0; i < 3; ++i) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (const Eigen::Vector3d &l : measuredLengths)
            if (std::isfinite(l(i))) {
                lo = std::min(lo, l(i));
                hi = std::max(hi, l(i));
            }
        ChamberErrorFigures &f = out.chambers[i];
        f.strokeMm = hi > lo ? hi - lo : 0.0;
        double sumAbove = 0.0, sumBelow = 0.0;
        for (std::size_t h = 0; h < holds.size(); ++h) {
            const double e = std::abs(out.measuredDisplacementMm[h](i) - out.modelDisplacementMm[h](i));
            if (!std::isfinite(e))
                continue;
            if (holds[h].pressuresKPa(i) >= stictionBelowKPa) {
                f.maxAboveMm = std::max(f.maxAboveMm, e);
                sumAbove += e * e;
                ++f.holdsAbove;
            } else {
                f.maxBelowMm = std::max(f.maxBelowMm, e);
                sumBelow += e * e;
                ++f.holdsBelow;
            }
        }
        f.rmsAboveMm = f.holdsAbove ? std::sqrt(sumAbove / f.holdsAbove) : 0.0;
        f.rmsBelowMm = f.holdsBelow ? std::sqrt(sumBelow / f.holdsBelow) : 0.0;
        if (f.strokeMm > 0.0) {
            const double percent = 100.0 / f.strokeMm;
            f.maxAbovePercent = f.maxAboveMm * percent;
            f.rmsAbovePercent = f.rmsAboveMm * percent;
            f.maxBelowPercent = f.maxBelowMm * percent;
            f.rmsBelowPercent = f.rmsBelowMm * percent;
        }
    }
    return out;
}

Result<TrackerRegistration> registerTracker(const BalloonParams &nominal, const RobotGeometry &geometry,
                                            const Eigen::Isometry3d &trackerToBaseGuess,
                                            const std::vector<BenchObservation> &poses, const std::vector<bool> &excluded)
{
    if (!excluded.empty() && excluded.size() != poses.size())
        return Error{format("{} exclusion flags for {} poses", excluded.size(), poses.size())};
    const BenchFitOptions defaults;
    std::vector<bool> left(poses.size(), false); // out of the fit: excluded or in the stiction band
    int usable = 0, stiction = 0, leftOut = 0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
        if (!excluded.empty() && excluded[k]) {
            left[k] = true;
            ++leftOut;
            continue;
        }
        const BenchObservation &pose = poses[k];
        if (!pose.pressuresKPa.allFinite() || !pose.tipTrackerMm.allFinite())
            return Error{format("pose {}: a pressure or tip coordinate is not a finite number", k + 1)};
        if (pose.frames < kMinFramesPerPose)
            return Error{format("pose {}: {} tracker frames; a pose needs at least {} (did the tracker drop out?)",
                                k + 1, pose.frames, kMinFramesPerPose)};
        if (pose.pressuresKPa.minCoeff() < defaults.stictionBelowKPa) {
            left[k] = true;
            ++stiction;
            continue;
        }
        ++usable;
    }
    if (usable < kMinTrackerPoses)
        return Error{format("{} usable poses ({} in all, {} excluded, {} with a chamber below {} kPa); "
                            "a tracker registration needs at least {}",
                            usable, poses.size(), leftOut, stiction, defaults.stictionBelowKPa, kMinTrackerPoses)};
    if (!finite(trackerToBaseGuess))
        return Error{"trackerToBaseGuess has an entry that is not a finite number"};
    auto model = makeModel(nominal, geometry, actuatorConstants(nominal, geometry));
    if (!model)
        return Error{"nominal model: " + model.error()};

    // An excluded pose may hold anything (a dropped-out tracker's NaN): it stands at the origin
    // for the rigid start, which leaves it out anyway.
    std::vector<Eigen::Vector3d> tracked, modelTips;
    for (const BenchObservation &pose : poses) {
        const bool finitePose = pose.pressuresKPa.allFinite() && pose.tipTrackerMm.allFinite();
        tracked.push_back(finitePose ? pose.tipTrackerMm : Eigen::Vector3d::Zero());
        modelTips.push_back(finitePose ? model.value().kinematics.toolTip(
                                             model.value().balloon.lengthsMmClamped(pose.pressuresKPa)).positionMm
                                       : Eigen::Vector3d::Zero());
    }

    // Nearly coplanar poses: the smallest principal spread of the used model tips. A rigid
    // registration alone is determined by coplanar points, but the joint fit separates the
    // mounting's tilt from the chambers' ℓ0 and c differences (a constant bend, nearly a tilt)
    // only through the poses' spread in height and bend. kMinPoseSpreadMm = 1 mm is ten times
    // the per-pose tracker noise at the 10-frame minimum (0.3 mm/√10 per axis), so a set that
    // flat is flat by choice (all poses at one height, e.g. against the plate), not by chance;
    // the 20-pose sets of the default workspace (z ≤ 38 mm) have 2.8 to 3.7 mm (random) and
    // 6.6 mm (trackerPosePressures). Flatness is not the only weakness: the predicted 1σ of the
    // mounting (rotationSigmaDeg) says how well any set does.
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < poses.size(); ++k)
        if (!left[k])
            mean += modelTips[k];
    mean /= usable;
    Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < poses.size(); ++k)
        if (!left[k])
            covariance += (modelTips[k] - mean) * (modelTips[k] - mean).transpose();
    covariance /= usable;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(covariance);
    TrackerRegistration out;
    out.spreadMm = std::sqrt(std::max(principal.eigenvalues()(0), 0.0));
    if (out.spreadMm < kMinPoseSpreadMm)
        return Error{format("the {} usable poses are nearly coplanar: their tips are {} mm (RMS) off one plane, "
                            "at least {} mm needed; spread the poses in height and bend",
                            usable, out.spreadMm, kMinPoseSpreadMm)};

    RegistrationOptions rigid;
    rigid.excluded = left;
    auto umeyama = registerPoints(tracked, modelTips, rigid);
    if (!umeyama)
        return Error{"the rigid start: " + umeyama.error()};
    out.umeyamaFreMm = umeyama.value().freMm;
    Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
    start.linear() = umeyama.value().fromToTo.linear();
    start.translation() = umeyama.value().fromToTo.translation();
    double guessSum = 0.0;
    for (std::size_t k = 0; k < poses.size(); ++k)
        if (!left[k])
            guessSum += (trackerToBaseGuess * tracked[k] - modelTips[k]).squaredNorm();
    if (std::sqrt(guessSum / usable) < out.umeyamaFreMm)
        start = trackerToBaseGuess;

    BenchFitOptions joint;
    joint.excluded = left;
    auto fit = fitBench(nominal, geometry, start, poses, joint);
    if (!fit)
        return Error{"the joint fit: " + fit.error()};
    out.trackerToBase = fit.value().trackerToBase;
    out.constants = fit.value().constants;
    out.residualsMm = fit.value().residualsMm;
    out.usedPoses = usable;
    out.freMm = fit.value().rmsMm;
    out.rotationSigmaDeg = fit.value().rotationSigmaDeg;
    out.translationSigmaMm = fit.value().translationSigmaMm;
    out.playMm = fit.value().playMm;
    out.iterations = fit.value().iterations;

    // Leave-one-out: the joint fit again without pose k, started from the full fit (the same
    // minimum, fewer iterations), and its error at k.
    BalloonParams fittedBalloon = nominal;
    RobotGeometry fittedGeometry = geometry;
    applyActuatorConstants(out.constants, fittedBalloon, fittedGeometry);
    out.looTreMm.assign(poses.size(), kNaN);
    double sum = 0.0;
    int counted = 0;
    for (std::size_t k = 0; k < poses.size(); ++k) {
        if (left[k])
            continue;
        BenchFitOptions without = joint;
        without.excluded[k] = true;
        auto loo = fitBench(fittedBalloon, fittedGeometry, out.trackerToBase, poses, without);
        if (!loo)
            continue; // too few poses left to determine the joint fit: no TRE for this one
        out.looTreMm[k] = loo.value().residualsMm[k];
        sum += out.looTreMm[k] * out.looTreMm[k];
        ++counted;
    }
    out.treMm = counted ? std::sqrt(sum / counted) : kNaN;
    return out;
}

std::vector<Eigen::Vector3d> trackerPosePressures(const BalloonParams &nominal, const RobotGeometry &geometry,
                                                  int count, double biasKPa, double maxKPa, double maxTipZMm)
{
    if (!std::isfinite(maxTipZMm))
        return {};
    return trackerPosePressures(nominal, geometry, count, biasKPa, maxKPa,
                                [maxTipZMm](const Eigen::Vector3d &tipMm) { return tipMm.z() <= maxTipZMm; });
}

std::vector<Eigen::Vector3d> trackerPosePressures(const BalloonParams &nominal, const RobotGeometry &geometry,
                                                  int count, double biasKPa, double maxKPa,
                                                  const std::function<bool(const Eigen::Vector3d &tipMm)> &allowed)
{
    auto model = makeModel(nominal, geometry, actuatorConstants(nominal, geometry));
    if (!model || count < 1 || !(maxKPa > biasKPa) || !std::isfinite(biasKPa))
        return {};
    constexpr int kLevels = 8;
    std::vector<BenchObservation> candidates;
    for (int a = 0; a < kLevels; ++a)
        for (int b = 0; b < kLevels; ++b)
            for (int c = 0; c < kLevels; ++c) {
                BenchObservation o;
                const auto level = [&](int j) { return biasKPa + (maxKPa - biasKPa) * j / (kLevels - 1); };
                o.pressuresKPa = Eigen::Vector3d(level(a), level(b), level(c));
                o.tipTrackerMm = model.value().kinematics.toolTip(
                    model.value().balloon.lengthsMmClamped(o.pressuresKPa)).positionMm;
                o.frames = kMinFramesPerPose;
                if (allowed(o.tipTrackerMm))
                    candidates.push_back(o);
            }
    if (int(candidates.size()) < count)
        return {};

    std::vector<int> all(candidates.size());
    for (std::size_t k = 0; k < all.size(); ++k)
        all[k] = int(k);
    BenchFitOptions joint;
    joint.fitPlay = false;
    const ActuatorConstants start = actuatorConstants(nominal, geometry);
    Problem problem(nominal, geometry, start, candidates, all, joint);
    problem.setCentroid(Eigen::Isometry3d::Identity());
    Eigen::VectorXd r;
    Eigen::MatrixXd jacobian;
    problem.evaluate(start, 0.0, Eigen::Isometry3d::Identity(), r, &jacobian);
    const int n = problem.parameterCount();
    // A small ridge keeps the first few poses' information invertible; it is far below what
    // one pose adds (the scaled Jacobian's entries are of order one).
    Eigen::MatrixXd information = 1e-6 * Eigen::MatrixXd::Identity(n, n);
    std::vector<bool> taken(candidates.size(), false);
    std::vector<Eigen::Vector3d> out;
    while (int(out.size()) < count) {
        int best = -1;
        double bestTrace = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < candidates.size(); ++k) {
            if (taken[k])
                continue;
            const auto rows = jacobian.middleRows<3>(3 * k);
            const Eigen::MatrixXd covariance = (information + rows.transpose() * rows).ldlt().solve(
                Eigen::MatrixXd::Identity(n, n));
            const double trace = covariance.bottomRightCorner(6, 6).trace(); // the mounting's block
            if (trace < bestTrace) {
                bestTrace = trace;
                best = int(k);
            }
        }
        taken[best] = true;
        const auto rows = jacobian.middleRows<3>(3 * best);
        information += rows.transpose() * rows;
        out.push_back(candidates[best].pressuresKPa);
    }
    return out;
}

PoseDifference poseDifference(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b)
{
    PoseDifference d;
    d.translationMm = (a.translation() - b.translation()).norm();
    d.rotationDeg = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * kDegPerRad;
    return d;
}

PoseDifference poseDifference(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, const Eigen::Vector3d &atMm)
{
    PoseDifference d = poseDifference(a, b);
    d.translationMm = (a * (b.inverse() * atMm) - atMm).norm();
    return d;
}

Eigen::Vector3d meanTrackedTipMm(const Eigen::Isometry3d &trackerToBase, const std::vector<BenchObservation> &holds)
{
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (const BenchObservation &h : holds)
        sum += trackerToBase * h.tipTrackerMm;
    return holds.empty() ? sum : Eigen::Vector3d(sum / double(holds.size()));
}

} // namespace coil
