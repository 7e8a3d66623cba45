// SPDX-License-Identifier: MIT
#include "soilbin_twin/bridge/pass_bag.h"

#include <geometry_msgs/WrenchStamped.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/Imu.h>
#include <std_msgs/String.h>

#include <cmath>
#include <stdexcept>

#include <soilbin_twin/CartState.h>
#include <soilbin_twin/ImuRaw.h>
#include <soilbin_twin/PenetrationResistance.h>
#include <soilbin_twin/RunEvent.h>

namespace soilbin_twin::bridge {

namespace {

/// The messages of a recorded pass into `rec` (throws rosbag::BagException or ros::Exception on
/// a damaged bag; readPassBag names the bag).
void readMessages(rosbag::Bag& bag, const std::string& path, const PassTopics& topics, core::PassRecord& rec,
                  std::vector<double>& raw_imu_s) {
  rosbag::View view(bag);
  bool have_events_topic = false;
  for (const auto* c : view.getConnections()) have_events_topic |= c->topic == topics.events;
  if (!have_events_topic)
    throw std::runtime_error(path + ": bag has no " + topics.events + " topic (not a recorded pass)");
  for (const rosbag::MessageInstance& m : view) {
    const std::string& t = m.getTopic();
    if (t == topics.events) {
      if (auto e = m.instantiate<RunEvent>()) {
        rec.events.push_back({e->header.stamp.toSec(), e->type, e->pass_id, e->tool, e->reason, e->speed_mps,
                              e->distance_m, e->depth_m});
      }
    } else if (t == topics.cart) {
      if (auto s = m.instantiate<CartState>())
        rec.cart.push_back({s->header.stamp.toSec(), s->position_m, s->velocity_mps, s->tool_depth_m, s->vp_depth_m,
                            s->vp_point});
    } else if (t == topics.hp_cone || t == topics.vp) {
      if (auto r = m.instantiate<PenetrationResistance>()) {
        core::PassRecord::ForceSample f{r->header.stamp.toSec(), r->force_n, r->depth_m, r->displacement_m,
                                        r->resistance_pa, r->valid != 0};
        (t == topics.hp_cone ? rec.hp_cone : rec.vp).push_back(f);
      }
    } else if (t == topics.sweep) {
      if (auto w = m.instantiate<geometry_msgs::WrenchStamped>())
        rec.sweep.push_back({w->header.stamp.toSec(), -w->wrench.force.x, 0.0, 0.0, 0.0, true});
    } else if (t == topics.imu) {
      if (auto i = m.instantiate<sensor_msgs::Imu>()) {
        core::PassRecord::ImuSample s;
        s.time_s = i->header.stamp.toSec();
        s.accel_mps2 = {i->linear_acceleration.x, i->linear_acceleration.y, i->linear_acceleration.z};
        s.gyro_radps = {i->angular_velocity.x, i->angular_velocity.y, i->angular_velocity.z};
        rec.imu.push_back(s);
      }
    } else if (t == topics.imu_raw) {
      if (auto r = m.instantiate<ImuRaw>()) raw_imu_s.push_back(r->header.stamp.toSec());
    } else if (t == topics.config) {
      if (auto c = m.instantiate<std_msgs::String>()) rec.config_yaml = c->data;
    }
  }
}

}  // namespace

core::PassRecord readPassBag(const std::string& path, const PassTopics& topics) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": cannot read bag (" + e.what() +
                             "); a bag left by a killed recorder is repaired with 'rosbag reindex'");
  }
  core::PassRecord rec;
  rec.source = path;
  std::vector<double> raw_imu_s;
  try {
    readMessages(bag, path, topics, rec, raw_imu_s);
  } catch (const rosbag::BagException& e) {  // corrupted chunks, a file cut short
    throw std::runtime_error(path + ": cannot read the bag's messages (" + e.what() +
                             "); the bag is damaged: a copy, or 'rosbag reindex' for a bag left by a killed "
                             "recorder, may recover it");
  } catch (const ros::Exception& e) {  // a message that does not deserialise
    throw std::runtime_error(path + ": a message of the bag does not deserialise (" + e.what() + "); the bag is damaged");
  }
  rec.markDroppedImu(std::move(raw_imu_s));  // raw samples the driver held back
  // Sweep samples carry no displacement: attach the cart position at their stamp.
  std::size_t k = 0;
  for (auto& f : rec.sweep) {
    while (k + 1 < rec.cart.size() && rec.cart[k + 1].time_s <= f.time_s) ++k;
    if (!rec.cart.empty()) {
      f.displacement_m = rec.cart[k].position_m;
      f.depth_m = rec.cart[k].tool_depth_m;
    }
  }
  return rec;
}

}  // namespace soilbin_twin::bridge
