// SPDX-License-Identifier: BSD-3-Clause
// The language switched at run time from View → Language, on the real console (window,
// controller, control thread, simulated bench) offscreen: every text the operator can
// read follows, numbers take the locale's format, shortcuts stay unique, and the E-stop
// works in every language.
#include "tests/translations/tsfile.h"

#include "app/console.h"
#include "devices/benchprofile.h"
#include "ui/scene/glprobe.h"
#include "ui/language.h"
#include "ui/panels/mainwindow.h"
#include "ui/panels/measuredialog.h"
#include "ui/panels/replaybar.h"
#include "ui/theme.h"
#include "ui/wizards/actuatorplotview.h"

#include <QAbstractButton>
#include <QAbstractSpinBox>
#include <QAction>
#include <QChart>
#include <QChartView>
#include <QApplication>
#include <QComboBox>
#include <QDir>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QSignalSpy>
#include <QTableView>
#include <QToolBar>
#include <QAbstractAxis>
#include <QAbstractSeries>
#include <QtTest>

#include <map>
#include <set>

using namespace coil;

namespace {

struct Console {
    ui::MainWindow window{ui::probeOpenGl()};
    std::unique_ptr<app::ConsoleController> controller;

    Console()
    {
        auto profile = devices::loadBenchProfile(QString::fromLatin1(devices::kDefaultProfilePath));
        controller = app::ConsoleController::create(profile.value(), 1, window).value();
        controller->setPath(app::loadSampleAnnulus().value());
        controller->start();
        window.resize(1280, 800);
        window.show();
    }
    template <typename T = QLabel>
    T *child(const char *name) { return window.findChild<T *>(QLatin1String(name)); }
    QString label(const char *name) { return child(name)->text(); }
    void choose(const char *language) { child<QAction>(language)->trigger(); }
};

/// Every text a person can read in these widgets and their children, keyed by the object
/// and the property, so that the same place can be compared across languages.
using Texts = std::map<QString, QString>;

Texts readableTexts(const QList<QWidget *> &roots)
{
    Texts out;
    auto put = [&out](const QObject *o, const char *what, const QString &text, int index = 0) {
        if (!text.isEmpty())
            out[QString::fromLatin1(o->metaObject()->className()) + QLatin1Char('/') + o->objectName()
                + QStringLiteral("/%1/").arg(quintptr(o)) + QLatin1String(what) + QString::number(index)] = text;
    };
    auto visit = [&](QObject *o) {
        if (auto *w = qobject_cast<QWidget *>(o); w && w->isWindow())
            put(w, "windowTitle", w->windowTitle());
        if (auto *a = qobject_cast<QAction *>(o)) {
            put(a, "text", a->text());
            put(a, "toolTip", a->toolTip());
        }
        if (auto *m = qobject_cast<QMenu *>(o))
            put(m, "title", m->title());
        if (auto *b = qobject_cast<QAbstractButton *>(o)) {
            // A button's text broken into lines to fit it (the E-STOP's) is its text still.
            put(b, "text", QString(b->text()).replace(QLatin1Char('\n'), QLatin1Char(' ')));
            put(b, "toolTip", b->toolTip());
        }
        if (auto *l = qobject_cast<QLabel *>(o))
            put(l, "text", l->text());
        if (auto *d = qobject_cast<QDockWidget *>(o))
            put(d, "title", d->windowTitle());
        if (auto *t = qobject_cast<QToolBar *>(o))
            put(t, "title", t->windowTitle());
        if (auto *e = qobject_cast<QLineEdit *>(o))
            put(e, "placeholder", e->placeholderText());
        if (auto *s = qobject_cast<QAbstractSpinBox *>(o))
            put(s, "suffix", s->property("suffix").toString());
        if (auto *c = qobject_cast<QComboBox *>(o)) {
            put(c, "toolTip", c->toolTip());
            for (int i = 0; i < c->count(); ++i)
                put(c, "item", c->itemText(i), i);
        }
        if (auto *v = qobject_cast<QTableView *>(o); v && v->model())
            for (int c = 0; c < v->model()->columnCount(); ++c)
                put(v, "header", v->model()->headerData(c, Qt::Horizontal).toString(), c);
        if (auto *view = qobject_cast<QChartView *>(o)) {
            const QList<QAbstractSeries *> series = view->chart()->series();
            for (int i = 0; i < series.size(); ++i)
                put(view, "series", series[i]->name(), i);
            const QList<QAbstractAxis *> axes = view->chart()->axes();
            for (int i = 0; i < axes.size(); ++i)
                put(view, "axis", axes[i]->titleText(), i);
            put(view, "title", view->chart()->title(), 0);
        }
    };
    for (QWidget *root : roots) {
        visit(root);
        for (QObject *o : root->findChildren<QObject *>())
            visit(o);
    }
    return out;
}

/// Source text → what it may become in a language (a text has one per context and comment).
std::map<QString, std::set<QString>> catalogue(const QString &code)
{
    std::map<QString, std::set<QString>> out;
    for (const auto &e : test::readTs(test::tsPath(code)))
        out[e.source].insert(e.translation);
    return out;
}

/// The letters marked with & in a menu's entries (or the menu bar's titles), each once.
QStringList repeatedMnemonics(const QList<QAction *> &actions)
{
    std::map<QChar, QStringList> byLetter;
    for (QAction *a : actions) {
        const QString text = a->text();
        const qsizetype at = text.indexOf(QLatin1Char('&'));
        if (at >= 0 && at + 1 < text.size() && text[at + 1] != QLatin1Char('&'))
            byLetter[text[at + 1].toLower()] << text;
    }
    QStringList out;
    for (const auto &[letter, texts] : byLetter)
        if (texts.size() > 1)
            out << texts.join(QStringLiteral(" / "));
    return out;
}

} // namespace

class TestLanguage : public QObject {
    Q_OBJECT
private slots:
    void initTestCase()
    {
        QCOMPARE(QGuiApplication::platformName(), QStringLiteral("offscreen"));
        app::registerLoopMetaTypes();
    }

    void cleanup() { ui::applyLanguage(QStringLiteral("en")); }

    void theCalibrationPlotsWordsFollowTheLanguage()
    {
        // GIVEN the actuator calibration's Fig. 3c on the wizard's result page
        ui::ActuatorPlot plot;
        plot.holds = 24;
        ui::ActuatorPlotView view;
        view.setPlot(plot);
        QCOMPARE(view.shownPlot().text.pressure, QStringLiteral("pressure (kPa)"));
        // WHEN the console switches to German, then Spanish
        QVERIFY(ui::applyLanguage(QStringLiteral("de")));
        // THEN its title, axes and legend are drawn in that language
        QCOMPARE(view.shownPlot().text.pressure, QStringLiteral("Druck (kPa)"));
        QCOMPARE(view.shownPlot().text.chamber.arg(2), QStringLiteral("Kammer 2"));
        QVERIFY2(view.shownPlot().title.contains(QStringLiteral("24 Haltepunkte")), qPrintable(view.shownPlot().title));
        QVERIFY(ui::applyLanguage(QStringLiteral("es")));
        QCOMPARE(view.shownPlot().text.band, QStringLiteral("banda de adherencia"));
        // and the figure drawn from it says so
        const ui::figure::Figure drawn = ui::actuatorPlotFigure(view.shownPlot());
        QCOMPARE(drawn.panels.front().xTitle, QStringLiteral("presión (kPa)"));
    }

    void everyTextFollowsTheLanguageChosenFromTheViewMenu_data()
    {
        QTest::addColumn<QString>("code");
        QTest::newRow("de") << QStringLiteral("de");
        QTest::newRow("es") << QStringLiteral("es");
    }

    void everyTextFollowsTheLanguageChosenFromTheViewMenu()
    {
        QFETCH(QString, code);
        // GIVEN the console in English, a snapshot shown, the measure dialog and a replay bar open
        Console c;
        QTRY_VERIFY_WITH_TIMEOUT(c.label("tipLabel").contains(QStringLiteral(" mm")), 3000);
        ui::MeasureDialog *measure = c.controller->openMeasureDialog();
        ui::ReplayBar bar;
        bar.show();
        const QList<QWidget *> roots{&c.window, &bar};
        const Texts english = readableTexts(roots);
        const auto translations = catalogue(code);

        // WHEN the operator picks the language from View → Language
        QSignalSpy changed(&c.window, &ui::MainWindow::languageChanged);
        c.choose(qPrintable(QStringLiteral("language_") + code));
        QCOMPARE(changed.count(), 1);
        QCOMPARE(changed.at(0).at(0).toString(), code);
        QCOMPARE(ui::currentLanguage(), code);
        QVERIFY(c.child<QAction>(qPrintable(QStringLiteral("language_") + code))->isChecked());

        // THEN every text that was a catalogue entry is now that entry's translation
        const Texts translated = readableTexts(roots);
        QStringList left;
        int checked = 0;
        for (const auto &[where, text] : english) {
            const auto it = translations.find(text);
            if (it == translations.end() || it->second.count(text))
                continue; // not a catalogue text (a name, a number), or one that stays as it is
            ++checked;
            const auto now = translated.find(where);
            if (now == translated.end() || !it->second.count(now->second))
                left << where + QStringLiteral(": \"") + text + QStringLiteral("\" → \"")
                            + (now == translated.end() ? QString() : now->second) + QStringLiteral("\"");
        }
        QVERIFY2(left.isEmpty(), qPrintable(QStringLiteral("not translated:\n  ") + left.join(QStringLiteral("\n  "))));
        QVERIFY2(checked > 120, qPrintable(QString::number(checked))); // the walk saw the whole console
        qInfo("%s: %d texts on screen checked, %zu in the walk", qPrintable(code), checked, english.size());
        QCOMPARE(measure->windowTitle(), *translations.at(QStringLiteral("Measure implants")).begin());

        // AND numbers are written the locale's way
        QVERIFY2(c.label("pathSummary").contains(QStringLiteral("75,6 mm")), qPrintable(c.label("pathSummary")));
        QTRY_VERIFY_WITH_TIMEOUT(c.label("tipLabel").contains(QRegularExpression(QStringLiteral("\\d,\\d"))), 2000);
        QVERIFY(bar.findChild<QComboBox *>(QStringLiteral("replaySpeed"))->itemText(0) == QStringLiteral("0,25×"));

        // AND no menu has one shortcut letter twice
        QStringList clashes = repeatedMnemonics(c.window.menuBar()->actions());
        for (QMenu *menu : c.window.menuBar()->findChildren<QMenu *>())
            clashes << repeatedMnemonics(menu->actions());
        QVERIFY2(clashes.isEmpty(), qPrintable(clashes.join(QStringLiteral("; "))));

        // AND back in English every text is what it was
        c.choose("language_en");
        const Texts again = readableTexts(roots);
        for (const auto &[where, text] : english)
            if (translations.count(text))
                QVERIFY2(again.count(where) && again.at(where) == text,
                         qPrintable(where + QStringLiteral(": \"") + text + QStringLiteral("\" → \"")
                                    + (again.count(where) ? again.at(where) : QString()) + QStringLiteral("\"")));
        QVERIFY(c.label("pathSummary").contains(QStringLiteral("75.6 mm")));
        delete measure;
    }

    void theEStopWorksInEveryLanguage()
    {
        Console c;
        QVERIFY(QTest::qWaitForWindowActive(&c.window));
        QTRY_VERIFY_WITH_TIMEOUT(c.label("modeIndicator") == QStringLiteral("IDLE"), 3000);
        for (const char *language : {"language_de", "language_es"}) {
            c.choose(language);
            const QString estop = QCoreApplication::translate("coil::ui::MainWindow", "E-STOP");
            QVERIFY(estop != QStringLiteral("E-STOP"));
            // Esc, from wherever the focus is
            QTest::keyClick(&c.window, Qt::Key_Escape);
            QTRY_COMPARE_WITH_TIMEOUT(c.label("modeIndicator"), estop, 2000);
            QVERIFY(c.child("estopBanner")->isVisible());
            QCOMPARE(c.controller->loop()->latestSnapshot().mode, LoopMode::EStop);
            auto *reset = c.child<QPushButton>("resetEmergencyStop");
            QTRY_VERIFY_WITH_TIMEOUT(reset->isEnabled(), 2000);
            reset->click();
            QTRY_VERIFY_WITH_TIMEOUT(c.controller->loop()->latestSnapshot().mode != LoopMode::EStop, 2000);
            // and the button itself, pressed
            QTest::mousePress(c.child<QPushButton>("emergencyStop"), Qt::LeftButton);
            QTRY_COMPARE_WITH_TIMEOUT(c.controller->loop()->latestSnapshot().mode, LoopMode::EStop, 2000);
            QTest::mouseRelease(c.child<QPushButton>("emergencyStop"), Qt::LeftButton);
            QTRY_VERIFY_WITH_TIMEOUT(reset->isEnabled(), 2000);
            reset->click();
            QTRY_VERIFY_WITH_TIMEOUT(c.controller->loop()->latestSnapshot().mode != LoopMode::EStop, 2000);
        }
    }

    void theNextLineIsWhollyShownInEStop()
    {
        // In E-stop the procedure panel's "Next" line is the longest it gets; it wraps, and in
        // a panel as narrow as the window lets it be, its wrapped lines were squeezed into one
        // line's height and drawn over each other (English and German alike). With the
        // console's own theme (its bold, larger values), as the operator sees it.
        ui::applyConsoleTheme(*qApp);
        Console c;
        QVERIFY(QTest::qWaitForWindowActive(&c.window));
        QTRY_VERIFY_WITH_TIMEOUT(c.label("modeIndicator") == QStringLiteral("IDLE"), 3000);
        QTest::keyClick(&c.window, Qt::Key_Escape);
        QTRY_COMPARE_WITH_TIMEOUT(c.controller->loop()->latestSnapshot().mode, LoopMode::EStop, 2000);
        auto *dock = c.child<QDockWidget>("procedureDock");
        QVERIFY(dock);
        QDir().mkpath(QStringLiteral(COILPILOT_ARTIFACT_DIR));
        for (const char *language : {"language_en", "language_de"}) {
            c.choose(language);
            const QString expected = QCoreApplication::translate("coil::ui::MainWindow",
                                                                 "Make the bench safe, then Reset E-stop");
            QTRY_COMPARE_WITH_TIMEOUT(c.label("nextLabel"), expected, 2000);
            for (const QSize size : {QSize(1280, 800), QSize(c.window.minimumSizeHint().width(), 800)}) {
                c.window.resize(size);
                QApplication::processEvents();
                QTest::qWait(50);
                QApplication::processEvents();
                QVERIFY(dock->grab().save(QStringLiteral(COILPILOT_ARTIFACT_DIR "/procedure-estop-%1-%2.png")
                                              .arg(QLatin1String(language + 9))
                                              .arg(size.width())));
                // Every line of the panel as tall as its text needs at its width: none of them
                // wrapped into fewer pixels than its lines take.
                for (QLabel *label : dock->widget()->findChildren<QLabel *>()) {
                    if (!label->isVisible() || label->text().isEmpty())
                        continue;
                    const int needed = label->wordWrap() ? label->heightForWidth(label->contentsRect().width())
                                                         : label->sizeHint().height();
                    QVERIFY2(label->height() >= needed,
                             qPrintable(QStringLiteral("%1 at %2 px wide (%3): \"%4\" is %5 px tall, needs %6")
                                            .arg(QLatin1String(language), QString::number(c.window.width()),
                                                 label->objectName(), label->text())
                                            .arg(label->height())
                                            .arg(needed)));
                }
                // and every button as wide as its text: a button does not wrap, it clips.
                for (QPushButton *button : dock->widget()->findChildren<QPushButton *>()) {
                    if (!button->isVisible() || button->text().isEmpty())
                        continue;
                    QVERIFY2(button->width() >= button->sizeHint().width(),
                             qPrintable(QStringLiteral("%1 at %2 px wide (%3): \"%4\" is %5 px wide, needs %6")
                                            .arg(QLatin1String(language), QString::number(c.window.width()),
                                                 button->objectName(), button->text())
                                            .arg(button->width())
                                            .arg(button->sizeHint().width())));
                }
            }
        }
    }
};

QTEST_MAIN(TestLanguage)
#include "tst_language.moc"
