// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/actuatorwizard.h"
#include "ui/theme.h"

#include "ui/wizards/actuatorplotview.h"
#include "ui/wizards/sweepplot.h"

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace coil::ui {

namespace {

QString triple(const std::array<double, 3> &v, int decimals)
{
    const QLocale locale;
    return QStringLiteral("%1 / %2 / %3")
        .arg(locale.toString(v[0], 'f', decimals), locale.toString(v[1], 'f', decimals),
             locale.toString(v[2], 'f', decimals));
}

constexpr int kFigureColumns = 8;

} // namespace

ActuatorWizard::ActuatorWizard(double ceilingKPa, double minKPa, double biasKPa, std::function<int(double)> holdsFor,
                               QWidget *parent)
    : CalibrationWizard(parent)
    , m_ceilingKPa(ceilingKPa)
    , m_minKPa(minKPa)
    , m_biasKPa(biasKPa)
    , m_holdsFor(std::move(holdsFor))
    , m_maxLabel(new QLabel(this))
    , m_max(new QDoubleSpinBox(this))
    , m_settingsText(new QLabel(this))
    , m_sweep(new SweepPlot(this))
    , m_plotView(new ActuatorPlotView(this))
    , m_summary(new QLabel(this))
    , m_table(new QTableWidget(6, 2 + kFigureColumns, this))
{
    setObjectName(QStringLiteral("actuatorWizard"));
    m_max->setObjectName(QStringLiteral("maxKPa"));
    m_max->setDecimals(1);
    m_max->setSingleStep(1.0);
    m_max->setRange(std::min(minKPa, ceilingKPa), ceilingKPa);
    m_max->setValue(std::min(60.0, ceilingKPa));
    connect(m_max, &QDoubleSpinBox::valueChanged, this, [this] { updateSettingsText(); });
    QWidget *settings = settingsPage(m_maxLabel, m_max, m_settingsText);

    setUpResult(m_summary, m_table, QStringLiteral("figuresTable"));
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    m_table->horizontalHeader()->setSectionResizeMode(1, QHeaderView::ResizeToContents);
    m_table->setHorizontalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    m_table->setMinimumHeight(270); // the six rows and the two-line header, without scrolling
    auto *result = new QWidget(this);
    auto *resultLayout = new QVBoxLayout(result);
    resultLayout->setContentsMargins(0, 0, 0, 0);
    resultLayout->addWidget(m_summary);
    resultLayout->addWidget(m_plotView);
    resultLayout->addWidget(m_table, 1);

    setPages(settings, m_sweep, result);
    resize(sizeOnScreen(this, QSize(1180, 860)));
}

double ActuatorWizard::maxKPa() const
{
    return m_max->value();
}

void ActuatorWizard::setMaxKPa(double kPa)
{
    m_max->setValue(kPa);
}

QString ActuatorWizard::settingsText() const
{
    return m_settingsText->text();
}

QString ActuatorWizard::summaryText() const
{
    return m_summary->text();
}

void ActuatorWizard::updateSettingsText()
{
    const double top = m_max->value();
    const int holds = m_holdsFor ? m_holdsFor(top) : 0;
    m_settingsText->setText(
        tr("<p><b>What will move:</b> all three chambers inflate together from deflated up to %L1 kPa and back "
           "down, then each chamber alone and then each pair from %L2 kPa up to %L1 kPa and back, the others held "
           "at %L2 kPa: "
           "%3 holds, each waited out and averaged over the tracked tip. The robot bends as far as the sweep "
           "takes it: keep the workspace clear.</p>"
           "<p>With a plate tracked, the sweep stops short of its swept volume. The sweep never goes above the "
           "ceiling, %L4 kPa. Esc or the E-STOP stops everything at once.</p>")
            .arg(top, 0, 'f', 1)
            .arg(m_biasKPa, 0, 'f', 1)
            .arg(holds)
            .arg(m_ceilingKPa, 0, 'f', 1));
}

void ActuatorWizard::start()
{
    m_haveResult = false;
    m_sweep->setMaxKPa(m_max->value());
    m_sweep->setObservations({});
    setRunTitle(tr("Actuator sweep to %L1 kPa: all chambers together, then each alone and in pairs").arg(m_max->value(), 0, 'f', 1));
    emit startRequested(m_max->value());
}

void ActuatorWizard::progressChanged(const CalibrationProgressView &view)
{
    m_sweep->setObservations(view.observations);
}

void ActuatorWizard::showResult(const ActuatorResultView &view)
{
    m_result = view;
    m_haveResult = true;
    const bool ok = view.error.isEmpty();
    m_plotView->setVisible(ok);
    m_table->setVisible(ok);
    if (ok) {
        m_plotView->setPlot(view.plot);
        fillTable();
    }
    retranslate();
    showResultPage(ok && view.refusal.isEmpty());
}

void ActuatorWizard::fillTable()
{
    const ActuatorResultView &v = m_result;
    const QLocale locale;
    for (int i = 0; i < 3; ++i) {
        for (int which = 0; which < 2; ++which) {
            const ChamberErrorFigures &e = which == 0 ? v.before.chambers[i] : v.after.chambers[i];
            const int row = 2 * i + which;
            const double values[kFigureColumns] = {e.maxAboveMm, e.maxAbovePercent, e.rmsAboveMm, e.rmsAbovePercent,
                                                   e.maxBelowMm, e.maxBelowPercent, e.rmsBelowMm, e.rmsBelowPercent};
            const bool haveAbove = e.holdsAbove > 0, haveBelow = e.holdsBelow > 0;
            for (int c = 0; c < kFigureColumns; ++c) {
                const bool have = c < 4 ? haveAbove : haveBelow;
                auto *item = new QTableWidgetItem(have ? locale.toString(values[c], 'f', 2) : QStringLiteral("–"));
                item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
                if (which == 1) {
                    QFont bold = item->font();
                    bold.setBold(true);
                    item->setFont(bold);
                }
                m_table->setItem(row, 2 + c, item);
            }
        }
    }
}

QString ActuatorWizard::proposedFileName() const
{
    return QStringLiteral("bench-actuator-calibrated.json");
}

void ActuatorWizard::retranslate()
{
    setWindowTitle(tr("Calibrate the actuator"));
    m_maxLabel->setText(tr("Sweep up to"));
    m_max->setSuffix(tr(" kPa"));
    m_max->setToolTip(tr("The sweep's top: from %L1 kPa (enough of the curve above the stiction band) up to the "
                         "ceiling, %L2 kPa")
                          .arg(m_minKPa, 0, 'f', 1)
                          .arg(m_ceilingKPa, 0, 'f', 1));
    updateSettingsText();
    const double band = m_haveResult ? m_result.stictionBelowKPa : 5.0;
    QStringList headers{tr("Chamber"), tr("Model")};
    for (const QString &side : {tr("above %L1 kPa").arg(band), tr("below %L1 kPa").arg(band)}) {
        headers << tr("%1\nmax (mm)").arg(side) << tr("%1\nmax (%)").arg(side) << tr("%1\nRMS (mm)").arg(side)
                << tr("%1\nRMS (%)").arg(side);
    }
    m_table->setHorizontalHeaderLabels(headers);
    for (int i = 0; i < 3; ++i)
        for (int which = 0; which < 2; ++which) {
            m_table->setItem(2 * i + which, 0, new QTableWidgetItem(tr("Chamber %1").arg(i + 1)));
            m_table->setItem(2 * i + which, 1, new QTableWidgetItem(which == 0 ? tr("before the fit") : tr("after the fit")));
        }
    if (!m_haveResult) {
        m_summary->clear();
    } else if (!m_result.error.isEmpty()) {
        m_summary->setText(tr("The fit failed: %1. Nothing can be saved.").arg(m_result.error));
    } else {
        const ActuatorResultView &v = m_result;
        QStringList lines;
        lines << tr("%1 holds in %L2 s of bench time; the chambers vented.").arg(v.holds).arg(v.benchTimeS, 0, 'f', 1)
              << tr("Open-end correction c per chamber: %1 → %2")
                     .arg(triple(v.constantsBefore.openEndCorrection, 4), triple(v.constantsAfter.openEndCorrection, 4))
              << tr("Deflated length ℓ0 per chamber: %1 → %2 mm")
                     .arg(triple(v.constantsBefore.deflatedLengthMm, 3), triple(v.constantsAfter.deflatedLengthMm, 3))
              << tr("Chamber offset d: %L1 → %L2 mm")
                     .arg(v.constantsBefore.chamberOffsetMm, 0, 'f', 3)
                     .arg(v.constantsAfter.chamberOffsetMm, 0, 'f', 3)
              << tr("Stiction band per chamber: below %1 → %2 kPa, exponent %3, play in it %4 mm")
                     .arg(triple(v.bandBeforeKPa, 1), triple(v.bandAfterKPa, 1), triple(v.bandExponentAfter, 2),
                          triple(v.bandPlayAfterMm, 2));
        if (!v.refusal.isEmpty())
            lines << tr("Not offered for saving: %1.").arg(v.refusal);
        else if (v.mountingLooksOff)
            lines << tr("The tracker's mounting looks %L1 mm and %L2° off the profile's trackerToBase: calibrate the "
                        "tracker too.")
                         .arg(v.mountingOffsetMm, 0, 'f', 1)
                         .arg(v.mountingOffsetDeg, 0, 'f', 1);
        m_summary->setText(lines.join(QLatin1Char('\n')));
    }
    CalibrationWizard::retranslate();
}

} // namespace coil::ui
