// SPDX-License-Identifier: BSD-3-Clause
#include "ui/panels/landmarkimportdialog.h"
#include "ui/theme.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QRadioButton>
#include <QSignalBlocker>
#include <QTableWidget>
#include <QVBoxLayout>

#include <cmath>
#include <map>

namespace coil::ui {

namespace {

QString mm(double v)
{
    return QLocale().toString(v, 'f', 2);
}

QTableWidgetItem *cell(const QString &text, bool numeric = true)
{
    auto *item = new QTableWidgetItem(text);
    item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsSelectable);
    if (numeric)
        item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    return item;
}

QString convention(const anatomy::LandmarkSet &set)
{
    const QString system = QString::fromLatin1(anatomy::toString(set.source.system));
    if (!set.source.stated)
        return LandmarkImportDialog::tr("not stated in the file; %1 assumed").arg(system);
    if (set.source.system == anatomy::CoordinateSystem::LPS)
        return LandmarkImportDialog::tr("LPS, as stated in the file");
    return LandmarkImportDialog::tr("%1, as stated in the file; converted to LPS").arg(system);
}

/// Pairs by label when every CT label names exactly one base fiducial; otherwise in order.
Result<std::vector<Eigen::Vector3d>> pairedBase(const anatomy::LandmarkSet &ct, const anatomy::LandmarkSet &base)
{
    std::map<std::string, int> byLabel;
    for (std::size_t i = 0; i < base.labels.size(); ++i)
        if (!base.labels[i].empty())
            byLabel[base.labels[i]] += 1;
    bool byName = !ct.labels.empty();
    for (const auto &label : ct.labels)
        byName = byName && !label.empty() && byLabel.count(label) == 1 && byLabel[label] == 1;
    std::vector<Eigen::Vector3d> out;
    if (byName) {
        for (const auto &label : ct.labels)
            for (std::size_t i = 0; i < base.labels.size(); ++i)
                if (base.labels[i] == label)
                    out.push_back(base.pointsLpsMm[i]);
        return out;
    }
    if (ct.pointsLpsMm.size() != base.pointsLpsMm.size())
        return Error{LandmarkImportDialog::tr("CT fiducials: %1, base fiducials: %2, and their labels do not pair them")
                         .arg(ct.pointsLpsMm.size())
                         .arg(base.pointsLpsMm.size())
                         .toStdString()};
    return base.pointsLpsMm;
}

} // namespace

LandmarkImportDialog::LandmarkImportDialog(const QString &fileName, anatomy::LandmarkSet landmarks,
                                           const Eigen::Affine3d &profileCtToBase, FiducialReader readFiducials,
                                           QWidget *parent)
    : QDialog(parent), m_landmarks(std::move(landmarks)), m_profileCtToBase(profileCtToBase),
      m_readFiducials(std::move(readFiducials))
{
    setWindowTitle(tr("Import landmarks"));
    setObjectName(QStringLiteral("landmarkImportDialog"));
    auto *layout = new QVBoxLayout(this);

    auto *summary = new QLabel(tr("<b>%1</b><br>%2%3 · points: %L4<br>Coordinate system: %5")
                                   .arg(QFileInfo(fileName).fileName().toHtmlEscaped(),
                                        QString::fromStdString(m_landmarks.formatName).toHtmlEscaped(),
                                        m_landmarks.curveType.empty()
                                            ? QString()
                                            : QStringLiteral(", ") + QString::fromStdString(m_landmarks.curveType))
                                   .arg(m_landmarks.pointsLpsMm.size())
                                   .arg(convention(m_landmarks)));
    summary->setObjectName(QStringLiteral("importSummary"));
    summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
    layout->addWidget(summary);
    if (!m_landmarks.warnings.empty()) {
        QStringList lines;
        for (const auto &w : m_landmarks.warnings)
            lines << QString::fromStdString(w).toHtmlEscaped();
        auto *warnings = new QLabel(lines.join(QStringLiteral("<br>")));
        warnings->setObjectName(QStringLiteral("importWarnings"));
        warnings->setProperty("severity", QStringLiteral("warning"));
        warnings->setWordWrap(true);
        layout->addWidget(warnings);
    }

    auto *points = new QTableWidget(int(m_landmarks.pointsLpsMm.size()), 4, this);
    points->setObjectName(QStringLiteral("landmarkTable"));
    points->setHorizontalHeaderLabels({tr("Label"), tr("L (mm)"), tr("P (mm)"), tr("S (mm)")});
    for (int i = 0; i < points->rowCount(); ++i) {
        const Eigen::Vector3d &p = m_landmarks.pointsLpsMm[std::size_t(i)];
        points->setItem(i, 0, cell(QString::fromStdString(m_landmarks.labels[std::size_t(i)]), false));
        for (int a = 0; a < 3; ++a)
            points->setItem(i, a + 1, cell(mm(p[a])));
    }
    points->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    points->verticalHeader()->setDefaultSectionSize(22);
    points->setMinimumHeight(180);
    layout->addWidget(points);

    auto *group = new QGroupBox(tr("CT → base registration"));
    auto *g = new QVBoxLayout(group);
    m_useProfile = new QRadioButton(tr("The bench profile's: %1").arg(describeTransform(m_profileCtToBase)));
    m_useProfile->setObjectName(QStringLiteral("useProfileRegistration"));
    m_useFiducials = new QRadioButton(tr("From paired fiducials (CT and base frame):"));
    m_useFiducials->setObjectName(QStringLiteral("useFiducialRegistration"));
    m_useProfile->setChecked(true);
    auto *choice = new QButtonGroup(this);
    choice->addButton(m_useProfile);
    choice->addButton(m_useFiducials);
    g->addWidget(m_useProfile);
    g->addWidget(m_useFiducials);

    auto fileRow = [&](const QString &text, QLabel *&label, const char *name, void (LandmarkImportDialog::*set)(const QString &)) {
        auto *row = new QHBoxLayout;
        auto *button = new QPushButton(text);
        button->setObjectName(QLatin1String(name));
        label = new QLabel(tr("none"));
        row->addWidget(button);
        row->addWidget(label, 1);
        connect(button, &QPushButton::clicked, this, [this, set] {
            const QString path = QFileDialog::getOpenFileName(
                this, tr("Fiducials"), QString(),
                tr("Landmarks (*.mrk.json *.json *.fcsv *.vtp *.vtk *.csv *.txt)"));
            if (!path.isEmpty())
                (this->*set)(path);
        });
        g->addLayout(row);
    };
    fileRow(tr("CT fiducials…"), m_ctFiducialsLabel, "ctFiducialsButton", &LandmarkImportDialog::setCtFiducials);
    fileRow(tr("Base fiducials…"), m_baseFiducialsLabel, "baseFiducialsButton",
            &LandmarkImportDialog::setBaseFiducials);
    m_withScale = new QCheckBox(tr("Fit a uniform scale too (similarity)"));
    m_withScale->setObjectName(QStringLiteral("withScale"));
    g->addWidget(m_withScale);
    m_residuals = new QTableWidget(0, 3, this);
    m_residuals->setObjectName(QStringLiteral("residualTable"));
    m_residuals->setHorizontalHeaderLabels({tr("Use"), tr("Fiducial"), tr("Residual (mm)")});
    m_residuals->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
    m_residuals->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    m_residuals->verticalHeader()->setDefaultSectionSize(22);
    m_residuals->setMinimumHeight(120);
    g->addWidget(m_residuals);
    m_fre = new QLabel;
    m_fre->setObjectName(QStringLiteral("freLabel"));
    m_fre->setWordWrap(true);
    g->addWidget(m_fre);
    m_save = new QPushButton(tr("Save to bench profile…"));
    m_save->setObjectName(QStringLiteral("saveRegistration"));
    g->addWidget(m_save, 0, Qt::AlignLeft);
    layout->addWidget(group);

    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    m_ok = buttons->button(QDialogButtonBox::Ok);
    m_ok->setText(tr("Use as the path"));
    layout->addWidget(buttons);

    connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(m_useProfile, &QRadioButton::toggled, this, [this] { recompute(); });
    connect(m_withScale, &QCheckBox::toggled, this, [this] { recompute(); });
    connect(m_residuals, &QTableWidget::itemChanged, this, [this](QTableWidgetItem *item) {
        if (item->column() == 0)
            setFiducialUsed(item->row(), item->checkState() == Qt::Checked);
    });
    connect(m_save, &QPushButton::clicked, this, [this] { emit saveRegistrationRequested(ctToBase()); });
    resize(sizeOnScreen(this, QSize(560, 720)));
    recompute();
}

QString LandmarkImportDialog::describeTransform(const Eigen::Affine3d &t) const
{
    if (t.matrix().isIdentity(1e-12))
        return tr("identity (the landmarks are in the base frame)");
    const Eigen::Vector3d x = t.translation();
    const double scale = std::cbrt(t.linear().determinant());
    const double angle = Eigen::AngleAxisd(t.linear() / scale).angle() * 180.0 / M_PI;
    return tr("rotation %L1°, translation (%2, %3, %4) mm%5")
        .arg(angle, 0, 'f', 1)
        .arg(mm(x.x()), mm(x.y()), mm(x.z()))
        .arg(std::abs(scale - 1.0) > 1e-9 ? tr(", scale %L1").arg(scale, 0, 'f', 4) : QString());
}

Eigen::Affine3d LandmarkImportDialog::ctToBase() const
{
    if (m_useFiducials->isChecked() && m_registration)
        return m_registration->fromToTo;
    return m_profileCtToBase;
}

void LandmarkImportDialog::setCtFiducials(const QString &path)
{
    auto set = m_readFiducials(path);
    if (!set) {
        m_ctFiducialsLabel->setText(QString::fromStdString(set.error()));
        m_ctFiducials.reset();
    } else {
        m_ctFiducialsLabel->setText(tr("%1 · points: %2 (%3)")
                                        .arg(QFileInfo(path).fileName())
                                        .arg(set.value().pointsLpsMm.size())
                                        .arg(convention(set.value())));
        m_ctFiducials = std::move(set).value();
        m_used.assign(m_ctFiducials->pointsLpsMm.size(), true);
    }
    m_useFiducials->setChecked(true);
    recompute();
}

void LandmarkImportDialog::setBaseFiducials(const QString &path)
{
    auto set = m_readFiducials(path);
    if (!set) {
        m_baseFiducialsLabel->setText(QString::fromStdString(set.error()));
        m_baseFiducials.reset();
    } else {
        // The base frame is not a patient frame: the numbers are taken as the file writes
        // them, undoing the RAS → LPS conversion of a file that says RAS.
        anatomy::LandmarkSet base = std::move(set).value();
        if (base.source.system == anatomy::CoordinateSystem::RAS)
            for (auto &p : base.pointsLpsMm)
                p = anatomy::toLps(p, anatomy::CoordinateSystem::RAS);
        m_baseFiducialsLabel->setText(tr("%1 · points: %2 (the numbers as written, in the base frame)")
                                          .arg(QFileInfo(path).fileName())
                                          .arg(base.pointsLpsMm.size()));
        m_baseFiducials = std::move(base);
    }
    m_useFiducials->setChecked(true);
    recompute();
}

void LandmarkImportDialog::setFiducialUsed(int index, bool used)
{
    if (index < 0 || index >= int(m_used.size()) || m_used[std::size_t(index)] == used)
        return;
    m_used[std::size_t(index)] = used;
    recompute();
}

void LandmarkImportDialog::setWithScale(bool on)
{
    m_withScale->setChecked(on);
}

void LandmarkImportDialog::recompute()
{
    m_registration.reset();
    QString status;
    if (m_useFiducials->isChecked()) {
        if (!m_ctFiducials || !m_baseFiducials) {
            status = tr("Choose the CT fiducials and the same fiducials in the base frame.");
        } else if (auto base = pairedBase(*m_ctFiducials, *m_baseFiducials); !base) {
            status = QString::fromStdString(base.error());
        } else {
            RegistrationOptions options;
            options.withScale = m_withScale->isChecked();
            options.excluded.resize(m_used.size());
            for (std::size_t i = 0; i < m_used.size(); ++i)
                options.excluded[i] = !m_used[i];
            auto reg = registerPoints(m_ctFiducials->pointsLpsMm, base.value(), options);
            if (!reg)
                status = QString::fromStdString(reg.error());
            else
                m_registration = std::move(reg).value();
        }
    }
    showResiduals();
    if (m_registration) {
        const int left = int(m_used.size()) - m_registration->usedPoints;
        status = tr("FRE %L1 mm · fiducials used: %2%3. %4")
                     .arg(m_registration->freMm, 0, 'f', 2)
                     .arg(m_registration->usedPoints)
                     .arg(left > 0 ? tr(", left out: %1").arg(left) : QString())
                     .arg(describeTransform(m_registration->fromToTo));
    }
    m_fre->setText(status);
    m_fre->setProperty("severity", m_useFiducials->isChecked() && !m_registration ? QStringLiteral("warning")
                                                                                   : QString());
    m_save->setEnabled(m_useFiducials->isChecked() && m_registration.has_value());
    // A fiducial registration that failed must not silently fall back to the profile's.
    m_ok->setEnabled(!m_useFiducials->isChecked() || m_registration.has_value());
}

void LandmarkImportDialog::showResiduals()
{
    const QSignalBlocker blocker(m_residuals);
    const int rows = m_ctFiducials ? int(m_ctFiducials->pointsLpsMm.size()) : 0;
    m_residuals->setRowCount(rows);
    for (int i = 0; i < rows; ++i) {
        auto *use = new QTableWidgetItem;
        use->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
        use->setCheckState(m_used[std::size_t(i)] ? Qt::Checked : Qt::Unchecked);
        m_residuals->setItem(i, 0, use);
        const std::string &label = m_ctFiducials->labels[std::size_t(i)];
        m_residuals->setItem(i, 1, cell(label.empty() ? QString::number(i + 1) : QString::fromStdString(label), false));
        m_residuals->setItem(i, 2, cell(m_registration ? mm(m_registration->residualsMm[std::size_t(i)])
                                                       : QStringLiteral("–")));
    }
}

} // namespace coil::ui
