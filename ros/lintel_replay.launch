<!-- Replays a bag through lintel with RViz (docs/ros.md "RViz"): rosbag play publishes the
     bag's topics and /clock, `lintel ros` runs the pipeline on them live and publishes
     /lintel/markers and /lintel/results, RViz shows both with ros/lintel.rviz.

     lintel is not a catkin package: roslaunch finds the program through the package folder
     the build makes (build/ros/rospkg/lintel: a package.xml and a link to the lintel program),
     so put it on ROS_PACKAGE_PATH first:
       export ROS_PACKAGE_PATH=$PWD/build/ros/rospkg:$ROS_PACKAGE_PATH
       roslaunch ros/lintel_replay.launch bag:=$PWD/run.bag pipeline:=$PWD/pipelines/laser.yaml
     docs/ros.md "RViz" shows how to check what it would start without starting it. -->
<launch>
  <arg name="bag" doc="bag to replay (absolute path)"/>
  <arg name="pipeline" doc="lintel pipeline YAML (absolute path)"/>
  <arg name="rate" default="1.0" doc="playback speed factor"/>
  <arg name="delay" default="2" doc="seconds rosbag play waits so lintel can subscribe"/>
  <arg name="lintel_args" default="" doc="more options of the lintel ros command (see its help)"/>
  <arg name="rviz" default="true" doc="start RViz with ros/lintel.rviz"/>

  <!-- Bag time: tf lookups and the markers' stamps follow the recording, not the wall clock. -->
  <param name="use_sim_time" value="true"/>

  <node pkg="rosbag" type="play" name="play" required="true"
        args="--clock -d $(arg delay) -r $(arg rate) $(arg bag)"/>
  <node pkg="lintel" type="lintel" name="lintel" output="screen"
        args="ros $(arg pipeline) $(arg lintel_args)"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/lintel.rviz"/>
</launch>
