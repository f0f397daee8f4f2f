// SPDX-License-Identifier: BSD-3-Clause
#include "app/runtime/sessionrecorder.h"

#include "devices/benchprofile.h"

#include <QCoreApplication>
#include <QDateTime>
#include <QElapsedTimer>
#include <QThread>

#include <algorithm>
#include <chrono>

namespace coil::app {

devices::SessionInfo sessionInfo(const devices::BenchProfile &profile, const QString &profileSource,
                                 const std::string &command, bool virtualClock, std::uint64_t seed,
                                 double trackerRateHz)
{
    devices::SessionInfo info;
    info.appVersion = QCoreApplication::applicationVersion().toStdString();
    info.command = command;
    info.clock = virtualClock ? QT_TRANSLATE_NOOP("ReportText", "virtual") : QT_TRANSLATE_NOOP("ReportText", "real");
    info.startUtcMs = QDateTime::currentMSecsSinceEpoch();
    info.seed = seed;
    info.trackerRateHz = trackerRateHz;
    info.profileSource = profileSource.toStdString();
    info.profileJson = profile.sourceJson.toStdString();
    info.plateTargetsMm = profile.plate.targetsMm;
    return info;
}

SessionRecorder::SessionRecorder(QString path) : m_path(std::move(path)) {}

Result<std::unique_ptr<SessionRecorder>> SessionRecorder::start(const QString &path, const devices::SessionInfo &info)
{
    std::unique_ptr<SessionRecorder> r(new SessionRecorder(path));
    SessionRecorder *self = r.get();
    r->m_thread.reset(QThread::create([self, info] { self->run(info); }));
    r->m_thread->setObjectName(QStringLiteral("coilpilot-recorder"));
    r->m_thread->start();
    std::unique_lock lock(r->m_mutex);
    r->m_written.wait(lock, [&] { return r->m_created || r->m_createError; });
    if (r->m_createError) {
        const std::string error = *r->m_createError;
        lock.unlock();
        r->m_thread->wait();
        return Error{error};
    }
    return r;
}

SessionRecorder::~SessionRecorder()
{
    {
        std::lock_guard lock(m_mutex);
        m_stop = true;
    }
    m_wake.notify_all();
    m_thread->wait();
}

void SessionRecorder::record(devices::TickRecord tick)
{
    std::lock_guard lock(m_mutex);
    m_ticks.push_back(std::move(tick));
    ++m_queuedTotal;
    ++m_stats.samplesQueued;
    m_stats.maxBacklog = std::max(m_stats.maxBacklog, m_ticks.size());
}

void SessionRecorder::event(devices::SessionEvent event)
{
    std::lock_guard lock(m_mutex);
    m_events.push_back(std::move(event));
    ++m_queuedTotal;
}

void SessionRecorder::setMeta(std::string key, std::string value)
{
    std::lock_guard lock(m_mutex);
    m_meta.emplace_back(std::move(key), std::move(value));
}

Status SessionRecorder::flush()
{
    std::unique_lock lock(m_mutex);
    const std::uint64_t target = m_queuedTotal;
    m_flushNow = true;
    m_wake.notify_all();
    m_written.wait(lock, [&] { return m_writtenTotal >= target || m_error; });
    if (m_error)
        return Error{*m_error};
    return {};
}

std::optional<std::string> SessionRecorder::takeError()
{
    std::lock_guard lock(m_mutex);
    if (!m_error || m_errorReported)
        return std::nullopt;
    m_errorReported = true;
    return m_error;
}

RecorderStats SessionRecorder::stats() const
{
    std::lock_guard lock(m_mutex);
    return m_stats;
}

void SessionRecorder::run(devices::SessionInfo info)
{
    // The writer lives and dies on this thread: a database connection stays on its thread.
    auto created = devices::SessionWriter::create(m_path, info);
    {
        std::lock_guard lock(m_mutex);
        if (!created)
            m_createError = created.error();
        else
            m_created = true;
    }
    m_written.notify_all();
    if (!created)
        return;
    std::unique_ptr<devices::SessionWriter> writer = std::move(created).value();
    // Open until the last batch is written: a file that still says so was cut short.
    if (Status s = writer->setMeta("closed", "false"); !s) {
        std::lock_guard lock(m_mutex);
        m_error = "recording stopped: " + s.error();
    }

    std::vector<devices::TickRecord> ticks;
    std::vector<devices::SessionEvent> events;
    std::vector<std::pair<std::string, std::string>> meta;
    for (;;) {
        bool stop = false;
        {
            std::unique_lock lock(m_mutex);
            m_wake.wait_for(lock, std::chrono::milliseconds(kBatchPeriodMs), [&] { return m_stop || m_flushNow; });
            m_flushNow = false;
            stop = m_stop;
            ticks.swap(m_ticks);
            events.swap(m_events);
            meta.swap(m_meta);
        }
        const std::uint64_t count = ticks.size() + events.size();
        Status status;
        QElapsedTimer timer;
        timer.start();
        if (!m_error) {
            for (const auto &[key, value] : meta)
                if (status)
                    status = writer->setMeta(key, value);
            if (status)
                status = writer->append(ticks, events);
        }
        const double ms = double(timer.nsecsElapsed()) * 1e-6;
        {
            std::lock_guard lock(m_mutex);
            if (!status && !m_error)
                m_error = "recording stopped: " + status.error();
            if (status && count > 0) {
                m_stats.samplesWritten += ticks.size();
                m_stats.eventsWritten += events.size();
                ++m_stats.batches;
                m_stats.maxBatchMs = std::max(m_stats.maxBatchMs, ms);
            }
            m_writtenTotal += count;
        }
        m_written.notify_all();
        ticks.clear();
        events.clear();
        meta.clear();
        if (stop)
            break;
    }
    if (!m_error)
        if (Status s = writer->setMeta("closed", "true"); !s) {
            std::lock_guard lock(m_mutex);
            m_error = "recording stopped: " + s.error();
        }
}

} // namespace coil::app
