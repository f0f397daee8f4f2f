// SPDX-License-Identifier: BSD-3-Clause
#include "mainwindow.h"

#include "sceneview.h"

#include <QAction>
#include <QApplication>
#include <QKeySequence>
#include <QLabel>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>

namespace coil::ui {

MainWindow::MainWindow(const GlProbe &probe, QWidget *parent)
    : QMainWindow(parent)
    , m_sceneView(new SceneView(probe, this))
    , m_bench(new QLabel(this))
{
    setWindowTitle(tr("CoilPilot"));
    setObjectName(QStringLiteral("mainWindow"));
    setCentralWidget(m_sceneView);

    QMenu *file = menuBar()->addMenu(tr("&File"));
    QAction *quit = file->addAction(tr("&Quit"), this, &QWidget::close);
    quit->setShortcut(QKeySequence::Quit);

    QMenu *view = menuBar()->addMenu(tr("&View"));
    QAction *reset = view->addAction(tr("&Reset view"), m_sceneView, &SceneView::frameScene);
    reset->setShortcut(QKeySequence(Qt::Key_Home));
    reset->setEnabled(m_sceneView->isAvailable());

    QMenu *help = menuBar()->addMenu(tr("&Help"));
    help->addAction(tr("&About CoilPilot"), this, [this] {
        QMessageBox::about(this, tr("About CoilPilot"),
                           tr("<b>CoilPilot %1</b><p>Bench console for a soft robotic catheter "
                              "that implants coiled anchors into the beating heart.</p>")
                               .arg(QApplication::applicationVersion()));
    });

    m_bench->setObjectName(QStringLiteral("benchLabel"));
    statusBar()->addWidget(m_bench, 1);
    if (!m_sceneView->isAvailable())
        statusBar()->addPermanentWidget(new QLabel(tr("3D view unavailable"), this));
}

void MainWindow::setBenchDescription(const QString &text)
{
    m_bench->setText(text);
}

} // namespace coil::ui
