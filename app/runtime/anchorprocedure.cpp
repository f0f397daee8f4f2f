// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/anchorprocedure.h"

#include "app/runtime/controlengine.h"

#include "core/format.h"
#include "devices/sim/simbench.h"

#include <algorithm>
#include <cmath>

namespace coil::app {

namespace {

constexpr double kVentedKPa = 1.0;

} // namespace

AnchorProcedure::AnchorProcedure(AnchorMedium medium, int anchorsPlanned, Post post)
    : m_medium(medium), m_anchorsPlanned(anchorsPlanned), m_post(std::move(post))
{
}

Status AnchorProcedure::setMedium(AnchorMedium medium)
{
    if (state() != ProcedureState::Idle && state() != ProcedureState::Ready && state() != ProcedureState::Planned
        && state() != ProcedureState::Done)
        return Error{"the medium can change only between runs"};
    m_medium = medium;
    return {};
}

Status AnchorProcedure::setAnchorsPlanned(int anchors)
{
    if (anchors < 1 || anchors > 64)
        return Error{format("{} anchors: from 1 to 64", anchors)};
    if (state() != ProcedureState::Idle && state() != ProcedureState::Ready && state() != ProcedureState::Planned
        && state() != ProcedureState::Done)
        return Error{"the number of anchors can change only between runs"};
    m_anchorsPlanned = anchors;
    return {};
}

void AnchorProcedure::enter(ProcedureState to, Timestamp now, const std::string &cause, devices::SimBench *sim)
{
    if (auto ok = m_machine.transition(to, now, cause); !ok) {
        m_post(Severity::Error, "procedure", ok.error());
        return;
    }
    const int anchor = m_machine.anchor();
    const std::string which = anchor >= 0 ? format("anchor {} of {}: ", anchor + 1, m_anchorsPlanned) : std::string();
    m_post(Severity::Info, "procedure", which + toString(to) + " (" + cause + ")");
    // The simulated world follows the step: an anchor in the driver, then on the tissue.
    if (sim) {
        if (to == ProcedureState::Load)
            sim->handle().beginLoading(m_medium);
        else if (to == ProcedureState::Implant)
            sim->handle().beginDeployment(m_medium);
        else if (to == ProcedureState::Verify || to == ProcedureState::SafeHold || to == ProcedureState::Done)
            sim->handle().setIdle();
    }
}

Status AnchorProcedure::request(ProcedureState to, ControlEngine &engine, Timestamp now)
{
    if (!m_machine.allows(to))
        return Error{format("the procedure cannot go from {} to {}", toString(state()), toString(to))};
    const LoopSample &s = engine.sample();
    const LoopMode mode = engine.mode();
    if (to != ProcedureState::SafeHold && (mode == LoopMode::EStop || mode == LoopMode::SafeHold))
        return Error{format("the loop is in {}: reset it first", toString(mode))};
    const int targets = int(s.targetsMm.size());
    switch (to) {
    case ProcedureState::Ready: {
        for (const DeviceStatus &d : engine.deviceStatuses())
            if (d.state != "streaming")
                return Error{format("{} is {}, not streaming", d.name, d.state)};
        if (state() == ProcedureState::Idle && s.measuredKPa.maxCoeff() > kVentedKPa)
            return Error{format("chambers at up to {} kPa: the procedure starts vented (Control → Vent chambers)",
                                fixed(s.measuredKPa.maxCoeff(), 1))};
        // After a SafeHold the tip may still be on the plate, an anchor in it.
        if (state() == ProcedureState::SafeHold && s.measuredKPa.maxCoeff() > kVentedKPa
            && (!s.plateValid || std::isnan(s.plateGapMm) || s.plateGapMm < kRetractedGapMm))
            return Error{format("retract the tip from the plate first ({} mm clear, {} needed)",
                                fixed(s.plateGapMm, 2), kRetractedGapMm)};
        enter(to, now, "devices streaming", m_sim);
        return {};
    }
    case ProcedureState::Planned:
        if (!s.plateValid || targets == 0)
            return Error{"the plate is not tracked: no anchor targets"};
        if (!engine.hasTorqueHandle())
            return Error{"no torque handle: the self-release cannot be watched"};
        if (state() == ProcedureState::Done)
            m_anchors.clear(); // a new run; after a SafeHold the anchors in the plate stay on record
        enter(to, now, format("{} anchors over {} targets, {}", m_anchorsPlanned, targets, toString(m_medium)), m_sim);
        return {};
    case ProcedureState::Load: {
        if (state() == ProcedureState::Verify || state() == ProcedureState::Planned) {
            if (int(m_anchors.size()) >= m_anchorsPlanned)
                return Error{"every planned anchor is in: the procedure is Done"};
            if (!s.plateValid || std::isnan(s.plateGapMm) || s.plateGapMm < kRetractedGapMm)
                return Error{format("retract the tip from the plate first ({} mm clear, {} needed)",
                                    fixed(s.plateGapMm, 2), kRetractedGapMm)};
        }
        auto check = LoadingCheck::create(mediumPreset(m_medium).preloadNmm);
        if (!check)
            return Error{check.error()};
        m_loading = std::move(check).value();
        m_warnedOvershoot = false;
        enter(to, now, format("preload {} N·mm ({})", mediumPreset(m_medium).preloadNmm, toString(m_medium)), m_sim);
        return {};
    }
    case ProcedureState::Navigate: {
        if (state() == ProcedureState::Load && !preloadReached())
            return Error{format("the preload is not reached ({} of {} N·mm)",
                                fixed(m_loading ? m_loading->filteredNmm() : 0.0, 2),
                                mediumPreset(m_medium).preloadNmm)};
        const int target = targetOf(m_machine.anchor(), targets);
        if (auto ok = engine.goToTarget(target); !ok)
            return ok;
        enter(to, now, format("to projected target {}", target + 1), m_sim);
        return {};
    }
    case ProcedureState::Contact:
        return Error{"Contact follows the arrival at the projected target"};
    case ProcedureState::Implant: {
        if (mode != LoopMode::Manual)
            return Error{format("the loop is in {}: implant from manual contact", toString(mode))};
        if (!s.tipValid || !s.plateValid || std::isnan(s.plateGapMm))
            return Error{"the tip or the plate is not tracked: contact cannot be confirmed"};
        if (!s.contactHeld)
            return Error{format("no contact with the plate over the last beat (the closest {} mm away): close it by "
                                "keyboard first",
                                fixed(s.beatMinGapMm, 2))};
        // Over the target, within what the paper's worst anchor missed by.
        const int target = targetOf(m_machine.anchor(), targets);
        if (target >= 0 && s.plateValid) {
            const Eigen::Vector3d offset = s.plateToBase.inverse() * s.tipMm
                                           - s.plateToBase.inverse() * s.targetsMm[std::size_t(target)];
            const double lateralMm = offset.head<2>().norm();
            if (lateralMm > kMaxImplantOffsetMm)
                return Error{format("the tip is {} mm from target {} ({} mm at most): move over the target first",
                                    fixed(lateralMm, 2), target + 1, kMaxImplantOffsetMm)};
        }
        auto monitor = DeploymentMonitor::create(mediumPreset(m_medium).expectedPeakNmm);
        if (!monitor)
            return Error{monitor.error()};
        m_deployment = std::move(monitor).value();
        m_deploymentStart = now;
        m_tipPlateSumMm.setZero();
        m_tipPlateSamples = 0;
        m_warnedNoEngagement = false;
        enter(to, now, "in contact: turn the handle", m_sim);
        return {};
    }
    case ProcedureState::Verify:
        return Error{"Verify follows the self-release"};
    case ProcedureState::Done:
        if (int(m_anchors.size()) < m_anchorsPlanned)
            return Error{format("{} of {} anchors are in", m_anchors.size(), m_anchorsPlanned)};
        if (!s.plateValid || std::isnan(s.plateGapMm) || s.plateGapMm < kRetractedGapMm)
            return Error{format("retract the tip from the plate first ({} mm clear, {} needed)",
                                fixed(s.plateGapMm, 2), kRetractedGapMm)};
        enter(to, now, format("{} anchors implanted", m_anchors.size()), m_sim);
        return {};
    case ProcedureState::SafeHold:
        abort(engine, now, "operator abort");
        return {};
    case ProcedureState::Idle:
        break;
    }
    return Error{format("{} cannot be requested", toString(to))};
}

void AnchorProcedure::abort(ControlEngine &engine, Timestamp now, const std::string &cause)
{
    engine.holdForProcedure(cause);
    if (state() != ProcedureState::SafeHold) {
        m_machine.safeHold(now, cause);
        m_post(Severity::Warning, "procedure", "procedure in SafeHold: " + cause);
        if (m_sim)
            m_sim->handle().setIdle();
    }
}

void AnchorProcedure::recordImplant(ControlEngine &engine, Timestamp now, devices::SimBench *sim)
{
    const LoopSample &s = engine.sample();
    const DeploymentSummary summary = m_deployment->summary();
    AnchorRecord r;
    r.anchor = m_machine.anchor();
    r.target = targetOf(r.anchor, int(s.targetsMm.size()));
    r.preloadNmm = m_loading ? m_loading->peakNmm() : 0.0;
    r.peakNmm = summary.peakNmm;
    r.releaseAfterS = seconds(summary.releaseTime - m_deploymentStart);
    r.implantedAt = now;
    const Eigen::Vector3d targetPlate = s.plateToBase.inverse() * s.targetsMm[std::size_t(r.target)];
    // The tracked tip in the plate's frame, averaged over the deployment: one reading
    // carries the tracker's 0.3 mm of noise.
    r.anchorPlateMm = m_tipPlateSamples > 0 ? Eigen::Vector3d(m_tipPlateSumMm / double(m_tipPlateSamples))
                                            : Eigen::Vector3d(s.plateToBase.inverse() * s.tipMm);
    r.trackedErrorMm = (r.anchorPlateMm - targetPlate).head<2>().norm();
    if (sim) {
        // Truth: where the tip touches the plate, against the target in the plate's frame.
        const Eigen::Vector3d truth = sim->contactPointPlateMm();
        const Eigen::Vector3d target = engine.plateTargetsMm()[std::size_t(r.target)];
        r.trueErrorMm = (truth - target).head<2>().norm();
        r.contactForceMeanN = m_forceSamples > 0 ? m_forceSumN / double(m_forceSamples) : 0.0;
        r.contactForceMaxN = m_forceMaxN;
        r.anchorPlateMm = truth;
    }
    m_anchors.push_back(r);
    m_post(Severity::Info, "anchor-implanted",
           format("anchor {} implanted at target {}: peak {} N·mm, released {} s into deployment, {} mm from the target",
                  r.anchor + 1, r.target + 1, fixed(r.peakNmm, 2), fixedSeconds(r.releaseAfterS),
                  fixed(std::isnan(r.trueErrorMm) ? r.trackedErrorMm : r.trueErrorMm, 2)));
}

void AnchorProcedure::tick(ControlEngine &engine, Timestamp now, const std::vector<devices::TorqueSample> &torque,
                           devices::SimBench *sim)
{
    for (const devices::TorqueSample &t : torque) {
        const double torqueNmm = m_calibration ? m_calibration->torqueNmm(t.hallCounts) : t.torqueNmm;
        if (!std::isfinite(torqueNmm))
            continue;
        m_torqueNmm = torqueNmm;
        if (state() == ProcedureState::Load && m_loading) {
            const bool before = m_loading->preloadReached();
            m_loading->addSample(t.time, torqueNmm);
            if (!before && m_loading->preloadReached())
                m_post(Severity::Info, "preload",
                       format("preload reached: {} N·mm — stop turning, then navigate",
                              fixed(m_loading->filteredNmm(), 2)));
        } else if (state() == ProcedureState::Implant && m_deployment) {
            m_deployment->addSample(t.time, torqueNmm);
        }
    }
    if (state() == ProcedureState::Load && m_loading && m_loading->overshootWarning() && !m_warnedOvershoot) {
        m_warnedOvershoot = true;
        m_post(Severity::Warning, "preload-overshoot",
               format("loading went {} % past the preload", fixed(m_loading->overshootPercent(), 1)));
    }

    const LoopMode mode = engine.mode();
    if ((mode == LoopMode::EStop || mode == LoopMode::SafeHold) && state() != ProcedureState::SafeHold
        && state() != ProcedureState::Idle) {
        m_machine.safeHold(now, format("the loop is in {}", toString(mode)));
        m_post(Severity::Error, "procedure", format("procedure in SafeHold: the loop is in {}", toString(mode)));
        if (sim)
            sim->handle().setIdle();
        return;
    }

    if (sim && (state() == ProcedureState::Contact || state() == ProcedureState::Implant)) {
        const double f = sim->contactForceN();
        m_forceSumN += f;
        m_forceMaxN = std::max(m_forceMaxN, f);
        ++m_forceSamples;
    }
    if (state() == ProcedureState::Implant) {
        const LoopSample &s = engine.sample();
        if (s.plateValid && s.tipValid) {
            m_tipPlateSumMm += s.plateToBase.inverse() * s.tipMm;
            ++m_tipPlateSamples;
        }
    }
    switch (state()) {
    case ProcedureState::Navigate:
        if (mode == LoopMode::Manual && engine.arrivedAtTarget()) {
            m_forceSumN = m_forceMaxN = 0.0;
            m_forceSamples = 0;
            enter(ProcedureState::Contact, now, "at the projected target: close the contact by keyboard", sim);
        }
        break;
    case ProcedureState::Implant:
        if (m_deployment && m_deployment->released()) {
            recordImplant(engine, now, sim);
            enter(ProcedureState::Verify, now, "self-release detected", sim);
        } else if (m_deployment && m_deployment->noEngagement() && !m_warnedNoEngagement) {
            m_warnedNoEngagement = true;
            m_post(Severity::Warning, "no-engagement", "the coil is not biting: check the contact");
        }
        break;
    default:
        break;
    }
}

void AnchorProcedure::describe(LoopSample &sample, const Eigen::Isometry3d &plateToBase) const
{
    sample.procedureState = state();
    sample.anchor = m_machine.anchor();
    sample.anchorsPlanned = m_anchorsPlanned;
    sample.anchorTarget = targetOf(sample.anchor, int(sample.targetsMm.size()));
    sample.torqueNmm = m_torqueNmm;
    sample.preloadNmm = mediumPreset(m_medium).preloadNmm;
    sample.expectedPeakNmm = mediumPreset(m_medium).expectedPeakNmm;
    sample.preloadReached = preloadReached();
    sample.handleTurning = m_sim && m_sim->handle().turning();
    sample.anchorsMm.clear();
    for (const AnchorRecord &r : m_anchors)
        sample.anchorsMm.push_back(plateToBase * r.anchorPlateMm);
}

} // namespace coil::app
