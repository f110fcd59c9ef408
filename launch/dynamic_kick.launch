<launch>
  <!-- The kick on a robot: the kick node (actionlib server `dynamic_kick`, engine, stabilizer,
       dynamic_reconfigure) and the IK node. The robot (or the simulation) provides joint_states,
       foot_pressure, imu/data and takes joint_goals (trajectory_msgs/JointTrajectory). -->
  <arg name="urdf" default="$(find dynamic_kick)/urdf/kid_humanoid.urdf"/>
  <arg name="robot_yaml" default="$(find dynamic_kick)/urdf/kid_humanoid.yaml"/>
  <arg name="load_robot" default="true" doc="set robot_description and /robot_config from the two files"/>
  <arg name="drive" default="timer" doc="timer (real robot, engine_rate Hz) or joint_states (simulation lockstep)"/>
  <arg name="base_footprint" default="true" doc="publish base_link -> base_footprint from the joint angles"/>
  <arg name="stabilizer" default="" doc="none, open_loop or closed_loop; empty: the YAML's default"/>
  <arg name="rviz" default="false" doc="open rviz with launch/dynamic_kick.rviz (robot, tf, kick/markers)"/>
  <arg name="rviz_frame" default="base_footprint" doc="rviz's fixed frame: the YAML's frames.base_footprint"/>
  <arg name="planner" default="process" doc="process (goals planned in a child process, beside the control loop) or thread"/>
  <arg name="planner_nice" default="-10" doc="the planner process's niceness against the kick node's (negative: more of a busy core; needs CAP_SYS_NICE or a nice limit, else it stays at the node's)"/>

  <group if="$(arg load_robot)">
    <param name="robot_description" textfile="$(arg urdf)"/>
    <rosparam command="load" file="$(arg robot_yaml)" ns="/robot_config"/>
  </group>

  <node pkg="dynamic_kick" type="ik_node" name="ik_node" output="screen" required="true"/>
  <node pkg="dynamic_kick" type="kick_node" name="dynamic_kick" output="screen" required="true">
    <param name="drive" value="$(arg drive)"/>
    <param name="planner" value="$(arg planner)"/>
    <param name="planner_nice" value="$(arg planner_nice)"/>
    <param if="$(eval stabilizer != '')" name="stabilizer" value="$(arg stabilizer)"/>
  </node>
  <node if="$(arg base_footprint)" pkg="dynamic_kick" type="base_footprint_publisher"
        name="base_footprint_publisher"/>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(find dynamic_kick)/launch/dynamic_kick.rviz -f $(arg rviz_frame)"/>
</launch>
