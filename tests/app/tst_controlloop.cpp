// SPDX-License-Identifier: BSD-3-Clause
// The control loop on its own thread, in real time, driven from this (the GUI) thread.
#include "app/runtime/controlloop.h"
#include "app/runtime/landmarkfile.h"

#include "devices/benchprofile.h"

#include <QSignalSpy>
#include <QtTest>

#include <atomic>

using namespace coil;
using namespace coil::app;

namespace {

/// Records a cross-thread signal on this thread, through a queued connection. QSignalSpy
/// records in the emitting thread, which races with the test reading it.
template <typename Signal>
class Received : public QObject {
public:
    Received(ControlLoop *loop, Signal signal)
    {
        connect(loop, signal, this, [this](const auto &...args) {
            ++count;
            (values.push_back(QVariant::fromValue(args)), ...);
        }, Qt::QueuedConnection);
    }
    int count = 0;
    QVariantList values;
};

} // namespace

class TestControlLoop : public QObject {
    Q_OBJECT

private:
    devices::BenchProfile profile()
    {
        auto p = devices::loadBenchProfile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/profiles/sim.json"));
        [&] { QVERIFY2(p.ok(), p.ok() ? "" : p.error().c_str()); }();
        return p.value();
    }
    static std::vector<Eigen::Vector3d> samplePath()
    {
        auto fitted = fitLandmarkFile(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/landmarks/sample-annulus.csv"), 500);
        return fitted.value().pathMm;
    }

private slots:
    void calibrationIsReachableBetweenAnchorsAndAfterAnAbort()
    {
        using app::calibrationRefusal;
        QVERIFY(calibrationRefusal(LoopMode::Idle, ProcedureState::Idle, 0.0).empty());
        QVERIFY(calibrationRefusal(LoopMode::Idle, ProcedureState::Verify, 0.0).empty());
        QVERIFY(calibrationRefusal(LoopMode::Idle, ProcedureState::Done, 0.0).empty());
        // After an Abort, once reset: free once vented; until then the tip may be in the plate.
        QVERIFY(calibrationRefusal(LoopMode::Idle, ProcedureState::SafeHold, 0.5).empty());
        QVERIFY(QString::fromStdString(calibrationRefusal(LoopMode::Idle, ProcedureState::SafeHold, 12.0))
                    .contains(QStringLiteral("vent")));
        // During an anchor, and in any mode but Idle, it is refused with the reason.
        for (ProcedureState p : {ProcedureState::Load, ProcedureState::Navigate, ProcedureState::Contact,
                                 ProcedureState::Implant})
            QVERIFY(QString::fromStdString(calibrationRefusal(LoopMode::Idle, p, 0.0)).contains(QStringLiteral("anchor")));
        for (LoopMode m : {LoopMode::Auto, LoopMode::Hold, LoopMode::Manual, LoopMode::EStop, LoopMode::SafeHold})
            QVERIFY(!calibrationRefusal(m, ProcedureState::Idle, 0.0).empty());
    }

    void initTestCase() { registerLoopMetaTypes(); }

    void startsOnANamedThreadStreamsAndStopsCleanly()
    {
        std::atomic<int> samples{0};
        std::atomic<bool> onControlThread{true};
        QThread *controlThread = nullptr;
        {
            ControlThread control(profile(), 1);
            controlThread = control.thread();
            control.loop()->setSampleSink([&](const LoopSample &) {
                ++samples;
                if (QThread::currentThread()->objectName() != QStringLiteral("coilpilot-control"))
                    onControlThread = false;
            });
            Received started(control.loop(), &ControlLoop::started);
            Received snapshots(control.loop(), &ControlLoop::snapshotReady);
            QObject reader; // reads each snapshot, as the GUI does, so the next one is announced
            connect(control.loop(), &ControlLoop::snapshotReady, &reader,
                    [&] { (void)control.loop()->latestSnapshot(); }, Qt::QueuedConnection);
            QElapsedTimer running;
            running.start();
            control.start();
            QTRY_COMPARE_WITH_TIMEOUT(started.count, 1, 5000);
            QTRY_VERIFY_WITH_TIMEOUT(snapshots.count >= 20, 5000);
            QCOMPARE(control.thread()->objectName(), QStringLiteral("coilpilot-control"));
            // Snapshots are coalesced to about 60 a second, however many ticks there were.
            QTRY_VERIFY_WITH_TIMEOUT(control.loop()->timing().measured, 5000);
            QVERIFY(snapshots.count <= running.elapsed() / 16 + 1);
            // Every 1 ms deadline of a second was a tick or is counted missed, however busy
            // the machine (the figures are the loop's, not this test's clock).
            const LoopTiming t = control.loop()->timing();
            QVERIFY2(std::abs(t.rateHz * t.deadlines.windowS + double(t.deadlines.missed) - 1000.0 * t.deadlines.windowS)
                         < 2.0,
                     describeTiming(t).c_str());
        }
        // The destructor stopped the loop, quit and waited.
        QVERIFY(onControlThread.load());
        QVERIFY(samples.load() > 0);
        Q_UNUSED(controlThread);
    }

    void traceFromTheGuiThreadRaisesThePressures()
    {
        ControlThread control(profile(), 2);
        Received started(control.loop(), &ControlLoop::started);
        control.start();
        QTRY_COMPARE_WITH_TIMEOUT(started.count, 1, 5000);
        QMetaObject::invokeMethod(control.loop(), "setPath", Qt::QueuedConnection,
                                  Q_ARG(std::vector<Eigen::Vector3d>, samplePath()));
        QTest::qWait(300); // the tracker's first frames
        QMetaObject::invokeMethod(control.loop(), &ControlLoop::startTrace, Qt::QueuedConnection);
        LoopSample last;
        QObject context; // dies before `last`, dropping any snapshot still queued for it
        connect(control.loop(), &ControlLoop::snapshotReady, &context,
                [&] { last = control.loop()->latestSnapshot(); }, Qt::QueuedConnection);
        QTRY_VERIFY_WITH_TIMEOUT(last.mode == LoopMode::Auto && last.setpointKPa.minCoeff() > 10.0, 5000);
        QVERIFY(last.measuredKPa.minCoeff() > 5.0);
    }

    void torqueCaptureAveragesAHoldOfRawCountsAndTheReference()
    {
        ControlThread control(profile(), 4);
        Received started(control.loop(), &ControlLoop::started);
        control.start();
        QTRY_COMPARE_WITH_TIMEOUT(started.count, 1, 5000);
        ControlLoop *loop = control.loop();
        auto request = [loop](bool fixture, double nmm) {
            TorqueCaptureRequest r;
            r.applyFixture = fixture;
            r.fixtureNmm = nmm;
            QMetaObject::invokeMethod(loop, [loop, r] { loop->captureTorqueHold(r); }, Qt::QueuedConnection);
        };
        auto ended = [loop](std::uint64_t id) {
            const TorqueCapture c = loop->latestTorqueCapture();
            return c.id == id && c.state != TorqueCapture::State::Capturing;
        };

        // A fixture torque beyond the bound is refused, and says so
        request(true, kMaxFixtureTorqueNmm + 1.0);
        QTRY_VERIFY_WITH_TIMEOUT(ended(1), 3000);
        TorqueCapture c = loop->latestTorqueCapture();
        QCOMPARE(c.state, TorqueCapture::State::Failed);
        QVERIFY2(QString::fromStdString(c.failure).contains(QStringLiteral("within ±")), c.failure.c_str());

        // The fixture at 3 N·mm: settled, then 0.5 s of the handle's counts (100 Hz) and the
        // reference's readings (500 Hz), each averaged
        QElapsedTimer clock;
        clock.start();
        request(true, 3.0);
        QTRY_VERIFY_WITH_TIMEOUT(loop->latestTorqueCapture().id == 2, 3000);
        request(true, 5.0); // while it runs: refused, and the capture under way goes on
        QTRY_VERIFY_WITH_TIMEOUT(ended(2), 3000);
        QVERIFY(clock.elapsed() >= qint64((kTorqueCaptureSettleS + kTorqueCaptureHoldS) * 1000) - 20);
        c = loop->latestTorqueCapture();
        QVERIFY2(c.state == TorqueCapture::State::Done, c.failure.c_str());
        QVERIFY2(std::abs(c.referenceNmm - 3.0) < 0.02, qPrintable(QString::number(c.referenceNmm)));
        QVERIFY(c.referenceSpreadNmm < 0.05);
        QVERIFY2(c.referenceReadings >= 200 && c.referenceReadings <= 260, qPrintable(QString::number(c.referenceReadings)));
        QVERIFY2(c.countsReadings >= 40 && c.countsReadings <= 55, qPrintable(QString::number(c.countsReadings)));
        QVERIFY2(c.countsMean > 512.0 + 30.0 && c.countsMean < 512.0 + 60.0, qPrintable(QString::number(c.countsMean)));
        QVERIFY(c.countsSpread < 2.0);
        const double at3 = c.countsMean;

        // A hold without setting the fixture: it still holds 3 N·mm
        request(false, 0.0);
        QTRY_VERIFY_WITH_TIMEOUT(ended(3), 3000);
        c = loop->latestTorqueCapture();
        QCOMPARE(c.state, TorqueCapture::State::Done);
        QVERIFY(std::abs(c.countsMean - at3) < 1.0);
        QVERIFY(std::abs(c.referenceNmm - 3.0) < 0.02);

        // Out of the fixture: the handle at rest, and no reference
        QMetaObject::invokeMethod(loop, &ControlLoop::releaseTorqueFixture, Qt::QueuedConnection);
        request(false, 0.0);
        QTRY_VERIFY_WITH_TIMEOUT(ended(4), 3000);
        c = loop->latestTorqueCapture();
        QCOMPARE(c.state, TorqueCapture::State::Done);
        QVERIFY(std::isnan(c.referenceNmm));
        QVERIFY2(std::abs(c.countsMean - 512.0) < 5.0, qPrintable(QString::number(c.countsMean)));

        // Checked and planned, the handle is still free for the fixture…
        for (ProcedureState to : {ProcedureState::Ready, ProcedureState::Planned}) {
            QMetaObject::invokeMethod(loop, [loop, to] { loop->requestProcedure(to); }, Qt::QueuedConnection);
            QTRY_VERIFY_WITH_TIMEOUT(loop->latestSnapshot().procedureState == to, 3000);
        }
        request(false, 0.0);
        QTRY_VERIFY_WITH_TIMEOUT(ended(5), 3000);
        QCOMPARE(loop->latestTorqueCapture().state, TorqueCapture::State::Done);
        // …but once an anchor is loaded the procedure has it, and a capture is refused
        QMetaObject::invokeMethod(loop, [loop] { loop->requestProcedure(ProcedureState::Load); }, Qt::QueuedConnection);
        QTRY_VERIFY_WITH_TIMEOUT(loop->latestSnapshot().procedureState == ProcedureState::Load, 3000);
        request(true, 2.0);
        QTRY_VERIFY_WITH_TIMEOUT(ended(6), 3000);
        c = loop->latestTorqueCapture();
        QCOMPARE(c.state, TorqueCapture::State::Failed);
        QVERIFY2(QString::fromStdString(c.failure).contains(QStringLiteral("anchor procedure")), c.failure.c_str());
    }

    void emergencyStopFromTheGuiThreadStopsEverything()
    {
        ControlThread control(profile(), 3);
        Received started(control.loop(), &ControlLoop::started);
        std::vector<LoopMessage> messages;
        QObject messageReader;
        connect(control.loop(), &ControlLoop::messagesReady, &messageReader, [&] {
            for (const auto &m : control.loop()->takeMessages())
                messages.push_back(m);
        }, Qt::QueuedConnection);
        control.start();
        QTRY_COMPARE_WITH_TIMEOUT(started.count, 1, 5000);
        QMetaObject::invokeMethod(control.loop(), "setPath", Qt::QueuedConnection,
                                  Q_ARG(std::vector<Eigen::Vector3d>, samplePath()));
        QTest::qWait(300);
        QMetaObject::invokeMethod(control.loop(), &ControlLoop::startTrace, Qt::QueuedConnection);
        LoopSample last;
        QObject context; // dies before `last`, dropping any snapshot still queued for it
        connect(control.loop(), &ControlLoop::snapshotReady, &context,
                [&] { last = control.loop()->latestSnapshot(); }, Qt::QueuedConnection);
        QTRY_VERIFY_WITH_TIMEOUT(last.setpointKPa.minCoeff() > 5.0, 5000);

        // A direct call, not a queued one: the E-stop does not wait for the loop's queue.
        control.loop()->emergencyStop();
        control.loop()->emergencyStop();
        QTRY_COMPARE_WITH_TIMEOUT(last.mode, LoopMode::EStop, 2000);
        QTRY_COMPARE_WITH_TIMEOUT(last.pumpState, devices::PumpState::Fault, 2000);
        const Eigen::Vector3d sent = last.setpointKPa;
        QTest::qWait(500);
        QCOMPARE(last.mode, LoopMode::EStop);
        QCOMPARE(last.setpointKPa, sent);
        int estops = 0;
        for (const auto &m : messages)
            estops += m.cause == "estop" ? 1 : 0;
        QCOMPARE(estops, 1);
    }

    void emergencyStopBeforeStartIsKept()
    {
        ControlThread control(profile(), 4);
        control.loop()->emergencyStop();
        LoopSample last;
        QObject context; // dies before `last`, dropping any snapshot still queued for it
        connect(control.loop(), &ControlLoop::snapshotReady, &context,
                [&] { last = control.loop()->latestSnapshot(); }, Qt::QueuedConnection);
        control.start();
        QTRY_COMPARE_WITH_TIMEOUT(last.mode, LoopMode::EStop, 5000);
    }

    void badProfileFailsToStartWithTheReason()
    {
        devices::BenchProfile p = profile();
        p.devices["tracker"].driver = "aurora-on-mars";
        ControlThread control(p, 5);
        Received failed(control.loop(), &ControlLoop::startFailed);
        control.start();
        QTRY_COMPARE_WITH_TIMEOUT(failed.count, 1, 5000);
        QVERIFY(failed.values.at(0).toString().contains(QStringLiteral("devices.tracker.driver")));
    }
};

QTEST_MAIN(TestControlLoop)
#include "tst_controlloop.moc"
