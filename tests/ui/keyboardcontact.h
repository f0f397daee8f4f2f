// SPDX-License-Identifier: BSD-3-Clause
#pragma once

// The operator closing the last millimetres by keyboard, as a person at the console does:
// arrows across the tool toward the anchor's target, Page Up held along the tool until the
// plate holds the tip, over the target, for a whole beat. A key held down repeats as a
// keyboard does. Shared by the procedure-panel
// test and the screenshot maker, which both drive the real console through its keys.

#include "core/loopstate.h"
#include "ui/panels/mainwindow.h"

#include <QApplication>
#include <QElapsedTimer>
#include <QKeyEvent>
#include <QTest>

namespace coil::uitest {

/// Presses and releases keys on `window` until the tip has held contact over the target for
/// 30 steps of 40 ms, or `timeoutMs` has passed. `last` is the newest snapshot, kept up to
/// date by the caller's connection while this waits. Every key pressed is released again.
inline void closeContactByKeyboard(ui::MainWindow &window, const LoopSample &last, int timeoutMs = 30000)
{
    QElapsedTimer held;
    held.start();
    int inContactFor = 0;
    int pressed = 0;
    while (held.elapsed() < timeoutMs && inContactFor < 30) {
        const Eigen::Vector3d normal = last.plateToBase.linear().col(2);
        Eigen::Vector3d toTarget = last.targetsMm[std::size_t(last.anchorTarget)] - last.tipMm;
        toTarget -= toTarget.dot(normal) * normal;
        int key = 0;
        if (toTarget.norm() > 0.5) {
            double best = 0.0;
            for (int k : {Qt::Key_Left, Qt::Key_Right, Qt::Key_Up, Qt::Key_Down}) {
                const double along = window.jogForKey(k).normalized().dot(toTarget.normalized());
                if (along > best) {
                    best = along;
                    key = k;
                }
            }
        } else if (!last.inContact || last.plateGapMm > 0.0) {
            key = Qt::Key_PageUp;
        }
        if (key != pressed && pressed != 0)
            QTest::keyRelease(&window, Qt::Key(pressed));
        if (key != 0 && key == pressed) {
            // Still held: the keyboard's auto-repeat, which adds nothing to the held jog.
            QKeyEvent repeat(QEvent::KeyPress, key, Qt::NoModifier, QString(), true);
            QApplication::sendEvent(&window, &repeat);
        } else if (key != 0) {
            QTest::keyPress(&window, Qt::Key(key));
        }
        pressed = key;
        QTest::qWait(40);
        inContactFor = last.inContact && last.plateGapMm < 0.0 && toTarget.norm() < 1.5 ? inContactFor + 1 : 0;
    }
    if (pressed != 0)
        QTest::keyRelease(&window, Qt::Key(pressed));
}

} // namespace coil::uitest
