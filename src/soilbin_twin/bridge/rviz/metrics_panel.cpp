// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/rviz/metrics_panel.h"

#include <QHeaderView>
#include <QLabel>
#include <QPainter>
#include <QPen>
#include <QPixmap>
#include <QPolygonF>
#include <QTimer>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

namespace soilbin_twin::bridge {

namespace {

QString number(double v) { return std::isfinite(v) ? QString::number(v, 'g', 5) : QString("-"); }

QTableWidgetItem* item(const QString& text) {
  auto* i = new QTableWidgetItem(text);
  i->setFlags(i->flags() & ~Qt::ItemIsEditable);
  return i;
}

/// Error [%] over the versions as a polyline, lowest and highest value at the box edges;
/// the last point (the newest version) as a dot.
QPixmap sparkline(const std::vector<double>& errors) {
  QPixmap p(72, 18);
  p.fill(Qt::transparent);
  if (errors.empty()) return p;
  const auto [lo, hi] = std::minmax_element(errors.begin(), errors.end());
  const double span = *hi - *lo > 0 ? *hi - *lo : 1.0;
  QPolygonF line;
  for (size_t i = 0; i < errors.size(); ++i)
    line << QPointF(errors.size() > 1 ? 2.0 + 68.0 * i / (errors.size() - 1) : 36.0,
                    16.0 - 14.0 * (errors[i] - *lo) / span);
  QPainter g(&p);
  g.setRenderHint(QPainter::Antialiasing);
  g.setPen(QPen(QColor(40, 90, 200), 1.5));
  g.drawPolyline(line);
  g.setBrush(QColor(200, 40, 40));
  g.drawEllipse(line.back(), 2.0, 2.0);
  return p;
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
  layout->addWidget(new QLabel("Error history (% per model version) topic"));
  history_topic_edit_ = new QLineEdit("/twin/error_history");
  layout->addWidget(history_topic_edit_);
  history_ = new QTableWidget(0, 2);
  history_->setHorizontalHeaderLabels({"metric", "trend"});
  history_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  history_->verticalHeader()->hide();
  history_->setIconSize(QSize(72, 18));
  layout->addWidget(history_, 2);
  setLayout(layout);
  connect(topic_edit_, SIGNAL(editingFinished()), this, SLOT(onTopicEdited()));
  connect(history_topic_edit_, SIGNAL(editingFinished()), this, SLOT(onTopicEdited()));
  auto* timer = new QTimer(this);
  connect(timer, SIGNAL(timeout()), this, SLOT(refresh()));
  timer->start(250);
  subscribe();
}

void MetricsPanel::subscribe() {
  sub_.shutdown();
  history_sub_.shutdown();
  const auto topic = topic_edit_->text().toStdString(), history = history_topic_edit_->text().toStdString();
  if (!topic.empty()) sub_ = nh_.subscribe(topic, 5, &MetricsPanel::onMetrics, this);
  if (!history.empty()) history_sub_ = nh_.subscribe(history, 1, &MetricsPanel::onHistory, this);
}

void MetricsPanel::onTopicEdited() {
  subscribe();
  Q_EMIT configChanged();
}

void MetricsPanel::onMetrics(const MetricArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  latest_ = m;
  dirty_ = true;
}

void MetricsPanel::onHistory(const MetricArray::ConstPtr& m) {
  std::lock_guard<std::mutex> lock(mutex_);
  history_msg_ = m;
  history_dirty_ = true;
}

void MetricsPanel::fillHistory() {
  // Versions (window) and metrics (name) in the order they first appear.
  QStringList versions, names;
  std::map<QString, std::map<QString, double>> error;  // metric → version → error [%]
  for (const auto& x : history_msg_->metrics) {
    const QString n = QString::fromStdString(x.name), v = QString::fromStdString(x.window);
    if (!versions.contains(v)) versions << v;
    if (!names.contains(n)) names << n;
    error[n][v] = x.error;
  }
  history_->setColumnCount(2 + versions.size());
  history_->setHorizontalHeaderLabels(QStringList{"metric", "trend"} + versions);
  history_->setRowCount(names.size());
  for (int r = 0; r < names.size(); ++r) {
    std::vector<double> trend;
    history_->setItem(r, 0, item(names[r]));
    for (int c = 0; c < versions.size(); ++c) {
      const auto it = error[names[r]].find(versions[c]);
      const bool has = it != error[names[r]].end() && std::isfinite(it->second);
      if (has) trend.push_back(it->second);
      history_->setItem(r, 2 + c, item(has ? number(it->second) : QString("-")));
    }
    auto* spark = item(QString());
    spark->setData(Qt::DecorationRole, sparkline(trend));
    history_->setItem(r, 1, spark);
  }
}

void MetricsPanel::refresh() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (history_dirty_ && history_msg_) {
    history_dirty_ = false;
    fillHistory();
  }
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
}

void MetricsPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString topic;
  if (config.mapGetString("Topic", &topic)) topic_edit_->setText(topic);
  if (config.mapGetString("History Topic", &topic)) history_topic_edit_->setText(topic);
  subscribe();
}

void MetricsPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  config.mapSetValue("Topic", topic_edit_->text());
  config.mapSetValue("History Topic", history_topic_edit_->text());
}

}  // namespace soilbin_twin::bridge

#include <pluginlib/class_list_macros.hpp>
PLUGINLIB_EXPORT_CLASS(soilbin_twin::bridge::MetricsPanel, rviz::Panel)
