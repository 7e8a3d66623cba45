// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/rviz/metrics_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QTimer>
#include <QVBoxLayout>

#include <cmath>
#include <set>

namespace soilbin_twin::bridge {

namespace {

QString number(double v) { return std::isfinite(v) ? QString::number(v, 'g', 5) : QString("-"); }

QTableWidgetItem* item(const QString& text) {
  auto* i = new QTableWidgetItem(text);
  i->setFlags(i->flags() & ~Qt::ItemIsEditable);
  return i;
}

}  // namespace

MetricsPanel::MetricsPanel(QWidget* parent) : rviz::Panel(parent) {
  auto* layout = new QVBoxLayout;
  layout->addWidget(new QLabel("Metrics topic"));
  topic_edit_ = new QLineEdit("/twin/metrics");
  layout->addWidget(topic_edit_);
  table_ = new QTableWidget(0, 6);
  table_->setHorizontalHeaderLabels({"metric", "measured", "twin", "error %", "unit", "window"});
  table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  table_->verticalHeader()->hide();
  layout->addWidget(table_, 3);
  layout->addWidget(new QLabel("Error history (% per model version)"));
  history_ = new QTableWidget(0, 1);
  history_->setHorizontalHeaderLabels({"model"});
  history_->verticalHeader()->hide();
  layout->addWidget(history_, 1);
  setLayout(layout);
  connect(topic_edit_, SIGNAL(editingFinished()), this, SLOT(onTopicEdited()));
  auto* timer = new QTimer(this);
  connect(timer, SIGNAL(timeout()), this, SLOT(refresh()));
  timer->start(250);
  subscribe(topic_edit_->text().toStdString());
}

void MetricsPanel::subscribe(const std::string& topic) {
  sub_.shutdown();
  if (!topic.empty()) sub_ = nh_.subscribe(topic, 5, &MetricsPanel::onMetrics, this);
}

void MetricsPanel::onTopicEdited() {
  subscribe(topic_edit_->text().toStdString());
  Q_EMIT configChanged();
}

void MetricsPanel::onMetrics(const MetricArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = m;
  for (const auto& x : m->metrics)
    if (std::isfinite(x.error)) error_by_version_[m->model_version][x.name] = x.error;
  dirty_ = true;
}

void MetricsPanel::refresh() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!dirty_ || !latest_) return;
  dirty_ = false;
  table_->setRowCount(static_cast<int>(latest_->metrics.size()));
  for (int r = 0; r < static_cast<int>(latest_->metrics.size()); ++r) {
    const auto& x = latest_->metrics[r];
    table_->setItem(r, 0, item(QString::fromStdString(x.name)));
    table_->setItem(r, 1, item(number(x.measured)));
    table_->setItem(r, 2, item(number(x.simulated)));
    table_->setItem(r, 3, item(number(x.error)));
    table_->setItem(r, 4, item(QString::fromStdString(x.unit)));
    table_->setItem(r, 5, item(QString::fromStdString(x.window)));
  }
  std::set<std::string> names;
  for (const auto& [v, errors] : error_by_version_)
    for (const auto& [n, e] : errors) names.insert(n);
  QStringList header{"model"};
  for (const auto& n : names) header << QString::fromStdString(n);
  history_->setColumnCount(header.size());
  history_->setHorizontalHeaderLabels(header);
  history_->setRowCount(static_cast<int>(error_by_version_.size()));
  int r = 0;
  for (const auto& [v, errors] : error_by_version_) {
    history_->setItem(r, 0, item(QString::number(v)));
    int c = 1;
    for (const auto& n : names) {
      const auto it = errors.find(n);
      history_->setItem(r, c++, item(it == errors.end() ? QString("-") : number(it->second)));
    }
    ++r;
  }
}

void MetricsPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString topic;
  if (config.mapGetString("Topic", &topic)) {
    topic_edit_->setText(topic);
    subscribe(topic.toStdString());
  }
}

void MetricsPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  config.mapSetValue("Topic", topic_edit_->text());
}

}  // namespace soilbin_twin::bridge

#include <pluginlib/class_list_macros.hpp>
PLUGINLIB_EXPORT_CLASS(soilbin_twin::bridge::MetricsPanel, rviz::Panel)
