// SPDX-License-Identifier: BSD-3-Clause
#include "guideviewer.h"
#include "ui/theme.h"

#include <QAbstractTextDocumentLayout>
#include <QDesktopServices>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QLineEdit>
#include <QRegularExpression>
#include <QScrollBar>
#include <QSplitter>
#include <QTextBlock>
#include <QTextCursor>
#include <QTextFragment>
#include <QTextBrowser>
#include <QTextDocument>
#include <QTreeWidget>
#include <QUrl>
#include <QVBoxLayout>

namespace coil::ui {

namespace {

constexpr const char *kFolder = ":/guide/";
constexpr const char *kIndex = "README.md";

QStringList markdownLines(const QString &markdown)
{
    return markdown.split(QLatin1Char('\n'));
}

/// Screenshots are 1280 px wide: shown at most kImageWidth wide, in proportion.
constexpr int kImageWidth = 640;

void fitImages(QTextDocument *document)
{
    QTextCursor cursor(document);
    for (QTextBlock block = document->begin(); block.isValid(); block = block.next()) {
        for (auto it = block.begin(); !it.atEnd(); ++it) {
            const QTextFragment fragment = it.fragment();
            if (!fragment.charFormat().isImageFormat())
                continue;
            QTextImageFormat image = fragment.charFormat().toImageFormat();
            const QImage picture(QString(image.name()).replace(QLatin1String("qrc:"), QLatin1String(":")));
            if (picture.isNull() || picture.width() <= kImageWidth)
                continue;
            image.setWidth(kImageWidth);
            image.setHeight(double(picture.height()) * kImageWidth / picture.width());
            cursor.setPosition(fragment.position());
            cursor.setPosition(fragment.position() + fragment.length(), QTextCursor::KeepAnchor);
            cursor.setCharFormat(image);
        }
    }
}

} // namespace

QString headingAnchor(const QString &heading)
{
    QString out;
    for (const QChar c : heading.toLower()) {
        if (c.isLetterOrNumber() || c == QLatin1Char('-') || c == QLatin1Char('_'))
            out += c;
        else if (c == QLatin1Char(' '))
            out += QLatin1Char('-');
    }
    return out;
}

GuideViewer::GuideViewer(QWidget *parent) : QWidget(parent, Qt::Window)
{
    setObjectName(QStringLiteral("guideViewer"));
    setWindowTitle(tr("CoilPilot — User guide"));
    m_search = new QLineEdit(this);
    m_search->setObjectName(QStringLiteral("guideSearch"));
    m_search->setPlaceholderText(tr("Search the guide"));
    m_search->setClearButtonEnabled(true);
    m_contents = new QTreeWidget(this);
    m_contents->setObjectName(QStringLiteral("guideContents"));
    m_contents->setHeaderHidden(true);
    m_browser = new QTextBrowser(this);
    m_browser->setObjectName(QStringLiteral("guidePage"));
    m_browser->setOpenLinks(false);
    m_status = new QLabel(this);
    m_status->setObjectName(QStringLiteral("guideStatus"));

    auto *left = new QWidget(this);
    auto *leftLayout = new QVBoxLayout(left);
    leftLayout->setContentsMargins(0, 0, 0, 0);
    leftLayout->addWidget(m_search);
    leftLayout->addWidget(m_contents);
    auto *split = new QSplitter(this);
    split->addWidget(left);
    split->addWidget(m_browser);
    split->setStretchFactor(1, 3);
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(split);
    layout->addWidget(m_status);
    resize(sizeOnScreen(this, QSize(1000, 700)));

    load();
    fillContents();
    const auto open = [this](QTreeWidgetItem *item) {
        showPage(item->data(0, Qt::UserRole).toString(), item->data(0, Qt::UserRole + 1).toString());
    };
    connect(m_contents, &QTreeWidget::itemActivated, this, open); // Enter
    connect(m_contents, &QTreeWidget::itemClicked, this, open);
    connect(m_search, &QLineEdit::textChanged, this, [this](const QString &text) { search(text); });
    connect(m_search, &QLineEdit::returnPressed, this, [this] { findNext(); });
    connect(m_browser, &QTextBrowser::anchorClicked, this, &GuideViewer::follow);
    showPage(QString::fromLatin1(kIndex));
}

void GuideViewer::load()
{
    // The index first, then the pages in the order it links them, then any it does not.
    QStringList order{QString::fromLatin1(kIndex)};
    QFile index(QString::fromLatin1(kFolder) + QString::fromLatin1(kIndex));
    if (index.open(QIODevice::ReadOnly)) {
        const QRegularExpression link(QStringLiteral("\\]\\(([a-z0-9-]+\\.md)"));
        for (auto it = link.globalMatch(QString::fromUtf8(index.readAll())); it.hasNext();) {
            const QString file = it.next().captured(1);
            if (!order.contains(file))
                order << file;
        }
    }
    for (const QString &file : QDir(QString::fromLatin1(kFolder)).entryList({QStringLiteral("*.md")}, QDir::Files, QDir::Name))
        if (!order.contains(file))
            order << file;
    for (const QString &file : order) {
        QFile f(QString::fromLatin1(kFolder) + file);
        if (!f.open(QIODevice::ReadOnly))
            continue;
        Page p;
        p.file = file;
        p.markdown = QString::fromUtf8(f.readAll());
        bool fenced = false;
        const QStringList lines = markdownLines(p.markdown);
        for (int i = 0; i < lines.size(); ++i) {
            const QString &l = lines[i];
            if (l.startsWith(QLatin1String("```")))
                fenced = !fenced;
            if (fenced || !l.startsWith(QLatin1Char('#')))
                continue;
            const int level = int(l.indexOf(QLatin1Char(' ')));
            if (level < 1 || level > 4)
                continue;
            const QString text = l.mid(level + 1).trimmed();
            p.headings.push_back({level, text, headingAnchor(text), i});
        }
        p.title = p.headings.empty() ? file : p.headings.front().text;
        m_pages.push_back(std::move(p));
    }
}

void GuideViewer::fillContents()
{
    m_contents->clear();
    int shown = 0;
    for (const Page &p : m_pages) {
        const bool pageMatches = m_query.isEmpty() || p.markdown.contains(m_query, Qt::CaseInsensitive);
        if (!pageMatches)
            continue;
        ++shown;
        auto *item = new QTreeWidgetItem(m_contents, {p.title});
        item->setData(0, Qt::UserRole, p.file);
        const QStringList lines = markdownLines(p.markdown);
        for (std::size_t h = 1; h < p.headings.size(); ++h) {
            const Heading &heading = p.headings[h];
            if (heading.level > 3)
                continue;
            if (!m_query.isEmpty()) {
                // A heading stays when its section (up to the next heading) holds the text.
                const int end = h + 1 < p.headings.size() ? p.headings[h + 1].line : int(lines.size());
                if (!lines.mid(heading.line, end - heading.line).join(QLatin1Char('\n')).contains(m_query, Qt::CaseInsensitive))
                    continue;
            }
            auto *child = new QTreeWidgetItem(item, {heading.text});
            child->setData(0, Qt::UserRole, p.file);
            child->setData(0, Qt::UserRole + 1, heading.anchor);
        }
        item->setExpanded(!m_query.isEmpty());
    }
    m_status->setText(m_query.isEmpty() ? tr("Pages: %1").arg(m_pages.size())
                                        : tr("Pages with \"%1\": %2 (Enter finds the next)").arg(m_query).arg(shown));
}

const GuideViewer::Page *GuideViewer::page(const QString &file) const
{
    for (const Page &p : m_pages)
        if (p.file == file)
            return &p;
    return nullptr;
}

QStringList GuideViewer::pages() const
{
    QStringList out;
    for (const Page &p : m_pages)
        out << p.file;
    return out;
}

bool GuideViewer::showPage(const QString &file, const QString &anchor)
{
    const Page *p = page(file);
    if (!p)
        return false;
    if (m_current != file) {
        // The screenshots, as the repository's pages reach them, are built in beside the pages.
        QString markdown = p->markdown;
        markdown.replace(QRegularExpression(QStringLiteral("\\]\\((?:\\.\\./)+(?:resources/)?screenshots/")),
                         QStringLiteral("](qrc:/screenshots/"));
        m_browser->document()->setMarkdown(markdown, QTextDocument::MarkdownDialectGitHub);
        fitImages(m_browser->document());
        m_current = file;
    }
    m_browser->verticalScrollBar()->setValue(0);
    for (const Heading &h : p->headings)
        if (!anchor.isEmpty() && h.anchor == anchor)
            scrollTo(h.text);
    return true;
}

void GuideViewer::scrollTo(const QString &headingText)
{
    // The rendered heading: its text, as Markdown leaves it (without `code` marks).
    QString plain = headingText;
    plain.remove(QLatin1Char('`')).remove(QLatin1Char('*'));
    const QTextCursor found = m_browser->document()->find(plain);
    if (found.isNull())
        return;
    m_browser->setTextCursor(found);
    const QRectF block = m_browser->document()->documentLayout()->blockBoundingRect(found.block());
    m_browser->verticalScrollBar()->setValue(int(block.top()));
}

void GuideViewer::follow(const QUrl &link)
{
    if (!link.scheme().isEmpty()) {
        QDesktopServices::openUrl(link); // a web page: outside the console
        return;
    }
    const QString file = link.path().isEmpty() ? m_current : QFileInfo(link.path()).fileName();
    if (!showPage(file, link.fragment()))
        m_status->setText(tr("%1 is not a page of the guide (it is in the source tree)").arg(link.toString()));
}

int GuideViewer::search(const QString &text)
{
    m_query = text.trimmed();
    fillContents();
    if (m_query.isEmpty())
        return 0;
    int pages = 0;
    for (const Page &p : m_pages)
        pages += p.markdown.contains(m_query, Qt::CaseInsensitive) ? 1 : 0;
    if (pages > 0 && !(page(m_current) && page(m_current)->markdown.contains(m_query, Qt::CaseInsensitive)))
        for (const Page &p : m_pages)
            if (p.markdown.contains(m_query, Qt::CaseInsensitive)) {
                showPage(p.file);
                break;
            }
    m_browser->moveCursor(QTextCursor::Start);
    findNext();
    return pages;
}

bool GuideViewer::findNext()
{
    if (m_query.isEmpty())
        return false;
    if (m_browser->find(m_query))
        return true;
    // Not further on this page: the next page that has it, from its start.
    const QStringList order = pages();
    const int at = int(order.indexOf(m_current));
    for (int step = 1; step <= order.size(); ++step) {
        const QString next = order[(at + step) % order.size()];
        if (!page(next)->markdown.contains(m_query, Qt::CaseInsensitive))
            continue;
        showPage(next);
        m_browser->moveCursor(QTextCursor::Start);
        if (m_browser->find(m_query))
            return true;
    }
    return false;
}

} // namespace coil::ui
