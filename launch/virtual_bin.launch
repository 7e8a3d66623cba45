<!-- Working without hardware: the virtual bin (an LCM program that behaves like the cart
     DAQ and plays a truth run through the sensor models) plus cart.launch. -->
<launch>
  <arg name="lcm_url" default="udpm://239.255.76.67:7667?ttl=0"/>
  <arg name="truth" default="$(find soilbin_twin)/config/truth/analytic_pass.yaml" doc="truth-run file"/>
  <arg name="tool" default="hp_sweep"/>
  <arg name="speed" default="0.5"/>
  <arg name="distance" default="3.0"/>
  <arg name="depth" default="0.25"/>
  <arg name="run_pass" default="false"/>
  <arg name="daq_config" default="$(find soilbin_twin)/config/daq.yaml"/>

  <node pkg="soilbin_twin" type="virtual_bin" name="virtual_bin" required="true" output="screen"
        args="--config $(arg daq_config) --truth $(arg truth) --lcm-url $(arg lcm_url)"/>
  <include file="$(find soilbin_twin)/launch/cart.launch">
    <arg name="lcm_url" value="$(arg lcm_url)"/>
    <arg name="tool" value="$(arg tool)"/>
    <arg name="speed" value="$(arg speed)"/>
    <arg name="distance" value="$(arg distance)"/>
    <arg name="depth" value="$(arg depth)"/>
    <arg name="run_pass" value="$(arg run_pass)"/>
    <arg name="daq_config" value="$(arg daq_config)"/>
  </include>
</launch>
