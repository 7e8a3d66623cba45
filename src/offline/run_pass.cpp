// SPDX-License-Identifier: MIT
// run_pass: start one pass through the cart driver's service and wait for its END event.
// Exit status: 0 the pass reached the end of the section; 1 refused, stopped early, the DAQ
// lost (END daq_lost) or restarted, the cart driver gone, or no END in time; 2 bad command
// line. `run_pass --help` lists the options with their units.
#include <ros/ros.h>

#include <iostream>
#include <mutex>
#include <string>
#include <vector>

#include <soilbin_twin/RunEvent.h>
#include <soilbin_twin/RunPass.h>

#include "cli_checks.h"

namespace {

/// What the pass's END reason means for the operator (README "Faults and recovery").
std::string explain(const std::string& reason) {
  if (reason.rfind("daq_lost", 0) == 0)
    return " (the DAQ fell silent during the pass; the recorder closed the partial pass with this END; see README "
           "\"Faults and recovery\")";
  if (reason.rfind("daq_restarted", 0) == 0) return " (the DAQ restarted during the pass)";
  if (reason.rfind("heartbeat_lost", 0) == 0) return " (the DAQ stopped the cart: no host heartbeat)";
  if (reason.rfind("estop", 0) == 0) return " (e-stop: call /cart/reset before the next pass)";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "run_pass", ros::init_options::AnonymousName);  // takes the ROS arguments
  soilbin_twin::RunPass srv;
  srv.request.tool = "hp_sweep";
  srv.request.speed_mps = 0.5;
  srv.request.distance_m = 3.0;
  srv.request.depth_m = 0.25;
  double timeout_s = 60.0, wait_s = 30.0;
  namespace cli = soilbin_twin::cli;
  CLI::App app{"run_pass: start one pass of the cart through the service /cart/run_pass (cart.launch) and wait for "
               "its END event. The cart driver refuses a pass outside the cart limits of config/daq.yaml, with the "
               "reason. Exit status: 0 the pass reached the end of the section, 1 refused or ended otherwise "
               "(stop, e-stop, heartbeat_lost, daq_lost, ...), 2 bad command line.",
               "run_pass"};
  app.add_option("--tool", srv.request.tool, "tool of the pass")
      ->capture_default_str()->check(CLI::IsMember({"hp", "sweep", "hp_sweep", "vp"}));
  app.add_option("--speed-mps", srv.request.speed_mps,
                 "cart speed [m/s] (vp: push speed); the cart's limits: config/daq.yaml cart.min_speed_mps, "
                 "max_speed_mps, vp_max_push_speed_mps")
      ->capture_default_str()->check(cli::finiteIn(0.0, 10.0, "m/s"));
  app.add_option("--distance-m", srv.request.distance_m,
                 "pass length from the start of the measuring section [m] (ignored for vp); at most "
                 "cart.measuring_section_length_m")
      ->capture_default_str()->check(cli::finiteIn(0.0, 100.0, "m"));
  app.add_option("--depth-m", srv.request.depth_m, "tool depth [m] (vp: maximum push depth); cart.min/max_tool_depth_m")
      ->capture_default_str()->check(cli::finiteIn(0.0, 10.0, "m"));
  app.add_option("--timeout-s", timeout_s, "longest wait for the pass's END after it started [s]")
      ->capture_default_str()->check(cli::finiteIn(1.0, 86400.0, "s"));
  app.add_option("--wait-s", wait_s, "longest wait for the cart driver (service and run events) [s]")
      ->capture_default_str()->check(cli::finiteIn(0.0, 3600.0, "s"));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  ros::NodeHandle nh;
  // Every event from the moment the service is called: the START of the pass arrives before
  // the service answers. Only an END after its pass's START counts: the latched last event of
  // an earlier pass (whose id a restarted DAQ may reuse) comes first on the connection, so it
  // is never taken for this pass's END.
  std::mutex m;
  bool calling = false;
  std::vector<soilbin_twin::RunEvent> events;
  auto sub = nh.subscribe<soilbin_twin::RunEvent>("/run/events", 50, [&](const soilbin_twin::RunEvent::ConstPtr& e) {
    std::lock_guard<std::mutex> l(m);
    if (calling) events.push_back(*e);
  });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  const ros::WallTime wait_end = ros::WallTime::now() + ros::WallDuration(wait_s);
  if (!ros::service::waitForService("/cart/run_pass", ros::Duration(std::max(0.1, wait_s)))) {
    std::cerr << "run_pass: service /cart/run_pass not available after " << wait_s << " s (is cart.launch running?)\n";
    return 1;
  }
  while (ros::ok() && sub.getNumPublishers() == 0 && ros::WallTime::now() < wait_end) ros::WallDuration(0.02).sleep();
  if (sub.getNumPublishers() == 0) {
    std::cerr << "run_pass: /run/events has no publisher after " << wait_s << " s (is the cart driver running?)\n";
    return 1;
  }
  {
    std::lock_guard<std::mutex> l(m);
    calling = true;
  }
  if (!ros::service::call("/cart/run_pass", srv)) {
    std::cerr << "run_pass: the call of /cart/run_pass failed (the cart driver went away?)\n";
    return 1;
  }
  if (!srv.response.accepted) {
    std::cerr << "run_pass: refused: " << srv.response.reason << "\n";
    return 1;
  }
  const int32_t pass_id = srv.response.pass_id;
  if (srv.request.tool == "vp")
    std::cout << "run_pass: " << srv.response.reason << " (vp, push " << srv.request.speed_mps << " m/s to "
              << srv.request.depth_m << " m at every point)" << std::endl;
  else
    std::cout << "run_pass: " << srv.response.reason << " (" << srv.request.tool << ", " << srv.request.speed_mps
              << " m/s, " << srv.request.distance_m << " m, depth " << srv.request.depth_m << " m)" << std::endl;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  ros::WallTime gone_since, next_check = ros::WallTime::now();
  std::string end_reason;
  bool ended = false;
  while (ros::ok() && !ended && ros::WallTime::now() < deadline) {
    {
      std::lock_guard<std::mutex> l(m);
      bool started = false;
      for (const auto& e : events) {
        if (e.pass_id != pass_id) continue;
        if (e.type == soilbin_twin::RunEvent::START) started = true;
        if (e.type == soilbin_twin::RunEvent::END && started) {
          ended = true;
          end_reason = e.reason;
        }
      }
    }
    if (ended) break;
    // The cart driver gone: its service no longer answers (a killed node stays registered with
    // the master, and roscpp keeps retrying its topic connections). A driver restarted within
    // the grace time takes the pass over and publishes its END.
    if (ros::WallTime::now() >= next_check) {
      next_check = ros::WallTime::now() + ros::WallDuration(0.25);
      if (ros::service::exists("/cart/run_pass", false)) {
        gone_since = ros::WallTime();
      } else {
        if (gone_since.isZero()) gone_since = ros::WallTime::now();
        if ((ros::WallTime::now() - gone_since).toSec() > 1.5) {
          std::cerr << "run_pass: the cart driver is gone (its service /cart/run_pass does not answer) before pass "
                    << pass_id << " ended\n";
          return 1;
        }
      }
    }
    ros::WallDuration(0.02).sleep();
  }
  if (!ended) {
    std::cerr << "run_pass: no END event of pass " << pass_id << " within " << timeout_s << " s\n";
    return 1;
  }
  const bool ok = end_reason == "end_of_section";
  (ok ? std::cout : std::cerr) << "run_pass: pass " << pass_id << " ended: " << end_reason << explain(end_reason)
                               << std::endl;
  return ok ? 0 : 1;
}
