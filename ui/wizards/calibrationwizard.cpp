// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/calibrationwizard.h"

#include <QCloseEvent>
#include <QEvent>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QStackedWidget>
#include <QTableWidget>
#include <QVBoxLayout>

namespace coil::ui {

namespace {

QPushButton *button(const char *name, QWidget *parent)
{
    auto *b = new QPushButton(parent);
    b->setObjectName(QLatin1String(name));
    b->setAutoDefault(false); // Enter must not start a run or cancel one
    return b;
}

} // namespace

QPushButton *emergencyStopButton(QWidget *parent)
{
    auto *b = new QPushButton(parent);
    b->setObjectName(QStringLiteral("emergencyStop"));
    b->setAutoDefault(false);
    b->setFocusPolicy(Qt::NoFocus);
    b->setMinimumSize(140, 56);
    QFont font = b->font();
    font.setPointSize(14);
    font.setBold(true);
    b->setFont(font);
    return b;
}

CalibrationWizard::CalibrationWizard(QWidget *parent)
    : QDialog(parent)
    , m_pages(new QStackedWidget(this))
    , m_runTitle(new QLabel(this))
    , m_progress(new QProgressBar(this))
    , m_runStatus(new QLabel(this))
    , m_notes(new QLabel(this))
    , m_resultStatus(new QLabel(this))
    , m_start(button("startCalibration", this))
    , m_cancel(button("cancelCalibration", this))
    , m_again(button("runAgain", this))
    , m_save(button("saveProfile", this))
    , m_close(button("closeWizard", this))
    , m_estop(emergencyStopButton(this))
    , m_blocked(new QLabel(this))
{
    // Not modal: the console's E-stop and its Esc stay live while this is open.
    setModal(false);
    setWindowModality(Qt::NonModal);
    m_runStatus->setObjectName(QStringLiteral("runStatus"));
    m_runStatus->setWordWrap(true);
    m_notes->setObjectName(QStringLiteral("runNotes"));
    m_notes->setWordWrap(true);
    m_resultStatus->setObjectName(QStringLiteral("resultStatus"));
    m_resultStatus->setWordWrap(true);
    m_resultStatus->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_progress->setObjectName(QStringLiteral("runProgress"));
    QFont title = m_runTitle->font();
    title.setBold(true);
    m_runTitle->setFont(title);

    m_blocked->setObjectName(QStringLiteral("startBlocked"));
    m_blocked->setWordWrap(true);
    m_blocked->setStyleSheet(QStringLiteral("color:#e69f00;"));
    m_blocked->hide();
    auto *layout = new QVBoxLayout(this);
    layout->addWidget(m_pages, 1);
    layout->addWidget(m_blocked);
    auto *buttons = new QHBoxLayout;
    // This window is large enough to cover the console's E-STOP: it carries its own.
    buttons->addWidget(m_estop);
    buttons->addWidget(m_start);
    buttons->addWidget(m_cancel);
    buttons->addWidget(m_again);
    buttons->addWidget(m_save);
    buttons->addStretch(1);
    buttons->addWidget(m_close);
    layout->addLayout(buttons);

    connect(m_start, &QPushButton::clicked, this, [this] {
        m_running = true;
        m_haveProgress = false;
        m_last = {};
        setPage(Page::Run);
        updateRunStatus();
        start();
    });
    connect(m_estop, &QPushButton::pressed, this, &CalibrationWizard::emergencyStopRequested);
    connect(m_cancel, &QPushButton::clicked, this, &CalibrationWizard::cancelRequested);
    connect(m_again, &QPushButton::clicked, this, [this] { setPage(Page::Settings); });
    connect(m_save, &QPushButton::clicked, this, &CalibrationWizard::chooseFile);
    connect(m_close, &QPushButton::clicked, this, &QWidget::close);
}

QWidget *CalibrationWizard::settingsPage(QLabel *label, QWidget *field, QLabel *explanation)
{
    label->setBuddy(field);
    explanation->setObjectName(QStringLiteral("settingsText"));
    explanation->setWordWrap(true);
    auto *settings = new QWidget(this);
    auto *form = new QVBoxLayout(settings);
    auto *row = new QHBoxLayout;
    row->addWidget(label);
    row->addWidget(field);
    row->addStretch(1);
    form->addLayout(row);
    form->addWidget(explanation);
    form->addStretch(1);
    return settings;
}

void CalibrationWizard::setUpResult(QLabel *summary, QTableWidget *table, const QString &tableName)
{
    summary->setObjectName(QStringLiteral("resultSummary"));
    summary->setWordWrap(true);
    summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
    table->setObjectName(tableName);
    table->verticalHeader()->setVisible(false);
    table->setEditTriggers(QAbstractItemView::NoEditTriggers);
}

void CalibrationWizard::setPages(QWidget *settings, QWidget *live, QWidget *result)
{
    m_pages->addWidget(settings);
    auto *run = new QWidget(this);
    auto *layout = new QVBoxLayout(run);
    layout->addWidget(m_runTitle);
    layout->addWidget(m_progress);
    layout->addWidget(m_runStatus);
    layout->addWidget(live, 1);
    layout->addWidget(m_notes);
    m_pages->addWidget(run);
    auto *resultPage = new QWidget(this);
    auto *resultLayout = new QVBoxLayout(resultPage);
    resultLayout->addWidget(result, 1);
    resultLayout->addWidget(m_resultStatus);
    m_pages->addWidget(resultPage);
    retranslate();
    setPage(Page::Settings);
}

CalibrationWizard::Page CalibrationWizard::page() const
{
    return Page(m_pages->currentIndex());
}

void CalibrationWizard::setPage(Page page)
{
    m_pages->setCurrentIndex(int(page));
    const bool ended = m_haveProgress && m_last.ended();
    m_start->setVisible(page == Page::Settings);
    m_start->setEnabled(m_blockedReason.isEmpty());
    m_blocked->setVisible(page == Page::Settings && !m_blockedReason.isEmpty());
    m_cancel->setVisible(page == Page::Run && !ended);
    m_again->setVisible(page == Page::Result || (page == Page::Run && ended));
    m_save->setVisible(page == Page::Result);
    if (page != Page::Result)
        m_save->setEnabled(false);
}

void CalibrationWizard::showProgress(const CalibrationProgressView &view)
{
    m_last = view;
    m_haveProgress = true;
    m_running = !view.ended();
    if (page() != Page::Run)
        setPage(Page::Run);
    m_progress->setRange(0, std::max(view.holds, 1));
    m_progress->setValue(view.state == CalibrationProgressView::State::Done ? std::max(view.holds, 1)
                                                                            : std::min(view.hold, view.holds));
    progressChanged(view);
    updateRunStatus();
    setPage(Page::Run); // the buttons follow the state
}

void CalibrationWizard::setStartBlocked(const QString &reason)
{
    if (reason == m_blockedReason)
        return;
    m_blockedReason = reason;
    m_blocked->setText(tr("Start is not possible now: %1.").arg(reason));
    setPage(page());
}

QString CalibrationWizard::startBlockedText() const
{
    return m_blocked->isVisible() ? m_blocked->text() : QString();
}

QString CalibrationWizard::runStatusText() const
{
    return m_runStatus->text();
}

QString CalibrationWizard::resultStatusText() const
{
    return m_resultStatus->text();
}

void CalibrationWizard::updateRunStatus()
{
    using State = CalibrationProgressView::State;
    const CalibrationProgressView &v = m_last;
    QString text;
    QString colour;
    if (!m_haveProgress) {
        text = tr("Starting…");
    } else {
        switch (v.state) {
        case State::Watching:
            text = tr("Watching the plate before the first hold (%L1 s)…").arg(v.benchTimeS, 0, 'f', 1);
            break;
        case State::Running:
            text = tr("Hold %1 of %2 · %L3 s of bench time").arg(v.hold + 1).arg(v.holds).arg(v.benchTimeS, 0, 'f', 1);
            break;
        case State::Done:
            text = tr("All %1 holds taken in %L2 s of bench time.").arg(v.holds).arg(v.benchTimeS, 0, 'f', 1);
            break;
        case State::Stopped:
            text = tr("Stopped by the E-stop: %1. Nothing was written.").arg(v.failure);
            colour = QStringLiteral("#e69f00");
            break;
        case State::Failed:
            text = tr("The run failed: %1. Nothing was written.").arg(v.failure);
            colour = QStringLiteral("#e69f00");
            break;
        case State::Cancelled:
            text = tr("Cancelled (%1): the chambers hold their pressures. Nothing was written.").arg(v.failure);
            break;
        }
    }
    m_runStatus->setText(text);
    m_runStatus->setStyleSheet(colour.isEmpty() ? QString() : QStringLiteral("color: %1; font-weight: bold").arg(colour));
    QStringList notes = v.notes;
    if (m_haveProgress && !v.clearanceChecked && v.state != State::Watching)
        notes.prepend(tr("No plate is tracked: the clearance from the tissue was not checked."));
    m_notes->setText(notes.join(QLatin1Char('\n')));
    m_notes->setVisible(!notes.isEmpty());
}

void CalibrationWizard::showResultPage(bool canSave)
{
    m_running = false;
    setResultStatus(canSave ? tr("Not saved yet: Save as… writes a new bench profile (never the one the console "
                                 "was started with).")
                            : QString(),
                    false);
    setPage(Page::Result);
    m_save->setEnabled(canSave);
}

void CalibrationWizard::setResultStatus(const QString &text, bool error)
{
    m_resultStatus->setText(text);
    m_resultStatus->setStyleSheet(error ? QStringLiteral("color: #e69f00; font-weight: bold") : QString());
    m_resultStatus->setVisible(!text.isEmpty());
}

void CalibrationWizard::setRunTitle(const QString &text)
{
    m_runTitle->setText(text);
}

bool CalibrationWizard::saveEnabled() const
{
    return m_save->isVisible() && m_save->isEnabled();
}

void CalibrationWizard::chooseFile()
{
    // Not modal either: the E-stop stays live while a file is chosen.
    auto *dialog = new QFileDialog(this, tr("Save the calibrated bench profile"), proposedFileName(),
                                   tr("Bench profile (*.json)"));
    dialog->setObjectName(QStringLiteral("saveProfileDialog"));
    dialog->setAcceptMode(QFileDialog::AcceptSave);
    dialog->setDefaultSuffix(QStringLiteral("json"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowModality(Qt::NonModal);
    connect(dialog, &QFileDialog::fileSelected, this, &CalibrationWizard::saveTo);
    dialog->show();
}

void CalibrationWizard::saveTo(const QString &path)
{
    if (!saveEnabled() || path.isEmpty())
        return;
    emit saveRequested(path);
}

void CalibrationWizard::showSaved(const QString &path)
{
    setResultStatus(tr("Saved to %1. Start the console with it (--profile) to use it.").arg(path), false);
}

void CalibrationWizard::showSaveError(const QString &message)
{
    setResultStatus(tr("Not saved: %1").arg(message), true);
}

void CalibrationWizard::retranslate()
{
    m_start->setText(tr("&Start"));
    m_cancel->setText(tr("&Cancel run"));
    m_cancel->setToolTip(tr("End the run where it is: the chambers hold their pressures"));
    m_again->setText(tr("&Run again"));
    m_save->setText(tr("Save &as…"));
    m_close->setText(tr("C&lose"));
    m_estop->setText(tr("E-STOP", "the emergency stop button: large, at most two short lines"));
    m_estop->setToolTip(tr("Stop every pump now (Esc), from any state"));
    if (!m_blockedReason.isEmpty())
        m_blocked->setText(tr("Start is not possible now: %1.").arg(m_blockedReason));
    updateRunStatus();
}

void CalibrationWizard::keyPressEvent(QKeyEvent *event)
{
    // Esc is the E-stop, here as everywhere in the console; it never closes the wizard (whose
    // run page must go on to say how the run ended).
    if (event->key() == Qt::Key_Escape) {
        emit emergencyStopRequested();
        event->accept();
        return;
    }
    QDialog::keyPressEvent(event);
}

void CalibrationWizard::closeEvent(QCloseEvent *event)
{
    if (m_running)
        emit cancelRequested();
    QDialog::closeEvent(event);
}

void CalibrationWizard::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange)
        retranslate();
    QDialog::changeEvent(event);
}

} // namespace coil::ui
