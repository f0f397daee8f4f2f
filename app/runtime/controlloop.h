// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "app/calibration/calibrationrun.h"
#include "app/runtime/controlengine.h"
#include "app/runtime/loopdata.h"
#include "app/runtime/realtime.h"

#include "devices/benchprofile.h"

#include <QElapsedTimer>
#include <QMutex>
#include <QObject>
#include <QThread>

#include <atomic>
#include <memory>
#include <vector>

class QTimer;

namespace coil::app {

class SessionRecorder;

/// Timing of the real-time loop over the last second, for the status bar, the session and
/// the benchmarks: how long a tick's work took, how late ticks started (jitter) and how
/// many deadlines passed with none.
struct LoopTiming {
    double rateHz = 0.0;       ///< ticks per second
    double p50WorkMicros = 0.0;
    double p99WorkMicros = 0.0;
    double maxWorkMicros = 0.0;
    DeadlineFigures deadlines;
    std::size_t ticks = 0;
    RealtimeGrant realtime;    ///< what the control thread was granted
    bool measured = false;     ///< a whole second has been measured
};

/// One line for a person: the rate, the ticks' lateness, the misses and the scheduling.
std::string describeTiming(const LoopTiming &t);

/// A bench calibration the console asks the loop to run (File → Calibrate).
struct CalibrationRequest {
    enum class Kind { Actuator, Tracker };
    Kind kind = Kind::Actuator;
    double maxKPa = 60.0; ///< actuator: the sweep's top, kMinActuatorSweepKPa up to the ceiling
    int poses = 20;       ///< tracker: kMinTrackerPoses to 200
};

/// A calibration run as the GUI reads it from ControlLoop::latestCalibration(): a copy.
struct CalibrationProgress {
    enum class State {
        None,      ///< no run yet
        Watching,  ///< watching the plate before the first hold (the plan is not made yet)
        Running,   ///< holding, one after another
        Done,      ///< every hold taken: the observations are the run's result
        Failed,    ///< ended early (failure says why): nothing of it is a result
        Cancelled, ///< the operator cancelled it: the chambers hold where they were
    };
    std::uint64_t id = 0; ///< each start counts up: a reader drops a run it did not start
    CalibrationRequest request;
    State state = State::None;
    std::string failure;       ///< Failed: why; Cancelled: where
    bool stoppedByEStop = false;
    std::size_t holdIndex = 0; ///< the hold under way (holdCount when done)
    std::size_t holdCount = 0; ///< of the plan as run (0 while watching)
    double benchTimeS = 0.0;
    std::vector<BenchObservation> observations; ///< the holds taken so far, in order
    std::vector<PlannedHold> plan;              ///< as run (after clearOfTissue)
    std::vector<std::string> notes;             ///< sweeps shortened by the tissue
    bool clearanceChecked = false;              ///< a plate was tracked and the plan checked against it
    bool active() const { return state == State::Watching || state == State::Running; }
};

/// A hold of the torque handle the console asks the loop to capture (File → Calibrate →
/// Torque): on the simulator the calibration fixture may first be set to a torque.
struct TorqueCaptureRequest {
    bool applyFixture = false; ///< sim only: clamp the handle and hold fixtureNmm
    double fixtureNmm = 0.0;   ///< within ±kMaxFixtureTorqueNmm
};

/// The most torque the simulated fixture is asked to hold, N·mm (the Nano17 reads 120).
inline constexpr double kMaxFixtureTorqueNmm = 50.0;
/// A capture waits this long for the torque to settle, then averages this long.
inline constexpr double kTorqueCaptureSettleS = 0.3;
inline constexpr double kTorqueCaptureHoldS = 0.5;

/// A captured hold, as the GUI reads it from ControlLoop::latestTorqueCapture(): each
/// reading averaged with steadyHold (spikes left out). The reference is NaN without a
/// simulated reference sensor (a real bench's comes typed or from a file).
struct TorqueCapture {
    enum class State { None, Capturing, Done, Failed };
    std::uint64_t id = 0; ///< each request counts up
    TorqueCaptureRequest request;
    State state = State::None;
    std::string failure; ///< Failed: why
    double countsMean = 0.0, countsSpread = 0.0; ///< the handle's raw Hall counts (spread: SD)
    std::size_t countsReadings = 0, countsOutliers = 0;
    double referenceNmm = 0.0, referenceSpreadNmm = 0.0; ///< NaN without a simulated reference
    std::size_t referenceReadings = 0;
};

/// Why a bench calibration may not start with the loop in `mode`, the procedure in
/// `procedure` and the highest measured chamber pressure (empty: it may). The loop refuses
/// with it; the wizards show it before Start.
std::string calibrationRefusal(LoopMode mode, ProcedureState procedure, double maxMeasuredKPa);

/// The control loop as a worker: lives on the control thread (ControlThread moves it
/// there), owns the bench through its ControlEngine and ticks it at 1 kHz in real time.
/// The GUI talks to it through queued slots and hears from it through signals carrying
/// value types; snapshots are coalesced to about 60 Hz, every sample goes to the sample
/// sink on the control thread. emergencyStop() is the one member any thread may call.
class ControlLoop : public QObject {
    Q_OBJECT
public:
    ControlLoop(devices::BenchProfile profile, std::uint64_t seed);
    ~ControlLoop() override;

    /// Called on the control thread for every tick's sample; set before start().
    void setSampleSink(ControlEngine::SampleSink sink) { m_sink = std::move(sink); }

    /// Records the session to `recorder` (not owned; it must outlive the loop); set before
    /// start().
    void setRecorder(SessionRecorder *recorder) { m_recorder = recorder; }

    /// Thread-safe and idempotent. Before start() it is kept and applied at start.
    void emergencyStop();

    /// Thread-safe copy of the newest timing figures.
    LoopTiming timing() const;

public slots:
    /// Builds the bench from the profile, connects it and starts ticking.
    void start();
    /// Stops ticking, vents and disconnects. Blocking-queued by ControlThread on exit.
    void stop();
    void setPath(const std::vector<Eigen::Vector3d> &goalsMm);
    /// The path and the landmarks it was fitted through (they name where a path comes too
    /// close to the tissue).
    void setPathAndLandmarks(const std::vector<Eigen::Vector3d> &goalsMm,
                             const std::vector<Eigen::Vector3d> &landmarksMm);
    void startTrace();
    /// The operator has seen the "clearance" refusal and traces anyway.
    void startTraceAllowingContact();
    /// Trace at a stand-off from the plate's swept volume (0: as drawn); before start() it
    /// is kept and applied at start. Refusals come back as messages.
    void setStandOffMm(double mm);
    void pause();
    void resume();
    void requestSetpoints(const Eigen::Vector3d &pressuresKPa);
    void resetEmergencyStop();
    void goToTarget(int n);
    /// The operator has seen the "clearance" refusal and goes to target n anyway.
    void goToTargetAllowingContact(int n);
    /// The anchor procedure: the next state, Abort, and (sim only) the operator turning
    /// the handle. Refusals come back as messages saying why.
    void requestProcedure(coil::ProcedureState to);
    void abortProcedure();
    /// Vents every chamber (the robot at rest).
    void ventChambers();
    void turnSimulatedHandle(bool turning);
    void enterManual();
    void leaveManual();
    void jog(const Eigen::Vector3d &deltaMm);
    /// A jog key held: one step now, then on at the step's speed until stopJog().
    void startJog(const Eigen::Vector3d &stepMm);
    void stopJog();
    /// Quit with the bench live: recorded in the session, then stop() (vent, the E-stop
    /// reachable meanwhile); stopped() follows.
    void stopForQuit();
    /// The loop's clock now: the time base of its samples (thread-safe).
    devices::Timestamp clockNow() const
    {
        return devices::Timestamp(m_clock.isValid() ? m_clock.nsecsElapsed() : 0);
    }
    void setExpertChambers(bool on);
    void stepChamber(int chamber, double deltaKPa);
    /// A bench calibration (CalibrationRun) on this thread, ticked after every engine tick:
    /// the setups are the CLI's (actuatorCalibrationSetup, trackerCalibrationSetup).
    /// Refused, with a message, while a trace, a target, Manual or the anchor procedure is
    /// active, in E-stop or SafeHold, or while another run is under way; and while one is,
    /// every other motion command is refused. When it is done the chambers vent.
    void startCalibration(const coil::app::CalibrationRequest &request);
    /// Ends the run where it is; the chambers hold their pressures (a message says so).
    void cancelCalibration();
    /// Captures a hold of the torque handle on this thread: (sim, when asked) sets the
    /// fixture's torque, waits kTorqueCaptureSettleS, then collects kTorqueCaptureHoldS of
    /// the handle's raw counts and (sim) the reference sensor's readings and averages each
    /// (steadyHold). Refused (a Failed capture saying why) without a torque handle, while
    /// the anchor procedure or a bench calibration runs, with a fixture torque on a real
    /// bench or beyond ±kMaxFixtureTorqueNmm, and while another capture is under way.
    /// Moves no chamber: the E-stop has nothing to stop here, and does not end it.
    void captureTorqueHold(const coil::app::TorqueCaptureRequest &request);
    /// Takes the simulated handle out of the fixture (the wizard closed); a capture under
    /// way fails.
    void releaseTorqueFixture();

    /// The newest snapshot (about 60 a second are published). Thread-safe.
    LoopSample latestSnapshot() const;
    /// Every message since the last call, in order: none is ever dropped. Thread-safe.
    std::vector<LoopMessage> takeMessages();
    /// The devices and their state (published about twice a second). Thread-safe.
    std::vector<DeviceStatus> latestDevices() const;
    /// The newest calibration run's progress (published on each hold, on each change of
    /// state and about ten times a second meanwhile). Thread-safe.
    CalibrationProgress latestCalibration() const;
    /// The newest torque capture (published when it starts and when it ends). Thread-safe.
    TorqueCapture latestTorqueCapture() const;

signals:
    void started();
    void startFailed(const QString &reason);
    void stopped();
    // Values cross to the GUI through the mailboxes above, not in the signals: a signal only
    // says there is something new, and is not sent again until it has been read (or has
    // gone unread for 250 ms). So a stalled GUI never makes snapshots queue up, and the
    // hand-over is a mutex that every tool (ThreadSanitizer included) can see.
    /// A new snapshot is in latestSnapshot().
    void snapshotReady();
    /// Messages wait in takeMessages().
    void messagesReady();
    /// A new device list is in latestDevices().
    void devicesReady();
    /// A calibration run's progress is in latestCalibration().
    void calibrationReady();
    /// A torque capture is in latestTorqueCapture().
    void torqueCaptureReady();

private:
    void tick();
    void refuse(const char *what, const Status &status);
    void traceWith(ContactPolicy policy);
    void goToTargetWith(int n, ContactPolicy policy);
    void post(const LoopMessage &message);
    /// While a calibration runs: refuses `what` with a message and returns true.
    bool refusedForCalibration(const char *what);
    void tickCalibration(qint64 now);
    void publishCalibration(qint64 now);
    void tickTorqueCapture(qint64 now);
    void finishTorqueCapture(qint64 now, std::string failure = {});
    /// The newest sample to the GUI's mailbox, at most at the display rate.
    void publishSnapshot(qint64 now, const LoopSample &sample);
    void publishTorqueCapture(qint64 now);

    devices::BenchProfile m_profile;
    std::uint64_t m_seed;
    ControlEngine::SampleSink m_sink;
    SessionRecorder *m_recorder = nullptr;
    std::unique_ptr<ControlEngine> m_engine;
    std::vector<Eigen::Vector3d> m_pendingPath; ///< a path given before start()
    std::vector<Eigen::Vector3d> m_pendingLandmarks;
    double m_pendingStandOffMm = 0.0; ///< a stand-off given before start()
    mutable QMutex m_engineMutex; ///< guards m_engine's lifetime for emergencyStop()
    std::atomic<bool> m_estopBeforeStart{false};
    QTimer *m_timer = nullptr;
    QElapsedTimer m_clock;
    std::int64_t m_clockBaseNs = 0; ///< CLOCK_MONOTONIC at m_clock's zero: the deadlines' base
    RealtimeGrant m_realtime;
    DeadlineMonitor m_deadlines{1'000'000};
    qint64 m_timingNotedNs = 0;     ///< the session's last timing event
    void noteTiming(const LoopTiming &t);
    qint64 m_lastSnapshotNs = 0;
    qint64 m_nextTickNs = 0;
    qint64 m_lastDevicesNs = 0;

    std::vector<double> m_workMicros; ///< the last second of tick work
    mutable PiMutex m_timingMutex;
    LoopTiming m_timing;

    std::unique_ptr<CalibrationRun> m_calibrationRun; ///< the run under way, control thread only
    CalibrationProgress m_calibrationState;           ///< its progress as last published
    std::size_t m_calibrationPublishedHolds = 0;
    qint64 m_calibrationPublishedNs = 0;

    TorqueCapture m_captureState;        ///< control thread only
    qint64 m_captureStartNs = 0;
    std::vector<double> m_captureCounts;  ///< the hold's readings so far
    std::vector<double> m_captureReference;

    mutable PiMutex m_mailboxMutex; ///< guards the five mailboxes
    LoopSample m_snapshot;
    std::vector<LoopMessage> m_messages;
    std::vector<DeviceStatus> m_devices;
    CalibrationProgress m_calibration;
    TorqueCapture m_capture;
    std::atomic<bool> m_snapshotNotified{false};
    std::atomic<bool> m_messagesNotified{false};
    std::atomic<bool> m_devicesNotified{false};
    std::atomic<bool> m_calibrationNotified{false};
    std::atomic<bool> m_captureNotified{false};
    qint64 m_snapshotNotifiedNs = 0;
    qint64 m_messagesNotifiedNs = 0;
    qint64 m_devicesNotifiedNs = 0;
    qint64 m_calibrationNotifiedNs = 0;
    qint64 m_captureNotifiedNs = 0;
};

/// Owns the control thread and the ControlLoop on it: starts it named
/// "coilpilot-control", and on destruction stops the loop, quits and waits.
class ControlThread {
public:
    ControlThread(devices::BenchProfile profile, std::uint64_t seed);
    ~ControlThread();
    ControlThread(const ControlThread &) = delete;
    ControlThread &operator=(const ControlThread &) = delete;

    ControlLoop *loop() const { return m_loop; }
    QThread *thread() { return &m_thread; }
    /// Starts the thread and, on it, the loop.
    void start();

private:
    QThread m_thread;
    ControlLoop *m_loop;
};

/// Registers the value types that cross the thread boundary; call once before connecting.
void registerLoopMetaTypes();

} // namespace coil::app

Q_DECLARE_METATYPE(std::vector<Eigen::Vector3d>)
Q_DECLARE_METATYPE(coil::app::CalibrationRequest)
Q_DECLARE_METATYPE(coil::app::TorqueCaptureRequest)
