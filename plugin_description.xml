<library path="lib/libsoilbin_twin_rviz">
  <class name="soilbin_twin/MetricsPanel" type="soilbin_twin::bridge::MetricsPanel" base_class_type="rviz::Panel">
    <description>Twin metrics: metric / measured / twin / error table and error history by model version.</description>
  </class>
</library>
