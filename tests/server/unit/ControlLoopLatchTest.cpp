// The control loop's latching faults (issue 14 item 5) without a daemon: a control period that
// throws reports a "control_loop" latch (the App stores it; EstopLatchTest covers the API side).
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "TestConfig.hpp"
#include "daemon/ControlLoop.hpp"
#include "daemon/Migrations.hpp"
#include "daemon/Store.hpp"

using namespace dockpilot;
using namespace dockpilot::server;
using namespace dockpilot::server::test;

namespace {

/// A ready truck standing still whose feedback read throws once `broken` is set.
class BreakableTruck : public Truck {
 public:
  std::atomic<bool> broken{false};
  TruckState read(SteadyTime) override {
    if (broken.load()) throw std::runtime_error("feedback decoder exploded");
    TruckState s;
    s.ready = true;
    s.speed_age_s = 0.0;
    return s;
  }
  void command(const TruckCommand&) override {}
  bool place(const TrailerAxleState&, double) override { return true; }
  void set_vehicle(const VehicleParams&) override {}
  bool start_log(const std::string&) override { return false; }
  std::string transport() const override { return "sim"; }
};

}  // namespace

TEST(ControlLoopLatch, AControlPeriodThatThrowsLatchesTheEmergencyStop) {
  TempDir d;
  const Config config = load(d.path, config_json(d.path));
  Store store(config.db_path, load_migrations(config.migrations_dir));  // the writer's tables
  Metrics metrics;
  TelemetryWriter writer(config.db_path, 0.05);
  auto truck = std::make_unique<BreakableTruck>();
  BreakableTruck& t = *truck;
  ControlLoop::Params params;
  params.realtime_priority = 0;
  ControlLoop loop(params, config.vehicle, std::move(truck), metrics, writer,
                   [](nlohmann::json) {});
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::pair<std::string, std::string>> latches;
  loop.set_latch_sink([&](const std::string& source, const std::string& reason) {
    std::lock_guard lock(m);
    latches.emplace_back(source, reason);
    cv.notify_all();
  });
  loop.start();
  // Healthy periods latch nothing; the first failing one does.
  {
    std::unique_lock lock(m);
    EXPECT_FALSE(
        cv.wait_for(lock, std::chrono::milliseconds(200), [&] { return !latches.empty(); }));
  }
  t.broken.store(true);
  {
    std::unique_lock lock(m);
    ASSERT_TRUE(cv.wait_for(lock, std::chrono::seconds(5), [&] { return !latches.empty(); }));
    EXPECT_EQ(latches.front().first, "control_loop");
    EXPECT_NE(latches.front().second.find("feedback decoder exploded"), std::string::npos)
        << latches.front().second;
  }
  t.broken.store(false);
  loop.shutdown("test over");
  EXPECT_GE(metrics.control_internal_errors.load(), 1u);
}
