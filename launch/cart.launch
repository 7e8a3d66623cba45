<!-- Drivers of the soil-bin cart: strain gauges (HP cone, sweep, vertical penetrometer),
     buried IMU, cart driver with the pass services and run events.
     Optional: run_pass:=true starts one pass with tool/speed/distance/depth. -->
<launch>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0" doc="LCM URL of the cart DAQ"/>
  <arg name="tool" default="hp_sweep" doc="hp, sweep, hp_sweep or vp"/>
  <arg name="speed" default="0.5" doc="cart speed [m/s] (vp: push speed)"/>
  <arg name="distance" default="3.0" doc="pass length [m]"/>
  <arg name="depth" default="0.25" doc="tool depth [m] (vp: maximum depth)"/>
  <arg name="run_pass" default="false" doc="start one pass and wait for its end"/>
  <arg name="daq_config" default="$(find soilbin_twin)/config/daq.yaml"/>

  <group ns="cart">
    <node pkg="soilbin_twin" type="cart_driver_node" name="cart_driver" required="true" output="screen">
      <param name="daq_config" value="$(arg daq_config)"/>
      <param name="node_config" value="$(find soilbin_twin)/config/cart_driver.yaml"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
    </node>
  </group>
  <group ns="hp/cone">
    <node pkg="soilbin_twin" type="gauge_driver_node" name="gauge_driver" required="true" output="screen">
      <param name="gauge" value="hp_cone"/>
      <param name="daq_config" value="$(arg daq_config)"/>
      <param name="node_config" value="$(find soilbin_twin)/config/gauge_driver.yaml"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
    </node>
  </group>
  <group ns="sweep">
    <node pkg="soilbin_twin" type="gauge_driver_node" name="gauge_driver" required="true" output="screen">
      <param name="gauge" value="sweep"/>
      <param name="daq_config" value="$(arg daq_config)"/>
      <param name="node_config" value="$(find soilbin_twin)/config/gauge_driver.yaml"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
    </node>
  </group>
  <group ns="vp">
    <node pkg="soilbin_twin" type="gauge_driver_node" name="gauge_driver" required="true" output="screen">
      <param name="gauge" value="vp"/>
      <param name="daq_config" value="$(arg daq_config)"/>
      <param name="node_config" value="$(find soilbin_twin)/config/gauge_driver.yaml"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
    </node>
  </group>
  <group ns="sensor/imu">
    <node pkg="soilbin_twin" type="imu_driver_node" name="imu_driver" required="true" output="screen">
      <param name="daq_config" value="$(arg daq_config)"/>
      <param name="node_config" value="$(find soilbin_twin)/config/imu_driver.yaml"/>
      <param name="lcm_url" value="$(arg lcm_url)"/>
    </node>
  </group>

  <node if="$(arg run_pass)" pkg="soilbin_twin" type="run_pass" name="run_pass" output="screen"
        args="--tool $(arg tool) --speed-mps $(arg speed) --distance-m $(arg distance) --depth-m $(arg depth)"/>
</launch>
