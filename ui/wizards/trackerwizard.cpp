// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/trackerwizard.h"
#include "ui/theme.h"

#include "ui/wizards/tipmap.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLocale>
#include <QScrollBar>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>

namespace coil::ui {

namespace {

enum Column { PoseColumn, PressuresColumn, FramesColumn, ResidualColumn, TreColumn, ExcludeColumn, ColumnCount };

QString millimetres(double mm)
{
    return std::isfinite(mm) ? QLocale().toString(mm, 'f', 3) : QStringLiteral("–");
}

} // namespace

TrackerWizard::TrackerWizard(int minPoses, double poseMinKPa, double poseMaxKPa, QWidget *parent)
    : CalibrationWizard(parent)
    , m_minPoses(minPoses)
    , m_poseMinKPa(poseMinKPa)
    , m_poseMaxKPa(poseMaxKPa)
    , m_posesLabel(new QLabel(this))
    , m_poses(new QSpinBox(this))
    , m_settingsText(new QLabel(this))
    , m_map(new TipMap(this))
    , m_resultMap(new TipMap(this))
    , m_summary(new QLabel(this))
    , m_table(new QTableWidget(0, ColumnCount, this))
{
    setObjectName(QStringLiteral("trackerWizard"));
    m_poses->setObjectName(QStringLiteral("poses"));
    m_poses->setRange(minPoses, 200);
    m_poses->setValue(20);
    connect(m_poses, &QSpinBox::valueChanged, this, [this] { updateSettingsText(); });
    QWidget *settings = settingsPage(m_posesLabel, m_poses, m_settingsText);

    setUpResult(m_summary, m_table, QStringLiteral("posesTable"));
    m_table->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    m_resultMap->setObjectName(QStringLiteral("resultTipMap"));
    m_resultMap->setMaximumWidth(420);
    auto *result = new QWidget(this);
    auto *resultLayout = new QVBoxLayout(result);
    resultLayout->setContentsMargins(0, 0, 0, 0);
    resultLayout->addWidget(m_summary);
    auto *row2 = new QHBoxLayout;
    row2->addWidget(m_table, 3);
    row2->addWidget(m_resultMap, 2);
    resultLayout->addLayout(row2, 1);

    setPages(settings, m_map, result);
    resize(sizeOnScreen(this, QSize(1180, 720)));
}

int TrackerWizard::poses() const
{
    return m_poses->value();
}

void TrackerWizard::setPoses(int poses)
{
    m_poses->setValue(poses);
}

QString TrackerWizard::summaryText() const
{
    return m_summary->text();
}

void TrackerWizard::updateSettingsText()
{
    m_settingsText->setText(
        tr("<p><b>What will move:</b> the robot goes through %1 poses spread over its workspace, the chambers "
           "between %L2 and %L3 kPa (clear of the plate's swept volume when a plate is tracked), and holds each "
           "until the tracker has averaged at least 80 frames of the tip.</p>"
           "<p>The model's tips are then registered to the tracked tips (with the actuator's constants fitted "
           "alongside, so that the model's error does not bias the mounting): the new trackerToBase. A "
           "registration needs at least %4 usable poses that are not nearly coplanar. Esc or the E-STOP stops "
           "everything at once.</p>")
            .arg(m_poses->value())
            .arg(m_poseMinKPa, 0, 'f', 1)
            .arg(m_poseMaxKPa, 0, 'f', 1)
            .arg(m_minPoses));
}

void TrackerWizard::start()
{
    m_haveResult = false;
    m_map->setTips({}, {}, {});
    m_resultMap->setTips({}, {}, {});
    setRunTitle(tr("Tracker registration: %1 poses").arg(m_poses->value()));
    emit startRequested(m_poses->value());
}

void TrackerWizard::progressChanged(const CalibrationProgressView &view)
{
    m_map->setTips(view.plannedTipsMm, view.modelTipsMm, view.trackedTipsMm);
    m_resultMap->setTips(view.plannedTipsMm, view.modelTipsMm, view.trackedTipsMm);
}

void TrackerWizard::showResult(const TrackerResultView &view)
{
    m_result = view;
    m_haveResult = true;
    fillTable();
    fillSummary();
    showResultPage(view.refusal.isEmpty());
}

void TrackerWizard::setPoseExcluded(int pose, bool excluded)
{
    if (pose < 0 || pose >= m_table->rowCount())
        return;
    if (auto *box = qobject_cast<QCheckBox *>(m_table->cellWidget(pose, ExcludeColumn)))
        box->setChecked(excluded);
}

void TrackerWizard::fillTable()
{
    m_filling = true;
    const QLocale locale;
    m_table->setRowCount(int(m_result.poses.size()));
    for (int k = 0; k < int(m_result.poses.size()); ++k) {
        const TrackerResultView::Pose &p = m_result.poses[std::size_t(k)];
        auto cell = [&](int column, const QString &text) {
            auto *item = new QTableWidgetItem(text);
            item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
            if (p.excluded)
                item->setForeground(QColor(0x8a, 0x93, 0x9e));
            m_table->setItem(k, column, item);
        };
        cell(PoseColumn, QString::number(k + 1));
        cell(PressuresColumn, QStringLiteral("%1 / %2 / %3")
                                  .arg(locale.toString(p.pressuresKPa(0), 'f', 1), locale.toString(p.pressuresKPa(1), 'f', 1),
                                       locale.toString(p.pressuresKPa(2), 'f', 1)));
        cell(FramesColumn, QString::number(p.frames));
        cell(ResidualColumn, millimetres(p.residualMm));
        cell(TreColumn, millimetres(p.looTreMm));
        auto *box = qobject_cast<QCheckBox *>(m_table->cellWidget(k, ExcludeColumn));
        if (!box) {
            box = new QCheckBox(m_table);
            box->setObjectName(QStringLiteral("exclude%1").arg(k + 1));
            connect(box, &QCheckBox::toggled, this, [this, k](bool on) {
                if (!m_filling)
                    emit poseExclusionChanged(k, on);
            });
            m_table->setCellWidget(k, ExcludeColumn, box);
        }
        box->setText(tr("Exclude"));
        box->setChecked(p.excluded);
    }
    // The table at least as wide as its columns and a vertical scroll bar: the map beside it gives up the
    // room. Narrower, the default 20 poses' scroll bar (or the wider German headers) pushed the last
    // column, Exclude, past the table's edge.
    m_table->resizeColumnsToContents();
    m_table->setMinimumWidth(m_table->horizontalHeader()->length() + m_table->verticalScrollBar()->sizeHint().width()
                             + 2 * m_table->frameWidth());
    m_filling = false;
}

void TrackerWizard::fillSummary()
{
    if (!m_haveResult) {
        m_summary->clear();
        return;
    }
    const TrackerResultView &v = m_result;
    if (!v.refusal.isEmpty()) {
        m_summary->setText(tr("Not registered: %1. Nothing can be saved; include poses again, or run again.")
                               .arg(v.refusal));
        m_summary->setStyleSheet(QStringLiteral("color: #e69f00; font-weight: bold"));
        return;
    }
    m_summary->setStyleSheet(QString());
    m_summary->setText(tr("%1 of %2 poses registered. FRE %L3 mm, leave-one-out TRE %L4 mm.\n"
                          "The new trackerToBase moves %L5 mm and %L6° from the profile's (a tip at the poses "
                          "moves %L7 mm).")
                           .arg(v.usedPoses)
                           .arg(v.poses.size())
                           .arg(v.freMm, 0, 'f', 3)
                           .arg(v.treMm, 0, 'f', 3)
                           .arg(v.changeMm, 0, 'f', 2)
                           .arg(v.changeDeg, 0, 'f', 2)
                           .arg(v.changeAtTipsMm, 0, 'f', 2));
}

QString TrackerWizard::proposedFileName() const
{
    return QStringLiteral("bench-tracker-calibrated.json");
}

void TrackerWizard::retranslate()
{
    setWindowTitle(tr("Calibrate the tracker"));
    m_posesLabel->setText(tr("Poses"));
    m_poses->setToolTip(tr("How many poses to register: at least %1").arg(m_minPoses));
    updateSettingsText();
    m_table->setHorizontalHeaderLabels({tr("Pose"), tr("Pressures (kPa)"), tr("Frames"), tr("Residual (mm)"),
                                        tr("Leave-one-out TRE (mm)"), tr("Exclude")});
    if (m_haveResult) {
        fillTable();
        fillSummary();
    }
    CalibrationWizard::retranslate();
}

} // namespace coil::ui
