// SPDX-License-Identifier: BSD-3-Clause
#include "ui/scene/glprobe.h"

#include <QCoreApplication>
#include <QGuiApplication>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QSurfaceFormat>

namespace coil::ui {

QString GlProbe::reason() const
{
    switch (failure) {
    case Failure::None: return {};
    case Failure::NoContext:
        return QCoreApplication::translate("coil::ui::GlProbe",
                                           "no OpenGL context can be created on the \"%1\" display platform")
            .arg(platform);
    case Failure::NotCurrent:
        return QCoreApplication::translate("coil::ui::GlProbe",
                                           "an OpenGL context was created on \"%1\" but cannot be made current")
            .arg(platform);
    }
    return {};
}

GlProbe probeOpenGl()
{
    GlProbe probe;
    probe.platform = QGuiApplication::platformName();
    QOpenGLContext context;
    context.setFormat(QSurfaceFormat::defaultFormat());
    if (!context.create()) {
        probe.failure = GlProbe::Failure::NoContext;
        return probe;
    }
    QOffscreenSurface surface;
    surface.setFormat(context.format());
    surface.create();
    if (!surface.isValid() || !context.makeCurrent(&surface)) {
        probe.failure = GlProbe::Failure::NotCurrent;
        return probe;
    }
    context.doneCurrent();
    probe.available = true;
    return probe;
}

} // namespace coil::ui
