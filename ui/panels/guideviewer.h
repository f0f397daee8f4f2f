// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <QString>
#include <QStringList>
#include <QWidget>

#include <vector>

class QLabel;
class QLineEdit;
class QTextBrowser;
class QTreeWidget;
class QTreeWidgetItem;
class QUrl;

namespace coil::ui {

/// The user guide inside the console (Help → User guide, F1): the pages of resources/guide,
/// built in under :/guide, in a contents list with each page's headings; a search over
/// every page; links between pages followed, others opened outside. Not modal: the E-stop
/// and the view stay live beside it. GUI thread.
class GuideViewer : public QWidget {
    Q_OBJECT
public:
    explicit GuideViewer(QWidget *parent = nullptr);

    /// Shows `page` ("hazards.md"), scrolled to the heading whose GitHub anchor is `anchor`
    /// when given; false for a page the guide does not have.
    bool showPage(const QString &page, const QString &anchor = {});
    QString currentPage() const { return m_current; }
    /// Every page, in the contents' order (the guide's index first).
    QStringList pages() const;
    /// Keeps in the contents the pages and headings whose text holds `text` (any case), and
    /// shows the first match; the number of pages that hold it. Empty text shows all again.
    int search(const QString &text);
    /// The next match of the search in the pages, from the current one; false when there is none.
    bool findNext();
    QTextBrowser *browser() const { return m_browser; }

private:
    struct Heading {
        int level = 1;
        QString text;
        QString anchor; ///< as GitHub makes it: "hazards-and-their-tests"
        int line = 0;   ///< in the page's Markdown
    };
    struct Page {
        QString file;
        QString title;
        QString markdown;
        std::vector<Heading> headings;
    };
    void load();
    void fillContents();
    void follow(const QUrl &link);
    void scrollTo(const QString &headingText);
    const Page *page(const QString &file) const;

    std::vector<Page> m_pages;
    QString m_current;
    QString m_query;
    QLineEdit *m_search = nullptr;
    QTreeWidget *m_contents = nullptr;
    QTextBrowser *m_browser = nullptr;
    QLabel *m_status = nullptr;
};

/// The anchor GitHub gives a heading: lower case, punctuation dropped, spaces as hyphens.
QString headingAnchor(const QString &heading);

} // namespace coil::ui
