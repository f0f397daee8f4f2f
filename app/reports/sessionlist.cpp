// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/sessionlist.h"

#include "app/reports/sessionruns.h"

#include "core/format.h"
#include "devices/session/sessionfile.h"

#include <QDir>
#include <QFileInfo>

#include <cmath>

namespace coil::app {

std::vector<ui::SessionListEntry> listSessions(const QString &folder, const QString &recording)
{
    std::vector<ui::SessionListEntry> out;
    const QDir dir(folder);
    const QString own = recording.isEmpty() ? QString() : QFileInfo(recording).absoluteFilePath();
    for (const QFileInfo &file : dir.entryInfoList({QStringLiteral("*.coilsession")}, QDir::Files, QDir::Name)) {
        ui::SessionListEntry e;
        e.path = file.absoluteFilePath();
        e.recording = e.path == own;
        for (const char *suffix : {"", "-wal", "-shm"})
            e.bytes += QFileInfo(e.path + QLatin1String(suffix)).size();
        auto session = devices::SessionReader::open(e.path);
        if (!session) {
            e.problem = QString::fromStdString(session.error());
            e.started = file.lastModified();
            out.push_back(std::move(e));
            continue;
        }
        const devices::SessionInfo &info = session.value()->info();
        if (info.startUtcMs > 0)
            e.started = QDateTime::fromMSecsSinceEpoch(info.startUtcMs).toLocalTime();
        e.lengthS = seconds(session.value()->lastTime() - session.value()->firstTime());
        e.runs = int(runsBegun(*session.value()));
        out.push_back(std::move(e));
    }
    return out;
}

std::optional<std::string> diskSpaceWarning(const QString &folder, double freeBytes, double bytesPerS)
{
    if (!(bytesPerS > 0.0) || !std::isfinite(freeBytes))
        return std::nullopt;
    const double minutes = freeBytes / bytesPerS / 60.0;
    if (minutes >= kDiskWarningMinutes)
        return std::nullopt;
    return format("the disk holding the sessions ({}) has {} MB free: the recording fills it in about {} min; "
                  "File → Sessions… deletes old sessions (when it is full, recording stops and the loop goes on "
                  "unrecorded)",
                  folder.toStdString(), std::lround(freeBytes / 1e6), std::max(0L, std::lround(std::floor(minutes))));
}

} // namespace coil::app
