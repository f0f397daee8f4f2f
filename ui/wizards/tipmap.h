// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>

#include <QWidget>

#include <vector>

namespace coil::ui {

/// A top view (x, y in {B}, mm, equal scales) of a tracker calibration's poses: the planned
/// poses' model tips faint, and per pose taken the model's tip and the tracked tip joined by
/// a line (its length is what the registration removes). QPainter; GUI thread.
class TipMap : public QWidget {
    Q_OBJECT
public:
    explicit TipMap(QWidget *parent = nullptr);

    void setTips(const std::vector<Eigen::Vector3d> &plannedMm, const std::vector<Eigen::Vector3d> &modelMm,
                 const std::vector<Eigen::Vector3d> &trackedMm);
    QSize sizeHint() const override { return {420, 340}; }

protected:
    void paintEvent(QPaintEvent *event) override;

private:
    std::vector<Eigen::Vector3d> m_planned, m_model, m_tracked;
};

} // namespace coil::ui
