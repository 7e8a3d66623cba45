// SPDX-License-Identifier: MIT
// run_pass: start one pass through the cart driver's service and wait for its end.
//   run_pass [--tool hp_sweep] [--speed-mps 0.5] [--distance-m 3.0] [--depth-m 0.25]
//            [--timeout-s 60]
// Exit status: 0 pass ended at the end of the section, 1 refused or stopped early, 2 usage.
#include <ros/ros.h>

#include <atomic>
#include <iostream>
#include <string>

#include <soilbin_twin/RunEvent.h>
#include <soilbin_twin/RunPass.h>

int main(int argc, char** argv) {
  ros::init(argc, argv, "run_pass", ros::init_options::AnonymousName);
  soilbin_twin::RunPass srv;
  srv.request.tool = "hp_sweep";
  srv.request.speed_mps = 0.5;
  srv.request.distance_m = 3.0;
  srv.request.depth_m = 0.25;
  double timeout_s = 60.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::cerr << "run_pass: " << a << " needs a value\n";
      return 2;
    }
    try {
      if (a == "--tool") srv.request.tool = argv[++i];
      else if (a == "--speed-mps") srv.request.speed_mps = std::stod(argv[++i]);
      else if (a == "--distance-m") srv.request.distance_m = std::stod(argv[++i]);
      else if (a == "--depth-m") srv.request.depth_m = std::stod(argv[++i]);
      else if (a == "--timeout-s") timeout_s = std::stod(argv[++i]);
      else {
        std::cerr << "run_pass: unknown option " << a << "\n";
        return 2;
      }
    } catch (const std::exception&) {
      std::cerr << "run_pass: " << a << " = '" << argv[i] << "' is not a number\n";
      return 2;
    }
  }
  ros::NodeHandle nh;
  std::atomic<int> end_status{-1};
  int32_t pass_id = -1;
  std::string end_reason;
  auto sub = nh.subscribe<soilbin_twin::RunEvent>("/run/events", 20, [&](const soilbin_twin::RunEvent::ConstPtr& e) {
    if (e->type == soilbin_twin::RunEvent::END && e->pass_id == pass_id) {
      end_reason = e->reason;
      end_status = e->reason == "end_of_section" ? 0 : 1;
    }
  });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  if (!ros::service::waitForService("/cart/run_pass", ros::Duration(30.0))) {
    std::cerr << "run_pass: service /cart/run_pass not available after 30 s (is cart.launch running?)\n";
    return 1;
  }
  if (!ros::service::call("/cart/run_pass", srv)) {
    std::cerr << "run_pass: service call failed\n";
    return 1;
  }
  if (!srv.response.accepted) {
    std::cerr << "run_pass: refused: " << srv.response.reason << "\n";
    return 1;
  }
  pass_id = std::stoi(srv.response.reason.substr(srv.response.reason.rfind(' ') + 1));
  if (srv.request.tool == "vp")
    std::cout << "run_pass: " << srv.response.reason << " (vp, push " << srv.request.speed_mps << " m/s to "
              << srv.request.depth_m << " m at every point)" << std::endl;
  else
    std::cout << "run_pass: " << srv.response.reason << " (" << srv.request.tool << ", " << srv.request.speed_mps
              << " m/s, " << srv.request.distance_m << " m, depth " << srv.request.depth_m << " m)" << std::endl;
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && end_status < 0 && ros::WallTime::now() < deadline) ros::WallDuration(0.05).sleep();
  if (end_status < 0) {
    std::cerr << "run_pass: no END event within " << timeout_s << " s\n";
    return 1;
  }
  std::cout << "run_pass: pass " << pass_id << " ended: " << end_reason << std::endl;
  return end_status;
}
