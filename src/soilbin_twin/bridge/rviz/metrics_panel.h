// SPDX-License-Identifier: MIT
#pragma once

#ifndef Q_MOC_RUN
#include <ros/ros.h>
#include <rviz/panel.h>
#include <soilbin_twin/MetricArray.h>
#endif

#include <QLineEdit>
#include <QTableWidget>

#include <mutex>
#include <string>

namespace soilbin_twin::bridge {

/// rviz panel `soilbin_twin/MetricsPanel`: a table of metric / measured / twin / error [%]
/// / unit / window from a soilbin_twin/MetricArray topic (default `/twin/metrics`), and
/// below it the error history of the model versions from a second MetricArray topic
/// (default `/twin/error_history`, as the twin node publishes a ledger: name = metric,
/// window = version id, error [%]): one row per metric with a sparkline of its error over
/// the versions and the error of each version. The topics are saved in the .rviz config
/// (`Topic:`, `History Topic:`).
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
  void subscribe();
  void onMetrics(const MetricArray::ConstPtr& m);
  void onHistory(const MetricArray::ConstPtr& m);
  void fillHistory();

  ros::NodeHandle nh_;
  ros::Subscriber sub_, history_sub_;
  QLineEdit* topic_edit_;
  QLineEdit* history_topic_edit_;
  QTableWidget* table_;
  QTableWidget* history_;
  std::mutex mutex_;
  MetricArray::ConstPtr latest_, history_msg_;
  bool dirty_ = false, history_dirty_ = false;
};

}  // namespace soilbin_twin::bridge
