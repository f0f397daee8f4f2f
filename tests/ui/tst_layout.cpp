// SPDX-License-Identifier: BSD-3-Clause
// The console at the screens people have (1024 × 768 up to 1920 × 1080) in every language,
// with the console's own theme: nothing the operator reads is clipped, elided or off the
// window, whatever the step, the mode or the message; the E-STOP stays whole and in one
// place; the panels can be hidden, shown, reset, and are remembered per screen size.
#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/language.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/messagelog.h"
#include "ui/scene/glprobe.h"
#include "ui/scene/sceneview.h"
#include "ui/theme.h"

#include <QAbstractButton>
#include <QAbstractSpinBox>
#include <QAction>
#include <QApplication>
#include <QDockWidget>
#include <QGraphicsSimpleTextItem>
#include <QGraphicsTextItem>
#include <QGraphicsView>
#include <QHeaderView>
#include <QLabel>
#include <QMenu>
#include <QProgressBar>
#include <QPushButton>
#include <QSettings>
#include <QStyleOptionDockWidget>
#include <QTabBar>
#include <QTableView>
#include <QTemporaryDir>
#include <QToolBar>
#include <QToolButton>
#include <QtTest>

using namespace coil;

namespace {

/// A tab's whole size, as the bar would like it (the protected hint, reached the legal way).
struct TabHint : QTabBar {
    static QSize of(const QTabBar *bar, int i) { return (bar->*(&TabHint::tabSizeHint))(i); }
};

QString where(const QWidget *w)
{
    QString path;
    for (const QObject *o = w; o; o = o->parent()) {
        if (!o->objectName().isEmpty()) {
            path = o->objectName() + (path.isEmpty() ? QString() : QStringLiteral("/") + path);
            if (qobject_cast<const QDockWidget *>(o) || qobject_cast<const QMainWindow *>(o))
                break;
        }
    }
    return QStringLiteral("%1 (%2)").arg(path, QLatin1String(w->metaObject()->className()));
}

/// Every place in `window` where a text the operator reads does not fit its widget, or a
/// widget lies off the window.
QStringList cutShort(QMainWindow &window)
{
    QStringList out;
    const QRect inside = window.rect();
    auto fail = [&out](const QWidget *w, const QString &what) { out << where(w) + QStringLiteral(": ") + what; };
    // A panel behind another's tab is laid out off the window: what it holds is seen only when
    // its tab is chosen (and checked then: the tab's text is checked here).
    auto behindATab = [&window](const QWidget *w) {
        for (const QWidget *p = w; p && p != &window; p = p->parentWidget()) {
            auto *dock = qobject_cast<const QDockWidget *>(p);
            if (dock && !window.tabifiedDockWidgets(const_cast<QDockWidget *>(dock)).isEmpty()
                && dock->visibleRegion().isEmpty())
                return true;
        }
        return false;
    };
    for (QWidget *w : window.findChildren<QWidget *>()) {
        if (!w->isVisible() || w->window() != &window || w->width() <= 0 || behindATab(w))
            continue;
        const QRect on(w->mapTo(&window, QPoint(0, 0)), w->size());
        const bool scrolled = w->parentWidget() && w->parentWidget()->objectName() == QLatin1String("qt_scrollarea_viewport");
        if (!scrolled && !inside.contains(on))
            fail(w, QStringLiteral("off the window at (%1, %2) %3 × %4")
                        .arg(on.x()).arg(on.y()).arg(on.width()).arg(on.height()));
        if (auto *label = qobject_cast<QLabel *>(w); label && !label->text().isEmpty()) {
            if (label->wordWrap()) {
                if (label->heightForWidth(label->width()) > label->height())
                    fail(w, QStringLiteral("\"%1\" needs %2 px of height, has %3")
                                .arg(label->text()).arg(label->heightForWidth(label->width())).arg(label->height()));
            } else if (label->sizeHint().width() > label->width()) {
                fail(w, QStringLiteral("\"%1\" needs %2 px, has %3").arg(label->text()).arg(label->sizeHint().width())
                            .arg(label->width()));
            }
        }
        if (auto *button = qobject_cast<QAbstractButton *>(w); button && !button->text().isEmpty()) {
            auto *tool = qobject_cast<QToolButton *>(w);
            if (!(tool && tool->toolButtonStyle() == Qt::ToolButtonIconOnly)
                && (button->width() < button->sizeHint().width() || button->height() < button->sizeHint().height()))
                fail(w, QStringLiteral("\"%1\" needs %2 × %3 px, has %4 × %5")
                            .arg(button->text()).arg(button->sizeHint().width()).arg(button->sizeHint().height())
                            .arg(button->width()).arg(button->height()));
        }
        if (auto *bar = qobject_cast<QTabBar *>(w)) {
            for (int i = 0; i < bar->count(); ++i) {
                if (bar->tabRect(i).width() < TabHint::of(bar, i).width() || !inside.contains(
                        QRect(bar->mapTo(&window, bar->tabRect(i).topLeft()), bar->tabRect(i).size())))
                    fail(w, QStringLiteral("tab \"%1\" needs %2 px, has %3")
                                .arg(bar->tabText(i)).arg(TabHint::of(bar, i).width()).arg(bar->tabRect(i).width()));
            }
        }
        if (auto *dock = qobject_cast<QDockWidget *>(w); dock && dock->widget() && !dock->isFloating()) {
            QStyleOptionDockWidget option;
            option.initFrom(dock);
            option.rect = QRect(0, 0, dock->width(), dock->widget()->geometry().top());
            option.title = dock->windowTitle();
            option.closable = dock->features().testFlag(QDockWidget::DockWidgetClosable);
            option.floatable = dock->features().testFlag(QDockWidget::DockWidgetFloatable);
            option.movable = dock->features().testFlag(QDockWidget::DockWidgetMovable);
            const QRect text = dock->style()->subElementRect(QStyle::SE_DockWidgetTitleBarText, &option, dock);
            if (dock->fontMetrics().horizontalAdvance(dock->windowTitle()) > text.width())
                fail(w, QStringLiteral("title \"%1\" needs %2 px, has %3")
                            .arg(dock->windowTitle()).arg(dock->fontMetrics().horizontalAdvance(dock->windowTitle()))
                            .arg(text.width()));
        }
        if (auto *header = qobject_cast<QHeaderView *>(w); header && header->orientation() == Qt::Horizontal) {
            for (int i = 0; i < header->count(); ++i) {
                if (!header->isSectionHidden(i) && header->sectionSize(i) < header->sectionSizeHint(i))
                    fail(w, QStringLiteral("column \"%1\" needs %2 px, has %3")
                                .arg(header->model()->headerData(i, Qt::Horizontal).toString())
                                .arg(header->sectionSizeHint(i)).arg(header->sectionSize(i)));
            }
        }
        if (auto *progress = qobject_cast<QProgressBar *>(w); progress && progress->isTextVisible()) {
            if (progress->fontMetrics().horizontalAdvance(progress->text()) + 8 > progress->width())
                fail(w, QStringLiteral("\"%1\" does not fit %2 px").arg(progress->text()).arg(progress->width()));
        }
        if (auto *spin = qobject_cast<QAbstractSpinBox *>(w); spin && spin->width() < spin->sizeHint().width())
            fail(w, QStringLiteral("\"%1\" needs %2 px, has %3").arg(spin->text()).arg(spin->sizeHint().width())
                        .arg(spin->width()));
        if (auto *tools = qobject_cast<QToolBar *>(w)) {
            auto *more = tools->findChild<QToolButton *>(QStringLiteral("qt_toolbar_ext_button"));
            if (more && more->isVisible())
                fail(w, QStringLiteral("buttons in the toolbar's overflow"));
        }
        if (auto *view = qobject_cast<QGraphicsView *>(w)) {
            // The strip charts' legends and titles, as Qt Charts draws them.
            view->viewport()->repaint();
            for (QGraphicsItem *item : view->scene()->items()) {
                QString text;
                if (auto *t = dynamic_cast<QGraphicsSimpleTextItem *>(item))
                    text = t->text();
                else if (auto *t = dynamic_cast<QGraphicsTextItem *>(item))
                    text = t->toPlainText();
                if (item->isVisible() && (text.contains(QChar(0x2026)) || text.contains(QStringLiteral("..."))))
                    fail(w, QStringLiteral("chart text \"%1\" is cut short").arg(text));
            }
        }
    }
    // The devices' rows whole: every cell's text within its column, every row in view.
    if (auto *devices = window.findChild<QTableView *>(QStringLiteral("devicesTable"));
        devices && devices->isVisible() && !behindATab(devices)) {
        for (int c = 0; c < devices->model()->columnCount(); ++c) {
            for (int r = 0; r < devices->model()->rowCount(); ++r) {
                const QModelIndex index = devices->model()->index(r, c);
                const int needed = static_cast<QAbstractItemView *>(devices)->sizeHintForIndex(index).width();
                if (needed > devices->columnWidth(c))
                    fail(devices, QStringLiteral("cell \"%1\" needs %2 px, has %3")
                                      .arg(index.data().toString()).arg(needed).arg(devices->columnWidth(c)));
            }
        }
        const int right = devices->columnViewportPosition(devices->model()->columnCount() - 1)
                          + devices->columnWidth(devices->model()->columnCount() - 1);
        if (right > devices->viewport()->width())
            fail(devices, QStringLiteral("the columns run %1 px past the panel").arg(right - devices->viewport()->width()));
        const int rows = devices->model()->rowCount();
        if (rows > 0 && devices->rowViewportPosition(rows - 1) + devices->rowHeight(rows - 1) > devices->viewport()->height())
            fail(devices, QStringLiteral("the last of %1 devices is out of view").arg(rows));
    }
    // The log's times and levels whole (its messages are cut at the panel's edge by design:
    // the detail under it, and the tooltip, show them whole).
    if (auto *log = window.findChild<QTableView *>(QStringLiteral("messageLog")); log && log->isVisible() && !behindATab(log)) {
        for (int c : {int(ui::MessageLogModel::TimeColumn), int(ui::MessageLogModel::SeverityColumn)}) {
            for (int r = 0; r < log->model()->rowCount(); ++r) {
                const QModelIndex index = log->model()->index(r, c);
                const int needed = static_cast<QAbstractItemView *>(log)->sizeHintForIndex(index).width();
                if (needed > log->columnWidth(c))
                    fail(log, QStringLiteral("\"%1\" needs %2 px, has %3").arg(index.data().toString()).arg(needed)
                                  .arg(log->columnWidth(c)));
            }
        }
    }
    return out;
}

/// A snapshot of the loop in each step and mode the panels show, with the longest texts
/// each gives: negative coordinates, the last goal, the manual jog line, the anchor steps.
std::vector<LoopSample> samples()
{
    std::vector<LoopSample> out;
    LoopSample s;
    s.time = std::chrono::seconds(754);
    s.goalCount = 500;
    s.tipValid = true;
    s.tipMm = {-18.27, -12.5, 31.04};
    s.errorMm = 0.0834;
    s.plateValid = true;
    s.plateToBase = Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.0, 40.0));
    s.plateGapMm = 12.345;
    s.trackerRateHz = 39.6;
    s.anchorsPlanned = 3;
    s.projectedTargetsMm = {{5, 0, 38}, {-3, 4, 38}, {-3, -4, 38}};
    s.targetsMm = s.projectedTargetsMm;
    for (LoopMode mode : {LoopMode::Idle, LoopMode::Auto, LoopMode::Hold, LoopMode::Manual, LoopMode::SafeHold,
                          LoopMode::EStop}) {
        s.mode = mode;
        s.goalIndex = mode == LoopMode::Auto ? 499 : 95;
        s.haveGoal = mode == LoopMode::Auto;
        s.resumable = mode == LoopMode::Hold ? ResumeKind::Trace : ResumeKind::None;
        out.push_back(s);
        if (mode == LoopMode::Manual) {
            s.expertChambers = true;
            out.push_back(s);
            s.expertChambers = false;
        }
    }
    s.mode = LoopMode::Idle;
    for (ProcedureState state : {ProcedureState::Ready, ProcedureState::Planned, ProcedureState::Load,
                                 ProcedureState::Navigate, ProcedureState::Contact, ProcedureState::Implant,
                                 ProcedureState::Verify, ProcedureState::Done, ProcedureState::SafeHold}) {
        s.procedureState = state;
        s.anchor = state == ProcedureState::Ready || state == ProcedureState::Planned ? -1 : 1;
        s.anchorTarget = 1;
        s.torqueNmm = 1.2345;
        s.contactHeld = state == ProcedureState::Contact;
        s.beatPeakForceN = 0.4321;
        if (state == ProcedureState::Done)
            s.anchorsMm = {{5, 0, 40}, {-3, 4, 40}, {-3, -4, 40}};
        out.push_back(s);
    }
    // Manual contact with "anchor implanted" still up: two banners under the E-STOP at once.
    s.mode = LoopMode::Manual;
    s.procedureState = ProcedureState::Contact;
    out.push_back(s);
    return out;
}

std::vector<DeviceStatus> devices()
{
    return {{"pressure", "sim pump controller", "streaming", "controller RUN"},
            {"tracker", "sim EM tracker", "streaming", "40 Hz, 2 tools"},
            {"torque", "sim torque handle", "streaming", "1000 Hz"},
            {"stage", "sim plate stage", "fault", "no reply for 1.2 s"}};
}

struct Console {
    ui::MainWindow window{ui::probeOpenGl()};
    std::unique_ptr<app::ConsoleController> controller;

    /// The console's window and controller, the loop not started: the test gives the window
    /// its snapshots, so that each step and mode is shown exactly.
    Console()
    {
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
        controller = app::ConsoleController::create(profile.value(), 1, window).value();
        controller->setPath(app::loadSampleAnnulus().value());
        window.setDevices(devices());
        window.appendMessage({std::chrono::seconds(3), Severity::Warning, "test",
                              "a long message, longer than any panel is wide: the tip has been 1.23 mm off the model "
                              "for 2.50 s, and the loop holds until the operator has looked at the bench"});
    }
    void show(QSize size)
    {
        window.resize(size);
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        settle();
    }
    void settle()
    {
        for (int i = 0; i < 3; ++i) {
            QApplication::processEvents();
            QTest::qWait(20);
        }
    }
    void show(const LoopSample &s)
    {
        window.showSample(s, controller->robotFor(s));
        settle();
    }
    QRect estop() const
    {
        auto *b = window.findChild<QPushButton *>(QStringLiteral("emergencyStop"));
        return QRect(b->mapTo(&window, QPoint(0, 0)), b->size());
    }
};

} // namespace

class TestLayout : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        app::registerLoopMetaTypes();
        ui::applyConsoleTheme(*qApp);
    }
    void cleanupTestCase() { ui::applyLanguage(QStringLiteral("en")); }

    void everyTextFitsEveryScreenInEveryLanguage_data()
    {
        QTest::addColumn<QString>("language");
        QTest::addColumn<QSize>("size");
        for (const char *language : {"en", "de", "es"}) {
            for (const QSize size : {QSize(1024, 768), QSize(1280, 800), QSize(1920, 1080)})
                QTest::addRow("%s %dx%d", language, size.width(), size.height()) << QString::fromLatin1(language) << size;
        }
    }

    void everyTextFitsEveryScreenInEveryLanguage()
    {
        QFETCH(QString, language);
        QFETCH(QSize, size);
        QVERIFY(ui::applyLanguage(language));
        Console c;
        c.show(size);
        // The window is the screen's size: no panel's least size makes it larger.
        QCOMPARE(c.window.size(), size);
        QVERIFY2(c.window.minimumSizeHint().width() <= size.width() && c.window.minimumSizeHint().height() <= size.height(),
                 qPrintable(QStringLiteral("needs %1 × %2").arg(c.window.minimumSizeHint().width())
                                .arg(c.window.minimumSizeHint().height())));
        const QRect estop = c.estop();
        QVERIFY(estop.width() >= 150 && estop.height() >= 150);
        QStringList problems = cutShort(c.window);
        for (const LoopSample &s : samples()) {
            c.show(s);
            QVERIFY2(c.estop() == estop, // the E-STOP never moves, whatever the step or the mode
                     qPrintable(QStringLiteral("%1 in procedure %2: the E-STOP moved to (%3, %4)")
                                    .arg(ui::MainWindow::modeName(s.mode)).arg(int(s.procedureState))
                                    .arg(c.estop().x()).arg(c.estop().y())));
            if (c.window.size() != size) // a panel's least size grew the window past the screen
                problems << QStringLiteral("%1 in procedure %2: the window grew to %3 × %4")
                                .arg(ui::MainWindow::modeName(s.mode)).arg(int(s.procedureState))
                                .arg(c.window.width()).arg(c.window.height());
            for (const QString &p : cutShort(c.window)) {
                const QString at = QStringLiteral("%1 in procedure %2: %3")
                                       .arg(ui::MainWindow::modeName(s.mode)).arg(int(s.procedureState)).arg(p);
                if (!problems.contains(at))
                    problems << at;
            }
        }
        // The 3D view keeps the room it needs: at least 40 % of the window's width and height.
        auto *view = c.window.sceneView();
        QVERIFY2(view->width() >= size.width() * 2 / 5 && view->height() >= size.height() * 2 / 5,
                 qPrintable(QStringLiteral("the view is %1 × %2").arg(view->width()).arg(view->height())));
        QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));
    }

    void everyDialogFitsTheSmallestScreen_data()
    {
        QTest::addColumn<QString>("language");
        for (const char *language : {"en", "de", "es"})
            QTest::addRow("%s", language) << QString::fromLatin1(language);
    }

    void everyDialogFitsTheSmallestScreen()
    {
        // Each window the console opens, at its least size, fits a 1024 × 768 screen with the
        // window manager's frame around it; and it opens no larger than the screen it is on.
        QFETCH(QString, language);
        QVERIFY(ui::applyLanguage(language));
        Console c;
        c.show(QSize(1024, 768));
        const QSize smallest(1024 - 16, 768 - 40);
        QStringList problems;
        for (const char *action : {"calibrateActuator", "calibrateTracker", "calibrateTorque", "measureImplants",
                                   "deviceSetup", "userGuideAction"}) {
            c.window.findChild<QAction *>(QLatin1String(action))->trigger();
            c.settle();
            int opened = 0;
            for (QWidget *w : QApplication::topLevelWidgets()) {
                if (w == &c.window || !w->isVisible() || qobject_cast<QMenu *>(w))
                    continue;
                ++opened;
                const QSize least = w->minimumSizeHint().expandedTo(w->minimumSize());
                if (least.width() > smallest.width() || least.height() > smallest.height())
                    problems << QStringLiteral("%1 (%2): needs %3 × %4").arg(QLatin1String(action),
                                                                          QLatin1String(w->metaObject()->className()))
                                    .arg(least.width()).arg(least.height());
                const QSize room = w->screen()->availableGeometry().size().expandedTo(least);
                if (w->width() > room.width() || w->height() > room.height())
                    problems << QStringLiteral("%1: opens at %2 × %3 on a %4 × %5 screen").arg(QLatin1String(action))
                                    .arg(w->width()).arg(w->height()).arg(room.width()).arg(room.height());
                w->close();
            }
            if (opened == 0)
                problems << QStringLiteral("%1 opened no window").arg(QLatin1String(action));
            c.settle();
        }
        QVERIFY2(problems.isEmpty(), qPrintable(problems.join(QLatin1Char('\n'))));
    }

    void panelsCanBeHiddenShownAndReset()
    {
        QVERIFY(ui::applyLanguage(QStringLiteral("en")));
        Console c;
        c.show(QSize(1280, 800));
        auto *menu = c.window.findChild<QMenu *>(QStringLiteral("panelsMenu"));
        QVERIFY(menu);
        const QList<QDockWidget *> docks = c.window.findChildren<QDockWidget *>();
        QCOMPARE(menu->actions().size(), docks.size());
        // Each panel hidden and shown again from View → Panels, by its title.
        for (QDockWidget *dock : docks) {
            QAction *toggle = nullptr;
            for (QAction *a : menu->actions())
                toggle = a->text() == dock->windowTitle() ? a : toggle;
            QVERIFY2(toggle, qPrintable(dock->windowTitle()));
            const bool shown = !dock->isHidden();
            toggle->trigger();
            QCOMPARE(dock->isHidden(), shown);
            toggle->trigger();
            QCOMPARE(dock->isHidden(), !shown);
        }
        // Hidden and floated: Reset layout puts every one back as it was.
        auto *procedure = c.window.findChild<QDockWidget *>(QStringLiteral("procedureDock"));
        auto *devicesDock = c.window.findChild<QDockWidget *>(QStringLiteral("devicesDock"));
        const QRect procedureAt = procedure->geometry();
        const QRect estop = c.estop();
        const int viewWidth = c.window.sceneView()->width();
        auto *messagesDock = c.window.findChild<QDockWidget *>(QStringLiteral("messageDock"));
        procedure->hide(); // the side column emptied: the view takes its room
        messagesDock->hide();
        devicesDock->setFloating(true);
        c.settle();
        QVERIFY(c.window.sceneView()->width() > viewWidth + procedureAt.width() / 2); // the view takes the room
        c.window.findChild<QAction *>(QStringLiteral("resetLayout"))->trigger();
        c.settle();
        QVERIFY(procedure->isVisible() && messagesDock->isVisible());
        QVERIFY(!devicesDock->isFloating());
        // On a short window the devices share the messages' place again.
        auto *messageDock = c.window.findChild<QDockWidget *>(QStringLiteral("messageDock"));
        QVERIFY(c.window.tabifiedDockWidgets(messageDock).contains(devicesDock));
        QVERIFY2((procedure->geometry().topLeft() - procedureAt.topLeft()).manhattanLength() <= 4,
                 qPrintable(QStringLiteral("(%1, %2)").arg(procedure->x()).arg(procedure->y())));
        QCOMPARE(c.estop(), estop);
    }

    void aWindowIsMovedClearWhenThePanelsMoveTheEStop()
    {
        // The E-STOP moves when the side column is closed (or the layout reset): a box left
        // where it comes to stand is moved clear, as when the console itself moves.
        QVERIFY(ui::applyLanguage(QStringLiteral("en")));
        Console c;
        c.show(QSize(1280, 800));
        QList<QDockWidget *> side;
        for (const char *name : {"procedureDock", "messageDock", "devicesDock"})
            side << c.window.findChild<QDockWidget *>(QLatin1String(name));
        const auto showSide = [&](bool shown) {
            for (QDockWidget *d : side)
                d->setVisible(shown);
            c.settle();
        };
        const QRect before = c.window.emergencyStopRect();
        showSide(false);
        const QRect after = c.window.emergencyStopRect();
        QVERIFY2(after.left() > before.right(), "closing the side column moves the E-STOP right");
        showSide(true);
        c.window.findChild<QAction *>(QStringLiteral("resetLayout"))->trigger();
        c.settle();
        QCOMPARE(c.window.emergencyStopRect(), before);
        c.window.findChild<QAction *>(QStringLiteral("keyboardHelpAction"))->trigger();
        c.settle();
        auto *box = c.window.findChild<QWidget *>(QStringLiteral("keyboardHelp"));
        QVERIFY(box && box->isVisible());
        box->move(after.topLeft() + QPoint(10, 10) - (box->geometry().topLeft() - box->frameGeometry().topLeft()));
        c.settle();
        QVERIFY(box->frameGeometry().intersects(after));      // where the E-STOP will stand
        QVERIFY(!box->frameGeometry().intersects(before));    // clear of where it stands now
        showSide(false);
        QVERIFY2(!box->frameGeometry().intersects(c.window.emergencyStopRect()),
                 qPrintable(QStringLiteral("the box at (%1, %2) covers the E-STOP").arg(box->x()).arg(box->y())));
        box->close();
    }

    void theLayoutIsRememberedPerScreenSize()
    {
        QVERIFY(ui::applyLanguage(QStringLiteral("en")));
        QTemporaryDir dir;
        QSettings settings(dir.filePath(QStringLiteral("layout.ini")), QSettings::IniFormat);
        QRect sideAt;
        {
            Console c;
            c.window.restoreLayout(settings); // nothing kept yet: the default size
            c.show(c.window.size());
            auto *procedure = c.window.findChild<QDockWidget *>(QStringLiteral("procedureDock"));
            auto *pressure = c.window.findChild<QDockWidget *>(QStringLiteral("pressureDock"));
            pressure->hide();
            const int before = procedure->width();
            c.window.resizeDocks({procedure}, {before + 60}, Qt::Horizontal);
            c.settle();
            sideAt = procedure->geometry();
            QVERIFY2(sideAt.width() >= before + 40, qPrintable(QStringLiteral("%1 → %2").arg(before)
                                                                      .arg(sideAt.width())));
            c.window.saveLayout(settings);
        }
        settings.sync();
        Console again;
        again.window.restoreLayout(settings);
        again.show(again.window.size());
        QVERIFY(again.window.findChild<QDockWidget *>(QStringLiteral("pressureDock"))->isHidden());
        const QRect sideNow = again.window.findChild<QDockWidget *>(QStringLiteral("procedureDock"))->geometry();
        QVERIFY2(std::abs(sideNow.width() - sideAt.width()) <= 4,
                 qPrintable(QStringLiteral("%1 then %2").arg(sideAt.width()).arg(sideNow.width())));
        // A screen of another size keeps its own: the key names the size.
        QVERIFY(!settings.childGroups().isEmpty());
        settings.beginGroup(QStringLiteral("layout"));
        QCOMPARE(settings.childGroups().size(), 1);
        QVERIFY(settings.childGroups().front().contains(QLatin1Char('x')));
    }

    void messagesAreStampedAndReadableWhole()
    {
        QVERIFY(ui::applyLanguage(QStringLiteral("en")));
        Console c;
        c.show(QSize(1024, 768));
        auto *detail = c.window.findChild<QLabel *>(QStringLiteral("messageDetail"));
        QVERIFY(detail);
        // The newest whole, with its session time, however narrow the log.
        QVERIFY2(detail->text().startsWith(QStringLiteral("00:03.000")), qPrintable(detail->text()));
        QVERIFY(detail->text().contains(QStringLiteral("until the operator has looked at the bench")));
        const QString tip = c.window.messages()->data(c.window.messages()->index(0, ui::MessageLogModel::TextColumn),
                                                      Qt::ToolTipRole).toString();
        QVERIFY2(tip.contains(QStringLiteral("until the operator has looked at the bench")), qPrintable(tip));
        // A message the console posts itself (an import, a save) carries the session's time,
        // not 00:00.000.
        c.controller->start();
        QTRY_VERIFY_WITH_TIMEOUT(c.controller->loop()->latestSnapshot().time > std::chrono::milliseconds(1500), 5000);
        QTest::qWait(100); // the snapshot through to the console
        c.controller->warn("test", "posted by the console");
        // mm:ss.mmm of the newest snapshot's time, a moment after 1.5 s, on a machine however busy.
        const QStringList stamp = detail->text().section(QLatin1Char(' '), 0, 0).split(QLatin1Char(':'));
        QCOMPARE(stamp.size(), 2);
        const double stampedS = stamp[0].toInt() * 60 + stamp[1].toDouble();
        QVERIFY2(stampedS >= 1.5 && stampedS <= seconds(c.controller->loop()->latestSnapshot().time) + 0.01,
                 qPrintable(detail->text()));
        QVERIFY(detail->text().endsWith(QStringLiteral("posted by the console")));
    }

    // GIVEN the loop's model adaptation learning (planner.adaptation), then a loop without it
    // WHEN its snapshots are shown
    // THEN the status bar shows the adapted c per chamber as factors of the profile's, its
    //      tooltip every chamber's c and ℓ0 beside the profile's and the tip offset; without
    //      the adaptation the label is not there
    void theAdaptedModelIsShownBesideTheProfiles()
    {
        QVERIFY(ui::applyLanguage(QStringLiteral("en")));
        Console c;
        c.show(QSize(1280, 800));
        auto *label = c.window.findChild<QLabel *>(QStringLiteral("adaptedModel"));
        QVERIFY(label);
        LoopSample s = samples().front();
        c.show(s);
        QVERIFY(label->isHidden());
        s.modelAdapted = true;
        s.modelGain = {0.97, 1.08, 1.0};
        s.modelShiftMm = {0.12, -0.25, 0.0};
        s.modelOffsetMm = {0.3, -0.1, 0.05};
        c.show(s);
        QVERIFY(!label->isHidden());
        QCOMPARE(label->text(), QStringLiteral("model c ×0.97 ×1.08 ×1.00"));
        QVERIFY2(label->toolTip().contains(QStringLiteral(
                     "chamber 2: open-end correction c ×1.080 of the profile's, deflated length ℓ0 −0.25 mm")),
                 qPrintable(label->toolTip()));
        QVERIFY2(label->toolTip().contains(QStringLiteral("tip offset (0.30, -0.10, 0.05) mm")), qPrintable(label->toolTip()));
        s.modelAdapted = false;
        c.show(s);
        QVERIFY(label->isHidden());
    }

    void theGoalsBarEndsAtTheEndAndResetsWithTheRun()
    {
        QVERIFY(ui::applyLanguage(QStringLiteral("en")));
        Console c;
        c.show(QSize(1280, 800));
        auto *bar = c.window.findChild<QProgressBar *>(QStringLiteral("goalProgress"));
        LoopSample s = samples().front();
        s.mode = LoopMode::Auto;
        s.goalIndex = 499;
        c.show(s);
        QCOMPARE(bar->text(), QStringLiteral("499 / 500"));
        s.mode = LoopMode::Idle;
        c.show(s);
        c.window.appendMessage({s.time, Severity::Info, "trace-done", "trace done: 500 goals reached, 0 skipped"});
        QCOMPARE(bar->value(), 500);
        QVERIFY2(bar->text().startsWith(QStringLiteral("500 / 500")), qPrintable(bar->text()));
        c.show(s); // and stays so
        QCOMPARE(bar->value(), 500);
        // A new trace counts from its start; an E-stop says where it stopped.
        s.mode = LoopMode::Auto;
        s.goalIndex = 0;
        c.show(s);
        QCOMPARE(bar->text(), QStringLiteral("0 / 500"));
        s.goalIndex = 95;
        c.show(s);
        s.mode = LoopMode::EStop;
        c.show(s);
        QCOMPARE(bar->text(), QStringLiteral("95 / 500 · stopped"));
        s.mode = LoopMode::Idle; // reset: still the last run's, said so
        c.show(s);
        QCOMPARE(bar->text(), QStringLiteral("95 / 500 · stopped"));
    }
};

QTEST_MAIN(TestLayout)
#include "tst_layout.moc"
