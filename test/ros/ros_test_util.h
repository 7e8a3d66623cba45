// SPDX-License-Identifier: MIT
#pragma once
// Helpers of the rostests that start nodes themselves: a child process, waiting for a
// condition, a subscription with a lambda, the files of a folder.
#include <fcntl.h>
#include <ros/ros.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace soilbin_twin::rostest_util {

/// A child process in its own process group (so that SIGINT reaches roslaunch's nodes);
/// with `log_path`, its stdout and stderr go to that file.
struct Child {
  pid_t pid = -1;
  explicit Child(const std::vector<std::string>& argv, const std::string& log_path = "") {
    pid = fork();
    if (pid == 0) {
      setpgid(0, 0);
      if (!log_path.empty()) {
        const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
          dup2(fd, 1);
          dup2(fd, 2);
          close(fd);
        }
      }
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      execvp(args[0], args.data());
      _exit(127);
    }
  }
  bool running() {
    if (pid <= 0) return false;
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      pid = -1;
      exit_status = status;
      return false;
    }
    return true;
  }
  int exit_status = -1;  ///< waitpid status once running() saw it end
  int stop(int sig = SIGINT, double timeout_s = 20.0) {
    if (pid <= 0) return exit_status;
    kill(-pid, sig);
    return wait(timeout_s);
  }
  int wait(double timeout_s) {
    if (pid <= 0) return exit_status;
    int status = 0;
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::WallTime::now() < end) {
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        exit_status = status;
        return status;
      }
      ros::WallDuration(0.01).sleep();
    }
    kill(-pid, SIGKILL);
    waitpid(pid, &status, 0);
    pid = -1;
    return -1;
  }
  ~Child() {
    if (pid > 0) stop(SIGKILL, 5);
  }
};

/// A subscription with a lambda (queue 1000): roscpp cannot tell the overloads apart otherwise.
template <typename Msg, typename F>
ros::Subscriber subscribe(ros::NodeHandle& nh, const std::string& topic, F f) {
  return nh.subscribe<Msg>(topic, 1000, boost::function<void(const typename Msg::ConstPtr&)>(f));
}

inline bool waitFor(const std::function<bool()>& done, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end) {
    if (done()) return true;
    ros::WallDuration(0.05).sleep();
  }
  return done();
}

inline std::vector<std::filesystem::path> filesIn(const std::filesystem::path& dir, const std::string& suffix) {
  std::vector<std::filesystem::path> out;
  if (!std::filesystem::exists(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string n = e.path().filename().string();
    if (n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
      out.push_back(e.path());
  }
  return out;
}

}  // namespace soilbin_twin::rostest_util
