// SPDX-License-Identifier: BSD-3-Clause
#include "glprobe.h"

#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>

namespace coil::ui {

GlProbe probeOpenGl()
{
    GlProbe probe;
    const QString platform = QGuiApplication::platformName();
    QOpenGLContext context;
    context.setFormat(QSurfaceFormat::defaultFormat());
    if (!context.create()) {
        probe.reason = QGuiApplication::tr("no OpenGL context can be created on the \"%1\" display "
                                           "platform")
                           .arg(platform);
        return probe;
    }
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    if (!surface.isValid() || !context.makeCurrent(&surface)) {
        probe.reason = QGuiApplication::tr("an OpenGL context was created on \"%1\" but cannot be made "
                                           "current")
                           .arg(platform);
        return probe;
    }
    context.doneCurrent();
    probe.available = true;
    return probe;
}

} // namespace coil::ui
