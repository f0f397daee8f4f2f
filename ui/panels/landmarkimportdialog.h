// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "core/anatomy/landmarkset.h"
#include "core/path/registration.h"
#include "core/result.h"

#include <Eigen/Geometry>

#include <QDialog>

#include <functional>
#include <optional>

class QCheckBox;
class QLabel;
class QPushButton;
class QRadioButton;
class QTableWidget;

namespace coil::ui {

/// Shows imported landmarks before they become the path: the points, the coordinate system
/// the file was in, and the CT → base registration that places them: the bench profile's,
/// or a new one from paired fiducials (CT and base-frame files), with per-fiducial residuals,
/// the FRE, a similarity option and any fiducial left out. GUI thread.
class LandmarkImportDialog : public QDialog {
    Q_OBJECT
public:
    /// Reads a fiducial file (the app's readers); errors name the file.
    using FiducialReader = std::function<Result<anatomy::LandmarkSet>(const QString &path)>;

    LandmarkImportDialog(const QString &fileName, anatomy::LandmarkSet landmarks, const Eigen::Affine3d &profileCtToBase,
                         FiducialReader readFiducials, QWidget *parent = nullptr);

    /// The registration to use: the profile's, or the one computed here.
    Eigen::Affine3d ctToBase() const;
    /// The registration computed from fiducials, if one is chosen and valid.
    const std::optional<Registration> &registration() const { return m_registration; }

    /// Loads the CT or the base-frame fiducials (also what the file buttons do).
    void setCtFiducials(const QString &path);
    void setBaseFiducials(const QString &path);
    /// Leaves fiducial `index` out of the fit, or puts it back.
    void setFiducialUsed(int index, bool used);
    void setWithScale(bool on);

signals:
    /// The operator asked to keep the registration in a bench profile.
    void saveRegistrationRequested(const Eigen::Affine3d &ctToBase);

private:
    void recompute();
    void showResiduals();
    QString describeTransform(const Eigen::Affine3d &t) const;

    anatomy::LandmarkSet m_landmarks;
    Eigen::Affine3d m_profileCtToBase;
    FiducialReader m_readFiducials;
    std::optional<anatomy::LandmarkSet> m_ctFiducials;
    std::optional<anatomy::LandmarkSet> m_baseFiducials;
    std::vector<bool> m_used;
    std::optional<Registration> m_registration;

    QRadioButton *m_useProfile;
    QRadioButton *m_useFiducials;
    QLabel *m_ctFiducialsLabel;
    QLabel *m_baseFiducialsLabel;
    QCheckBox *m_withScale;
    QTableWidget *m_residuals;
    QLabel *m_fre;
    QPushButton *m_save;
    QPushButton *m_ok;
};

} // namespace coil::ui
