// SPDX-License-Identifier: BSD-3-Clause
#pragma once

class QApplication;
class QSize;
class QWidget;

namespace coil::ui {

/// The console's dark clinical theme: Fusion with a dark palette and the style sheet from
/// resources/style/console.qss.
void applyConsoleTheme(QApplication &app);

/// `wanted`, no larger than the room on the screen `window` is on (its parent's, or the
/// primary one): a dialog made for 1280 px must not open past the edge of a 1024 × 768 screen.
QSize sizeOnScreen(const QWidget *window, QSize wanted);

} // namespace coil::ui
