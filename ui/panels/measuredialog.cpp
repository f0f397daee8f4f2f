// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/measuredialog.h"
#include "ui/theme.h"

#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QCheckBox>
#include <QEvent>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPainter>
#include <QPushButton>
#include <QScrollArea>
#include <QStackedWidget>
#include <QTabWidget>
#include <QTableWidget>
#include <QVBoxLayout>

namespace coil::ui {

namespace {

/// An image drawn whole in the space it is given, its aspect kept (never enlarged past its
/// pixels): the diagnostics' photos open fitted to the window, not at 1:1 with only a corner
/// of a 12 MP top view in sight.
class FittedImage final : public QWidget {
public:
    explicit FittedImage(const QImage &image) : m_image(image) { setMinimumSize(160, 120); }
    /// Where the image is drawn, in the widget.
    QRect drawnRect() const
    {
        if (m_image.isNull())
            return {};
        const QSize fitted = m_image.size().scaled(size(), Qt::KeepAspectRatio).boundedTo(m_image.size());
        return QRect(QPoint((width() - fitted.width()) / 2, (height() - fitted.height()) / 2), fitted);
    }

protected:
    void paintEvent(QPaintEvent *) override
    {
        QPainter painter(this);
        painter.setRenderHint(QPainter::SmoothPixmapTransform);
        painter.drawImage(drawnRect(), m_image);
    }

private:
    QImage m_image;
};


QTableWidgetItem *cell(const QString &text)
{
    auto *item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    return item;
}

QString mm(double v, int decimals = 2)
{
    return QLocale().toString(v, 'f', decimals);
}

} // namespace

MeasureDialog::MeasureDialog(QWidget *parent) : QDialog(parent)
{
    setObjectName(QStringLiteral("measureDialog"));
    auto *layout = new QVBoxLayout(this);
    auto *form = new QFormLayout;
    // The filter is asked for when the button is pressed: in the language of that moment.
    auto fileRow = [&](const char *name, QString (*filter)()) {
        auto *row = new QHBoxLayout;
        FileRow r{new QLabel, new QLineEdit, new QPushButton};
        r.edit->setObjectName(QLatin1String(name));
        connect(r.browse, &QPushButton::clicked, this, [this, edit = r.edit, filter] {
            const QString path = QFileDialog::getOpenFileName(this, tr("Open"), edit->text(), filter());
            if (!path.isEmpty())
                edit->setText(path);
        });
        row->addWidget(r.edit, 1);
        row->addWidget(r.browse);
        form->addRow(r.label, row);
        return r;
    };
    m_image = fileRow("measureImage", [] { return tr("Images (*.png *.jpg *.jpeg *.tif *.tiff *.bmp)"); });
    m_marker = new QDoubleSpinBox;
    m_marker->setObjectName(QStringLiteral("markerSide"));
    m_marker->setRange(1.0, 500.0);
    m_marker->setDecimals(2);
    m_marker->setValue(20.0);
    m_markerLabel = new QLabel;
    form->addRow(m_markerLabel, m_marker);
    m_targets = fileRow("measureTargets", [] { return tr("Targets (*.json)"); });
    m_calibration = fileRow("measureCalibration", [] { return tr("Calibration (*.json)"); });
    layout->addLayout(form);
    m_measure = new QPushButton;
    m_measure->setObjectName(QStringLiteral("measureButton"));
    connect(m_measure, &QPushButton::clicked, this, [this] { measure(request()); });
    layout->addWidget(m_measure, 0, Qt::AlignLeft);

    m_overlay = new QLabel;
    m_overlay->setObjectName(QStringLiteral("measureOverlay"));
    m_overlay->setAlignment(Qt::AlignCenter);
    auto *scroll = new QScrollArea;
    scroll->setWidget(m_overlay);
    scroll->setWidgetResizable(true);
    scroll->setMinimumHeight(280); // the dialog within a 768 px screen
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
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->verticalHeader()->hide();
    m_table->setMinimumHeight(140);
    layout->addWidget(m_table, 1);

    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    m_saveReport = buttons->addButton(QString(), QDialogButtonBox::ActionRole);
    m_saveReport->setObjectName(QStringLiteral("saveMeasureReport"));
    m_saveOverlay = buttons->addButton(QString(), QDialogButtonBox::ActionRole);
    m_saveOverlay->setObjectName(QStringLiteral("saveMeasureOverlay"));
    m_showDiagnostics = buttons->addButton(QString(), QDialogButtonBox::ActionRole);
    m_showDiagnostics->setObjectName(QStringLiteral("showMeasureDiagnostics"));
    m_showDiagnostics->setEnabled(false);
    connect(m_showDiagnostics, &QPushButton::clicked, this, [this] { showDiagnostics(); });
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
    retranslate();
    resize(sizeOnScreen(this, QSize(900, 860)));
}

void MeasureDialog::retranslate()
{
    setWindowTitle(tr("Measure implants"));
    m_image.label->setText(tr("Photo"));
    m_image.edit->setPlaceholderText(tr("a top view of the plate with the ArUco marker"));
    m_markerLabel->setText(tr("Marker side"));
    m_marker->setSuffix(tr(" mm"));
    m_targets.label->setText(tr("Plan targets"));
    m_targets.edit->setPlaceholderText(tr("optional: targets from the plan (coilpilot.targets/1)"));
    m_calibration.label->setText(tr("Calibration"));
    m_calibration.edit->setPlaceholderText(tr("optional: the camera's calibration (coilpilot.camera/1)"));
    for (QPushButton *browse : {m_image.browse, m_targets.browse, m_calibration.browse})
        browse->setText(tr("Open…"));
    m_measure->setText(m_busy ? tr("Measuring…") : tr("Measure"));
    m_table->setHorizontalHeaderLabels(
        {tr("Anchor"), tr("Target"), tr("Error (mm)"), tr("Anchor x, y (mm)"), tr("Target x, y (mm)")});
    m_saveReport->setText(tr("Save report…"));
    m_saveOverlay->setText(tr("Save overlay…"));
    m_showDiagnostics->setText(tr("Show diagnostics…"));
    if (m_implanted > 0)
        m_session->setText(tr("Anchors implanted in this session: %1. The measurement is kept with them.")
                               .arg(m_implanted));
    else if (m_implanted == 0)
        m_session->setText(tr("No anchors implanted in this session yet."));
    showSummary();
}

void MeasureDialog::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange)
        retranslate();
    QDialog::changeEvent(event);
}

MeasureRequestView MeasureDialog::request() const
{
    return {m_image.edit->text().trimmed(), m_marker->value(), m_targets.edit->text().trimmed(),
            m_calibration.edit->text().trimmed()};
}

void MeasureDialog::setBusy(bool busy)
{
    m_busy = busy;
    m_measure->setEnabled(!busy);
    m_measure->setText(busy ? tr("Measuring…") : tr("Measure"));
}

void MeasureDialog::measure(const MeasureRequestView &r)
{
    m_image.edit->setText(r.imagePath);
    m_marker->setValue(r.markerSideMm);
    m_targets.edit->setText(r.targetsPath);
    m_calibration.edit->setText(r.calibrationPath);
    if (r.imagePath.isEmpty()) {
        showError(tr("Choose a photo of the plate first."));
        return;
    }
    m_diagnostics.reset();
    m_showDiagnostics->setEnabled(false);
    setBusy(true);
    emit measureRequested(r);
}

void MeasureDialog::showResult(const MeasurementView &view)
{
    setBusy(false);
    m_result = view;
    m_error.clear();
    m_overlay->setPixmap(QPixmap::fromImage(view.overlay.scaledToWidth(std::min(view.overlay.width(), 860),
                                                                        Qt::SmoothTransformation)));
    showSummary();
    m_saveReport->setEnabled(true);
    m_saveOverlay->setEnabled(true);
}

void MeasureDialog::showError(const QString &message)
{
    setBusy(false);
    m_result.reset();
    m_error = message;
    m_overlay->setPixmap({});
    showSummary();
    m_saveReport->setEnabled(false);
    m_saveOverlay->setEnabled(false);
}

void MeasureDialog::showSummary()
{
    if (!m_result) {
        m_summary->setProperty("severity", m_error.isEmpty() ? QString() : QStringLiteral("warning"));
        m_summary->setText(m_error);
        m_table->setRowCount(0);
        m_overlay->setText(m_error.isEmpty() ? tr("No photo measured yet.") : tr("No measurement."));
        return;
    }
    const MeasurementView &view = *m_result;
    m_summary->setProperty("severity", QString());
    m_summary->setText(tr("Anchors: %1 · targets: %2 (%3). Error mean %4 mm, median %5, min %6, max %7. "
                          "Anchors unmatched: %8.")
                           .arg(view.anchorsFound)
                           .arg(view.targetsFound)
                           .arg(view.targetsFromPlan ? tr("targets from the plan") : tr("targets from the photo"))
                           .arg(mm(view.meanErrorMm), mm(view.medianErrorMm), mm(view.minErrorMm), mm(view.maxErrorMm))
                           .arg(view.unmatchedAnchors));
    m_table->setRowCount(int(view.rows.size()));
    for (int i = 0; i < int(view.rows.size()); ++i) {
        const auto &r = view.rows[std::size_t(i)];
        //: a point on the plate, x and y; German and Spanish write decimal commas, so not ", "
        const QString point = tr("%1, %2", "x, y");
        m_table->setItem(i, 0, cell(QString::number(r.anchor)));
        m_table->setItem(i, 1, cell(QStringLiteral("T%1").arg(r.target)));
        m_table->setItem(i, 2, cell(mm(r.errorMm, 3)));
        m_table->setItem(i, 3, cell(point.arg(mm(r.anchorXMm), mm(r.anchorYMm))));
        m_table->setItem(i, 4, cell(point.arg(mm(r.targetXMm), mm(r.targetYMm))));
    }
}

void MeasureDialog::setDiagnostics(const MeasureDiagnosticsView &view)
{
    m_diagnostics = view;
    m_showDiagnostics->setEnabled(true);
}

QDialog *MeasureDialog::showDiagnostics()
{
    if (!m_diagnostics)
        return nullptr;
    const MeasureDiagnosticsView &d = *m_diagnostics;
    auto *dialog = new QDialog(this);
    dialog->setObjectName(QStringLiteral("measureDiagnostics"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setWindowTitle(tr("Measurement diagnostics"));
    auto *layout = new QVBoxLayout(dialog);
    auto *summary = new QLabel(d.summary);
    summary->setObjectName(QStringLiteral("diagnosticsSummary"));
    summary->setWordWrap(true);
    summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(summary);
    auto *tabs = new QTabWidget;
    tabs->setObjectName(QStringLiteral("diagnosticsTabs"));
    // Each image fitted to the window, or at its own pixels (scrolled) when asked.
    auto imageTab = [&](const QImage &image, const char *name) {
        auto *label = new QLabel;
        label->setObjectName(QLatin1String(name));
        label->setAlignment(Qt::AlignCenter);
        label->setPixmap(QPixmap::fromImage(image));
        auto *scroll = new QScrollArea;
        scroll->setWidget(label);
        auto *fitted = new FittedImage(image);
        fitted->setObjectName(QLatin1String(name) + QStringLiteral("Fitted"));
        auto *views = new QStackedWidget;
        views->addWidget(fitted);
        views->addWidget(scroll);
        auto *actual = new QCheckBox(tr("Actual pixels (scroll)"));
        actual->setObjectName(QLatin1String(name) + QStringLiteral("Actual"));
        connect(actual, &QCheckBox::toggled, views, [views](bool on) { views->setCurrentIndex(on ? 1 : 0); });
        auto *page = new QWidget;
        auto *pageLayout = new QVBoxLayout(page);
        pageLayout->addWidget(views, 1);
        pageLayout->addWidget(actual);
        return page;
    };
    tabs->addTab(imageTab(d.candidateMap, "diagnosticsCandidateMap"), tr("Candidates"));
    tabs->addTab(imageTab(d.topView, "diagnosticsTopView"), tr("Top view"));
    auto *table = new QTableWidget(int(d.rejected.size()), 6);
    table->setObjectName(QStringLiteral("diagnosticsRejected"));
    table->setHorizontalHeaderLabels({tr("Search"), tr("Top view (px)"), tr("Plate (mm)"), tr("Area (mm²)"),
                                      tr("Contrast (grey levels)"), tr("Reason")});
    table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    table->horizontalHeader()->setStretchLastSection(true);
    table->verticalHeader()->hide();
    const QString point = tr("%1, %2", "x, y");
    for (int i = 0; i < int(d.rejected.size()); ++i) {
        const auto &r = d.rejected[std::size_t(i)];
        table->setItem(i, 0, cell(r.search));
        table->setItem(i, 1, cell(point.arg(mm(r.xPx, 1), mm(r.yPx, 1))));
        table->setItem(i, 2, cell(point.arg(mm(r.xMm), mm(r.yMm))));
        table->setItem(i, 3, cell(mm(r.areaMm2)));
        table->setItem(i, 4, cell(mm(r.contrastLevels, 1)));
        auto *reason = cell(r.reason);
        reason->setTextAlignment(Qt::AlignLeft | Qt::AlignVCenter);
        table->setItem(i, 5, reason);
    }
    tabs->addTab(table, tr("Rejected (%1)").arg(d.rejected.size()));
    layout->addWidget(tabs, 1);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Close);
    connect(buttons, &QDialogButtonBox::rejected, dialog, &QDialog::reject);
    layout->addWidget(buttons);
    dialog->resize(sizeOnScreen(dialog, QSize(900, 760)));
    dialog->show();
    return dialog;
}

void MeasureDialog::setImplantedAnchors(int count)
{
    m_implanted = count;
    retranslate();
}

} // namespace coil::ui
