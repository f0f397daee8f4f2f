// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/actuatorplotview.h"

#include <QPainter>

namespace coil::ui {

ActuatorPlotView::ActuatorPlotView(QWidget *parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("actuatorPlot"));
    QSizePolicy policy(QSizePolicy::Expanding, QSizePolicy::Preferred);
    policy.setHeightForWidth(true);
    setSizePolicy(policy);
    setMinimumSize(600, 208);
}

void ActuatorPlotView::setPlot(const ActuatorPlot &plot)
{
    m_plot = plot;
    m_have = true;
    updateGeometry();
    update();
}

int ActuatorPlotView::heightForWidth(int width) const
{
    const QSize size = actuatorPlotSize();
    return width * size.height() / size.width();
}

QSize ActuatorPlotView::sizeHint() const
{
    return {1000, heightForWidth(1000)};
}

void ActuatorPlotView::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), Qt::white);
    if (!m_have)
        return;
    const QSize size = actuatorPlotSize();
    const double scale = std::min(double(width()) / size.width(), double(height()) / size.height());
    p.translate((width() - scale * size.width()) / 2, (height() - scale * size.height()) / 2);
    p.scale(scale, scale);
    paintActuatorPlot(p, m_plot);
}

} // namespace coil::ui
