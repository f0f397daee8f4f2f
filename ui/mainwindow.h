// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "glprobe.h"

#include <QMainWindow>

class QLabel;

namespace coil::ui {

class SceneView;

/// The console's main window: the 3D view in the centre and the status bar. It renders
/// what it is given and emits intents; it knows no device and no thread.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(const GlProbe &probe, QWidget *parent = nullptr);

    SceneView *sceneView() const { return m_sceneView; }

    /// The bench the console is attached to and what it shows, for the status bar.
    void setBenchDescription(const QString &text);

private:
    SceneView *m_sceneView;
    QLabel *m_bench;
};

} // namespace coil::ui
