// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QObject>
#include <QPointer>
#include <QRect>

#include <functional>

class QWidget;

namespace coil::ui {

/// The live console's E-stop keys and the E-STOP's place, application-wide. Installed on
/// the application: Esc in any of its windows (the main window, every dialog and message
/// box, file dialogs, the wizards, the replay window) is the E-stop, taken before the
/// window's own Esc (cancel, close) sees it; and every window that opens over the E-STOP
/// button and has no E-STOP of its own is moved clear of it.
class EmergencyStopKeys : public QObject {
    Q_OBJECT
public:
    /// `stopRect` gives the E-STOP button's place on the screen (empty: not shown);
    /// `mainWindow` is left where it is.
    EmergencyStopKeys(QWidget *mainWindow, std::function<QRect()> stopRect, QObject *parent = nullptr);
    ~EmergencyStopKeys() override;

    /// Where `window` (of size `size`, now at `frame`) goes to leave `stop` uncovered within
    /// `screen`: of left, right, below and above it (each slid onto `screen`), the one that
    /// shows most of the window; `frame` itself if it covers nothing.
    static QRect placeClear(const QRect &frame, const QRect &stop, const QRect &screen);
    /// `place` holds the E-STOP inside the main window: when it moves or resizes (a panel
    /// closed, the layout reset), the E-STOP has moved, and the other windows are moved clear.
    void watchStopPlace(QWidget *place) { m_stopPlace = place; }

signals:
    void emergencyStop();

protected:
    bool eventFilter(QObject *watched, QEvent *event) override;

private:
    void placeClearOfTheStop(QWidget *window) const;

    QPointer<QWidget> m_mainWindow;
    QPointer<QWidget> m_stopPlace;
    std::function<QRect()> m_stopRect;
};

} // namespace coil::ui
