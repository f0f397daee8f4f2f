// SPDX-License-Identifier: BSD-3-Clause
#pragma once

class QApplication;

namespace coil::ui {

/// The console's dark clinical theme: Fusion with a dark palette and the style sheet from
/// resources/style/console.qss.
void applyConsoleTheme(QApplication &app);

} // namespace coil::ui
