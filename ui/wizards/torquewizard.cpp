// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/torquewizard.h"
#include "ui/theme.h"

#include "ui/wizards/calibrationwizard.h"
#include "ui/wizards/torqueplot.h"

#include <QButtonGroup>
#include <QCloseEvent>
#include <QDoubleSpinBox>
#include <QEvent>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QLocale>
#include <QPushButton>
#include <QRadioButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace coil::ui {

namespace {

QPushButton *button(const char *name, QWidget *parent)
{
    auto *b = new QPushButton(parent);
    b->setObjectName(QLatin1String(name));
    b->setAutoDefault(false); // Enter must not capture or save
    return b;
}

QString number(double v, int decimals)
{
    // In the locale of the moment (a decimal comma in German and Spanish); never "-0.000".
    if (!std::isfinite(v))
        return QStringLiteral("–");
    if (std::abs(v) < 0.5 * std::pow(10.0, -decimals))
        v = 0.0;
    return QLocale().toString(v, 'f', decimals);
}

} // namespace

TorqueWizard::TorqueWizard(bool simulatedReference, double maxFixtureNmm, double preloadNmm, QWidget *parent)
    : QDialog(parent)
    , m_simulated(simulatedReference)
    , m_preloadNmm(preloadNmm)
    , m_captureBox(new QGroupBox(this))
    , m_fromSim(new QRadioButton(this))
    , m_fromTyped(new QRadioButton(this))
    , m_fromFile(new QRadioButton(this))
    , m_referenceGroup(new QButtonGroup(this))
    , m_fixtureLabel(new QLabel(this))
    , m_fixture(new QDoubleSpinBox(this))
    , m_typedLabel(new QLabel(this))
    , m_typed(new QDoubleSpinBox(this))
    , m_file(new QLineEdit(this))
    , m_browse(button("browseReference", this))
    , m_capture(button("captureHold", this))
    , m_captureStatus(new QLabel(this))
    , m_table(new QTableWidget(0, 6, this))
    , m_delete(button("deletePair", this))
    , m_degreeLabel(new QLabel(this))
    , m_degree(new QSpinBox(this))
    , m_fit(new QLabel(this))
    , m_plot(new TorquePlot(this))
    , m_resultStatus(new QLabel(this))
    , m_save(button("saveProfile", this))
    , m_close(button("closeWizard", this))
    , m_estop(emergencyStopButton(this))
{
    // Not modal: the console's E-stop and its Esc stay live while this is open.
    setModal(false);
    setWindowModality(Qt::NonModal);
    setObjectName(QStringLiteral("torqueWizard"));
    m_fromSim->setObjectName(QStringLiteral("referenceSimulated"));
    m_fromTyped->setObjectName(QStringLiteral("referenceTyped"));
    m_fromFile->setObjectName(QStringLiteral("referenceFile"));
    m_referenceGroup->addButton(m_fromSim, int(TorqueCaptureIntent::Reference::Simulated));
    m_referenceGroup->addButton(m_fromTyped, int(TorqueCaptureIntent::Reference::Typed));
    m_referenceGroup->addButton(m_fromFile, int(TorqueCaptureIntent::Reference::File));
    m_fromSim->setVisible(m_simulated);
    (m_simulated ? m_fromSim : m_fromTyped)->setChecked(true);
    m_fixture->setObjectName(QStringLiteral("fixtureNmm"));
    m_fixture->setRange(-maxFixtureNmm, maxFixtureNmm);
    m_fixture->setDecimals(2);
    m_fixture->setSingleStep(0.5);
    m_fixture->setSuffix(QStringLiteral(" N·mm"));
    m_typed->setObjectName(QStringLiteral("typedNmm"));
    m_typed->setRange(-1000.0, 1000.0);
    m_typed->setDecimals(3);
    m_typed->setSingleStep(0.1);
    m_typed->setSuffix(QStringLiteral(" N·mm"));
    m_file->setObjectName(QStringLiteral("referencePath"));
    m_captureStatus->setObjectName(QStringLiteral("captureStatus"));
    m_captureStatus->setWordWrap(true);
    m_table->setObjectName(QStringLiteral("torquePairs"));
    m_table->setSelectionBehavior(QAbstractItemView::SelectRows);
    m_table->setSelectionMode(QAbstractItemView::SingleSelection);
    m_table->setEditTriggers(QAbstractItemView::NoEditTriggers);
    m_table->verticalHeader()->setVisible(false);
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_table->horizontalHeader()->setSectionResizeMode(5, QHeaderView::Stretch);
    m_degree->setObjectName(QStringLiteral("degree"));
    m_degree->setRange(1, 3);
    m_degree->setValue(2);
    m_fit->setObjectName(QStringLiteral("fitSummary"));
    m_fit->setWordWrap(true);
    m_fit->setTextInteractionFlags(Qt::TextSelectableByMouse);
    m_resultStatus->setObjectName(QStringLiteral("resultStatus"));
    m_resultStatus->setWordWrap(true);
    m_resultStatus->setTextInteractionFlags(Qt::TextSelectableByMouse);

    auto *captureLayout = new QGridLayout(m_captureBox);
    captureLayout->addWidget(m_fromSim, 0, 0);
    captureLayout->addWidget(m_fixtureLabel, 0, 1);
    captureLayout->addWidget(m_fixture, 0, 2);
    captureLayout->addWidget(m_fromTyped, 1, 0);
    captureLayout->addWidget(m_typedLabel, 1, 1);
    captureLayout->addWidget(m_typed, 1, 2);
    captureLayout->addWidget(m_fromFile, 2, 0);
    captureLayout->addWidget(m_file, 2, 1);
    captureLayout->addWidget(m_browse, 2, 2);
    captureLayout->addWidget(m_capture, 3, 0);
    captureLayout->addWidget(m_captureStatus, 3, 1, 1, 2);
    captureLayout->setColumnStretch(1, 1);

    auto *left = new QVBoxLayout;
    left->addWidget(m_captureBox);
    left->addWidget(m_table, 1);
    auto *tableButtons = new QHBoxLayout;
    tableButtons->addWidget(m_delete);
    tableButtons->addStretch(1);
    tableButtons->addWidget(m_degreeLabel);
    tableButtons->addWidget(m_degree);
    left->addLayout(tableButtons);
    auto *right = new QVBoxLayout;
    right->addWidget(m_plot, 1);
    right->addWidget(m_fit);
    auto *body = new QHBoxLayout;
    body->addLayout(left, 5);
    body->addLayout(right, 4);

    auto *layout = new QVBoxLayout(this);
    layout->addLayout(body, 1);
    layout->addWidget(m_resultStatus);
    auto *buttons = new QHBoxLayout;
    buttons->addWidget(m_save);
    buttons->addStretch(1);
    buttons->addWidget(m_close);
    buttons->insertWidget(0, m_estop); // it may cover the console's E-STOP: it carries its own
    layout->addLayout(buttons);

    connect(m_referenceGroup, &QButtonGroup::idToggled, this, [this](int, bool on) {
        if (on)
            updateReferenceWidgets();
    });
    connect(m_capture, &QPushButton::clicked, this, &TorqueWizard::capture);
    connect(m_browse, &QPushButton::clicked, this, &TorqueWizard::chooseReferenceFile);
    connect(m_delete, &QPushButton::clicked, this, &TorqueWizard::deleteSelectedPair);
    connect(m_table, &QTableWidget::itemSelectionChanged, this, &TorqueWizard::updateButtons);
    connect(m_degree, &QSpinBox::valueChanged, this, &TorqueWizard::degreeChanged);
    connect(m_save, &QPushButton::clicked, this, &TorqueWizard::chooseSaveFile);
    connect(m_close, &QPushButton::clicked, this, &QWidget::close);
    connect(m_estop, &QPushButton::pressed, this, &TorqueWizard::emergencyStopRequested);

    m_result.degree = m_degree->value();
    m_result.preloadNmm = m_preloadNmm;
    m_plot->setResult(m_result);
    retranslate();
    updateReferenceWidgets();
    resize(sizeOnScreen(this, QSize(1200, 640)));
}

TorqueCaptureIntent::Reference TorqueWizard::reference() const
{
    return TorqueCaptureIntent::Reference(m_referenceGroup->checkedId());
}

void TorqueWizard::setReference(TorqueCaptureIntent::Reference reference)
{
    if (reference == TorqueCaptureIntent::Reference::Simulated && !m_simulated)
        return;
    m_referenceGroup->button(int(reference))->setChecked(true);
}

void TorqueWizard::setFixtureNmm(double nmm)
{
    m_fixture->setValue(nmm);
}

void TorqueWizard::setTypedNmm(double nmm)
{
    m_typed->setValue(nmm);
}

void TorqueWizard::setReferenceFile(const QString &path)
{
    m_file->setText(path);
}

int TorqueWizard::degree() const
{
    return m_degree->value();
}

void TorqueWizard::setDegree(int degree)
{
    m_degree->setValue(degree);
}

void TorqueWizard::updateReferenceWidgets()
{
    const auto r = reference();
    m_fixtureLabel->setVisible(m_simulated);
    m_fixture->setVisible(m_simulated);
    m_fixture->setEnabled(r == TorqueCaptureIntent::Reference::Simulated);
    m_typed->setEnabled(r == TorqueCaptureIntent::Reference::Typed);
    m_file->setEnabled(r == TorqueCaptureIntent::Reference::File);
    m_browse->setEnabled(r == TorqueCaptureIntent::Reference::File);
    updateButtons();
}

void TorqueWizard::updateButtons()
{
    m_capture->setEnabled(!m_capturing);
    m_delete->setEnabled(!m_table->selectedItems().isEmpty());
    m_save->setEnabled(saveEnabled());
}

bool TorqueWizard::saveEnabled() const
{
    return m_result.fitted && m_result.refusal.isEmpty() && !m_capturing;
}

void TorqueWizard::capture()
{
    if (m_capturing)
        return;
    TorqueCaptureIntent intent;
    intent.reference = reference();
    intent.fixtureNmm = m_fixture->value();
    intent.typedNmm = m_typed->value();
    intent.filePath = m_file->text().trimmed();
    if (intent.reference == TorqueCaptureIntent::Reference::File && intent.filePath.isEmpty()) {
        captureFailed(tr("choose the reference file first"));
        return;
    }
    m_capturing = true;
    m_captureFailedLast = false;
    setStatus(m_captureStatus, tr("Capturing: the handle settles, then its counts are averaged over a steady hold…"),
              false);
    updateButtons();
    emit captureRequested(intent);
}

void TorqueWizard::captureFailed(const QString &message)
{
    m_capturing = false;
    m_captureFailedLast = true;
    m_captureError = message;
    setStatus(m_captureStatus, tr("Not captured: %1").arg(message), true);
    updateButtons();
}

void TorqueWizard::showResult(const TorqueResultView &view)
{
    const bool added = view.pairs.size() > m_result.pairs.size();
    m_result = view;
    if (m_capturing && added) {
        const auto &p = view.pairs.back();
        setStatus(m_captureStatus,
                  tr("Captured: %1 ± %2 counts at %3 N·mm.")
                      .arg(number(p.counts, 1), number(p.countsSpread, 2), number(p.torqueNmm, 3)),
                  false);
    }
    if (added)
        m_capturing = false;
    fillTable();
    fillFit();
    m_plot->setResult(view);
    updateButtons();
}

void TorqueWizard::deleteSelectedPair()
{
    const auto rows = m_table->selectionModel() ? m_table->selectionModel()->selectedRows() : QModelIndexList{};
    if (rows.isEmpty())
        return;
    emit deletePairRequested(rows.front().row());
}

void TorqueWizard::fillTable()
{
    const int selected = m_table->currentRow();
    m_table->setRowCount(int(m_result.pairs.size()));
    for (int row = 0; row < int(m_result.pairs.size()); ++row) {
        const auto &p = m_result.pairs[std::size_t(row)];
        const QString source = p.reference == TorqueCaptureIntent::Reference::Simulated ? tr("sensor")
                               : p.reference == TorqueCaptureIntent::Reference::File    ? tr("file")
                                                                                         : tr("typed");
        const QString cells[] = {number(p.counts, 1),    number(p.countsSpread, 2), number(p.torqueNmm, 3),
                                 number(p.torqueSpreadNmm, 3), number(p.residualNmm, 3), source};
        for (int col = 0; col < 6; ++col) {
            auto *item = new QTableWidgetItem(cells[col]);
            item->setTextAlignment(col < 5 ? Qt::AlignRight | Qt::AlignVCenter : Qt::AlignLeft | Qt::AlignVCenter);
            m_table->setItem(row, col, item);
        }
    }
    if (selected >= 0 && selected < m_table->rowCount())
        m_table->selectRow(selected);
    else
        m_table->clearSelection();
}

void TorqueWizard::fillFit()
{
    const TorqueResultView &v = m_result;
    QStringList lines;
    if (v.fitted) {
        lines << tr("Degree %1 over %2 pairs: RMS residual %3 N·mm, max %4 N·mm; monotonic over the range.")
                     .arg(v.degree)
                     .arg(v.pairs.size())
                     .arg(number(v.rmsNmm, 3), number(v.maxNmm, 3));
        const bool covers = v.rangeFromNmm <= v.preloadNmm && v.preloadNmm <= v.rangeToNmm;
        lines << (covers ? tr("The range, %1 to %2 N·mm, covers the tissue preload (%3 N·mm).")
                         : tr("The range, %1 to %2 N·mm, does not cover the tissue preload (%3 N·mm)."))
                     .arg(number(v.rangeFromNmm, 2), number(v.rangeToNmm, 2), number(v.preloadNmm, 1));
    } else if (v.pairs.empty()) {
        lines << tr("No pairs yet: capture holds from no torque to past the tissue preload (%1 N·mm).")
                     .arg(number(v.preloadNmm, 1));
    }
    if (!v.refusal.isEmpty())
        lines << tr("Cannot save: %1").arg(v.refusal);
    m_fit->setText(lines.join(QLatin1Char('\n')));
    QPalette palette = m_fit->palette();
    palette.setColor(QPalette::WindowText, v.refusal.isEmpty() || v.pairs.empty() ? QColor(Qt::black) : QColor(0xB0, 0x30, 0x00));
    m_fit->setPalette(palette);
}

QString TorqueWizard::fitText() const
{
    return m_fit->text();
}

QString TorqueWizard::captureStatusText() const
{
    return m_captureStatus->text();
}

QString TorqueWizard::resultStatusText() const
{
    return m_resultStatus->text();
}

void TorqueWizard::setStatus(QLabel *label, const QString &text, bool error)
{
    label->setText(text);
    QPalette palette = label->palette();
    palette.setColor(QPalette::WindowText, error ? QColor(0xB0, 0x30, 0x00) : QColor(Qt::black));
    label->setPalette(palette);
}

void TorqueWizard::chooseReferenceFile()
{
    // Not modal either: the E-stop stays live while a file is chosen.
    auto *dialog = new QFileDialog(this, tr("The reference sensor's log"), m_file->text(),
                                   tr("Reference log (timeS,torqueNmm) (*.csv);;All files (*)"));
    dialog->setObjectName(QStringLiteral("referenceFileDialog"));
    dialog->setFileMode(QFileDialog::ExistingFile);
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowModality(Qt::NonModal);
    connect(dialog, &QFileDialog::fileSelected, this, &TorqueWizard::setReferenceFile);
    dialog->show();
}

void TorqueWizard::chooseSaveFile()
{
    auto *dialog = new QFileDialog(this, tr("Save the calibrated bench profile"),
                                   QStringLiteral("torque-calibrated.json"), tr("Bench profile (*.json)"));
    dialog->setObjectName(QStringLiteral("saveProfileDialog"));
    dialog->setAcceptMode(QFileDialog::AcceptSave);
    dialog->setDefaultSuffix(QStringLiteral("json"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowModality(Qt::NonModal);
    connect(dialog, &QFileDialog::fileSelected, this, &TorqueWizard::saveTo);
    dialog->show();
}

void TorqueWizard::saveTo(const QString &path)
{
    if (!saveEnabled() || path.isEmpty())
        return;
    emit saveRequested(path);
}

void TorqueWizard::showSaved(const QString &path)
{
    setStatus(m_resultStatus, tr("Saved to %1. Start the console with it (--profile) to use it.").arg(path), false);
}

void TorqueWizard::showSaveError(const QString &message)
{
    setStatus(m_resultStatus, tr("Not saved: %1").arg(message), true);
}

void TorqueWizard::retranslate()
{
    setWindowTitle(tr("Calibrate the torque handle"));
    m_captureBox->setTitle(tr("Capture a hold"));
    m_fromSim->setText(tr("Simulated reference sensor"));
    m_fromSim->setToolTip(tr("The simulator's fixture holds the torque below; its reference sensor reads it"));
    m_fixtureLabel->setText(tr("Fixture torque:"));
    m_fromTyped->setText(tr("Typed value"));
    m_typedLabel->setText(tr("Reference reads:"));
    m_fromFile->setText(tr("Reference file"));
    m_file->setPlaceholderText(tr("a log of timeS,torqueNmm rows: their mean"));
    m_browse->setText(tr("&Browse…"));
    m_capture->setText(tr("&Capture"));
    m_capture->setToolTip(tr("Let the handle settle for 0.3 s, then average its counts over 0.5 s"));
    m_table->setHorizontalHeaderLabels({tr("Counts"), tr("± counts"), tr("Reference (N·mm)"), tr("± N·mm"),
                                        tr("Residual (N·mm)"), tr("Source")});
    m_delete->setText(tr("&Delete pair"));
    m_degreeLabel->setText(tr("Degree:"));
    m_save->setText(tr("Save &as…"));
    m_close->setText(tr("C&lose"));
    m_estop->setText(tr("E-STOP", "the emergency stop button: large, at most two short lines"));
    m_estop->setToolTip(tr("Stop every pump now (Esc), from any state"));
    if (m_captureFailedLast)
        setStatus(m_captureStatus, tr("Not captured: %1").arg(m_captureError), true);
    fillTable();
    fillFit();
}

void TorqueWizard::keyPressEvent(QKeyEvent *event)
{
    // Esc is the E-stop, here as everywhere in the console; it never closes the wizard.
    if (event->key() == Qt::Key_Escape) {
        emit emergencyStopRequested();
        event->accept();
        return;
    }
    QDialog::keyPressEvent(event);
}

void TorqueWizard::closeEvent(QCloseEvent *event)
{
    emit closed();
    QDialog::closeEvent(event);
}

void TorqueWizard::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange)
        retranslate();
    QDialog::changeEvent(event);
}

} // namespace coil::ui
