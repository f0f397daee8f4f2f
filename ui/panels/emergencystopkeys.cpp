// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/emergencystopkeys.h"

#include <QApplication>
#include <QKeyEvent>
#include <QPushButton>
#include <QScreen>
#include <QWidget>

#include <array>

namespace coil::ui {

namespace {

constexpr int kGapPx = 12; // between a dialog and the E-STOP

/// The windows that are placed: dialogs and tool windows, not menus, tooltips or popups.
bool isPlacedWindow(const QWidget *w)
{
    if (!w->isWindow())
        return false;
    const Qt::WindowType type = w->windowType();
    return type == Qt::Dialog || type == Qt::Window || type == Qt::Tool || type == Qt::Sheet;
}

/// A window with an E-STOP of its own (the wizards) may cover the console's.
bool hasOwnStop(const QWidget *w)
{
    for (const QPushButton *b : w->findChildren<QPushButton *>(QStringLiteral("emergencyStop")))
        if (b->window() == w)
            return true;
    return false;
}

} // namespace

EmergencyStopKeys::EmergencyStopKeys(QWidget *mainWindow, std::function<QRect()> stopRect, QObject *parent)
    : QObject(parent)
    , m_mainWindow(mainWindow)
    , m_stopRect(std::move(stopRect))
{
    qApp->installEventFilter(this);
}

EmergencyStopKeys::~EmergencyStopKeys()
{
    if (qApp)
        qApp->removeEventFilter(this);
}

QRect EmergencyStopKeys::placeClear(const QRect &frame, const QRect &stop, const QRect &screen)
{
    const QRect keepOff = stop.adjusted(-kGapPx, -kGapPx, kGapPx, kGapPx);
    if (stop.isEmpty() || !frame.intersects(keepOff))
        return frame;
    // Beside it (left, right), below or above; slid along that side to stay on the screen.
    // None of these covers it; of them, the one that shows most of the window wins.
    const std::array<QRect, 4> candidates = {
        QRect(QPoint(keepOff.left() - frame.width(), frame.top()), frame.size()),
        QRect(QPoint(keepOff.right() + 1, frame.top()), frame.size()),
        QRect(QPoint(frame.left(), keepOff.bottom() + 1), frame.size()),
        QRect(QPoint(frame.left(), keepOff.top() - frame.height()), frame.size())};
    QRect best;
    qint64 bestArea = -1;
    for (std::size_t i = 0; i < candidates.size(); ++i) {
        QRect r = candidates[i];
        if (screen.isValid()) {
            if (i < 2)
                r.moveTop(std::clamp(r.top(), screen.top(), std::max(screen.top(), screen.bottom() - r.height() + 1)));
            else
                r.moveLeft(std::clamp(r.left(), screen.left(), std::max(screen.left(), screen.right() - r.width() + 1)));
        }
        if (r.intersects(keepOff))
            continue;
        const QRect shown = screen.isValid() ? r.intersected(screen) : r;
        const qint64 area = qint64(shown.width()) * shown.height();
        if (area > bestArea) {
            bestArea = area;
            best = r;
        }
    }
    return best;
}

void EmergencyStopKeys::placeClearOfTheStop(QWidget *w) const
{
    if (!isPlacedWindow(w) || hasOwnStop(w))
        return;
    const QRect screen = w->screen() ? w->screen()->availableGeometry() : QRect();
    const QRect frame = w->frameGeometry();
    const QRect placed = placeClear(frame, m_stopRect(), screen);
    if (placed != frame)
        w->move(placed.topLeft());
}

bool EmergencyStopKeys::eventFilter(QObject *watched, QEvent *event)
{
    switch (event->type()) {
    case QEvent::ShortcutOverride:
    case QEvent::KeyPress: {
        auto *key = static_cast<QKeyEvent *>(event);
        if (key->key() != Qt::Key_Escape)
            break;
        // Claimed before any window's own Esc (cancel, close a menu): the E-stop, always.
        event->accept();
        if (event->type() == QEvent::KeyPress)
            emit emergencyStop();
        return true;
    }
    case QEvent::Show:
    case QEvent::Resize:
    case QEvent::Move: {
        // On showing, and again whenever it grows or moves (a file dialog sizes itself after
        // it is shown): never over the E-STOP. The console moving moves the E-STOP too, and so
        // does its column moving within it.
        if (!watched->isWidgetType())
            break;
        auto *w = static_cast<QWidget *>(watched);
        if (w == m_mainWindow || (w == m_stopPlace && event->type() != QEvent::Show)) {
            if (event->type() != QEvent::Show)
                for (QWidget *top : QApplication::topLevelWidgets())
                    if (top != m_mainWindow && top->isVisible())
                        placeClearOfTheStop(top);
        } else if (event->type() == QEvent::Show || w->isVisible()) {
            placeClearOfTheStop(w);
        }
        break;
    }
    default: break;
    }
    return QObject::eventFilter(watched, event);
}

} // namespace coil::ui
