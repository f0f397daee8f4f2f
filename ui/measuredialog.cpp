// SPDX-License-Identifier: BSD-3-Clause
#include "measuredialog.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QScrollArea>
#include <QTableWidget>
#include <QVBoxLayout>

namespace coil::ui {

namespace {

QTableWidgetItem *cell(const QString &text)
{
    auto *item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    return item;
}

QString mm(double v, int decimals = 2)
{
    return QString::number(v, 'f', decimals);
}

} // namespace

MeasureDialog::MeasureDialog(QWidget *parent) : QDialog(parent)
{
    setObjectName(QStringLiteral("measureDialog"));
    setWindowTitle(tr("Measure implants"));
    auto *layout = new QVBoxLayout(this);
    auto *form = new QFormLayout;
    auto fileRow = [&](QLineEdit *&edit, const char *name, const QString &filter, const QString &placeholder) {
        auto *row = new QHBoxLayout;
        edit = new QLineEdit;
        edit->setObjectName(QLatin1String(name));
        edit->setPlaceholderText(placeholder);
        auto *browse = new QPushButton(tr("Open…"));
        connect(browse, &QPushButton::clicked, this, [this, edit, filter] {
            const QString path = QFileDialog::getOpenFileName(this, tr("Open"), edit->text(), filter);
            if (!path.isEmpty())
                edit->setText(path);
        });
        row->addWidget(edit, 1);
        row->addWidget(browse);
        return row;
    };
    form->addRow(tr("Photo"), fileRow(m_image, "measureImage", tr("Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp)"),
                                      tr("a top view of the plate with the ArUco marker")));
    m_marker = new QDoubleSpinBox;
    m_marker->setObjectName(QStringLiteral("markerSide"));
    m_marker->setRange(1.0, 500.0);
    m_marker->setDecimals(2);
    m_marker->setValue(20.0);
    m_marker->setSuffix(tr(" mm"));
    form->addRow(tr("Marker side"), m_marker);
    form->addRow(tr("Plan targets"), fileRow(m_targets, "measureTargets", tr("Targets (*.json)"),
                                             tr("optional: targets from the plan (coilpilot.targets/1)")));
    form->addRow(tr("Calibration"), fileRow(m_calibration, "measureCalibration", tr("Calibration (*.json)"),
                                            tr("optional: the camera's calibration (coilpilot.camera/1)")));
    layout->addLayout(form);
    m_measure = new QPushButton(tr("Measure"));
    m_measure->setObjectName(QStringLiteral("measureButton"));
    connect(m_measure, &QPushButton::clicked, this, [this] { measure(request()); });
    layout->addWidget(m_measure, 0, Qt::AlignLeft);

    m_overlay = new QLabel(tr("No photo measured yet."));
    m_overlay->setObjectName(QStringLiteral("measureOverlay"));
    m_overlay->setAlignment(Qt::AlignCenter);
    auto *scroll = new QScrollArea;
    scroll->setWidget(m_overlay);
    scroll->setWidgetResizable(true);
    scroll->setMinimumHeight(320);
    layout->addWidget(scroll, 3);
    m_summary = new QLabel;
    m_summary->setObjectName(QStringLiteral("measureSummary"));
    m_summary->setWordWrap(true);
    m_summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(m_summary);
    m_session = new QLabel;
    m_session->setObjectName(QStringLiteral("measureSession"));
    m_session->setWordWrap(true);
    layout->addWidget(m_session);
    m_table = new QTableWidget(0, 5);
    m_table->setObjectName(QStringLiteral("measureTable"));
    m_table->setHorizontalHeaderLabels(
        {tr("Anchor"), tr("Target"), tr("Error (mm)"), tr("Anchor x, y (mm)"), tr("Target x, y (mm)")});
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->verticalHeader()->hide();
    m_table->setMinimumHeight(140);
    layout->addWidget(m_table, 1);

    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    m_saveReport = buttons->addButton(tr("Save report…"), QDialogButtonBox::ActionRole);
    m_saveReport->setObjectName(QStringLiteral("saveMeasureReport"));
    m_saveOverlay = buttons->addButton(tr("Save overlay…"), QDialogButtonBox::ActionRole);
    m_saveOverlay->setObjectName(QStringLiteral("saveMeasureOverlay"));
    m_saveReport->setEnabled(false);
    m_saveOverlay->setEnabled(false);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_saveReport, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Save report"), QStringLiteral("measurement.json"),
                                                          tr("JSON (*.json)"));
        if (!path.isEmpty())
            emit saveReportRequested(path);
    });
    connect(m_saveOverlay, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Save overlay"), QStringLiteral("overlay.png"),
                                                          tr("PNG (*.png)"));
        if (!path.isEmpty())
            emit saveOverlayRequested(path);
    });
    layout->addWidget(buttons);
    resize(900, 860);
}

MeasureRequestView MeasureDialog::request() const
{
    return {m_image->text().trimmed(), m_marker->value(), m_targets->text().trimmed(),
            m_calibration->text().trimmed()};
}

void MeasureDialog::setBusy(bool busy)
{
    m_busy = busy;
    m_measure->setEnabled(!busy);
    m_measure->setText(busy ? tr("Measuring…") : tr("Measure"));
}

void MeasureDialog::measure(const MeasureRequestView &r)
{
    m_image->setText(r.imagePath);
    m_marker->setValue(r.markerSideMm);
    m_targets->setText(r.targetsPath);
    m_calibration->setText(r.calibrationPath);
    if (r.imagePath.isEmpty()) {
        showError(tr("Choose a photo of the plate first."));
        return;
    }
    setBusy(true);
    emit measureRequested(r);
}

void MeasureDialog::showResult(const MeasurementView &view)
{
    setBusy(false);
    m_overlay->setPixmap(QPixmap::fromImage(view.overlay.scaledToWidth(std::min(view.overlay.width(), 860),
                                                                        Qt::SmoothTransformation)));
    m_summary->setProperty("severity", QString());
    m_summary->setText(tr("%1 anchors and %2 targets (%3). Error mean %4 mm, median %5, min %6, max %7; "
                          "%8 anchors unmatched.")
                           .arg(view.anchorsFound)
                           .arg(view.targetsFound)
                           .arg(view.targetsFromPlan ? tr("targets from the plan") : tr("targets from the photo"))
                           .arg(mm(view.meanErrorMm), mm(view.medianErrorMm), mm(view.minErrorMm), mm(view.maxErrorMm))
                           .arg(view.unmatchedAnchors));
    m_table->setRowCount(int(view.rows.size()));
    for (int i = 0; i < int(view.rows.size()); ++i) {
        const auto &r = view.rows[std::size_t(i)];
        m_table->setItem(i, 0, cell(QString::number(r.anchor)));
        m_table->setItem(i, 1, cell(QStringLiteral("T%1").arg(r.target)));
        m_table->setItem(i, 2, cell(mm(r.errorMm, 3)));
        m_table->setItem(i, 3, cell(mm(r.anchorXMm) + QStringLiteral(", ") + mm(r.anchorYMm)));
        m_table->setItem(i, 4, cell(mm(r.targetXMm) + QStringLiteral(", ") + mm(r.targetYMm)));
    }
    m_saveReport->setEnabled(true);
    m_saveOverlay->setEnabled(true);
}

void MeasureDialog::showError(const QString &message)
{
    setBusy(false);
    m_summary->setProperty("severity", QStringLiteral("warning"));
    m_summary->setText(message);
    m_table->setRowCount(0);
    m_overlay->setPixmap({});
    m_overlay->setText(tr("No measurement."));
    m_saveReport->setEnabled(false);
    m_saveOverlay->setEnabled(false);
}

void MeasureDialog::setSessionNote(const QString &text)
{
    m_session->setText(text);
}

} // namespace coil::ui
