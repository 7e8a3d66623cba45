<!-- One rosbag per pass of every run topic, raw and calibrated, plus the configuration
     and calibration files used (topic /run/config). Bags: <bag_dir>/<date>_<tool>_pass<N>.bag
     After END the bag stays open until the buried sensor has rested for the fusion's final
     rest, at most max_wait_s (fusion.pass_end of fusion_config: the setting the fusion node and
     `soilbin fuse` use); without that rest the bag's END carries the reason. -->
<launch>
  <arg name="bag_dir" default="$(optenv HOME /tmp)/soilbin_bags" doc="output folder"/>
  <arg name="daq_config" default="$(find soilbin_twin)/config/daq.yaml"/>
  <arg name="fusion_config" default="$(find soilbin_twin)/config/fusion.yaml" doc="fusion.pass_end: the final rest waited for after END"/>
  <node pkg="soilbin_twin" type="pass_recorder_node" name="pass_recorder" required="true" output="screen">
    <param name="output_dir" value="$(arg bag_dir)"/>
    <param name="preroll_s" value="1.0"/>
    <param name="postroll_s" value="0.5"/>
    <param name="fusion_config" value="$(arg fusion_config)"/>
    <rosparam param="topics">
      [/cart/state, /run/events, /hp/cone/force, /hp/cone/resistance, /hp/cone/raw,
       /sweep/force, /sweep/raw, /vp/force, /vp/resistance, /vp/raw,
       /sensor/imu/data_raw, /sensor/imu/raw, /diagnostics, /tf]
    </rosparam>
    <rosparam param="config_files" subst_value="true">
      [$(arg daq_config), $(find soilbin_twin)/config/cart_driver.yaml,
       $(find soilbin_twin)/config/gauge_driver.yaml, $(find soilbin_twin)/config/imu_driver.yaml,
       $(arg fusion_config)]
    </rosparam>
  </node>
</launch>
