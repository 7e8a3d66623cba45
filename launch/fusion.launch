<!-- Trajectory of the buried sensor from its IMU (live or on a replayed bag), and
     optionally the truth path of a truth run beside it (truth:=FILE). -->
<launch>
  <arg name="config" default="$(find soilbin_twin)/config/fusion.yaml"/>
  <arg name="truth" default="" doc="truth-run file whose sensor path is shown as /truth/sensor_path"/>
  <arg name="rviz" default="false"/>
  <node pkg="soilbin_twin" type="fusion_node" name="fusion" required="true" output="screen">
    <param name="config" value="$(arg config)"/>
    <param name="provisional_period_s" value="1.0"/>
  </node>
  <node unless="$(eval truth == '')" pkg="soilbin_twin" type="truth_publisher_node" name="truth_publisher" output="screen">
    <param name="truth" value="$(arg truth)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find soilbin_twin)/rviz/measurement.rviz"/>
</launch>
