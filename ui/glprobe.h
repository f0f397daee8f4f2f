// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QString>

namespace coil::ui {

/// Whether this display can give the 3D view an OpenGL context, and if not, why.
struct GlProbe {
    bool available = false;
    QString reason; ///< for a person, when not available
};

/// Tries to create and make current an OpenGL context on an offscreen surface. Qt3D
/// crashes or spins without one (the offscreen platform, a remote display without GLX),
/// so the console asks first. Needs a QGuiApplication.
GlProbe probeOpenGl();

} // namespace coil::ui
