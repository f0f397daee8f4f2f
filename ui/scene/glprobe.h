// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QString>

namespace coil::ui {

/// Whether this display can give the 3D view an OpenGL context, and if not, why.
struct GlProbe {
    enum class Failure { None, NoContext, NotCurrent };
    bool available = false;
    Failure failure = Failure::None;
    QString platform; ///< the display platform asked ("xcb", "offscreen", …)
    /// Why not, for a person, in the language in use when asked.
    QString reason() const;
};

/// Tries to create and make current an OpenGL context on an offscreen surface. Qt3D
/// crashes or spins without one (the offscreen platform, a remote display without GLX),
/// so the console asks first. Needs a QGuiApplication.
GlProbe probeOpenGl();

} // namespace coil::ui
