// SPDX-License-Identifier: BSD-3-Clause
#include "theme.h"

#include <QApplication>
#include <QScreen>
#include <QWidget>
#include <QFile>
#include <QPalette>
#include <QStyleFactory>

namespace coil::ui {

void applyConsoleTheme(QApplication &app)
{
    app.setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
    QPalette p;
    p.setColor(QPalette::Window, QColor(0x1b, 0x20, 0x27));
    p.setColor(QPalette::WindowText, QColor(0xe8, 0xed, 0xf2));
    p.setColor(QPalette::Base, QColor(0x16, 0x1a, 0x20));
    p.setColor(QPalette::AlternateBase, QColor(0x1b, 0x20, 0x27));
    p.setColor(QPalette::Text, QColor(0xe8, 0xed, 0xf2));
    p.setColor(QPalette::Button, QColor(0x2b, 0x33, 0x3d));
    p.setColor(QPalette::ButtonText, QColor(0xe8, 0xed, 0xf2));
    p.setColor(QPalette::Highlight, QColor(0x2e, 0xc4, 0xd6));
    p.setColor(QPalette::HighlightedText, QColor(0x14, 0x18, 0x1d));
    p.setColor(QPalette::ToolTipBase, QColor(0x23, 0x2a, 0x32));
    p.setColor(QPalette::ToolTipText, QColor(0xe8, 0xed, 0xf2));
    p.setColor(QPalette::Link, QColor(0x7c, 0xc8, 0xff));        // links (the guide): readable on the dark base
    p.setColor(QPalette::LinkVisited, QColor(0xb8, 0x9c, 0xff));
    p.setColor(QPalette::Disabled, QPalette::Text, QColor(0x5f, 0x68, 0x73));
    p.setColor(QPalette::Disabled, QPalette::ButtonText, QColor(0x5f, 0x68, 0x73));
    app.setPalette(p);
    QFile qss(QStringLiteral(":/style/console.qss"));
    if (qss.open(QIODevice::ReadOnly))
        app.setStyleSheet(QString::fromUtf8(qss.readAll()));
}

QSize sizeOnScreen(const QWidget *window, QSize wanted)
{
    const QWidget *anchor = window->parentWidget() ? window->parentWidget()->window() : window;
    const QScreen *screen = anchor->screen() ? anchor->screen() : QGuiApplication::primaryScreen();
    if (!screen)
        return wanted;
    // The window manager's frame and title bar come on top of the size asked for.
    const QSize room = screen->availableGeometry().size() - QSize(16, 40);
    return wanted.boundedTo(room).expandedTo(window->minimumSizeHint());
}

} // namespace coil::ui
