// SPDX-License-Identifier: BSD-3-Clause
#include "deviceregistry.h"

#include "handle/bletorquehandle.h"
#include "handle/serialtorquehandle.h"
#include "igtl/igtltracker.h"
#include "ndi/auroratracker.h"
#include "replay/replaydevices.h"
#include "serial/serialpumpcontroller.h"
#include "session/sessionfile.h"
#include "sim/simbench.h"
#include "sim/simdevices.h"

#include "core/format.h"

namespace coil::devices {

Bench::Bench() = default;
Bench::~Bench() = default;
Bench::Bench(Bench &&) noexcept = default;
Bench &Bench::operator=(Bench &&) noexcept = default;

std::vector<Device *> Bench::all() const
{
    std::vector<Device *> devices;
    for (Device *d : std::initializer_list<Device *>{pressure.get(), tracker.get(), torque.get(), stage.get()}) {
        if (d)
            devices.push_back(d);
    }
    return devices;
}

namespace {

/// The simulated world shared by every sim device of a bench, made on first use.
Result<SimBench *> simOf(const DeviceRegistry::Context &c)
{
    if (!c.bench.sim) {
        auto sim = SimBench::create(c.profile, c.seed);
        if (!sim)
            return Error{sim.error()};
        c.bench.sim = std::move(sim).value();
    }
    return c.bench.sim.get();
}

template <typename T>
DeviceRegistry::Factory simFactory()
{
    return [](const DeviceRegistry::Context &c) -> Result<std::unique_ptr<Device>> {
        auto sim = simOf(c);
        if (!sim)
            return Error{sim.error()};
        return std::unique_ptr<Device>(std::make_unique<T>(*sim.value()));
    };
}

/// The recorded session shared by every replay device of a bench, opened on first use.
Result<SessionReader *> replayOf(const DeviceRegistry::Context &c)
{
    if (!c.bench.replay) {
        const QString path = c.spec.settings.value(QStringLiteral("session")).toString();
        if (path.isEmpty())
            return Error{"devices." + c.role + ".session: the replay driver needs the session file to play"};
        auto reader = SessionReader::open(path);
        if (!reader)
            return Error{reader.error()};
        c.bench.replay = std::move(reader).value();
    }
    return c.bench.replay.get();
}

template <typename T>
DeviceRegistry::Factory replayFactory()
{
    return [](const DeviceRegistry::Context &c) -> Result<std::unique_ptr<Device>> {
        auto session = replayOf(c);
        if (!session)
            return Error{session.error()};
        return std::unique_ptr<Device>(std::make_unique<T>(*session.value()));
    };
}

template <typename T>
Status take(std::unique_ptr<Device> device, std::unique_ptr<T> &slot, const std::string &role)
{
    T *typed = dynamic_cast<T *>(device.get());
    if (!typed)
        return Error{"devices." + role + ": the driver made a device of the wrong kind"};
    device.release();
    slot.reset(typed);
    return {};
}

} // namespace

DeviceRegistry::DeviceRegistry()
{
    add("pressure", "sim", simFactory<SimPressureController>());
    add("tracker", "sim", simFactory<SimPoseTracker>());
    add("torque", "sim", simFactory<SimTorqueHandle>());
    add("stage", "sim", simFactory<SimMotionStage>());
    add("pressure", "replay", replayFactory<ReplayPressureController>());
    add("tracker", "replay", replayFactory<ReplayPoseTracker>());
    add("tracker", "aurora", [](const Context &c) -> Result<std::unique_ptr<Device>> {
        auto settings = AuroraTracker::settingsFrom(c.spec.settings, {c.profile.tipTool, c.profile.referenceTool});
        if (!settings)
            return Error{settings.error()};
        return std::unique_ptr<Device>(std::make_unique<AuroraTracker>(std::move(settings).value()));
    });
    add("tracker", "openigtlink", [](const Context &c) -> Result<std::unique_ptr<Device>> {
        auto settings = IgtlTracker::settingsFrom(c.spec.settings, {c.profile.tipTool, c.profile.referenceTool});
        if (!settings)
            return Error{settings.error()};
        return std::unique_ptr<Device>(std::make_unique<IgtlTracker>(std::move(settings).value()));
    });
    add("torque", "ble", [](const Context &c) -> Result<std::unique_ptr<Device>> {
        auto settings = BleTorqueHandle::settingsFrom(c.spec.settings);
        if (!settings)
            return Error{settings.error()};
        return std::unique_ptr<Device>(std::make_unique<BleTorqueHandle>(std::move(settings).value()));
    });
    add("torque", "serial", [](const Context &c) -> Result<std::unique_ptr<Device>> {
        auto settings = SerialTorqueHandle::settingsFrom(c.spec.settings);
        if (!settings)
            return Error{settings.error()};
        return std::unique_ptr<Device>(std::make_unique<SerialTorqueHandle>(std::move(settings).value()));
    });
    add("pressure", "serial", [](const Context &c) -> Result<std::unique_ptr<Device>> {
        auto settings = SerialPumpController::settingsFrom(c.spec.settings);
        if (!settings)
            return Error{settings.error()};
        return std::unique_ptr<Device>(std::make_unique<SerialPumpController>(std::move(settings).value()));
    });
    add("torque", "replay", replayFactory<ReplayTorqueHandle>());
}

DeviceRegistry &DeviceRegistry::instance()
{
    static DeviceRegistry registry;
    return registry;
}

void DeviceRegistry::add(const std::string &role, const std::string &driver, Factory factory)
{
    m_factories[role][driver] = std::move(factory);
}

std::vector<std::string> DeviceRegistry::drivers(const std::string &role) const
{
    std::vector<std::string> names;
    if (auto it = m_factories.find(role); it != m_factories.end()) {
        for (const auto &[name, factory] : it->second)
            names.push_back(name);
    }
    return names;
}

Result<Bench> DeviceRegistry::create(const BenchProfile &profile, std::uint64_t seed) const
{
    const auto inProfile = [&](const std::string &what) {
        return Error{profile.source.empty() ? what : profile.source + ": " + what};
    };
    Bench bench;
    for (const auto &[role, spec] : profile.devices) {
        const Factory *factory = nullptr;
        if (const auto r = m_factories.find(role); r != m_factories.end()) {
            if (const auto f = r->second.find(spec.driver); f != r->second.end())
                factory = &f->second;
        }
        if (!factory) {
            std::string known;
            for (const auto &name : drivers(role))
                known += (known.empty() ? "" : ", ") + name;
            return inProfile("devices." + role + ".driver " + quote(spec.driver)
                             + " is not available (this build has: " + known + ")");
        }
        auto device = (*factory)(Context{profile, spec, role, seed, bench});
        if (!device) {
            // "<file>: devices.torque.address: what is wrong". A driver names the setting it
            // refuses, and the simulated bench its sim.* field; anything else is the role's.
            const std::string &what = device.error();
            const bool named = what.rfind("devices." + role + ".", 0) == 0 || what.rfind("sim.", 0) == 0;
            return inProfile(named ? what : "devices." + role + ": " + what);
        }
        Status placed = role == "pressure" ? take(std::move(device).value(), bench.pressure, role)
                        : role == "tracker" ? take(std::move(device).value(), bench.tracker, role)
                        : role == "torque"  ? take(std::move(device).value(), bench.torque, role)
                                            : take(std::move(device).value(), bench.stage, role);
        if (!placed)
            return inProfile(placed.error());
    }
    return bench;
}

} // namespace coil::devices
