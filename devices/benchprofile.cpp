// SPDX-License-Identifier: BSD-3-Clause
#include "benchprofile.h"

#include "settingtext.h"

#include "core/files/pathcheck.h"
#include "core/format.h"
#include "core/json.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonParseError>

#include <cmath>
#include <functional>
#include <initializer_list>
#include <limits>
#include <set>

#include <sys/stat.h>

namespace coil::devices {

namespace {

/// No frame of a bench (a tracker's mounting, a CT's registration, the plate) is farther
/// from the robot's base than this.
constexpr double kMaxFrameOffsetMm = 2000.0;
/// A Hall sensor's counts (16 bits and then some) and a delivery handle's torque.
constexpr double kMaxTorqueCounts = 1e6;
constexpr double kMaxPairTorqueNmm = 1000.0;

constexpr qint64 kMaxProfileBytes = 4 * 1024 * 1024;

/// Walks one JSON object, remembering the dotted path for messages and which keys were
/// read, so that a misspelt field is an error rather than a silent default.
class Reader {
public:
    Reader(const QJsonObject &object, std::string path, std::string &error)
        : m_object(object), m_path(std::move(path)), m_error(error)
    {
    }

    std::string field(const char *key) const
    {
        return m_path.empty() ? std::string(key) : m_path + "." + key;
    }

    void number(const char *key, double &out, double min, double max)
    {
        m_seen.insert(QString::fromLatin1(key));
        const QJsonValue v = m_object.value(QLatin1String(key));
        if (v.isUndefined() || !m_error.empty())
            return;
        const double value = v.toDouble(std::numeric_limits<double>::quiet_NaN());
        if (!v.isDouble() || !std::isfinite(value) || value < min || value > max) {
            fail(field(key) + " must be a number from " + text(min) + " to " + text(max)
                 + ", got " + shownValue(v));
            return;
        }
        out = value;
    }

    void integer(const char *key, int &out, int min, int max)
    {
        double value = out;
        number(key, value, min, max);
        if (m_error.empty() && value != std::floor(value))
            fail(field(key) + " must be a whole number, got " + text(value));
        out = int(value);
    }

    void boolean(const char *key, bool &out)
    {
        m_seen.insert(QString::fromLatin1(key));
        const QJsonValue v = m_object.value(QLatin1String(key));
        if (v.isUndefined() || !m_error.empty())
            return;
        if (!v.isBool()) {
            fail(field(key) + " must be true or false, got " + shownValue(v));
            return;
        }
        out = v.toBool();
    }

    void string(const char *key, std::string &out)
    {
        m_seen.insert(QString::fromLatin1(key));
        const QJsonValue v = m_object.value(QLatin1String(key));
        if (v.isUndefined() || !m_error.empty())
            return;
        if (!v.isString() || v.toString().isEmpty()) {
            fail(field(key) + " must be a non-empty string, got " + shownValue(v));
            return;
        }
        out = v.toString().toStdString();
    }

    /// A value each chamber has: one number for the three, or an array of three.
    void perChamber(const char *key, std::array<double, 3> &out, double min, double max)
    {
        const QJsonValue v = m_object.value(QLatin1String(key));
        if (!v.isArray()) {
            double value = out[0];
            number(key, value, min, max);
            if (!v.isUndefined() && !failed())
                out.fill(value);
            return;
        }
        std::array<double, 3> values = out;
        fixedArray(key, 3, [&](int i, double x) { values[i] = x; });
        if (failed())
            return;
        for (int i = 0; i < 3; ++i) {
            if (!std::isfinite(values[i]) || values[i] < min || values[i] > max) {
                fail(field(key) + "[" + std::to_string(i) + "] (chamber " + std::to_string(i + 1)
                     + ") must be a number from " + text(min) + " to " + text(max) + ", got "
                     + text(values[i]));
                return;
            }
        }
        out = values;
    }

    void vector(const char *key, Eigen::Vector3d &out)
    {
        fixedArray(key, 3, [&](int i, double v) { out(i) = v; });
    }

    void fixedArray(const char *key, int size, const std::function<void(int, double)> &set)
    {
        m_seen.insert(QString::fromLatin1(key));
        const QJsonValue v = m_object.value(QLatin1String(key));
        if (v.isUndefined() || !m_error.empty())
            return;
        const QJsonArray array = v.toArray();
        if (!v.isArray() || array.size() != size) {
            fail(field(key) + " must be an array of " + std::to_string(size) + " numbers, got "
                 + shownValue(v));
            return;
        }
        for (int i = 0; i < size; ++i) {
            if (!array[i].isDouble()) {
                fail(field(key) + "[" + std::to_string(i) + "] must be a number, got "
                     + shownValue(array[i]));
                return;
            }
            set(i, array[i].toDouble());
        }
    }

    /// A nested object, read by `read`; absent objects are skipped.
    void object(const char *key, const std::function<void(Reader &)> &read)
    {
        m_seen.insert(QString::fromLatin1(key));
        const QJsonValue v = m_object.value(QLatin1String(key));
        if (v.isUndefined() || !m_error.empty())
            return;
        if (!v.isObject()) {
            fail(field(key) + " must be an object, got " + shownValue(v));
            return;
        }
        Reader inner(v.toObject(), field(key), m_error);
        read(inner);
        inner.finish();
    }

    /// Every key must have been read.
    void finish()
    {
        if (!m_error.empty())
            return;
        for (auto it = m_object.begin(); it != m_object.end(); ++it) {
            if (!m_seen.contains(it.key())) {
                fail(fieldName(m_path, it.key()) + " is not a known field");
                return;
            }
        }
    }

    void markSeen(const char *key) { m_seen.insert(QString::fromLatin1(key)); }
    bool has(const char *key) const { return m_object.contains(QLatin1String(key)); }
    const QJsonObject &json() const { return m_object; }
    void fail(const std::string &message)
    {
        if (m_error.empty())
            m_error = message;
    }
    bool failed() const { return !m_error.empty(); }

private:
    /// As given, to the last digit: "100.00000000001", not "100".
    static std::string text(double v) { return coil::number(v); }

    QJsonObject m_object;
    std::string m_path;
    std::string &m_error;
    std::set<QString> m_seen;
};

void readGeometry(Reader &r, RobotGeometry &g)
{
    r.perChamber("chamberOffsetMm", g.chamberOffsetMm, 1.0, 30.0);
    r.number("toolGuideMm", g.toolGuideMm, 0.0, 50.0);
}

void readBalloon(Reader &r, BalloonParams &b)
{
    r.number("radiusMm", b.radiusMm, 0.5, 20.0);
    r.number("filmThicknessMm", b.filmThicknessMm, 0.001, 1.0);
    r.number("youngsModulusNPerMm2", b.youngsModulusNPerMm2, 0.01, 10000.0);
    r.perChamber("openEndCorrection", b.openEndCorrection, 0.01, 1.0);
    r.integer("balloonsPerStack", b.balloonsPerStack, 1, 200);
    r.perChamber("deflatedLengthMm", b.deflatedLengthMm, 0.5, 200.0);
    r.perChamber("stictionBelowKPa", b.stictionBelowKPa, 0.0, 50.0);
    r.perChamber("stictionExponent", b.stictionExponent, 1.0, 6.0);
    r.perChamber("playMm", b.playMm, 0.0, 10.0);
    r.perChamber("stictionPlayMm", b.stictionPlayMm, 0.0, 10.0);
}

/// A setting that schema 1 gave as a count of frames or steps and schema 2 gives as a
/// time: the schema-1 field is read only in a schema-1 profile, and converted.
struct RenamedField {
    const char *oldKey;
    const char *newKey;
};

/// Refuses a profile that gives both fields of a pair, an old one in schema 2 or a new one
/// in schema 1. True if the old field is given (and may be read).
bool oldFieldGiven(Reader &r, int schema, const RenamedField &f)
{
    if (r.failed())
        return false;
    const bool old = r.has(f.oldKey);
    if (old && r.has(f.newKey)) {
        r.fail(r.field(f.oldKey) + " and " + r.field(f.newKey)
               + " both set the same thing: give only " + r.field(f.newKey));
        return false;
    }
    if (old && schema >= 2) {
        r.fail(r.field(f.oldKey) + " is a schema-1 field: a schema-2 profile gives " + r.field(f.newKey)
               + " instead (devices/README.md, \"Schema 1 profiles\")");
        return false;
    }
    if (r.has(f.newKey) && schema < 2) {
        r.fail(r.field(f.newKey) + " needs \"schema\": 2 (a schema-1 profile gives " + r.field(f.oldKey) + ")");
        return false;
    }
    return old;
}

void readPlanner(Reader &r, PlannerConfig &p, int schema)
{
    // Schema 1 counted in tracker frames; its values are converted at the Aurora's 40 Hz,
    // so that an old profile behaves as before on a 40 Hz tracker.
    constexpr double f = kNominalTrackerRateHz;
    r.number("goalToleranceMm", p.goalToleranceMm, 0.01, 10.0);
    if (oldFieldGiven(r, schema, {"gain", "gainTimeConstantS"})) {
        double gain = 0.5;
        r.number("gain", gain, 0.01, 0.99);
        p.gainTimeConstantS = timeConstantOfStepFraction(gain, f);
    } else {
        r.markSeen("gain");
        r.number("gainTimeConstantS", p.gainTimeConstantS, 0.001, 10.0);
    }
    if (oldFieldGiven(r, schema, {"tipFilterWeight", "tipFilterTimeConstantS"})) {
        double weight = 1.0;
        r.number("tipFilterWeight", weight, 0.001, 1.0);
        p.tipFilterTimeConstantS = timeConstantOfStepFraction(weight, f);
    } else {
        r.markSeen("tipFilterWeight");
        r.number("tipFilterTimeConstantS", p.tipFilterTimeConstantS, 0.0, 60.0);
    }
    if (oldFieldGiven(r, schema, {"maxStepMm", "maxChamberSpeedMmPerS"})) {
        double stepMm = 0.5;
        r.number("maxStepMm", stepMm, 0.01, 10.0);
        p.maxChamberSpeedMmPerS = stepMm * f;
    } else {
        r.markSeen("maxStepMm");
        r.number("maxChamberSpeedMmPerS", p.maxChamberSpeedMmPerS, 0.1, 1000.0);
    }
    if (oldFieldGiven(r, schema, {"firstGoalSettleSteps", "firstGoalSettleS"})) {
        // n steps in a row within ε span n − 1 frame intervals.
        int steps = 1;
        r.integer("firstGoalSettleSteps", steps, 1, 1000);
        p.firstGoalSettleS = (steps - 1) / f;
    } else {
        r.markSeen("firstGoalSettleSteps");
        r.number("firstGoalSettleS", p.firstGoalSettleS, 0.0, 60.0);
    }
    r.object("adaptation", [&](Reader &a) {
        AdaptationConfig &c = p.adaptation;
        a.boolean("enabled", c.enabled);
        a.number("readingNoiseMm", c.readingNoiseMm, 0.01, 5.0);
        a.number("modelNoiseMm", c.modelNoiseMm, 0.0, 20.0);
        a.number("maxBiasMm", c.maxBiasMm, 0.1, 20.0);
        a.number("maxLargeInnovationS", c.maxLargeInnovationS, 0.05, 60.0);
    });
}

void readLimits(Reader &r, SafetyLimits &l)
{
    // The saline ceiling of the SBA is 100 kPa; a profile may only lower it.
    r.number("maxPressureKPa", l.maxPressureKPa, 1.0, 100.0);
    r.number("maxPressureRateKPaPerS", l.maxPressureRateKPaPerS, 0.1, 1000.0);
    r.number("overPressureMarginKPa", l.overPressureMarginKPa, 0.5, 20.0);
    // A 20 Hz tracker 75 ms late needs 150 ms; beyond 250 ms the loop would move blind too long.
    r.number("trackerTimeoutMs", l.trackerTimeoutMs, 10.0, 250.0);
    r.number("heartbeatPeriodMs", l.heartbeatPeriodMs, 5.0, 100.0);
    r.number("goalTimeoutS", l.goalTimeoutS, 0.1, 600.0);
    r.number("trackerAutoResumeMs", l.trackerAutoResumeMs, 0.0, 5000.0);
    r.number("maxContactForceN", l.maxContactForceN, 0.1, 5.5);
    r.number("contactStiffnessNPerMm", l.contactStiffnessNPerMm, 0.01, 100.0);
    r.number("minTissueClearanceMm", l.minTissueClearanceMm, 0.0, 50.0);
}

void readTrackerToBase(Reader &r, Eigen::Isometry3d &t)
{
    Eigen::Vector3d translation = t.translation();
    Eigen::Vector4d q(1.0, 0.0, 0.0, 0.0);
    r.vector("translationMm", translation);
    r.fixedArray("rotationQuaternionWxyz", 4, [&](int i, double v) { q(i) = v; });
    if (r.failed())
        return;
    if (std::abs(q.norm() - 1.0) > 1e-3) {
        r.fail(r.field("rotationQuaternionWxyz") + " must be a unit quaternion, its norm is "
               + number(q.norm()));
        return;
    }
    // A tracker or a CT frame kilometres from the robot is a typing error, not a bench.
    if (translation.norm() > kMaxFrameOffsetMm) {
        r.fail(r.field("translationMm") + " is " + number(translation.norm()) + " mm from the base: more than "
               + number(kMaxFrameOffsetMm) + " mm, no bench is that large");
        return;
    }
    t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(q(0), q(1), q(2), q(3)).normalized().toRotationMatrix();
    t.translation() = translation;
}

void readCtToBase(Reader &r, Eigen::Affine3d &t)
{
    Eigen::Isometry3d rigid = Eigen::Isometry3d::Identity();
    readTrackerToBase(r, rigid);
    double scale = 1.0;
    r.number("scale", scale, 0.5, 2.0);
    if (r.failed())
        return;
    t = Eigen::Affine3d::Identity();
    t.linear() = scale * rigid.linear();
    t.translation() = rigid.translation();
}

void readSim(Reader &r, SimParams &s, int schema)
{
    r.object("plant", [&](Reader &p) {
        p.perChamber("openEndCorrectionScale", s.plant.openEndCorrectionScale, 0.5, 1.5);
        p.perChamber("deflatedLengthScale", s.plant.deflatedLengthScale, 0.5, 1.5);
        p.number("chamberOffsetScale", s.plant.chamberOffsetScale, 0.5, 1.5);
        p.number("stictionBelowKPa", s.plant.stictionBelowKPa, 0.0, 50.0);
        p.number("stictionExponent", s.plant.stictionExponent, 1.0, 10.0);
        p.number("hysteresisMm", s.plant.hysteresisMm, 0.0, 20.0);
        p.number("hysteresisAboveMm", s.plant.hysteresisAboveMm, 0.0, 5.0);
        p.number("lengthTimeConstantS", s.plant.lengthTimeConstantS, 0.001, 2.0);
    });
    r.object("pump", [&](Reader &p) {
        p.number("pidRateHz", s.pump.pidRateHz, 500.0, 10000.0);
        p.number("maxFlowUlPerS", s.pump.maxFlowUlPerS, 1.0, 100000.0);
        p.number("kp", s.pump.kp, 0.0, 100000.0);
        p.number("ki", s.pump.ki, 0.0, 100000.0);
        p.number("sensorNoiseKPa", s.pump.sensorNoiseKPa, 0.0, 10.0);
        p.number("chamberUlPerMm", s.pump.chamberUlPerMm, 0.1, 1000.0);
        p.number("complianceUlPerKPa", s.pump.complianceUlPerKPa, 0.0, 100.0);
        p.number("syringeUl", s.pump.syringeUl, 100.0, 100000.0);
        p.number("watchdogMs", s.pump.watchdogMs, 50.0, 10000.0);
        p.number("telemetryRateHz", s.pump.telemetryRateHz, 1.0, 1000.0);
        p.number("ventRateKPaPerS", s.pump.ventRateKPaPerS, 0.1, 1000.0);
    });
    r.object("tracker", [&](Reader &p) {
        p.number("rateHz", s.tracker.rateHz, 1.0, 1000.0);
        p.number("noiseMm", s.tracker.noiseMm, 0.0, 10.0);
        p.number("orientationNoiseDeg", s.tracker.orientationNoiseDeg, 0.0, 10.0);
        // Schema 1's latency in frames is converted at the simulated tracker's own rate:
        // the same delay as before, at whichever rate the profile gives.
        if (oldFieldGiven(p, schema, {"latencyFrames", "latencyMs"})) {
            int frames = 1;
            p.integer("latencyFrames", frames, 0, 10);
            s.tracker.latencyMs = frames * 1000.0 / s.tracker.rateHz;
            // Converted, it is held to the range a latency in ms has.
            if (!p.failed() && s.tracker.latencyMs > 1000.0)
                p.fail(p.field("latencyFrames") + " " + std::to_string(frames) + " at " + number(s.tracker.rateHz)
                       + " Hz is " + number(s.tracker.latencyMs) + " ms: more than 1000 ms");
        } else {
            p.markSeen("latencyFrames");
            p.number("latencyMs", s.tracker.latencyMs, 0.0, 1000.0);
        }
        p.number("missingProbability", s.tracker.missingProbability, 0.0, 0.5);
    });
    // The tracker's true mounting: what the top-level trackerToBase believes it to be is the
    // loop's, this is the world's (a bench calibration finds the difference).
    r.object("trackerToBase", [&](Reader &t) {
        Eigen::Isometry3d truth = Eigen::Isometry3d::Identity();
        readTrackerToBase(t, truth);
        s.trackerToBase = truth;
    });
    r.object("contact", [&](Reader &c) {
        c.number("plateStiffnessNPerMm", s.contact.plateStiffnessNPerMm, 0.01, 100.0);
        c.number("sbaAxialStiffnessNPerMm", s.contact.sbaAxialStiffnessNPerMm, 0.01, 100.0);
        c.number("sbaLateralStiffnessNPerMm", s.contact.sbaLateralStiffnessNPerMm, 0.01, 100.0);
    });
    r.object("plate", [&](Reader &p) {
        p.vector("centreMm", s.plate.centreMm);
        p.vector("normal", s.plate.normal);
        p.number("strokeMm", s.plate.strokeMm, 0.0, 40.0);
        p.number("beatsPerMinute", s.plate.beatsPerMinute, 0.0, 240.0);
        if (!p.failed() && s.plate.normal.norm() < 1e-9)
            p.fail(p.field("normal") + " must not be the zero vector");
        // Its length is no matter, but it must have one: 1e300 squared is infinite.
        if (!p.failed() && !(std::isfinite(s.plate.normal.norm()) && s.plate.normal.norm() < 1e100))
            p.fail(p.field("normal") + " is no direction (its length is not a number)");
        if (!p.failed() && s.plate.centreMm.norm() > kMaxFrameOffsetMm)
            p.fail(p.field("centreMm") + " is " + number(s.plate.centreMm.norm()) + " mm from the base: more than "
                   + number(kMaxFrameOffsetMm) + " mm");
        s.plate.normal.normalize();
    });
}

/// Whether two serial ports name one device, however written: "/dev//ttyACM0", a by-id
/// link, two nodes of the same device.
bool samePort(const QString &a, const QString &b)
{
    if (QDir::cleanPath(a) == QDir::cleanPath(b))
        return true;
    const QString ca = QFileInfo(a).canonicalFilePath(), cb = QFileInfo(b).canonicalFilePath();
    if (!ca.isEmpty() && ca == cb)
        return true;
    struct stat sa {}, sb {};
    if (::stat(QFile::encodeName(a).constData(), &sa) != 0 || ::stat(QFile::encodeName(b).constData(), &sb) != 0)
        return false;
    if (S_ISCHR(sa.st_mode) && S_ISCHR(sb.st_mode))
        return sa.st_rdev == sb.st_rdev;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

void readDevices(Reader &r, std::map<std::string, DeviceSpec> &devices)
{
    for (const char *role : {"pressure", "tracker", "torque", "stage"}) {
        r.markSeen(role);
        const QJsonValue v = r.json().value(QLatin1String(role));
        if (v.isUndefined())
            continue;
        if (!v.isObject()) {
            r.fail(r.field(role) + " must be an object with a \"driver\"");
            return;
        }
        const QJsonObject o = v.toObject();
        if (!o.value(QLatin1String("driver")).isString()
            || o.value(QLatin1String("driver")).toString().isEmpty()) {
            r.fail(r.field(role) + ".driver must name a driver, e.g. \"sim\"");
            return;
        }
        devices[role] = DeviceSpec{o.value(QLatin1String("driver")).toString().toStdString(), o};
    }
    r.finish();
    if (r.failed())
        return;
    // One serial port cannot serve two devices: each would read the other's bytes (a pump
    // report parsed as torque samples, or worse, the pump taking the handle's bytes as
    // commands). A "port" that is a number is a TCP port, not a serial one.
    for (auto a = devices.begin(); a != devices.end(); ++a) {
        const QJsonValue portA = a->second.settings.value(QLatin1String("port"));
        if (!portA.isString() || portA.toString().isEmpty())
            continue;
        for (auto b = std::next(a); b != devices.end(); ++b) {
            const QJsonValue portB = b->second.settings.value(QLatin1String("port"));
            if (!portB.isString() || !samePort(portA.toString(), portB.toString()))
                continue;
            r.fail(r.field(a->first.c_str()) + ".port and " + r.field(b->first.c_str()) + ".port "
                   + (portA == portB ? "are both " + shownValue(portA)
                                     : "are " + shownValue(portA) + " and " + shownValue(portB) + ", the same device")
                   + ": one serial port cannot serve two devices");
            return;
        }
    }
}

} // namespace

Result<BenchProfile> parseBenchProfile(const QByteArray &json, const std::string &source)
{
    // The strict reader first: QJsonDocument keeps the last of two members of the same name,
    // so that "maxPressureKPa": 1, "maxPressureKPa": 100 would run at 100 kPa. The strict
    // reader refuses that (and NaN, comments, trailing commas) with the line and column.
    if (auto strict = json::parse(std::string_view(json.constData(), std::size_t(json.size()))); !strict)
        return Error{source + ": " + strict.error()};
    QJsonParseError parseError;
    const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
    if (parseError.error != QJsonParseError::NoError)
        return Error{source + ": not valid JSON at byte " + std::to_string(parseError.offset) + ": "
                     + parseError.errorString().toStdString()};
    if (!doc.isObject())
        return Error{source + ": a bench profile is a JSON object"};

    BenchProfile profile;
    profile.source = source;
    profile.sourceJson = json;
    std::string error;
    Reader root(doc.object(), {}, error);
    // Schema 2 gives the loop's settings in seconds; schema 1 (in tracker frames) is read
    // and converted (devices/README.md, "Schema 1 profiles").
    int schema = 1;
    root.integer("schema", schema, 1, 2);
    root.string("name", profile.name);
    root.object("geometry", [&](Reader &r) { readGeometry(r, profile.geometry); });
    root.object("balloon", [&](Reader &r) { readBalloon(r, profile.balloon); });
    root.object("planner", [&](Reader &r) { readPlanner(r, profile.planner, schema); });
    root.object("limits", [&](Reader &r) { readLimits(r, profile.limits); });
    root.object("trackerToBase", [&](Reader &r) { readTrackerToBase(r, profile.trackerToBase); });
    root.object("ctToBase", [&](Reader &r) { readCtToBase(r, profile.ctToBase); });
    root.object("plate", [&](Reader &r) {
        r.number("standOffMm", profile.plate.standOffMm, 0.0, 50.0);
        r.markSeen("targetsMm");
        const QJsonValue v = r.json().value(QLatin1String("targetsMm"));
        if (v.isUndefined())
            return;
        const QJsonArray targets = v.toArray();
        if (!v.isArray() || targets.isEmpty() || targets.size() > 64) {
            r.fail("plate.targetsMm must be an array of 1 to 64 [x, y, z] points in mm");
            return;
        }
        profile.plate.targetsMm.clear();
        for (qsizetype i = 0; i < targets.size(); ++i) {
            const QJsonArray t = targets[i].toArray();
            if (t.size() != 3 || !t[0].isDouble() || !t[1].isDouble() || !t[2].isDouble()) {
                r.fail("plate.targetsMm[" + std::to_string(i) + "] must be [x, y, z] in mm");
                return;
            }
            profile.plate.targetsMm.emplace_back(t[0].toDouble(), t[1].toDouble(), t[2].toDouble());
        }
    });
    root.object("torqueCalibration", [&](Reader &r) {
        r.integer("degree", profile.torqueCalibration.degree, 1, 3);
        r.markSeen("pairsCountsNmm");
        const QJsonValue v = r.json().value(QLatin1String("pairsCountsNmm"));
        if (v.isUndefined())
            return;
        const QJsonArray pairs = v.toArray();
        if (!v.isArray() || std::size_t(pairs.size()) > kMaxProfileTorquePairs) {
            r.fail("torqueCalibration.pairsCountsNmm must be an array of up to " + std::to_string(kMaxProfileTorquePairs)
                   + " [counts, N·mm] pairs");
            return;
        }
        for (qsizetype i = 0; i < pairs.size(); ++i) {
            const QJsonArray p = pairs[i].toArray();
            if (p.size() != 2 || !p[0].isDouble() || !p[1].isDouble()) {
                r.fail("torqueCalibration.pairsCountsNmm[" + std::to_string(i) + "] must be [counts, N·mm]");
                return;
            }
            // A Hall sensor's counts and a handle's torque, not any number JSON can hold.
            if (std::abs(p[0].toDouble()) > kMaxTorqueCounts || std::abs(p[1].toDouble()) > kMaxPairTorqueNmm) {
                r.fail("torqueCalibration.pairsCountsNmm[" + std::to_string(i) + "] is [" + number(p[0].toDouble())
                       + ", " + number(p[1].toDouble()) + "]: counts within ±" + number(kMaxTorqueCounts)
                       + " and torque within ±" + number(kMaxPairTorqueNmm) + " N·mm");
                return;
            }
            profile.torqueCalibration.pairs.push_back({p[0].toDouble(), p[1].toDouble()});
        }
        if (auto fitted = TorqueCalibration::fit(profile.torqueCalibration.pairs, profile.torqueCalibration.degree);
            !fitted)
            r.fail("torqueCalibration: " + fitted.error());
    });
    root.object("tools", [&](Reader &r) {
        r.string("tip", profile.tipTool);
        r.string("reference", profile.referenceTool);
        // One sensor in both roles: tracing would follow the plate and report every goal reached.
        if (!r.failed() && profile.tipTool == profile.referenceTool)
            r.fail("tools.tip and tools.reference are both " + quote(profile.tipTool)
                   + ": the tip and the plate need two sensors");
    });
    root.markSeen("devices");
    const QJsonValue devices = doc.object().value(QLatin1String("devices"));
    if (devices.isObject()) {
        Reader r(devices.toObject(), "devices", error);
        readDevices(r, profile.devices);
    } else if (!devices.isUndefined()) {
        root.fail("devices must be an object");
    }
    root.object("sim", [&](Reader &r) { readSim(r, profile.sim, schema); });
    root.finish();
    if (devices.isUndefined())
        root.fail("devices is missing: a profile names a driver for pressure and tracker");
    if (error.empty()) {
        for (const char *role : {"pressure", "tracker"}) {
            if (!profile.devices.contains(role)) {
                error = std::string("devices.") + role + " is missing: the control loop needs it";
                break;
            }
        }
    }
    // A simulated tracker whose frames come later than the timeout (its latency and one
    // frame period) would never be fresh: nothing would ever start, or finish.
    const auto tracker = profile.devices.find("tracker");
    if (error.empty() && tracker != profile.devices.end() && tracker->second.driver == "sim") {
        const double periodMs = 1000.0 / profile.sim.tracker.rateHz;
        if (profile.sim.tracker.latencyMs + periodMs >= profile.limits.trackerTimeoutMs)
            error = "sim.tracker.latencyMs " + number(profile.sim.tracker.latencyMs) + " ms and its frame period "
                    + number(std::round(periodMs * 100.0) / 100.0) + " ms (" + number(profile.sim.tracker.rateHz)
                    + " Hz) reach limits.trackerTimeoutMs " + number(profile.limits.trackerTimeoutMs)
                    + " ms: no frame would ever be fresh; raise the timeout or lower the latency";
    }
    // The nominal model's range is the enforced ceiling, so the planner never plans past it.
    profile.balloon.maxPressureKPa = profile.limits.maxPressureKPa;
    if (!error.empty())
        return Error{source + ": " + error};
    return profile;
}

Result<NominalModel> nominalModel(const BenchProfile &profile)
{
    auto balloon = BalloonModel::create(profile.balloon);
    if (!balloon)
        return Error{"balloon: " + balloon.error()};
    auto kinematics = Kinematics::create(profile.geometry);
    if (!kinematics)
        return Error{"geometry: " + kinematics.error()};
    return NominalModel{balloon.value(), kinematics.value()};
}

Result<BenchProfile> loadBenchProfile(const QString &path)
{
    const std::string name = path.toStdString();
    QFile file(path);
    // stat only, before open: a FIFO given as the profile must not block the start. The
    // built-in profiles are Qt resources (":/profiles/sim.json"), not on the disk.
    if (path.startsWith(QLatin1Char(':'))) {
        if (!file.exists())
            return Error{name + ": no such file"};
    } else if (auto why = files::whyNotReadableFile(QFile::encodeName(path).toStdString())) {
        return Error{name + ": " + *why};
    }
    if (file.size() > kMaxProfileBytes)
        return Error{name + ": too large for a bench profile (" + std::to_string(file.size())
                     + " bytes)"};
    if (!file.open(QIODevice::ReadOnly))
        return Error{name + ": cannot open: " + file.errorString().toStdString()};
    return parseBenchProfile(file.readAll(), name);
}

} // namespace coil::devices

namespace coil::devices {

Result<QByteArray> withCtToBase(const QByteArray &profileJson, const Eigen::Affine3d &ctToBase,
                                const std::string &source)
{
    const Eigen::Matrix3d linear = ctToBase.linear();
    const double scale = std::cbrt(linear.determinant());
    if (!(scale >= 0.5 && scale <= 2.0))
        return Error{source + ": ctToBase scale " + number(scale) + " is outside 0.5 to 2"};
    Eigen::Isometry3d rigid = Eigen::Isometry3d::Identity();
    rigid.linear() = linear / scale;
    rigid.translation() = ctToBase.translation();
    QJsonObject section = rigidTransformJson(rigid);
    section.insert(QStringLiteral("scale"), scale);
    return withSections(profileJson, QJsonObject{{QStringLiteral("ctToBase"), section}}, source);
}

QJsonObject rigidTransformJson(const Eigen::Isometry3d &transform)
{
    const Eigen::Quaterniond q(transform.linear());
    const Eigen::Vector3d t = transform.translation();
    return {{QStringLiteral("translationMm"), QJsonArray{t.x(), t.y(), t.z()}},
            {QStringLiteral("rotationQuaternionWxyz"), QJsonArray{q.w(), q.x(), q.y(), q.z()}}};
}

Result<QByteArray> withSections(const QByteArray &profileJson, const QJsonObject &sections,
                                const std::string &source)
{
    // Parse first: nothing is ever written into a profile that would not load.
    if (auto parsed = parseBenchProfile(profileJson, source); !parsed)
        return Error{parsed.error()};
    QJsonObject root = QJsonDocument::fromJson(profileJson).object();
    for (auto it = sections.begin(); it != sections.end(); ++it)
        root.insert(it.key(), it.value());
    const QByteArray out = QJsonDocument(root).toJson(QJsonDocument::Indented);
    if (auto check = parseBenchProfile(out, source); !check)
        return Error{check.error()};
    return out;
}

} // namespace coil::devices
