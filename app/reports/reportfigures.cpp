// SPDX-License-Identifier: BSD-3-Clause
#include "app/reports/reportfigures.h"

#include "app/reports/reporttext.h"

#include "core/files/pathcheck.h"
#include "ui/figures/calibrationplot.h"
#include "ui/figures/figurestyle.h"

#include <QFile>
#include <QFileInfo>
#include <QImage>
#include <QJsonArray>
#include <QJsonDocument>
#include <QPainter>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>

namespace coil::app {

namespace fig = ui::figure;
namespace style = ui::style;

namespace {

/// The contact force that damages tissue (the paper's limit; the loop's own is lower:
/// limits.maxContactForceN).
constexpr double kTissueDamageForceN = 5.5;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Keeps a time series within about `buckets` columns over [t0, t1]: per column the first,
/// the least, the greatest and the last point, in time order — what a line drawn at that
/// width shows. A non-finite value breaks the line.
class TimeDecimator {
public:
    TimeDecimator(double t0, double t1, int buckets)
        : m_t0(t0), m_width(std::max(t1 - t0, 1e-9) / std::max(buckets, 1))
    {
    }

    void add(double t, double v)
    {
        if (!std::isfinite(v)) {
            flush();
            if (!m_points.empty() && std::isfinite(m_points.back().y()))
                m_points.emplace_back(t, kNaN);
            return;
        }
        const long bucket = long(std::floor((t - m_t0) / m_width));
        if (m_count > 0 && bucket != m_bucket)
            flush();
        if (m_count == 0) {
            m_bucket = bucket;
            m_first = m_min = m_max = m_last = {t, v};
        } else {
            if (v < m_min.y())
                m_min = {t, v};
            if (v > m_max.y())
                m_max = {t, v};
            m_last = {t, v};
        }
        ++m_count;
    }

    std::vector<QPointF> points()
    {
        flush();
        return m_points;
    }

private:
    void flush()
    {
        if (m_count == 0)
            return;
        std::vector<QPointF> keep{m_first, m_min, m_max, m_last};
        std::stable_sort(keep.begin(), keep.end(), [](const QPointF &a, const QPointF &b) { return a.x() < b.x(); });
        for (const QPointF &p : keep)
            if (m_points.empty() || m_points.back() != p)
                m_points.push_back(p);
        m_count = 0;
    }

    double m_t0, m_width;
    long m_bucket = 0;
    long m_count = 0;
    QPointF m_first, m_min, m_max, m_last;
    std::vector<QPointF> m_points;
};

/// A path in space thinned for drawing: a point is kept once it is `stepMm` from the last
/// one kept.
class PathDecimator {
public:
    explicit PathDecimator(double stepMm) : m_step2(stepMm * stepMm) {}
    void add(const Eigen::Vector3d &p)
    {
        if (!p.allFinite())
            return;
        if (m_points.empty() || (p - m_points.back()).squaredNorm() >= m_step2)
            m_points.push_back(p);
    }
    const std::vector<Eigen::Vector3d> &points() const { return m_points; }

private:
    double m_step2;
    std::vector<Eigen::Vector3d> m_points;
};

} // namespace

/// What the figures draw of the samples, thinned for drawing as they come.
struct SampleSeriesData {
    SampleSeriesData(double t0, double t1)
        : trackedTip(0.02), trueTip(0.02), forceTrue(t0, t1, kBuckets), forceSensed(t0, t1, kBuckets)
    {
        for (int i = 0; i < 3; ++i) {
            setpoint.emplace_back(t0, t1, kBuckets);
            measured.emplace_back(t0, t1, kBuckets);
        }
    }
    static constexpr int kBuckets = 1500;

    std::vector<TimeDecimator> setpoint, measured;
    PathDecimator trackedTip, trueTip;
    TimeDecimator forceTrue, forceSensed;
    bool haveTruth = false;
    std::vector<std::pair<double, LoopMode>> modes; ///< each change
    struct AnchorTrace {
        double startS = kNaN;
        double preloadReachedS = kNaN;
        std::vector<QPointF> torque; ///< (s since the anchor's loading began, N·mm), each change
    };
    std::map<int, AnchorTrace> anchors;
    Eigen::Vector3d lastTracked = Eigen::Vector3d::Constant(kNaN);
    double endS = 0.0;
};

namespace {

void collect(SampleSeriesData &c, const LoopSample &s, const std::optional<devices::GroundTruth> &truth)
{
    const double t = seconds(s.time);
    c.endS = t;
    for (int i = 0; i < 3; ++i) {
        c.setpoint[std::size_t(i)].add(t, s.setpointKPa[i]);
        c.measured[std::size_t(i)].add(t, s.measuredKPa[i]);
    }
    if (c.modes.empty() || c.modes.back().second != s.mode)
        c.modes.emplace_back(t, s.mode);
    if (s.tipValid && s.tipMm != c.lastTracked) {
        c.trackedTip.add(s.tipMm);
        c.lastTracked = s.tipMm;
    }
    c.forceSensed.add(t, s.contactForceEstimateN);
    if (truth) {
        c.haveTruth = true;
        c.trueTip.add(truth->tipMm);
        c.forceTrue.add(t, truth->contactForceN);
    }
    if (s.anchor >= 0 && anchorInWork(s.procedureState)) {
        SampleSeriesData::AnchorTrace &a = c.anchors[s.anchor];
        if (!std::isfinite(a.startS))
            a.startS = t;
        if (s.preloadReached && !std::isfinite(a.preloadReachedS))
            a.preloadReachedS = t - a.startS;
        if (a.torque.empty() || a.torque.back().y() != s.torqueNmm)
            a.torque.emplace_back(t - a.startS, s.torqueNmm);
    }
}

std::vector<QPointF> points2(const std::vector<Eigen::Vector3d> &p, int a, int b)
{
    std::vector<QPointF> out;
    out.reserve(p.size());
    for (const Eigen::Vector3d &v : p)
        out.emplace_back(v[a], v[b]);
    return out;
}

fig::Series series(QString label, QColor colour, std::vector<QPointF> points,
                   fig::Series::Kind kind = fig::Series::Kind::Line, bool dashed = false, double widthPx = 1.6)
{
    fig::Series s;
    s.label = std::move(label);
    s.colour = colour;
    s.kind = kind;
    s.dashed = dashed;
    s.widthPx = widthPx;
    s.points = std::move(points);
    return s;
}

fig::Rule rule(Qt::Orientation orientation, double at, QString label, QColor colour, bool dashed = true)
{
    return fig::Rule{orientation, at, std::move(label), colour, dashed};
}

QJsonArray jsonArray(const std::vector<double> &v)
{
    QJsonArray a;
    for (double x : v)
        a.append(std::isfinite(x) ? QJsonValue(x) : QJsonValue());
    return a;
}

std::vector<double> numbers(const QJsonValue &array)
{
    std::vector<double> out;
    for (const QJsonValue &v : array.toArray())
        out.push_back(v.isDouble() ? v.toDouble() : kNaN);
    return out;
}

/// The cumulative distribution of the finite values of `v`: steps at each sorted value.
std::vector<QPointF> cumulative(std::vector<double> v)
{
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
    std::sort(v.begin(), v.end());
    std::vector<QPointF> out;
    out.reserve(v.size() + 1);
    if (!v.empty())
        out.emplace_back(v.front(), 0.0);
    for (std::size_t i = 0; i < v.size(); ++i)
        out.emplace_back(v[i], 100.0 * double(i + 1) / double(v.size()));
    return out;
}

QColor sessionColour(int i)
{
    static const QColor colours[] = {style::kBlue, style::kOrange, style::kGreen, style::kVermilion,
                                     style::kPurple, style::kSky, style::kYellow, style::kBlack};
    return colours[i % 8];
}

/// The loop's mode as the console's mode label names it.
QString modeName(LoopMode mode)
{
    switch (mode) {
    case LoopMode::Idle: return ReportText::tr("IDLE");
    case LoopMode::Auto: return ReportText::tr("AUTO");
    case LoopMode::Manual: return ReportText::tr("MANUAL");
    case LoopMode::Hold: return ReportText::tr("HOLD");
    case LoopMode::SafeHold: return ReportText::tr("SAFE HOLD");
    case LoopMode::EStop: return ReportText::tr("E-STOP");
    }
    return QString::fromLatin1(toString(mode));
}

QColor modeColour(LoopMode mode)
{
    switch (mode) {
    case LoopMode::Idle: return style::kGrey;
    case LoopMode::Auto: return style::kBlue;
    case LoopMode::Manual: return style::kGreen;
    case LoopMode::Hold: return style::kOrange;
    case LoopMode::SafeHold: return style::kPurple;
    case LoopMode::EStop: return style::kVermilion;
    }
    return style::kGrey;
}

QColor runColour(const QString &kind)
{
    if (kind == QLatin1String("trace"))
        return style::kBlue;
    if (kind == QLatin1String("go-to-target"))
        return style::kSky;
    if (kind == QLatin1String("implant"))
        return style::kGreen;
    if (kind == QLatin1String("calibration"))
        return style::kPurple;
    if (kind == QLatin1String("torque-capture"))
        return style::kOrange;
    return style::kBlack; // a measurement
}

/// The photo as it was measured, with the matches drawn over it (numbered anchors, their
/// targets and the line between), from the measurement the session recorded.
QImage overlaid(const QImage &photo, const QJsonArray &errors)
{
    QImage image = photo.convertToFormat(QImage::Format_RGB32);
    QPainter painter(&image);
    painter.setRenderHint(QPainter::Antialiasing);
    const double unit = std::max(2.0, double(std::max(image.width(), image.height())) / 400.0);
    QFont font = style::figureFont(int(unit * 7));
    painter.setFont(font);
    for (const QJsonValue &v : errors) {
        const QJsonObject e = v.toObject();
        const QJsonArray a = e.value(QLatin1String("anchorPx")).toArray(), t = e.value(QLatin1String("targetPx")).toArray();
        if (a.size() != 2 || t.size() != 2)
            continue;
        const QPointF anchor(a[0].toDouble(), a[1].toDouble()), target(t[0].toDouble(), t[1].toDouble());
        painter.setPen(QPen(style::kOrange, unit));
        painter.drawLine(anchor, target);
        painter.drawEllipse(target, 3 * unit, 3 * unit);
        painter.setPen(QPen(style::kSky, unit));
        painter.drawEllipse(anchor, 5 * unit, 5 * unit);
        painter.drawText(anchor + QPointF(6 * unit, -6 * unit), QString::number(e.value(QLatin1String("anchor")).toInt()));
    }
    return image;
}

} // namespace

SampleSeries::SampleSeries(double t0S, double t1S) : m_data(std::make_unique<SampleSeriesData>(t0S, t1S)) {}

SampleSeries::~SampleSeries() = default;

void SampleSeries::add(const LoopSample &sample, const std::optional<devices::GroundTruth> &truth)
{
    collect(*m_data, sample, truth);
}

std::vector<ReportFigure> traceFigures(const QString &prefix, const QJsonObject &trace,
                  const std::vector<Eigen::Vector3d> &pathMm, SampleSeries &samples)
{
    std::vector<ReportFigure> out;
    SampleSeriesData &c = samples.data();
    // The path and the tip, from above and from the side, in {B}.
    {
        std::vector<Eigen::Vector3d> closed = pathMm;
        if (!closed.empty())
            closed.push_back(closed.front());
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("trace-path");
        f.figure.title = ReportText::tr("The path and the tip in the robot's base frame {B}");
        f.figure.caption = ReportText::tr("The traced path (grey), the true tip (blue, the simulator's ground truth) "
                                          "and the tracked tip (orange), seen from above (x–y) and from the side (x–z).");
        f.figure.size = QSize(1200, 560);
        for (auto [a, b, title] : {std::tuple{0, 1, ReportText::tr("top view")}, std::tuple{0, 2, ReportText::tr("side view")}}) {
            fig::Panel p;
            p.title = title;
            p.xTitle = ReportText::tr("x (mm)");
            p.yTitle = b == 1 ? ReportText::tr("y (mm)") : ReportText::tr("z (mm)");
            p.equalAspect = true;
            // The tracked tip's noise first, faint, so that the path shows through it.
            QColor tracked = style::kTrackedTip;
            tracked.setAlpha(150);
            p.series.push_back(series(ReportText::tr("tracked tip"), tracked, points2(c.trackedTip.points(), a, b),
                                      fig::Series::Kind::Line, false, 0.9));
            p.series.push_back(series(ReportText::tr("path"), style::kPath, points2(closed, a, b),
                                      fig::Series::Kind::Line, false, 3.0));
            if (c.haveTruth)
                p.series.push_back(series(ReportText::tr("true tip"), style::kTrueTip, points2(c.trueTip.points(), a, b)));
            f.figure.panels.push_back(std::move(p));
        }
        f.numbers = {{QStringLiteral("pathPoints"), qint64(pathMm.size())},
                     {QStringLiteral("trueTipPointsDrawn"), qint64(c.trueTip.points().size())},
                     {QStringLiteral("trackedTipPointsDrawn"), qint64(c.trackedTip.points().size())}};
        out.push_back(std::move(f));
    }

    const std::vector<double> errors = numbers(trace.value(QLatin1String("errorMmPerGoal")));
    const QJsonArray contact = trace.value(QLatin1String("contactPerGoal")).toArray();
    const double median = trace.value(QLatin1String("medianErrorMm")).toDouble(kNaN);
    const double p95 = trace.value(QLatin1String("p95ErrorMm")).toDouble(kNaN);
    const double max = trace.value(QLatin1String("maxErrorMm")).toDouble(kNaN);
    // The error along the path, contact goals marked.
    {
        std::vector<QPointF> all, inContact;
        for (std::size_t k = 0; k < errors.size(); ++k) {
            all.emplace_back(double(k + 1), errors[k]);
            if (k < std::size_t(contact.size()) && contact[qsizetype(k)].toBool() && std::isfinite(errors[k]))
                inContact.emplace_back(double(k + 1), errors[k]);
        }
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("trace-error");
        f.figure.title = ReportText::tr("The tip's error at each goal along the path");
        f.figure.caption = ReportText::tr("The distance of the tip from each goal when it was reached; goals reached in "
                                          "contact with the plate are marked. A gap is a goal skipped.");
        fig::Panel p;
        p.xTitle = ReportText::tr("goal");
        p.yTitle = ReportText::tr("error (mm)");
        p.xMin = 0.0;
        p.xMax = double(std::max<std::size_t>(errors.size(), 1));
        p.yMin = 0.0;
        p.series.push_back(series(ReportText::tr("error"), style::kError, all, fig::Series::Kind::Line));
        if (!inContact.empty())
            p.series.push_back(series(ReportText::tr("in contact"), style::kContact, inContact, fig::Series::Kind::Points));
        if (std::isfinite(median))
            p.rules.push_back(rule(Qt::Horizontal, median, ReportText::tr("median %1 mm").arg(ReportText::number(median, 3)), style::kBlack));
        if (std::isfinite(p95))
            p.rules.push_back(rule(Qt::Horizontal, p95, ReportText::tr("p95 %1 mm").arg(ReportText::number(p95, 3)), style::kGrey));
        f.figure.panels.push_back(std::move(p));
        f.numbers = {{QStringLiteral("errorMmPerGoal"), jsonArray(errors)},
                     {QStringLiteral("contactGoals"), trace.value(QLatin1String("contactGoals"))},
                     {QStringLiteral("medianErrorMm"), trace.value(QLatin1String("medianErrorMm"))},
                     {QStringLiteral("p95ErrorMm"), trace.value(QLatin1String("p95ErrorMm"))}};
        out.push_back(std::move(f));
    }
    // The error's cumulative distribution.
    {
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("trace-cdf");
        f.figure.title = ReportText::tr("The distribution of the tip's error over the goals reached");
        f.figure.caption = ReportText::tr("The share of goals reached within each error, with the median, the 95th "
                                          "percentile and the maximum marked.");
        f.figure.size = QSize(800, 480);
        fig::Panel p;
        p.xTitle = ReportText::tr("error (mm)");
        p.yTitle = ReportText::tr("goals within (%)");
        p.xMin = 0.0;
        p.yMin = 0.0;
        p.yMax = 100.0;
        p.series.push_back(series(QString(), style::kError, cumulative(errors), fig::Series::Kind::Steps));
        if (std::isfinite(median))
            p.rules.push_back(rule(Qt::Vertical, median, ReportText::tr("median %1").arg(ReportText::number(median, 3)), style::kBlack));
        if (std::isfinite(p95))
            p.rules.push_back(rule(Qt::Vertical, p95, QStringLiteral("p95 %1").arg(ReportText::number(p95, 3)), style::kGrey));
        if (std::isfinite(max))
            p.rules.push_back(rule(Qt::Vertical, max, ReportText::tr("max %1").arg(ReportText::number(max, 3)), style::kVermilion));
        f.figure.panels.push_back(std::move(p));
        f.numbers = {{QStringLiteral("medianErrorMm"), trace.value(QLatin1String("medianErrorMm"))},
                     {QStringLiteral("p95ErrorMm"), trace.value(QLatin1String("p95ErrorMm"))},
                     {QStringLiteral("maxErrorMm"), trace.value(QLatin1String("maxErrorMm"))},
                     {QStringLiteral("goals"), qint64(std::count_if(errors.begin(), errors.end(),
                                                                    [](double e) { return std::isfinite(e); }))}};
        out.push_back(std::move(f));
    }
    return out;
}

std::vector<ReportFigure> runFigures(const QString &prefix, const QJsonObject &report, SampleSeries &samples)
{
    std::vector<ReportFigure> out;
    SampleSeriesData &c = samples.data();
    // The session's timeline: its runs, the loop's mode, the safety events and warnings,
    // on one time axis.
    {
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("timeline");
        f.figure.title = ReportText::tr("The session's timeline");
        f.figure.caption = ReportText::tr("The runs (numbered as in the list of runs), the loop's mode (Idle, Auto: the "
                                          "closed loop, Manual: the keyboard, Hold, SafeHold, E-stop), the safety "
                                          "events and warnings, and each chamber's set point (dashed) and measured "
                                          "pressure (solid), on one time axis over the session.");
        f.figure.size = QSize(1200, 720);
        f.figure.columns = 1;
        const double t0 = c.modes.empty() ? 0.0 : c.modes.front().first;
        const double t1 = std::max(c.endS, t0 + 1e-3);
        auto strip = [&](const QString &title) {
            fig::Panel p;
            p.yTitle = title;
            p.yMin = 0.0;
            p.yMax = 1.0;
            p.yNumbers = false;
            p.xMin = t0;
            p.xMax = t1;
            p.xNumbers = false; // the pressures' axis at the foot numbers them all
            return p;
        };
        fig::Panel runs = strip(ReportText::tr("runs"));
        runs.heightShare = 0.7; // two legend rows at full size, also printed (at 0.7)
        const QJsonArray runList = report.value(QLatin1String("runs")).toArray();
        std::map<QString, bool> kindSeen;
        for (const QJsonValue &v : runList) {
            const QJsonObject o = v.toObject();
            const QString kind = o.value(QLatin1String("kind")).toString();
            const int k = o.value(QLatin1String("run")).toInt();
            double from = o.value(QLatin1String("startS")).toDouble(), to = o.value(QLatin1String("endS")).toDouble();
            to = std::max(to, from + (t1 - t0) * 0.004); // an instant (a measurement) still shows
            const QColor colour = runColour(kind);
            runs.spans.push_back({from, to, QString::number(k), colour});
            if (!kindSeen[kind]) {
                kindSeen[kind] = true;
                runs.series.push_back(series(ReportText::tr(kind.toStdString()), colour, {}));
            }
        }
        fig::Panel modes = strip(ReportText::tr("mode"));
        modes.heightShare = 0.7;
        std::map<LoopMode, bool> labelled;
        for (std::size_t k = 0; k < c.modes.size(); ++k) {
            const double to = k + 1 < c.modes.size() ? c.modes[k + 1].first : c.endS;
            modes.spans.push_back({c.modes[k].first, to, modeName(c.modes[k].second), modeColour(c.modes[k].second)});
            if (!labelled[c.modes[k].second]) {
                labelled[c.modes[k].second] = true;
                // A legend entry for each mode seen (a series with no points).
                modes.series.push_back(series(modeName(c.modes[k].second), modeColour(c.modes[k].second), {}));
            }
        }
        fig::Panel events = strip(ReportText::tr("events"));
        events.heightShare = 0.7;
        std::vector<QPointF> safety, warnings;
        for (const QJsonValue &v : report.value(QLatin1String("safetyEvents")).toArray())
            safety.emplace_back(v.toObject().value(QLatin1String("timeS")).toDouble(), 0.68);
        for (const QJsonValue &v : report.value(QLatin1String("warnings")).toArray())
            warnings.emplace_back(v.toObject().value(QLatin1String("timeS")).toDouble(), 0.32);
        events.series.push_back(series(ReportText::tr("safety event"), style::kVermilion, safety, fig::Series::Kind::Points,
                                       false, 2.4));
        events.series.push_back(series(ReportText::tr("warning"), style::kOrange, warnings, fig::Series::Kind::Points,
                                       false, 2.0));
        fig::Panel pressures;
        pressures.xTitle = ReportText::tr("time (s)");
        pressures.yTitle = ReportText::tr("pressure (kPa)");
        pressures.yMin = 0.0;
        pressures.xMin = t0;
        pressures.xMax = t1;
        pressures.heightShare = 2.6;
        for (int i = 0; i < 3; ++i) {
            pressures.series.push_back(series(ReportText::tr("set %1").arg(i + 1), style::chamberColour(i),
                                              c.setpoint[std::size_t(i)].points(), fig::Series::Kind::Steps, true, 1.2));
            pressures.series.push_back(series(ReportText::tr("chamber %1").arg(i + 1), style::chamberColour(i),
                                              c.measured[std::size_t(i)].points()));
        }
        events.xTitle.clear(); // the time axis is the pressures', at the foot
        f.figure.panels = {std::move(runs), std::move(modes), std::move(events), std::move(pressures)};
        f.numbers = {{QStringLiteral("maxMeasuredPressureKPa"), report.value(QLatin1String("maxMeasuredPressureKPa"))},
                     {QStringLiteral("secondsPerMode"), report.value(QLatin1String("secondsPerMode"))},
                     {QStringLiteral("changes"), qint64(c.modes.size())},
                     {QStringLiteral("runs"), qint64(runList.size())},
                     {QStringLiteral("safetyEvents"), qint64(safety.size())},
                     {QStringLiteral("warnings"), qint64(warnings.size())}};
        out.push_back(std::move(f));
    }
    return out;
}

std::vector<ReportFigure> implantFigures(const QString &prefix, const QJsonObject &implant,
                    const std::vector<AnchorRecord> &anchors, const std::vector<Eigen::Vector3d> &targetsMm,
                    SampleSeries &samples)
{
    std::vector<ReportFigure> out;
    SampleSeriesData &c = samples.data();
    // The anchors against their targets, in the plate's frame, and each anchor's offset from
    // its target (at the plate's scale a fraction of a millimetre does not show).
    {
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("implant-anchors");
        f.figure.title = ReportText::tr("Anchors against their targets on the plate");
        f.figure.caption = ReportText::tr("Left: each anchor (blue) where it went in and its target (black), in the plate's "
                                          "frame {S}, as the tracker placed it. Right: each anchor's offset from its target "
                                          "(tracked), with circles at the mean and the largest error (the ground truth "
                                          "where the bench is simulated).");
        f.figure.size = QSize(1200, 560);
        fig::Panel plate, offsets;
        plate.title = ReportText::tr("on the plate");
        plate.xTitle = ReportText::tr("x on the plate (mm)");
        plate.yTitle = ReportText::tr("y on the plate (mm)");
        plate.equalAspect = true;
        offsets.title = ReportText::tr("offset from the target");
        offsets.xTitle = ReportText::tr("x offset (mm)");
        offsets.yTitle = ReportText::tr("y offset (mm)");
        offsets.equalAspect = true;
        std::vector<QPointF> targets, placed, offset;
        for (const Eigen::Vector3d &t : targetsMm)
            targets.emplace_back(t.x(), t.y());
        QJsonArray list;
        double largest = 0.0, sum = 0.0;
        for (const AnchorRecord &a : anchors) {
            placed.emplace_back(a.anchorPlateMm.x(), a.anchorPlateMm.y());
            const double error = std::isfinite(a.trueErrorMm) ? a.trueErrorMm : a.trackedErrorMm;
            if (a.target >= 0 && std::size_t(a.target) < targetsMm.size()) {
                const Eigen::Vector3d &t = targetsMm[std::size_t(a.target)];
                offset.emplace_back(a.anchorPlateMm.x() - t.x(), a.anchorPlateMm.y() - t.y());
            }
            largest = std::max(largest, error);
            sum += error;
            list.append(QJsonObject{{QStringLiteral("anchor"), a.anchor + 1},
                                    {QStringLiteral("target"), a.target + 1},
                                    {QStringLiteral("anchorPlateMm"), QJsonArray{a.anchorPlateMm.x(), a.anchorPlateMm.y()}},
                                    {QStringLiteral("errorMm"), error}});
        }
        plate.series.push_back(series(ReportText::tr("target"), style::kBlack, targets, fig::Series::Kind::Points, false, 2.4));
        plate.series.push_back(series(ReportText::tr("anchor"), style::kBlue, placed, fig::Series::Kind::Points, false, 2.4));
        if (!anchors.empty()) {
            const double mean = sum / double(anchors.size());
            offsets.circles.push_back({QPointF(0, 0), std::max(mean, 1e-3), style::kGrey, true});
            offsets.circles.push_back({QPointF(0, 0), std::max(largest, 1e-3), style::kVermilion, true});
            offsets.series.push_back(series(ReportText::tr("mean %1 mm").arg(ReportText::number(mean, 2)), style::kGrey, {},
                                            fig::Series::Kind::Line, true));
            offsets.series.push_back(series(ReportText::tr("max %1 mm").arg(ReportText::number(largest, 2)), style::kVermilion, {},
                                            fig::Series::Kind::Line, true));
        }
        offsets.series.push_back(series(ReportText::tr("target"), style::kBlack, {QPointF(0, 0)}, fig::Series::Kind::Points,
                                        false, 2.4));
        offsets.series.push_back(series(ReportText::tr("anchor"), style::kBlue, offset, fig::Series::Kind::Points, false, 2.4));
        f.figure.panels.push_back(std::move(plate));
        f.figure.panels.push_back(std::move(offsets));
        f.numbers = {{QStringLiteral("anchors"), list}};
        out.push_back(std::move(f));
    }
    // Per-anchor errors.
    {
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("implant-errors");
        f.figure.title = ReportText::tr("Each anchor's implant error");
        f.figure.caption = ReportText::tr("The error of each anchor (bars: from the ground truth where the bench is "
                                          "simulated, else the tracker) and the tracked error (points), with the mean.");
        f.figure.size = QSize(800, 420);
        fig::Panel p;
        p.xTitle = ReportText::tr("anchor");
        p.yTitle = ReportText::tr("error (mm)");
        p.yMin = 0.0;
        p.xIntegers = true;
        std::vector<QPointF> tracked;
        for (const AnchorRecord &a : anchors) {
            const double error = std::isfinite(a.trueErrorMm) ? a.trueErrorMm : a.trackedErrorMm;
            p.bars.push_back({double(a.anchor + 1), error, std::nullopt, std::nullopt, style::kBlue});
            tracked.emplace_back(double(a.anchor + 1), a.trackedErrorMm);
        }
        p.series.push_back(series(ReportText::tr("error"), style::kBlue, {}, fig::Series::Kind::Line, false, 10.0));
        p.series.push_back(series(ReportText::tr("tracked"), style::kOrange, tracked, fig::Series::Kind::Points, false, 2.4));
        const double mean = implant.value(QLatin1String("meanErrorMm")).toDouble(kNaN);
        if (std::isfinite(mean))
            p.rules.push_back(rule(Qt::Horizontal, mean, ReportText::tr("mean %1 mm").arg(ReportText::number(mean, 2)), style::kBlack));
        if (!anchors.empty()) {
            p.xMin = 0.4;
            p.xMax = double(anchors.back().anchor + 1) + 0.6;
        }
        f.figure.panels.push_back(std::move(p));
        f.numbers = {{QStringLiteral("meanErrorMm"), implant.value(QLatin1String("meanErrorMm"))},
                     {QStringLiteral("minErrorMm"), implant.value(QLatin1String("minErrorMm"))},
                     {QStringLiteral("maxErrorMm"), implant.value(QLatin1String("maxErrorMm"))}};
        out.push_back(std::move(f));
    }
    // Each anchor's torque.
    if (!anchors.empty()) {
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("implant-torque");
        f.figure.title = ReportText::tr("The handle's torque for each anchor");
        f.figure.caption = ReportText::tr("From the anchor's loading to its check: the preload (dashed, and when it was "
                                          "reached), the deployment peak the procedure measured (dashed) and the detected "
                                          "self-release (vertical line).");
        const int columns = std::min<int>(3, int(anchors.size()));
        const int rows = (int(anchors.size()) + columns - 1) / columns;
        f.figure.columns = columns;
        f.figure.size = QSize(1200, 60 + 300 * rows);
        QJsonArray list;
        for (const AnchorRecord &a : anchors) {
            const auto found = c.anchors.find(a.anchor);
            fig::Panel p;
            p.title = ReportText::tr("anchor %1").arg(a.anchor + 1);
            p.xTitle = ReportText::tr("time since loading (s)");
            p.yTitle = ReportText::tr("torque (N·mm)");
            double releaseS = kNaN, preloadS = kNaN;
            if (found != c.anchors.end()) {
                const SampleSeriesData::AnchorTrace &t = found->second;
                p.series.push_back(series(ReportText::tr("torque"), style::kTorque, t.torque));
                releaseS = seconds(a.implantedAt) - t.startS;
                preloadS = t.preloadReachedS;
            }
            p.rules.push_back(rule(Qt::Horizontal, a.preloadNmm, ReportText::tr("preload %1").arg(ReportText::number(a.preloadNmm, 2)),
                                   style::kGreen));
            if (std::isfinite(preloadS))
                p.rules.push_back(rule(Qt::Vertical, preloadS, ReportText::tr("preload reached"), style::kGreen));
            if (std::isfinite(releaseS))
                p.rules.push_back(rule(Qt::Vertical, releaseS, ReportText::tr("release"), style::kVermilion, false));
            // The deployment peak as the procedure measured it (filtered: the raw samples'
            // maximum is a spike of the sensor's).
            p.rules.push_back(rule(Qt::Horizontal, a.peakNmm, ReportText::tr("peak %1").arg(ReportText::number(a.peakNmm, 2)),
                                   style::kVermilion));
            list.append(QJsonObject{{QStringLiteral("anchor"), a.anchor + 1},
                                    {QStringLiteral("preloadNmm"), a.preloadNmm},
                                    {QStringLiteral("torquePeakNmm"), a.peakNmm},
                                    {QStringLiteral("releaseTimeS"), a.releaseAfterS},
                                    {QStringLiteral("preloadReachedAtS"), std::isfinite(preloadS) ? QJsonValue(preloadS) : QJsonValue()},
                                    {QStringLiteral("releaseAtS"), std::isfinite(releaseS) ? QJsonValue(releaseS) : QJsonValue()}});
            f.figure.panels.push_back(std::move(p));
        }
        f.numbers = {{QStringLiteral("anchors"), list}};
        out.push_back(std::move(f));
    }
    // Contact force over time.
    {
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("implant-force");
        f.figure.title = ReportText::tr("Contact force over time");
        f.figure.caption = ReportText::tr("The force on the plate: the true force where the bench is simulated and the "
                                          "force the loop sensed through the SBA's compliance, with the 5.5 N line above "
                                          "which tissue is damaged.");
        fig::Panel p;
        p.xTitle = ReportText::tr("time (s)");
        p.yTitle = ReportText::tr("force (N)");
        p.yMin = 0.0;
        if (c.haveTruth)
            p.series.push_back(series(ReportText::tr("true force"), style::kContact, c.forceTrue.points()));
        p.series.push_back(series(ReportText::tr("sensed force"), style::kSky, c.forceSensed.points(),
                                  fig::Series::Kind::Line, true));
        p.rules.push_back(rule(Qt::Horizontal, kTissueDamageForceN, ReportText::tr("tissue damage 5.5 N"), style::kLimit, false));
        f.figure.panels.push_back(std::move(p));
        f.numbers = {{QStringLiteral("maxContactForceN"), implant.value(QLatin1String("maxContactForceN"))},
                     {QStringLiteral("maxContactForceEstimateN"), implant.value(QLatin1String("maxContactForceEstimateN"))},
                     {QStringLiteral("damageLineN"), kTissueDamageForceN}};
        out.push_back(std::move(f));
    }
    return out;
}

std::vector<ReportFigure> calibrationFigures(const QString &prefix, const devices::BenchProfile &profile,
                        const SessionCalibration &cal)
{
    std::vector<ReportFigure> out;
    const std::vector<BenchObservation> &holds = cal.recorded.holds;
    if (const auto &a = cal.actuator) {
        double maxKPa = 1.0;
        for (const BenchObservation &o : holds)
            maxKPa = std::max(maxKPa, o.pressuresKPa.maxCoeff());
        ReportFigure f;
        ui::ActuatorPlot plot = actuatorPlot(profile, *a, holds, std::ceil(maxKPa));
        plot.title = ReportText::tr("Displacement against pressure per chamber: %1 holds, the model before and after the fit")
                         .arg(plot.holds);
        plot.text = {ReportText::tr("Chamber %1"),        ReportText::tr("pressure (kPa)"),
                     ReportText::tr("tip displacement (mm)"), ReportText::tr("measured, rising"),
                     ReportText::tr("measured, falling"), ReportText::tr("model before"),
                     ReportText::tr("model after"),       ReportText::tr("stiction"),
                     ReportText::tr("stiction band")};
        f.figure = ui::actuatorPlotFigure(plot);
        f.figure.name = prefix + QStringLiteral("calibration-actuator");
        f.figure.caption = ReportText::tr("The paper's Fig. 3c: per chamber, the measured displacement against its "
                                          "pressure (up and down: the hysteresis) with the model before and after the "
                                          "fit; below %1 kPa (shaded) the films' stiction.")
                               .arg(kStictionBelowKPa);
        f.numbers = {{QStringLiteral("holds"), qint64(holds.size())}, {QStringLiteral("maxKPa"), std::ceil(maxKPa)}};
        out.push_back(std::move(f));

        ReportFigure r;
        r.figure.name = prefix + QStringLiteral("calibration-residuals");
        r.figure.title = ReportText::tr("The fit's residual at each hold");
        r.figure.caption = ReportText::tr("The distance between the fitted model's tip and the tracked tip at each hold, "
                                          "against the hold's highest pressure; holds in the stiction band are not fitted.");
        fig::Panel p;
        p.xTitle = ReportText::tr("highest chamber pressure (kPa)");
        p.yTitle = ReportText::tr("residual (mm)");
        p.xMin = 0.0; // a vented chamber reads a little below 0 (the sensor's noise)
        p.yMin = 0.0;
        std::vector<QPointF> used, unused;
        for (std::size_t k = 0; k < holds.size() && k < a->fit.residualsMm.size(); ++k)
            (k < a->fit.used.size() && a->fit.used[k] ? used : unused)
                .emplace_back(holds[k].pressuresKPa.maxCoeff(), a->fit.residualsMm[k]);
        p.series.push_back(series(ReportText::tr("fitted"), style::kBlue, used, fig::Series::Kind::Points, false, 2.0));
        p.series.push_back(series(ReportText::tr("not fitted"), style::kGrey, unused, fig::Series::Kind::Points, false, 2.0));
        p.rules.push_back(rule(Qt::Horizontal, a->fit.rmsMm, ReportText::tr("RMS %1 mm").arg(ReportText::number(a->fit.rmsMm, 3)),
                               style::kBlack));
        r.figure.panels.push_back(std::move(p));
        r.numbers = {{QStringLiteral("fitRmsMm"), a->fit.rmsMm}, {QStringLiteral("residualMmPerHold"), jsonArray(a->fit.residualsMm)}};
        out.push_back(std::move(r));
    }
    if (const auto &t = cal.tracker) {
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("calibration-tracker");
        f.figure.title = ReportText::tr("Tracker registration: each pose's residual and leave-one-out error");
        f.figure.caption = ReportText::tr("Per pose, the registered model tip's distance from the tracked tip (bars) and "
                                          "the target registration error with that pose left out (points); FRE and TRE "
                                          "are their RMS.");
        f.figure.size = QSize(1000, 440);
        fig::Panel p;
        p.xTitle = ReportText::tr("pose");
        p.yTitle = ReportText::tr("distance (mm)");
        p.yMin = 0.0;
        std::vector<QPointF> tre;
        for (std::size_t k = 0; k < t->residualsMm.size(); ++k) {
            p.bars.push_back({double(k + 1), t->residualsMm[k], std::nullopt, std::nullopt, style::kBlue});
            if (k < t->looTreMm.size())
                tre.emplace_back(double(k + 1), t->looTreMm[k]);
        }
        // The bars' legend entry: a series with no points, drawn as a broad stroke.
        p.series.push_back(series(ReportText::tr("residual"), style::kBlue, {}, fig::Series::Kind::Line, false, 10.0));
        p.series.push_back(series(ReportText::tr("leave-one-out TRE"), style::kOrange, tre, fig::Series::Kind::Points, false, 2.4));
        p.rules.push_back(rule(Qt::Horizontal, t->freMm, ReportText::tr("FRE %1 mm").arg(ReportText::number(t->freMm, 3)), style::kBlack));
        p.rules.push_back(rule(Qt::Horizontal, t->treMm, ReportText::tr("TRE %1 mm").arg(ReportText::number(t->treMm, 3)), style::kGrey));
        p.xMin = 0.4;
        p.xMax = double(t->residualsMm.size()) + 0.6;
        // Headroom over the largest, so that its marker is not cut by the frame.
        double top = 0.0;
        for (double v : t->residualsMm)
            top = std::max(top, std::isfinite(v) ? v : 0.0);
        for (double v : t->looTreMm)
            top = std::max(top, std::isfinite(v) ? v : 0.0);
        p.yMax = 1.1 * std::max(top, std::max(t->freMm, t->treMm));
        f.figure.panels.push_back(std::move(p));
        f.numbers = {{QStringLiteral("freMm"), t->freMm},
                     {QStringLiteral("treMm"), t->treMm},
                     {QStringLiteral("residualMmPerPose"), jsonArray(t->residualsMm)},
                     {QStringLiteral("leaveOneOutTreMmPerPose"), jsonArray(t->looTreMm)}};
        out.push_back(std::move(f));
    }
    return out;
}

std::vector<ReportFigure> measureFigures(const QString &prefix, const std::vector<devices::SessionEvent> &events)
{
    std::vector<ReportFigure> out;
    int n = 0;
    for (const devices::SessionEvent &e : events) {
        if (e.kind != "measurement")
            continue;
        ++n;
        const QJsonObject m = QJsonDocument::fromJson(QByteArray::fromStdString(e.data)).object();
        const QJsonArray errors = m.value(QLatin1String("errors")).toArray();
        const QString photoPath = QString::fromStdString(e.text);
        ReportFigure f;
        f.figure.name = prefix + QStringLiteral("measure-%1").arg(n);
        f.figure.title = ReportText::tr("Photo measurement %1: %2").arg(n).arg(QFileInfo(photoPath).fileName());
        f.figure.size = QSize(1200, 560);
        QImage photo;
        const bool havePhoto = files::checkReadableRegularFile(QFile::encodeName(photoPath).toStdString()).ok()
                               && photo.load(photoPath);
        if (havePhoto) {
            fig::Panel shot;
            shot.title = ReportText::tr("the photo, matches drawn");
            shot.photo = overlaid(photo, errors);
            f.figure.panels.push_back(std::move(shot));
        }
        fig::Panel p;
        p.title = ReportText::tr("anchors against targets");
        p.xTitle = ReportText::tr("x (mm)");
        p.yTitle = ReportText::tr("y (mm)");
        p.equalAspect = true;
        p.flipY = true; // the photo's rows go down
        std::vector<QPointF> anchors, targets;
        for (const QJsonValue &v : errors) {
            const QJsonObject err = v.toObject();
            const QJsonArray a = err.value(QLatin1String("anchorMm")).toArray(), t = err.value(QLatin1String("targetMm")).toArray();
            if (a.size() != 2 || t.size() != 2)
                continue;
            anchors.emplace_back(a[0].toDouble(), a[1].toDouble());
            targets.emplace_back(t[0].toDouble(), t[1].toDouble());
            p.circles.push_back({targets.back(), std::max(err.value(QLatin1String("errorMm")).toDouble(), 1e-3), style::kBlue, true});
        }
        p.series.push_back(series(ReportText::tr("target"), style::kBlack, targets, fig::Series::Kind::Points, false, 2.4));
        p.series.push_back(series(ReportText::tr("anchor"), style::kBlue, anchors, fig::Series::Kind::Points, false, 2.4));
        f.figure.panels.push_back(std::move(p));
        f.figure.caption = havePhoto ? ReportText::tr("The photo with each anchor (circle, numbered) joined to its target, "
                                                      "and the same in millimetres on the plate.")
                                     : ReportText::tr("The photo %1 is no longer there; the anchors and targets in "
                                                      "millimetres as measured.")
                                           .arg(photoPath);
        f.numbers = {{QStringLiteral("photo"), photoPath},
                     {QStringLiteral("photoFound"), havePhoto},
                     {QStringLiteral("errors"), errors},
                     {QStringLiteral("meanErrorMm"), m.value(QLatin1String("meanErrorMm"))},
                     {QStringLiteral("maxErrorMm"), m.value(QLatin1String("maxErrorMm"))}};
        out.push_back(std::move(f));

    }
    return out;
}

/// The figures that compare several sessions: the trace error's and the anchors' error's
/// distributions overlaid.
std::vector<ReportFigure> comparisonFigures(const std::vector<QJsonObject> &reports)
{
    std::vector<ReportFigure> out;
    auto overlay = [&](const char *section, const char *field, const QString &name, const QString &title,
                       const QString &xTitle) {
        ReportFigure f;
        f.figure.name = name;
        f.figure.title = title;
        f.figure.size = QSize(900, 480);
        fig::Panel p;
        p.xTitle = xTitle;
        p.yTitle = ReportText::tr("within (%)");
        p.xMin = 0.0;
        p.yMin = 0.0;
        p.yMax = 100.0;
        QJsonArray medians;
        for (std::size_t k = 0; k < reports.size(); ++k) {
            const QJsonObject s = reports[k].value(QLatin1String(section)).toObject();
            std::vector<double> values;
            if (std::string_view(section) == "trace")
                values = numbers(s.value(QLatin1String(field)));
            else
                for (const QJsonValue &a : s.value(QLatin1String("perAnchor")).toArray())
                    values.push_back(a.toObject().value(QLatin1String(field)).toDouble(
                        a.toObject().value(QLatin1String("trackedErrorMm")).toDouble(kNaN)));
            if (values.empty())
                continue;
            p.series.push_back(series(ReportText::tr("%1. seed %2").arg(k + 1).arg(reports[k].value(QLatin1String("seed")).toString()),
                                      sessionColour(int(k)), cumulative(values), fig::Series::Kind::Steps, false, 2.0));
            medians.append(QJsonObject{{QStringLiteral("session"), qint64(k + 1)}, {QStringLiteral("values"), jsonArray(values)}});
        }
        if (p.series.size() < 2)
            return;
        f.figure.panels.push_back(std::move(p));
        f.figure.caption = ReportText::tr("%1, one line per session.").arg(title);
        f.numbers = {{QStringLiteral("sessions"), medians}};
        out.push_back(std::move(f));
    };
    overlay("trace", "errorMmPerGoal", QStringLiteral("comparison-trace-error"),
            ReportText::tr("The trace error's distribution per session"), ReportText::tr("error (mm)"));
    overlay("implant", "errorMm", QStringLiteral("comparison-anchor-error"),
            ReportText::tr("The anchors' error's distribution per session"), ReportText::tr("anchor error (mm)"));
    return out;
}

} // namespace coil::app
