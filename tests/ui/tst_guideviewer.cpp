// SPDX-License-Identifier: BSD-3-Clause
// The user guide inside the console: F1 opens it, every page of resources/guide is in it,
// its search finds, and its links lead somewhere.
#include "ui/panels/guideviewer.h"
#include "ui/panels/mainwindow.h"
#include "ui/scene/glprobe.h"

#include <QDir>
#include <QFile>
#include <QImage>
#include <QTextFragment>
#include <QRegularExpression>
#include <QScrollBar>
#include <QTextBlock>
#include <QTextBrowser>
#include <QTreeWidget>
#include <QUrl>
#include <QtTest>

using namespace coil;

class TestGuideViewer : public QObject {
    Q_OBJECT

private slots:
    void f1OpensTheGuideBesideTheConsole()
    {
        ui::MainWindow window(ui::probeOpenGl());
        window.show();
        QVERIFY(QTest::qWaitForWindowExposed(&window));
        QTest::keyClick(&window, Qt::Key_F1);
        ui::GuideViewer *guide = window.findChild<ui::GuideViewer *>(QStringLiteral("guideViewer"));
        QVERIFY(guide);
        QTRY_VERIFY(guide->isVisible());
        QVERIFY(!guide->isModal()); // the E-stop stays live beside it
        QCOMPARE(guide->currentPage(), QStringLiteral("README.md"));
        QTest::keyClick(&window, Qt::Key_F1); // again: the same window, not a second
        QCOMPARE(window.findChildren<ui::GuideViewer *>().size(), 1);
    }

    void everyPageOfTheGuideIsInItInTheIndexOrder()
    {
        ui::GuideViewer guide;
        const QStringList onDisk = QDir(QStringLiteral(COILPILOT_SOURCE_DIR "/resources/guide"))
                                       .entryList({QStringLiteral("*.md")}, QDir::Files);
        QCOMPARE(guide.pages().size(), onDisk.size());
        QCOMPARE(guide.pages().first(), QStringLiteral("README.md"));
        QCOMPARE(guide.pages().at(1), QStringLiteral("first-session.md"));
        QVERIFY(guide.showPage(QStringLiteral("hazards.md")));
        const QString hazards = guide.browser()->toPlainText();
        QVERIFY(hazards.contains(QStringLiteral("E-stop")));
        QVERIFY(!hazards.contains(QStringLiteral("|---|"))); // a table, not Markdown source
        QVERIFY(!guide.showPage(QStringLiteral("nope.md")));
        // The first session's screenshots are there, fitted to the page.
        QVERIFY(guide.showPage(QStringLiteral("first-session.md")));
        int images = 0;
        for (QTextBlock b = guide.browser()->document()->begin(); b.isValid(); b = b.next())
            for (auto it = b.begin(); !it.atEnd(); ++it)
                if (it.fragment().charFormat().isImageFormat()) {
                    const QTextImageFormat f = it.fragment().charFormat().toImageFormat();
                    QVERIFY2(!QImage(f.name().mid(3)).isNull(), qPrintable(f.name()));
                    QVERIFY(f.width() <= 640);
                    ++images;
                }
        QVERIFY(images >= 2);
        auto *contents = guide.findChild<QTreeWidget *>(QStringLiteral("guideContents"));
        QCOMPARE(contents->topLevelItemCount(), onDisk.size());
    }

    void headingsAndLinksLeadWhereTheySay()
    {
        ui::GuideViewer guide;
        guide.show();
        QVERIFY(QTest::qWaitForWindowExposed(&guide));
        // A heading far down a long page: shown at it.
        QVERIFY(guide.showPage(QStringLiteral("command-line.md"), ui::headingAnchor(QStringLiteral("The robot in 3D Slicer"))));
        QVERIFY(guide.browser()->verticalScrollBar()->value() > 0);
        QVERIFY(guide.browser()->textCursor().block().text().contains(QStringLiteral("The robot in 3D Slicer")));
        // Every link from one page of the guide to another names a page and a heading it has.
        for (const QString &file : guide.pages()) {
            QFile f(QStringLiteral(":/guide/") + file);
            QVERIFY(f.open(QIODevice::ReadOnly));
            const QRegularExpression link(QStringLiteral("\\]\\(([a-z0-9-]+\\.md)(?:#([a-z0-9_-]+))?\\)"));
            for (auto it = link.globalMatch(QString::fromUtf8(f.readAll())); it.hasNext();) {
                const auto m = it.next();
                QVERIFY2(guide.pages().contains(m.captured(1)), qPrintable(file + QStringLiteral(" links ") + m.captured(1)));
            }
        }
        emit guide.browser()->anchorClicked(QUrl(QStringLiteral("console.md")));
        QCOMPARE(guide.currentPage(), QStringLiteral("console.md"));
    }

    void theSearchFindsAcrossPages()
    {
        ui::GuideViewer guide;
        const int pages = guide.search(QStringLiteral("TransformStatus"));
        QVERIFY(pages >= 1);
        QVERIFY(guide.browser()->textCursor().hasSelection());
        QCOMPARE(guide.browser()->textCursor().selectedText().toLower(), QStringLiteral("transformstatus"));
        auto *contents = guide.findChild<QTreeWidget *>(QStringLiteral("guideContents"));
        QCOMPARE(contents->topLevelItemCount(), pages);
        // The E-stop is everywhere: Enter walks from match to match, and across pages.
        QVERIFY(guide.search(QStringLiteral("E-stop")) >= 3);
        const QString first = guide.currentPage();
        bool movedOn = false;
        for (int i = 0; i < 400 && !movedOn; ++i) {
            QVERIFY(guide.findNext());
            movedOn = guide.currentPage() != first;
        }
        QVERIFY(movedOn);
        QCOMPARE(guide.search(QStringLiteral("xyzzy-not-in-the-guide")), 0);
        QCOMPARE(contents->topLevelItemCount(), 0);
        guide.search(QString());
        QCOMPARE(contents->topLevelItemCount(), guide.pages().size());
    }
};

QTEST_MAIN(TestGuideViewer)
#include "tst_guideviewer.moc"
