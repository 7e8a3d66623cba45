// SPDX-License-Identifier: MIT
// rostest, faults of the live link over real LCM (udpm in the test's network namespace) and real
// nodes: garbage packets on every channel, the DAQ killed mid-pass, the DAQ restarted while the
// drivers run, the cart driver restarted while the DAQ runs, the cart driver killed mid-pass. The test starts the virtual bin, the
// cart, HP-cone and IMU drivers and a pass recorder itself, so that it can kill and restart each
// end, and runs each pass with the run_pass program. The tests run in this order and share the
// processes; every wait is for a condition (a topic, a status, an exit), never a fixed time.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include <soilbin_twin/CartState.h>
#include <soilbin_twin/RunEvent.h>

#include "ros_test_util.h"
#include "soilbin_twin/bridge/pass_bag.h"
#include "soilbin_twin/drivers/lcm_daq.h"
#include "soilbin_twin/fusion/pass_trajectory.h"

namespace fs = std::filesystem;

namespace {

using soilbin_twin::RunEvent;
using soilbin_twin::rostest_util::Child;
using soilbin_twin::rostest_util::filesIn;
using soilbin_twin::rostest_util::subscribe;
using soilbin_twin::rostest_util::waitFor;

const fs::path kWork = fs::temp_directory_path() / ("soilbin_fault_" + std::to_string(getpid()));
const std::string kSrc = SOILBIN_SOURCE_DIR;
std::string nodeDir() { return std::getenv("SOILBIN_NODE_DIR"); }

/// What the test sees of the ROS side: the latest status per name, run events, message counts.
struct Observer {
  std::mutex m;
  std::map<std::string, diagnostic_msgs::DiagnosticStatus> status;
  std::map<std::string, ros::WallTime> first_error;  // first ERROR per status name since clearErrors()
  std::vector<std::pair<RunEvent, ros::WallTime>> events;
  int cart = 0, hp_force = 0, imu = 0;
  double cart_x_m = 0.0;

  void clearErrors() {
    std::lock_guard<std::mutex> l(m);
    first_error.clear();
  }
  std::string value(const std::string& name, const std::string& key) {
    std::lock_guard<std::mutex> l(m);
    const auto it = status.find(name);
    if (it == status.end()) return "";
    for (const auto& kv : it->second.values)
      if (kv.key == key) return kv.value;
    return "";
  }
  long number(const std::string& name, const std::string& key) {
    const std::string v = value(name, key);
    return v.empty() ? -1 : std::stol(v);
  }
  int counts(int Observer::*field) {
    std::lock_guard<std::mutex> l(m);
    return this->*field;
  }
  /// The first event of `type` of pass `pass_id` received after `since`.
  bool event(uint8_t type, int pass_id, const ros::WallTime& since, RunEvent* out = nullptr,
             ros::WallTime* at = nullptr) {
    std::lock_guard<std::mutex> l(m);
    for (const auto& [e, t] : events)
      if (e.type == type && e.pass_id == pass_id && t >= since) {
        if (out) *out = e;
        if (at) *at = t;
        return true;
      }
    return false;
  }
};
Observer* obs = nullptr;

/// Whether node `node` subscribes to `topic` (the master's system state).
bool subscribes(const std::string& node, const std::string& topic) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", args, result, payload, false)) return false;
  XmlRpc::XmlRpcValue& subs = payload[1];
  for (int i = 0; i < subs.size(); ++i) {
    if (std::string(subs[i][0]) != topic) continue;
    for (int j = 0; j < subs[i][1].size(); ++j)
      if (std::string(subs[i][1][j]) == node) return true;
  }
  return false;
}

int lines(const fs::path& file, const std::string& what) {
  std::ifstream in(file);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.find(what) != std::string::npos;
  return n;
}

std::string text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class FaultInjection : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::create_directories(kWork / "bags");
    startDaq("daq1");
    const std::string daq = "_daq_config:=" + kSrc + "/config/daq.yaml";
    const std::string cfg = kSrc + "/config/";
    hp_ = new Child({nodeDir() + "/gauge_driver_node", "__name:=gauge_driver", "__ns:=/hp/cone", "_gauge:=hp_cone", daq,
                     "_node_config:=" + cfg + "gauge_driver.yaml"},
                    (kWork / "hp.log").string());
    imu_ = new Child({nodeDir() + "/imu_driver_node", "__name:=imu_driver", "__ns:=/sensor/imu", daq,
                      "_node_config:=" + cfg + "imu_driver.yaml"},
                     (kWork / "imu.log").string());
    startCartDriver("cart1");
    ros::param::set("/fault_recorder/output_dir", (kWork / "bags").string());
    ros::param::set("/fault_recorder/topics", std::vector<std::string>{"/run/events", "/cart/state", "/hp/cone/force",
                                                                       "/sensor/imu/data_raw", "/sensor/imu/raw",
                                                                       "/diagnostics"});
    ros::param::set("/fault_recorder/fusion_config", cfg + "fusion.yaml");
    recorder_ = new Child({nodeDir() + "/pass_recorder_node", "__name:=fault_recorder"}, (kWork / "recorder.log").string());
  }
  static void TearDownTestSuite() {
    for (Child** c : {&daq_, &cart_, &hp_, &imu_, &recorder_}) {
      delete *c;
      *c = nullptr;
    }
  }
  static void startDaq(const std::string& log) {
    daq_ = new Child({nodeDir() + "/virtual_bin", "--config", kSrc + "/config/daq.yaml", "--truth",
                      kSrc + "/config/truth/analytic_pass.yaml"},
                     (kWork / (log + ".log")).string());
  }
  static void startCartDriver(const std::string& log) {
    cart_ = new Child({nodeDir() + "/cart_driver_node", "__name:=cart_driver", "__ns:=/cart",
                       "_daq_config:=" + kSrc + "/config/daq.yaml", "_node_config:=" + kSrc + "/config/cart_driver.yaml"},
                      (kWork / (log + ".log")).string());
  }
  /// Every driver publishes, and the recorder and this test are connected.
  static void waitForChain() {
    ASSERT_TRUE(waitFor([] { return obs->number("cart", "published") > 20 && obs->number("imu", "published") > 20 &&
                                    obs->number("gauge hp_cone", "published") > 20; },
                        60))
        << "the drivers did not publish";
    ASSERT_TRUE(waitFor([] { return subscribes("/fault_recorder", "/run/events") &&
                                    subscribes("/fault_recorder", "/sensor/imu/data_raw"); },
                        60))
        << "the recorder did not subscribe";
  }
  /// run_pass as an operator would call it; its output in `log`.
  static Child* runPass(const std::string& log, const std::string& distance_m) {
    return new Child({nodeDir() + "/run_pass", "--tool", "hp", "--speed-mps", "0.5", "--distance-m", distance_m,
                      "--depth-m", "0.25", "--timeout-s", "60"},
                     (kWork / (log + ".log")).string());
  }
  static int exitCode(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

  static Child *daq_, *cart_, *hp_, *imu_, *recorder_;
};
Child *FaultInjection::daq_ = nullptr, *FaultInjection::cart_ = nullptr, *FaultInjection::hp_ = nullptr,
      *FaultInjection::imu_ = nullptr, *FaultInjection::recorder_ = nullptr;

TEST_F(FaultInjection, GarbagePacketsAreCountedPerChannelAndLoggedSparingly) {
  waitForChain();
  soilbin_twin::drivers::LcmDaq lcm(soilbin_twin::drivers::kDefaultLcmUrl);
  std::mt19937 rng(17);
  using C = soilbin_twin::drivers::LcmChannels;
  const std::vector<std::string> channels = {C::kGauge, C::kImu, C::kCartState, C::kCartCommand};
  constexpr int kPerChannel = 300;  // half random bytes, half a valid sample cut short
  soilbin_lcm::strain_gauge_sample_t g{};
  std::vector<uint8_t> valid(g.getEncodedSize());
  g.encode(valid.data(), 0, static_cast<int>(valid.size()));
  const int cart_before = obs->counts(&Observer::cart);
  for (int k = 0; k < kPerChannel; ++k) {
    for (const auto& ch : channels) {
      std::vector<uint8_t> bytes(1 + rng() % 64);
      for (auto& b : bytes) b = static_cast<uint8_t>(rng());
      if (k % 2) bytes.assign(valid.begin(), valid.begin() + (rng() % (valid.size() - 1)));
      lcm.writeRaw(ch, bytes.data(), bytes.size());
    }
    // 1 kHz per channel, above the streams' own rates: a burst of all of them at once would
    // overflow the receivers' UDP buffers, and lost packets cannot be counted.
    ros::WallDuration(1e-3).sleep();
  }
  EXPECT_TRUE(waitFor([&] { return obs->number("gauge hp_cone", "undecodable_packets") == kPerChannel &&
                                   obs->number("imu", "undecodable_packets") == kPerChannel &&
                                   obs->number("cart", "undecodable_packets") == kPerChannel &&
                                   obs->number("cart DAQ link", "daq_undecodable_packets") == kPerChannel; },
                      15))
      << "counts: gauge " << obs->value("gauge hp_cone", "undecodable_packets") << ", imu "
      << obs->value("imu", "undecodable_packets") << ", cart " << obs->value("cart", "undecodable_packets")
      << ", at the DAQ (commands) " << obs->value("cart DAQ link", "daq_undecodable_packets");
  // The streams go on, and each program logged the garbage once, not once per packet.
  EXPECT_TRUE(waitFor([&] { return obs->counts(&Observer::cart) > cart_before + 50; }, 10));
  for (const auto* log : {"hp.log", "imu.log", "cart1.log", "daq1.log"}) {
    EXPECT_LE(lines(kWork / log, "did not decode"), 2) << log << ":\n" << text(kWork / log);
    EXPECT_EQ(lines(kWork / log, "decoding"), 0) << log << ": LCM printed a line per packet";
  }
}

TEST_F(FaultInjection, ADaqKilledMidPassEndsThePassAtOnceAndTheRecordedPartIsKept) {
  waitForChain();
  const ros::WallTime t_call = ros::WallTime::now();
  std::unique_ptr<Child> run(runPass("run_pass_killed", "3.0"));
  ASSERT_TRUE(waitFor([&] { return obs->event(RunEvent::START, 1, t_call); }, 30)) << text(kWork / "run_pass_killed.log");
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(obs->m); return obs->cart_x_m > 0.3; }, 10));
  obs->clearErrors();
  const ros::WallTime t_kill = ros::WallTime::now();
  daq_->stop(SIGKILL, 5);
  // /diagnostics ERROR within 1 s, for every stream.
  ASSERT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(obs->m);
    return obs->first_error.count("cart") && obs->first_error.count("imu") && obs->first_error.count("gauge hp_cone");
  }, 5)) << "no ERROR in /diagnostics after the DAQ was killed";
  for (const auto* name : {"cart", "imu", "gauge hp_cone"}) {
    std::lock_guard<std::mutex> l(obs->m);
    const double s = (obs->first_error[name] - t_kill).toSec();
    std::printf("fault: DAQ killed -> /diagnostics ERROR of '%s' after %.2f s\n", name, s);
    EXPECT_LT(s, 1.0) << name;
  }
  // END(daq_lost), and run_pass exits non-zero with that reason, within 2 s.
  RunEvent end;
  ros::WallTime t_end;
  ASSERT_TRUE(waitFor([&] { return obs->event(RunEvent::END, 1, t_call, &end, &t_end); }, 5));
  EXPECT_EQ(end.reason, "daq_lost");
  const int status = run->wait(5);
  const double t_exit = (ros::WallTime::now() - t_kill).toSec();
  std::printf("fault: DAQ killed -> END(%s) after %.2f s, run_pass exit %d after %.2f s\n", end.reason.c_str(),
              (t_end - t_kill).toSec(), exitCode(status), t_exit);
  EXPECT_LT((t_end - t_kill).toSec(), 2.0);
  EXPECT_LT(t_exit, 2.0);
  EXPECT_EQ(exitCode(status), 1);
  EXPECT_NE(text(kWork / "run_pass_killed.log").find("pass 1 ended: daq_lost"), std::string::npos)
      << text(kWork / "run_pass_killed.log");
  EXPECT_EQ(obs->value("cart DAQ link", "daq_lost"), "true");
  // The recorder closes the bag with that END: the partial pass is readable and fuses.
  ASSERT_TRUE(waitFor([&] { return filesIn(kWork / "bags", ".bag").size() == 1; }, 10))
      << "the recorder did not close the bag:\n" << text(kWork / "recorder.log");
  EXPECT_TRUE(filesIn(kWork / "bags", ".active").empty());
  const auto bag = filesIn(kWork / "bags", ".bag")[0];
  const auto rec = soilbin_twin::bridge::readPassBag(bag.string());
  const auto [start, end_in_bag] = rec.passBounds();
  EXPECT_EQ(end_in_bag.reason.rfind("daq_lost", 0), 0u) << end_in_bag.reason;
  ASSERT_FALSE(rec.cart.empty());
  EXPECT_GT(rec.cart.back().position_m, 0.3);
  EXPECT_GT(rec.imu.size(), 150u);
  const auto fused = soilbin_twin::fusion::fusePass(
      rec, soilbin_twin::fusion::FusionConfig::loadFile(kSrc + "/config/fusion.yaml"));
  EXPECT_FALSE(fused.points.empty());
  fs::rename(bag, kWork / "daq_lost.bag");  // kept for the next look (removed when all pass)
}

TEST_F(FaultInjection, ARestartedDaqIsFollowedAndAPassAfterItRuns) {
  ASSERT_EQ(obs->value("cart DAQ link", "daq_lost"), "true") << "runs after the DAQ was killed";
  const int force_before = obs->counts(&Observer::hp_force), imu_before = obs->counts(&Observer::imu);
  startDaq("daq2");
  // The drivers follow the new DAQ (its sequence starts again): the topics flow again.
  ASSERT_TRUE(waitFor([&] { return obs->number("cart", "daq_restarts") == 1 && obs->number("imu", "daq_restarts") == 1 &&
                                   obs->number("gauge hp_cone", "daq_restarts") == 1; },
                      30))
      << "restarts: cart " << obs->value("cart", "daq_restarts") << ", imu " << obs->value("imu", "daq_restarts");
  EXPECT_TRUE(waitFor([&] { return obs->counts(&Observer::hp_force) > force_before + 100 &&
                                   obs->counts(&Observer::imu) > imu_before + 150; },
                      10))
      << "the drivers drop the restarted DAQ's samples";
  EXPECT_TRUE(waitFor([&] { return obs->value("cart DAQ link", "daq_lost") == "false"; }, 5));
  // A pass commanded after the restart runs (pass ids start again at 1).
  const ros::WallTime t_call = ros::WallTime::now();
  std::unique_ptr<Child> run(runPass("run_pass_after_daq_restart", "0.5"));
  EXPECT_EQ(exitCode(run->wait(60)), 0) << text(kWork / "run_pass_after_daq_restart.log");
  RunEvent end;
  EXPECT_TRUE(obs->event(RunEvent::END, 1, t_call, &end));
  EXPECT_EQ(end.reason, "end_of_section");
}

TEST_F(FaultInjection, ARestartedCartDriverIsFollowedByTheDaqAndItsFirstPassRuns) {
  // The old driver has sent commands (the pass above); a new one starts its count again at 1,
  // which the DAQ took for repeats before.
  ASSERT_GE(obs->number("cart DAQ link", "daq_last_accepted_command"), 1);
  cart_->stop(SIGINT, 20);
  delete cart_;
  startCartDriver("cart2");
  ASSERT_TRUE(waitFor([&] { return obs->number("cart DAQ link", "driver_restarts_seen_by_daq") == 1; }, 30))
      << "the DAQ did not see the new driver: " << obs->value("cart DAQ link", "driver_restarts_seen_by_daq");
  const ros::WallTime t_call = ros::WallTime::now();
  std::unique_ptr<Child> run(runPass("run_pass_after_driver_restart", "0.5"));
  EXPECT_EQ(exitCode(run->wait(60)), 0) << text(kWork / "run_pass_after_driver_restart.log");
  RunEvent end;
  EXPECT_TRUE(obs->event(RunEvent::END, 2, t_call, &end)) << "pass 2 of the restarted DAQ";
  EXPECT_EQ(end.reason, "end_of_section");
  EXPECT_NE(text(kWork / "daq2.log").find("a new host driver"), std::string::npos) << text(kWork / "daq2.log");
}

TEST_F(FaultInjection, ACartDriverKilledMidPassLeavesABagThatEndsWithTheDaqsReason) {
  // The DAQ seen directly on LCM, while no cart driver runs.
  soilbin_twin::drivers::LcmDaq lcm(soilbin_twin::drivers::kDefaultLcmUrl);
  std::mutex m;
  soilbin_lcm::cart_state_t daq_state{};
  lcm.onCartState([&](const soilbin_lcm::cart_state_t& st, double) {
    std::lock_guard<std::mutex> l(m);
    daq_state = st;
  });
  std::atomic<bool> reading{true};
  std::thread io([&] {
    while (reading) lcm.read(0.05);
  });
  const ros::WallTime t_call = ros::WallTime::now();
  std::unique_ptr<Child> run(runPass("run_pass_driver_killed", "3.0"));
  ASSERT_TRUE(waitFor([&] { return obs->event(RunEvent::START, 3, t_call); }, 30))
      << text(kWork / "run_pass_driver_killed.log");
  ASSERT_TRUE(waitFor([&] { std::lock_guard<std::mutex> l(obs->m); return obs->cart_x_m > 0.3; }, 10));
  cart_->stop(SIGKILL, 5);
  delete cart_;
  cart_ = nullptr;
  // run_pass says so instead of waiting for its timeout; the DAQ stops the cart by itself.
  EXPECT_EQ(exitCode(run->wait(10)), 1);
  EXPECT_NE(text(kWork / "run_pass_driver_killed.log").find("the cart driver is gone"), std::string::npos)
      << text(kWork / "run_pass_driver_killed.log");
  EXPECT_TRUE(waitFor([&] {
    std::lock_guard<std::mutex> l(m);
    return daq_state.pass_id == 3 && daq_state.phase == 3 && daq_state.stop_reason == 4;  // stopped, heartbeat_lost
  }, 10)) << "the DAQ did not stop the cart when the driver fell silent";
  reading = false;
  io.join();
  // A new driver publishes the END of the pass that the DAQ stopped, and the recorder closes the
  // bag with it.
  startCartDriver("cart3");
  RunEvent end;
  ASSERT_TRUE(waitFor([&] { return obs->event(RunEvent::END, 3, t_call, &end); }, 30));
  EXPECT_EQ(end.reason, "heartbeat_lost");
  ASSERT_TRUE(waitFor([&] { return !filesIn(kWork / "bags", "_pass3.bag").empty(); }, 20))
      << text(kWork / "recorder.log");
  const auto rec = soilbin_twin::bridge::readPassBag(filesIn(kWork / "bags", "_pass3.bag")[0].string());
  EXPECT_EQ(rec.passBounds().second.reason.rfind("heartbeat_lost", 0), 0u) << rec.passBounds().second.reason;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "fault_injection_test");
  ros::NodeHandle nh;
  Observer o;
  obs = &o;
  auto diag = subscribe<diagnostic_msgs::DiagnosticArray>(nh, "/diagnostics", [](const auto& a) {
    std::lock_guard<std::mutex> l(obs->m);
    for (const auto& s : a->status) {
      obs->status[s.name] = s;
      if (s.level == diagnostic_msgs::DiagnosticStatus::ERROR && !obs->first_error.count(s.name))
        obs->first_error[s.name] = ros::WallTime::now();
    }
  });
  auto events = subscribe<RunEvent>(nh, "/run/events", [](const RunEvent::ConstPtr& e) {
    std::lock_guard<std::mutex> l(obs->m);
    obs->events.emplace_back(*e, ros::WallTime::now());
  });
  auto cart = subscribe<soilbin_twin::CartState>(nh, "/cart/state", [](const soilbin_twin::CartState::ConstPtr& s) {
    std::lock_guard<std::mutex> l(obs->m);
    ++obs->cart;
    obs->cart_x_m = s->position_m;
  });
  auto force = subscribe<geometry_msgs::WrenchStamped>(nh, "/hp/cone/force", [](const auto&) {
    std::lock_guard<std::mutex> l(obs->m);
    ++obs->hp_force;
  });
  auto imu = subscribe<sensor_msgs::Imu>(nh, "/sensor/imu/data_raw", [](const auto&) {
    std::lock_guard<std::mutex> l(obs->m);
    ++obs->imu;
  });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  std::error_code ec;
  if (result == 0) fs::remove_all(kWork, ec);
  else std::printf("fault_injection_test: logs and bags kept in %s\n", kWork.c_str());
  ros::shutdown();
  return result;
}
