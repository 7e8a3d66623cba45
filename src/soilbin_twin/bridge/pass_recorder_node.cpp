// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/pass_recorder_node.h"

#include <sensor_msgs/Imu.h>
#include <std_msgs/String.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "soilbin_twin/bridge/msg_conversion.h"
#include "soilbin_twin/bridge/params.h"
#include "soilbin_twin/fusion/pass_trajectory.h"

namespace soilbin_twin::bridge {

PassRecorderNode::PassRecorderNode(ros::NodeHandle nh, ros::NodeHandle pnh) {
  output_dir_ = requiredParam(pnh, "output_dir");
  if (!pnh.getParam("topics", topics_) || topics_.empty())
    throw std::runtime_error("parameter '" + pnh.resolveName("topics") + "' must be a non-empty list of topics");
  pnh.getParam("config_files", config_files_);
  fusion_ = fusion::FusionConfig::loadFile(requiredParam(pnh, "fusion_config"));
  pnh.param("imu_topic", imu_topic_, imu_topic_);
  if (std::find(topics_.begin(), topics_.end(), events_topic_) == topics_.end())
    throw std::runtime_error("parameter '" + pnh.resolveName("topics") + "' must hold " + events_topic_ +
                             " (the run events that open and close each pass)");
  pnh.param("preroll_s", preroll_s_, preroll_s_);
  pnh.param("postroll_s", postroll_s_, postroll_s_);
  if (!(preroll_s_ >= 0.0 && preroll_s_ <= 60.0))
    throw std::runtime_error("parameter '" + pnh.resolveName("preroll_s") + "' = " + std::to_string(preroll_s_) +
                             " is outside [0, 60] s");
  if (!(postroll_s_ >= 0.0 && postroll_s_ <= 60.0))
    throw std::runtime_error("parameter '" + pnh.resolveName("postroll_s") + "' = " +
                             std::to_string(postroll_s_) + " is outside [0, 60] s");
  for (const auto& f : config_files_)
    if (!std::filesystem::is_regular_file(f))
      throw std::runtime_error("parameter '" + pnh.resolveName("config_files") + "' names '" + f +
                               "', which is not a readable file");
  std::filesystem::create_directories(output_dir_);
  for (const auto& t : topics_) {
    boost::function<void(const ros::MessageEvent<const topic_tools::ShapeShifter>&)> cb =
        [this, t](const ros::MessageEvent<const topic_tools::ShapeShifter>& e) { onMessage(e, t); };
    subs_.push_back(nh.subscribe<topic_tools::ShapeShifter>(t, 1000, cb));
  }
  close_timer_ = nh.createWallTimer(ros::WallDuration(0.1), &PassRecorderNode::checkClose, this);
  ROS_INFO("pass recorder: %zu topics into %s (one bag per pass; after END it waits up to %.1f s for a %.1f s rest "
           "of the sensor on %s)", topics_.size(), output_dir_.c_str(), fusion_.pass_end.max_wait_s,
           fusion_.pass_end.final_rest_s, imu_topic_.c_str());
}

PassRecorderNode::~PassRecorderNode() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (end_) closeBag("the recorder was stopped while it waited for the sensor's rest");
  else closeWithoutEnd("the recorder was stopped before the pass's END");
}

void PassRecorderNode::write(const Buffered& b) {
  bag_->write(b.topic, b.time, b.msg, b.header);
  last_time_ = std::max(last_time_, b.time);
  ++written_;
}

void PassRecorderNode::closeWithoutEnd(const std::string& why) {
  if (!bag_) return;
  RunEvent e = start_;
  e.type = RunEvent::END;
  e.header.stamp = std::max(last_time_, start_.header.stamp);
  e.reason = "end_missing: " + why;
  ROS_WARN("pass recorder: pass %d closed without its END (%s); the bag ends with END(%s)", e.pass_id, why.c_str(),
           e.reason.c_str());
  end_ = e;
  end_buffered_ = Buffered{events_topic_, e.header.stamp, nullptr, nullptr};
  closeBag();
}

void PassRecorderNode::onMessage(const ros::MessageEvent<const topic_tools::ShapeShifter>& event,
                                 const std::string& topic) {
  std::lock_guard<std::mutex> lock(mutex_);
  Buffered b{topic, event.getReceiptTime(), event.getConstMessage(), event.getConnectionHeaderPtr()};
  if (topic == events_topic_ && onRunEvent(b)) return;
  if (bag_) {
    if (topic == imu_topic_)
      if (auto m = b.msg->instantiate<sensor_msgs::Imu>()) imu_.push_back(toImuMeasurement(*m));
    write(b);
    return;
  }
  preroll_.push_back(b);
  while (!preroll_.empty() && (b.time - preroll_.front().time).toSec() > preroll_s_) preroll_.pop_front();
}

bool PassRecorderNode::onRunEvent(const Buffered& b) {
  const auto e = b.msg->instantiate<RunEvent>();
  if (!e) return false;
  if (e->type == RunEvent::START) {
    if (bag_) {
      ROS_WARN("pass recorder: START of pass %d while %s is open; closing it", e->pass_id, bag_path_.c_str());
      if (end_) closeBag("the next pass started before the sensor had rested");
      else closeWithoutEnd("pass " + std::to_string(e->pass_id) + " started before this pass's END arrived (was the "
                           "cart driver restarted?)");
    }
    preroll_.push_back(b);
    openBag(*e);
    return true;
  }
  if (e->type == RunEvent::END && bag_ && !end_) {
    end_ = *e;
    end_buffered_ = b;
    end_received_ = ros::Time::now();
    return true;
  }
  return false;
}

void PassRecorderNode::openBag(const RunEvent& start) {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof(date), "%Y-%m-%d-%H-%M-%S", std::localtime(&now));
  bag_path_ = output_dir_ + "/" + date + "_" + (start.tool.empty() ? "unknown" : start.tool) + "_pass" +
              std::to_string(start.pass_id) + ".bag";
  start_ = start;
  last_time_ = ros::Time();
  bag_ = std::make_unique<rosbag::Bag>();
  bag_->open(bag_path_ + ".active", rosbag::bagmode::Write);
  // Small chunks reach the file every few tenths of a second, so a recorder that is
  // killed loses at most the last chunk (16 KB) of what it had received.
  bag_->setChunkThreshold(16 * 1024);
  // Configuration and calibration used for this pass.
  YAML::Emitter out;
  out << YAML::BeginMap;
  for (const auto& f : config_files_) {
    std::ifstream in(f);
    std::stringstream ss;
    ss << in.rdbuf();
    out << YAML::Key << f << YAML::Value << YAML::Literal << ss.str();
  }
  out << YAML::EndMap;
  std_msgs::String cfg;
  cfg.data = out.c_str();
  const ros::Time t0 = preroll_.empty() ? start.header.stamp : std::min(preroll_.front().time, start.header.stamp);
  bag_->write("/run/config", t0, cfg);
  imu_.clear();
  for (const auto& b : preroll_) {
    if (b.topic == imu_topic_)
      if (auto m = b.msg->instantiate<sensor_msgs::Imu>()) imu_.push_back(toImuMeasurement(*m));
    write(b);
  }
  preroll_.clear();
  ROS_INFO("pass recorder: pass %d -> %s", start.pass_id, bag_path_.c_str());
}

void PassRecorderNode::closeBag(const std::string& missing_rest) {
  if (!bag_) return;
  if (end_) {
    RunEvent e = *end_;
    if (!missing_rest.empty()) {
      e.reason += "; final_rest_missing: " + missing_rest;
      ROS_WARN("pass recorder: pass %d closed without the sensor's final rest: %s", e.pass_id, missing_rest.c_str());
    }
    if (end_buffered_.header) bag_->write(end_buffered_.topic, end_buffered_.time, e, end_buffered_.header);
    else bag_->write(end_buffered_.topic, end_buffered_.time, e);  // written by the recorder itself
    ++written_;
  }
  bag_->close();
  bag_.reset();
  std::error_code ec;
  std::filesystem::rename(bag_path_ + ".active", bag_path_, ec);
  if (ec) ROS_ERROR("pass recorder: could not rename %s.active: %s", bag_path_.c_str(), ec.message().c_str());
  ROS_INFO("pass recorder: closed %s (%lu messages)", bag_path_.c_str(), static_cast<unsigned long>(written_));
  written_ = 0;
  end_.reset();
  imu_.clear();
}

void PassRecorderNode::checkClose(const ros::WallTimerEvent&) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!bag_ || !end_) return;
  const double since_end_s = (ros::Time::now() - end_received_).toSec();
  if (since_end_s < postroll_s_) return;
  const auto& pe = fusion_.pass_end;
  const double rest_s = fusion::trailingRestS(imu_, fusion_);
  // A pass that ended because the DAQ was lost (or restarted) gets no more samples: waiting
  // for the rest would only keep a partial pass open.
  const bool daq_gone = end_->reason == "daq_lost" || end_->reason == "daq_restarted";
  if (imu_.empty() || rest_s >= pe.final_rest_s) {
    closeBag();
  } else if (daq_gone) {
    char why[200];
    std::snprintf(why, sizeof(why), "the pass ended with %s, no rest of the sensor can follow (its rest at the end "
                  "of the bag: %.2f s)", end_->reason.c_str(), rest_s);
    closeBag(why);
  } else if (since_end_s >= pe.max_wait_s) {
    char why[200];
    std::snprintf(why, sizeof(why), "the sensor did not rest for %.2f s within %.1f s after END (its rest at the "
                  "end of the bag: %.2f s)", pe.final_rest_s, pe.max_wait_s, rest_s);
    closeBag(why);
  }
}

}  // namespace soilbin_twin::bridge
