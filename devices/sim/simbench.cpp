// SPDX-License-Identifier: BSD-3-Clause
#include "simbench.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace coil::devices {

namespace {

using namespace std::chrono;

Timestamp fromSeconds(double s)
{
    return duration_cast<Timestamp>(duration<double>(s));
}

} // namespace

Result<std::unique_ptr<SimBench>> SimBench::create(const BenchProfile &profile, std::uint64_t seed)
{
    BalloonParams plant = profile.balloon;
    // The plant's stiction is sim.plant's (staticLengthMm), not the model's band.
    plant.stictionBelowKPa.fill(0.0);
    plant.stictionExponent.fill(1.0);
    for (int i = 0; i < 3; ++i) {
        plant.openEndCorrection[i] *= profile.sim.plant.openEndCorrectionScale[i];
        plant.deflatedLengthMm[i] *= profile.sim.plant.deflatedLengthScale[i];
    }
    // The plant's films take more than the ceiling; the firmware refuses more than that.
    plant.maxPressureKPa = std::max(150.0, profile.limits.maxPressureKPa * 1.5);
    auto balloon = BalloonModel::create(plant);
    if (!balloon)
        return Error{"sim.plant: " + balloon.error()};
    RobotGeometry geometry = profile.geometry;
    for (double &d : geometry.chamberOffsetMm)
        d *= profile.sim.plant.chamberOffsetScale;
    auto kinematics = Kinematics::create(geometry);
    if (!kinematics)
        return Error{"sim.plant: " + kinematics.error()};
    return std::unique_ptr<SimBench>(new SimBench(profile, balloon.value(), kinematics.value(), seed));
}

SimBench::SimBench(const BenchProfile &profile, const BalloonModel &plantBalloon,
                   const Kinematics &plantKinematics, std::uint64_t seed)
    : m_params(profile.sim)
    , m_limits(profile.limits)
    , m_plantBalloon(plantBalloon)
    , m_plantKinematics(plantKinematics)
    , m_baseToTracker(profile.sim.trackerToBase.value_or(profile.trackerToBase).inverse())
    , m_tipTool(profile.tipTool)
    , m_referenceTool(profile.referenceTool)
    , m_rng(seed)
    , m_step(fromSeconds(1.0 / profile.sim.pump.pidRateHz))
    , m_handle(seed ^ 0x68616e646c65ull) // its own stream: the handle does not shift the tracker's noise
{
    for (int i = 0; i < 3; ++i) {
        m_chambers[i].lengthMm = m_plantBalloon.minLengthMm(i);
        m_chambers[i].playLengthMm = m_chambers[i].lengthMm;
    }
    m_tipPose.status = PoseStatus::Missing;
    m_platePose.status = PoseStatus::Missing;
    updateContact();
    captureTrackerFrame();
    m_nextFrame = fromSeconds(1.0 / m_params.tracker.rateHz);
}

double SimBench::staticLengthMm(int chamber, double pressureKPa) const
{
    // Below the stiction pressure the films stick: the curve flattens (paper, Fig. 3c).
    const double ps = m_params.plant.stictionBelowKPa;
    const double p = std::max(pressureKPa, 0.0);
    const double effective = (ps > 0.0 && p < ps) ? ps * std::pow(p / ps, m_params.plant.stictionExponent) : p;
    return m_plantBalloon.lengthMmClamped(chamber, effective);
}

double SimBench::volumeOf(int chamber, double pressureKPa) const
{
    return m_params.pump.chamberUlPerMm * (staticLengthMm(chamber, pressureKPa) - m_plantBalloon.minLengthMm(chamber))
           + m_params.pump.complianceUlPerKPa * std::max(pressureKPa, 0.0);
}

double SimBench::pressureOfVolume(int chamber, double volumeUl, double guessKPa) const
{
    // V(p) is increasing. Bracket the root next to the last pressure (it moves little in
    // one 1 ms step), then Illinois regula falsi: a handful of evaluations.
    const double maxKPa = m_plantBalloon.params().maxPressureKPa;
    if (volumeUl <= 0.0)
        return 0.0;
    if (volumeUl >= volumeOf(chamber, maxKPa))
        return maxKPa;
    double lo = std::clamp(guessKPa, 0.0, maxKPa);
    double flo = volumeOf(chamber, lo) - volumeUl;
    if (flo == 0.0)
        return lo;
    const double direction = flo < 0.0 ? 1.0 : -1.0;
    double hi = lo;
    double fhi = flo;
    for (double step = 0.05; fhi * flo > 0.0; step *= 4.0) {
        lo = hi;
        flo = fhi;
        hi = std::clamp(lo + direction * step, 0.0, maxKPa);
        fhi = volumeOf(chamber, hi) - volumeUl;
    }
    int side = 0;
    double x = lo;
    for (int i = 0; i < 60; ++i) {
        x = (lo * fhi - hi * flo) / (fhi - flo);
        const double fx = volumeOf(chamber, x) - volumeUl;
        if (std::abs(fx) < 1e-9 || std::abs(hi - lo) < 1e-12)
            break;
        if (fx * fhi > 0.0) {
            hi = x;
            fhi = fx;
            if (side == -1)
                flo *= 0.5;
            side = -1;
        } else {
            lo = x;
            flo = fx;
            if (side == 1)
                fhi *= 0.5;
            side = 1;
        }
    }
    return x;
}

void SimBench::advanceTo(Timestamp now)
{
    const double dt = seconds(m_step);
    while (m_now + m_step <= now) {
        m_now += m_step;
        step(dt);
    }
}

void SimBench::step(double dt)
{
    if (m_estopRequested.exchange(false) && m_pumpState != PumpState::Fault) {
        m_pumpState = PumpState::Fault;
        m_faultEvent = "ESTOP";
    }
    if (m_pumpState == PumpState::Run
        && seconds(m_now - m_lastHeartbeat) * 1000.0 > m_params.pump.watchdogMs) {
        m_pumpState = PumpState::Fault;
        m_faultEvent = "WATCHDOG";
    }

    const SimPumpParams &pump = m_params.pump;
    for (int i = 0; i < 3; ++i) {
        Chamber &c = m_chambers[i];
        if (m_venting)
            c.setpointKPa = std::max(0.0, c.setpointKPa - pump.ventRateKPaPerS * dt);
        double flow = 0.0;
        // In FAULT the motors halt and hold: the syringe volume stays where it is.
        if (m_pumpState != PumpState::Fault && !m_pumpUnplugged) {
            const double measured = c.pressureKPa + pump.sensorNoiseKPa * m_unitNormal(m_rng);
            const double error = c.setpointKPa - measured;
            c.integral = std::clamp(c.integral + error * dt, -pump.maxFlowUlPerS / std::max(pump.ki, 1e-9),
                                    pump.maxFlowUlPerS / std::max(pump.ki, 1e-9));
            flow = std::clamp(pump.kp * error + pump.ki * c.integral, -pump.maxFlowUlPerS,
                              pump.maxFlowUlPerS);
        }
        c.volumeUl = std::clamp(c.volumeUl + flow * dt, 0.0, pump.syringeUl);
        c.pressureKPa = pressureOfVolume(i, c.volumeUl, std::max(0.0, c.pressureKPa - c.externalKPa))
                        + c.externalKPa;

        // The stack follows its pressure through play (films sticking and sliding), wide
        // in the stiction band and narrow above it, then a first-order lag.
        const double target = staticLengthMm(i, c.pressureKPa);
        const double ps = m_params.plant.stictionBelowKPa;
        const double band = ps > 0.0 ? std::clamp(1.0 - c.pressureKPa / ps, 0.0, 1.0) : 0.0;
        double play = m_params.plant.hysteresisAboveMm
                      + (m_params.plant.hysteresisMm - m_params.plant.hysteresisAboveMm) * band;
        play *= std::min(1.0, c.pressureKPa / 0.5); // a deflated stack springs back to ℓ0
        c.playLengthMm = std::clamp(c.playLengthMm, target - 0.5 * play, target + 0.5 * play);
        c.playLengthMm = std::max(c.playLengthMm, m_plantBalloon.minLengthMm(i));
        c.lengthMm += (c.playLengthMm - c.lengthMm) * std::min(1.0, dt / m_params.plant.lengthTimeConstantS);
    }
    updateContact();

    if (m_now >= m_nextTelemetry) {
        m_nextTelemetry += fromSeconds(1.0 / pump.telemetryRateHz);
        if (!m_pumpUnplugged) {
            m_telemetry.time = m_now;
            ++m_telemetry.sequence;
            m_telemetry.state = m_pumpState;
            for (int i = 0; i < 3; ++i) {
                const Chamber &c = m_chambers[i];
                m_telemetry.chambers[i] = {m_telemetryCorrupt ? std::nan("")
                                                              : c.pressureKPa + pump.sensorNoiseKPa * m_unitNormal(m_rng),
                                           c.setpointKPa, c.volumeUl};
            }
        }
    }

    if (m_now >= m_nextFrame) {
        m_nextFrame += fromSeconds(1.0 / m_params.tracker.rateHz);
        captureTrackerFrame();
    } else {
        publishTrackerFrames();
    }

    m_handle.setContactForceN(m_contact.forceN);
    m_handle.advanceTo(m_now);
}

void SimBench::captureTrackerFrame()
{
    // Truth now, in {T}: the tip where contact leaves it.
    const Pose tip = m_plantKinematics.toolTip(trueLengthsMm());
    Eigen::Isometry3d tipToBase = Eigen::Isometry3d::Identity();
    tipToBase.linear() = tip.rotation;
    tipToBase.translation() = m_contact.tipMm;
    const Eigen::Isometry3d plateToBase = plateToBaseAt(m_now);

    m_newestFrame = {m_now, m_baseToTracker * tipToBase, m_baseToTracker * plateToBase};
    m_haveFrame = true;
    m_frames.push_back(m_newestFrame);
    publishTrackerFrames();
}

void SimBench::publishTrackerFrames()
{
    // Each frame is reported latencyMs after its capture (to the nearest pump step).
    const Timestamp latency = fromSeconds(m_params.tracker.latencyMs * 1e-3);
    while (!m_frames.empty() && m_frames.front().time + latency <= m_now + m_step / 2) {
        const Frame f = m_frames.front();
        m_frames.pop_front();
        publishTrackerFrame(f);
    }
}

void SimBench::publishTrackerFrame(const Frame &f)
{
    // The frame as reported, with noise, or MISSING.
    if (m_trackerSilent)
        return;
    ++m_frameNumber;
    auto report = [&](const Eigen::Isometry3d &truth, ToolPose &pose) {
        pose.time = f.time;
        pose.frame = m_frameNumber;
        if (m_unitUniform(m_rng) < m_params.tracker.missingProbability) {
            pose.status = PoseStatus::Missing;
            return;
        }
        const double sigma = m_params.tracker.noiseMm;
        pose.positionMm = truth.translation()
                          + sigma * Eigen::Vector3d(m_unitNormal(m_rng), m_unitNormal(m_rng), m_unitNormal(m_rng));
        const double angle = m_params.tracker.orientationNoiseDeg * std::numbers::pi / 180.0;
        const Eigen::Vector3d axis(m_unitNormal(m_rng), m_unitNormal(m_rng), m_unitNormal(m_rng));
        pose.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(angle * m_unitNormal(m_rng), axis.normalized()))
                           * Eigen::Quaterniond(truth.linear());
        pose.rmsErrorMm = sigma;
        pose.status = PoseStatus::Valid;
    };
    report(f.tipToTracker, m_tipPose);
    report(f.plateToTracker, m_platePose);
    if (m_plateHidden)
        m_platePose.status = PoseStatus::Missing;
}

bool SimBench::setSetpoints(const Eigen::Vector3d &pressuresKPa)
{
    if (m_pumpUnplugged)
        return false;
    for (int i = 0; i < 3; ++i) {
        if (!std::isfinite(pressuresKPa(i)) || pressuresKPa(i) < 0.0
            || pressuresKPa(i) > m_limits.maxPressureKPa)
            return false; // the firmware refuses over-pressure: ERR, not a silent clip
    }
    if (m_pumpState == PumpState::Fault)
        return false;
    m_venting = false;
    for (int i = 0; i < 3; ++i)
        m_chambers[i].setpointKPa = pressuresKPa(i);
    if (m_pumpState == PumpState::Idle) {
        m_pumpState = PumpState::Run;
        m_lastHeartbeat = m_now;
    }
    return true;
}

void SimBench::vent()
{
    if (!m_pumpUnplugged && m_pumpState != PumpState::Fault)
        m_venting = true;
}

void SimBench::clearFault()
{
    if (m_pumpUnplugged || m_pumpState != PumpState::Fault)
        return;
    for (Chamber &c : m_chambers) {
        c.setpointKPa = c.pressureKPa;
        c.integral = 0.0;
    }
    m_venting = false;
    m_pumpState = PumpState::Idle;
    m_faultEvent.clear();
}

ToolPose SimBench::trackerPose(const std::string &tool) const
{
    if (tool == m_tipTool)
        return m_tipPose;
    if (tool == m_referenceTool)
        return m_platePose;
    ToolPose none;
    none.status = PoseStatus::Disabled;
    return none;
}

StagePose SimBench::platePose() const
{
    StagePose pose;
    if (!m_haveFrame)
        return pose;
    pose.time = m_newestFrame.time;
    pose.plateToTracker = m_newestFrame.plateToTracker;
    pose.valid = true;
    return pose;
}

std::vector<TorqueSample> SimBench::takeTorqueSamples()
{
    return m_handle.takeSamples();
}

Eigen::Vector3d SimBench::trueLengthsMm() const
{
    return {m_chambers[0].lengthMm, m_chambers[1].lengthMm, m_chambers[2].lengthMm};
}

Eigen::Isometry3d SimBench::plateToBaseAt(Timestamp t) const
{
    const SimPlateParams &plate = m_params.plate;
    const double phase = 2.0 * std::numbers::pi * plate.beatsPerMinute / 60.0 * seconds(t);
    Eigen::Isometry3d plateToBase = Eigen::Isometry3d::Identity();
    plateToBase.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), plate.normal)
                               .toRotationMatrix();
    plateToBase.translation() = plate.centreMm + plate.normal * (0.5 * plate.strokeMm * std::sin(phase));
    return plateToBase;
}

void SimBench::updateContact()
{
    // The tip as the chambers place it, and the plate surface (its z points at the robot).
    const Pose free = m_plantKinematics.toolTip(trueLengthsMm());
    const Eigen::Isometry3d plateToBase = plateToBaseAt(m_now);
    const Eigen::Vector3d normal = plateToBase.linear().col(2);
    const double gapMm = (free.positionMm - plateToBase.translation()).dot(normal);
    m_contact = {free.positionMm, plateToBase.inverse() * free.positionMm, 0.0};
    if (gapMm >= 0.0)
        return;
    // The plate and the SBA in series along the normal. The SBA's compliance along the
    // normal mixes its axial and lateral stiffness by the angle between tool and normal.
    const SimContactParams &k = m_params.contact;
    const double along = free.rotation.col(2).dot(normal);
    const double sbaCompliance = along * along / k.sbaAxialStiffnessNPerMm
                                 + (1.0 - along * along) / k.sbaLateralStiffnessNPerMm;
    const double stiffness = 1.0 / (sbaCompliance + 1.0 / k.plateStiffnessNPerMm);
    const double penetrationMm = -gapMm;
    m_contact.forceN = stiffness * penetrationMm;
    // The SBA yields by force × its compliance; the plate is indented by the rest.
    m_contact.tipMm = free.positionMm + normal * (m_contact.forceN * sbaCompliance);
    m_contact.pointPlateMm = plateToBase.inverse() * m_contact.tipMm;
}

Eigen::Vector3d SimBench::truePressuresKPa() const
{
    return {m_chambers[0].pressureKPa, m_chambers[1].pressureKPa, m_chambers[2].pressureKPa};
}

} // namespace coil::devices
