// SPDX-License-Identifier: BSD-3-Clause
#include "ui/wizards/actuatorplotview.h"

#include <QEvent>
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

ActuatorPlot ActuatorPlotView::shownPlot() const
{
    ActuatorPlot plot = m_plot;
    plot.title = tr("Displacement against pressure per chamber: %1 holds, the model before and after the fit")
                     .arg(m_plot.holds);
    plot.text = {tr("Chamber %1"),       tr("pressure (kPa)"), tr("tip displacement (mm)"),
                 tr("measured, rising"), tr("measured, falling"), tr("model before"),
                 tr("model after"),      tr("stiction"),       tr("stiction band")};
    return plot;
}

void ActuatorPlotView::changeEvent(QEvent *event)
{
    if (event->type() == QEvent::LanguageChange)
        update(); // its words are drawn, not a child's text
    QWidget::changeEvent(event);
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
    paintActuatorPlot(p, shownPlot());
}

} // namespace coil::ui
