// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include "benchprofile.h"
#include "motionstage.h"
#include "posetracker.h"
#include "pressurecontroller.h"
#include "torquehandle.h"

#include "core/result.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace coil::devices {

class SimBench;
class SessionReader;

/// The devices of one bench, made from a profile. Owns them and, for the simulated
/// drivers, the simulated world they share. Threads: moved to and used on the control
/// thread as a whole.
struct Bench {
    Bench();
    ~Bench();
    Bench(Bench &&) noexcept;
    Bench &operator=(Bench &&) noexcept;

    /// The simulated world, when any device is simulated: ground truth for reports.
    /// Declared first so that it outlives the devices that refer to it.
    std::unique_ptr<SimBench> sim;
    /// The recorded session the replay devices play, when any device is a replay.
    std::unique_ptr<SessionReader> replay;
    std::unique_ptr<PressureController> pressure;
    std::unique_ptr<PoseTracker> tracker;
    std::unique_ptr<TorqueHandle> torque; ///< may be null
    std::unique_ptr<MotionStage> stage;   ///< may be null

    /// Every device present, for lifecycle loops.
    std::vector<Device *> all() const;
};

/// Makes devices by the profile's driver names, as PlusLib's device factory does. The
/// simulated and replay drivers are always registered; real drivers register themselves here.
class DeviceRegistry {
public:
    /// Everything a factory may need: the whole profile and its role's settings.
    struct Context {
        const BenchProfile &profile;
        const DeviceSpec &spec;
        const std::string &role; ///< "pressure", "tracker", "torque" or "stage"
        std::uint64_t seed;
        Bench &bench; ///< the bench being built (its sim, once made)
    };
    using Factory = std::function<Result<std::unique_ptr<Device>>(const Context &)>;

    /// The one registry, with every built-in driver (sim, replay, aurora, openigtlink, ble, serial).
    static DeviceRegistry &instance();

    void add(const std::string &role, const std::string &driver, Factory factory);
    std::vector<std::string> drivers(const std::string &role) const;

    /// Builds every device the profile names. An unknown driver is an error naming the
    /// role and the drivers there are; nothing is half-built.
    Result<Bench> create(const BenchProfile &profile, std::uint64_t seed) const;

private:
    DeviceRegistry();
    std::map<std::string, std::map<std::string, Factory>> m_factories;
};

} // namespace coil::devices
