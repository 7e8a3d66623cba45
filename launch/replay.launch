<!-- Replay a recorded pass so that downstream nodes see the same topics, stamps and
     /clock as in the live pass (use_sim_time). -->
<launch>
  <arg name="bag" doc="bag file of one pass"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="delay" default="1.0" doc="seconds between advertising and playing"/>
  <param name="use_sim_time" value="true"/>
  <node pkg="rosbag" type="play" name="replay" required="true" output="screen"
        args="--clock -q -d $(arg delay) -r $(arg rate) $(arg bag)"/>
</launch>
