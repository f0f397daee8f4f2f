// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/sessionruns.h"

#include "devices/session/sessionfile.h"

#include <QCoreApplication>
#include <QFileInfo>
#include <QString>

#include <optional>

namespace coil::app {

// The fixed words of a run (its kind, how it ended) are marked for the report's catalogue
// (QT_TRANSLATE_NOOP: the text itself here, translated where the report shows it, see
// reporttext.h); session JSON keeps them in English.

namespace {

using Kind = SessionRun::Kind;

/// Divides a console session as sessionRuns() says, fed its events and samples in time order.
class RunSplitter {
public:
    void event(const devices::SessionEvent &e, std::size_t index)
    {
        if (e.kind == "command" && (e.cause == "start-trace" || e.cause == "go-to-target")) {
            // The procedure's own navigation; or refused: the loop starts neither in Auto,
            // E-stop or SafeHold, nor while a calibration runs.
            const bool calibrating = m_loop && m_runs[*m_loop].kind == Kind::Calibration;
            if (m_implant || calibrating || m_mode == LoopMode::Auto || m_mode == LoopMode::EStop
                || m_mode == LoopMode::SafeHold)
                return;
            close(e.time, QT_TRANSLATE_NOOP("ReportText", "another run began"));
            const bool trace = e.cause == "start-trace";
            open({trace ? Kind::Trace : Kind::GoToTarget, trace ? std::string(QT_TRANSLATE_NOOP("ReportText", "trace")) : e.text, e.time, e.time, {},
                  true, index});
            m_entered = false;
        } else if (e.kind == "command" && m_loop && (e.cause == "reset" || e.cause == "vent")) {
            m_lastCommand = e.cause;
        } else if (e.kind == "message" && e.cause == "trace-done") {
            m_traceDone = true;
        } else if (e.kind == "run" && e.cause == "start") {
            close(e.time, QT_TRANSLATE_NOOP("ReportText", "another run began"));
            open({Kind::Calibration, e.text, e.time, e.time, {}, true, index});
            m_entered = true;
        } else if (e.kind == "run" && e.cause == "end") {
            if (m_loop && m_runs[*m_loop].kind == Kind::Calibration)
                close(e.time, e.text);
        } else if (e.kind == "command" && e.cause == "torque-capture") {
            m_capture = m_runs.size();
            m_runs.push_back({Kind::TorqueCapture, "torque hold: " + e.text, e.time, e.time, {}, true, index});
        } else if (e.kind == "run" && e.cause == "torque-capture") {
            if (m_capture) {
                m_runs[*m_capture].end = e.time;
                m_runs[*m_capture].ending = e.text;
                m_capture.reset();
            }
        } else if (e.kind == "quit") {
            close(e.time, e.text); // "quit on signal 15 …", "quit with the bench live, in AUTO: …"
        } else if (e.kind == "measurement") {
            m_runs.push_back({Kind::Measurement, QFileInfo(QString::fromStdString(e.text)).fileName().toStdString(),
                              e.time, e.time, QT_TRANSLATE_NOOP("ReportText", "measured"), true, index});
        }
    }

    void sample(const LoopSample &s)
    {
        m_mode = s.mode;
        if (anchorInWork(s.procedureState)) {
            if (!m_implant) {
                close(s.time, QT_TRANSLATE_NOOP("ReportText", "the anchor procedure began"));
                open({Kind::Implant, QT_TRANSLATE_NOOP("ReportText", "anchor procedure"), s.time, s.time, {}, true, 0});
                m_implant = true;
                m_entered = true;
            }
        } else if (m_implant) {
            close(s.time, s.procedureState == ProcedureState::Done ? QT_TRANSLATE_NOOP("ReportText", "every anchor implanted")
                          : s.procedureState == ProcedureState::SafeHold ? QT_TRANSLATE_NOOP("ReportText", "SAFE HOLD (the procedure aborted)")
                                                                          : QT_TRANSLATE_NOOP("ReportText", "the procedure left its anchors"));
        }
        if (!m_loop || (m_runs[*m_loop].kind != Kind::Trace && m_runs[*m_loop].kind != Kind::GoToTarget))
            return;
        if (s.mode == LoopMode::Auto || s.mode == LoopMode::Hold) {
            m_entered = true;
            return;
        }
        // Idle before it entered Auto: a run waiting for the plate. E-stop, SafeHold or
        // Manual end it whether it entered or not (one never entered is dropped).
        if (s.mode == LoopMode::EStop)
            close(s.time, QT_TRANSLATE_NOOP("ReportText", "E-stop"));
        else if (s.mode == LoopMode::SafeHold)
            close(s.time, QT_TRANSLATE_NOOP("ReportText", "SAFE HOLD"));
        else if (s.mode == LoopMode::Manual)
            close(s.time, QT_TRANSLATE_NOOP("ReportText", "manual control"));
        else if (m_entered)
            close(s.time, m_traceDone ? QT_TRANSLATE_NOOP("ReportText", "the path done") : m_lastCommand == "reset" ? QT_TRANSLATE_NOOP("ReportText", "reset") : QT_TRANSLATE_NOOP("ReportText", "stopped"));
    }

    std::vector<SessionRun> finish(Timestamp last)
    {
        if (m_capture) {
            m_runs[*m_capture].end = std::max(m_runs[*m_capture].start, last);
            m_runs[*m_capture].ending = QT_TRANSLATE_NOOP("ReportText", "the session ended");
            m_runs[*m_capture].finished = false;
            m_capture.reset();
        }
        if (m_loop) {
            const std::size_t k = *m_loop;
            close(last, "the session ended");
            if (k < m_runs.size() && m_runs[k].ending == "the session ended")
                m_runs[k].finished = false;
        }
        return std::move(m_runs);
    }

private:
    void open(SessionRun run)
    {
        m_loop = m_runs.size();
        m_runs.push_back(std::move(run));
        m_traceDone = false;
        m_lastCommand.clear();
    }

    void close(Timestamp at, std::string ending)
    {
        if (!m_loop)
            return;
        const std::size_t k = *m_loop;
        m_loop.reset();
        m_implant = false;
        if (!m_entered) {
            m_runs.erase(m_runs.begin() + std::ptrdiff_t(k));
            if (m_capture && *m_capture > k)
                --*m_capture;
            return;
        }
        m_runs[k].end = std::max(m_runs[k].start, at);
        m_runs[k].ending = std::move(ending);
    }

    std::vector<SessionRun> m_runs;
    std::optional<std::size_t> m_loop;    ///< the trace, go-to-target, implant or calibration open
    std::optional<std::size_t> m_capture; ///< the torque capture open
    LoopMode m_mode = LoopMode::Idle; ///< the newest sample's
    bool m_implant = false;
    bool m_entered = false; ///< the open run's loop has been in Auto or Hold
    bool m_traceDone = false;
    std::string m_lastCommand;
};

} // namespace

const char *toString(SessionRun::Kind kind)
{
    switch (kind) {
    case Kind::Trace: return QT_TRANSLATE_NOOP("ReportText", "trace");
    case Kind::GoToTarget: return QT_TRANSLATE_NOOP("ReportText", "go-to-target");
    case Kind::Implant: return QT_TRANSLATE_NOOP("ReportText", "implant");
    case Kind::Calibration: return QT_TRANSLATE_NOOP("ReportText", "calibration");
    case Kind::TorqueCapture: return QT_TRANSLATE_NOOP("ReportText", "torque-capture");
    case Kind::Measurement: return QT_TRANSLATE_NOOP("ReportText", "measurement");
    }
    return "?";
}

bool isHeadlessSession(const std::string &command)
{
    return command == "trace" || command == "implant" || command.rfind("calibrate", 0) == 0;
}

std::size_t runsBegun(const devices::SessionReader &session)
{
    if (isHeadlessSession(session.info().command))
        return 1;
    std::size_t runs = 0;
    bool implant = false;
    for (const devices::SessionEvent &e : session.events()) {
        if (e.kind == "transition") {
            const auto state = devices::procedureStateFromString(e.cause);
            if (state && anchorInWork(*state) && !implant)
                ++runs;
            if (state)
                implant = anchorInWork(*state);
        } else if (e.kind == "command" && (e.cause == "start-trace" || e.cause == "go-to-target")) {
            runs += implant ? 0 : 1;
        } else if ((e.kind == "run" && e.cause == "start") || (e.kind == "command" && e.cause == "torque-capture")
                   || e.kind == "measurement") {
            ++runs;
        }
    }
    return runs;
}

Result<std::vector<SessionRun>> sessionRuns(devices::SessionReader &session)
{
    const std::vector<devices::SessionEvent> &events = session.events();
    const std::string &command = session.info().command;
    if (isHeadlessSession(command)) {
        SessionRun run;
        run.kind = command == "trace" ? Kind::Trace : command == "implant" ? Kind::Implant : Kind::Calibration;
        run.label = command;
        run.start = session.firstTime();
        run.end = session.lastTime();
        run.ending = "the session ended";
        run.finished = false;
        for (std::size_t k = 0; k < events.size(); ++k) {
            if (events[k].kind == "run" && events[k].cause == "start") {
                run.label = events[k].text;
                run.event = k;
            } else if (events[k].kind == "run" && events[k].cause == "end") {
                run.end = events[k].time;
                run.ending = events[k].text;
                run.finished = true;
            }
        }
        return std::vector<SessionRun>{run};
    }
    RunSplitter splitter;
    std::size_t next = 0;
    // Only where the mode or the procedure's state changes: the runs begin and end there.
    Status walked = session.forEachChange({"mode", "procedure"}, [&](const LoopSample &s, const auto &) {
        for (; next < events.size() && events[next].time <= s.time; ++next)
            splitter.event(events[next], next);
        splitter.sample(s);
        return true;
    });
    if (!walked)
        return Error{walked.error()};
    for (; next < events.size(); ++next)
        splitter.event(events[next], next);
    std::vector<SessionRun> runs = splitter.finish(session.lastTime());
    std::stable_sort(runs.begin(), runs.end(), [](const SessionRun &a, const SessionRun &b) { return a.start < b.start; });
    return runs;
}

} // namespace coil::app
