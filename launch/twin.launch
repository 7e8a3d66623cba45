<!-- DEM twin of a recorded pass (offline): re-runs the bag's pass in DEM and shows it in
     rviz beside the measured sensor path (fused from the same bag). -->
<launch>
  <arg name="bag" default="" doc="bag file of one pass (recorded from the bin or the virtual bin); empty with live:=true"/>
  <arg name="live" default="false" doc="replay each live pass after its END event instead of a bag"/>
  <arg name="scenario" default="$(find soilbin_twin)/config/twin/hp_small.yaml" doc="twin scenario"/>
  <arg name="out" default="" doc="run record written at the end (truth-run YAML); empty = none"/>
  <arg name="fusion_config" default="$(find soilbin_twin)/config/fusion.yaml" doc="fusion of the measured path; empty = none"/>
  <arg name="compare" default="$(find soilbin_twin)/config/compare.yaml" doc="comparison config (windows, cone areas) of the metrics on /twin/metrics"/>
  <arg name="ledger" default="" doc="model ledger YAML (soilbin diagnose: DIR/ledger.yaml) whose error history is shown; empty = none"/>
  <arg name="snapshot_period_s" default="0.5"/>
  <arg name="max_particles_shown" default="20000"/>
  <arg name="rviz" default="true"/>
  <arg name="exit_when_done" default="false"/>
  <node pkg="soilbin_twin" type="twin_node" name="twin" output="screen" required="true">
    <param name="bag" value="$(arg bag)"/>
    <param name="live" value="$(arg live)"/>
    <param name="scenario" value="$(arg scenario)"/>
    <param name="out" value="$(arg out)"/>
    <param name="fusion_config" value="$(arg fusion_config)"/>
    <param name="compare_config" value="$(arg compare)"/>
    <param name="ledger" value="$(arg ledger)"/>
    <param name="snapshot_period_s" value="$(arg snapshot_period_s)"/>
    <param name="max_particles_shown" value="$(arg max_particles_shown)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz_twin" args="-d $(find soilbin_twin)/rviz/twin.rviz"/>
</launch>
