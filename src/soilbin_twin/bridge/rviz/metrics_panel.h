// SPDX-License-Identifier: MIT
#pragma once

#ifndef Q_MOC_RUN
#include <ros/ros.h>
#include <rviz/panel.h>
#include <soilbin_twin/MetricArray.h>
#endif

#include <QLineEdit>
#include <QTableWidget>

#include <map>
#include <mutex>
#include <string>

namespace soilbin_twin::bridge {

/// rviz panel `soilbin_twin/MetricsPanel`: a table of metric / measured / twin / error [%]
/// / unit / window from a soilbin_twin/MetricArray topic (default `/twin/metrics`), and
/// below it the error history: one row per model_version with each metric's last error,
/// so that successive calibrated models can be compared. The topic is saved in the .rviz
/// config (`Topic:`).
class MetricsPanel : public rviz::Panel {
  Q_OBJECT

 public:
  explicit MetricsPanel(QWidget* parent = nullptr);
  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;

 private Q_SLOTS:
  void onTopicEdited();
  void refresh();

 private:
  void subscribe(const std::string& topic);
  void onMetrics(const MetricArray::ConstPtr& m);

  ros::NodeHandle nh_;
  ros::Subscriber sub_;
  QLineEdit* topic_edit_;
  QTableWidget* table_;
  QTableWidget* history_;
  std::mutex mutex_;
  MetricArray::ConstPtr latest_;
  std::map<int, std::map<std::string, double>> error_by_version_;  // model_version → metric → error [%]
  bool dirty_ = false;
};

}  // namespace soilbin_twin::bridge
