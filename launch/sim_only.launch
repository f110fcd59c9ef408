<launch>
  <!-- The pybullet simulation alone: sim_node (sensors, /clock, lockstep servo goals), the robot's
       URDF and YAML as parameters, robot_state_publisher for tf. -->
  <arg name="gui" default="false"/>
  <arg name="lockstep" default="true"/>
  <arg name="lockstep_timeout" default="3.0" doc="wall seconds without an answer before the sim runs freely (longer than the slowest plan)"/>
  <arg name="real_time_factor" default="1.0"/>
  <arg name="imu_noise" default="true"/>
  <arg name="ground_friction" default="1.0"/>
  <arg name="ball_x" default="" doc="m in base_footprint; empty: ball_ahead in the robot's units"/>
  <arg name="ball_y" default="" doc="m; empty: ball_aside in the robot's units"/>
  <arg name="ball_ahead" default="1.25" doc="reaches ahead (half the sole plus the ball: 1 touches the toes; goal_places.py)"/>
  <arg name="ball_aside" default="0.0" doc="half stances aside (-1: in front of the right foot)"/>
  <arg name="seed" default="0"/>
  <arg name="realism" default="ideal" doc="ideal, robot (a typical Dynamixel kid-size robot's faults) or randomized (drawn at every reset from the seed)"/>
  <arg name="torso_mass_offset" default="[]" doc="[kg, x, y, z]: extra mass in the torso at that point (m), e.g. [0.3, 0.1, 0.06, 0.1]"/>
  <arg name="urdf" default="$(find dynamic_kick)/urdf/kid_humanoid.urdf"/>
  <arg name="robot_yaml" default="$(find dynamic_kick)/urdf/kid_humanoid.yaml"/>
  <arg name="robot_state_publisher" default="true"/>

  <param name="/use_sim_time" value="true"/>
  <param name="robot_description" textfile="$(arg urdf)"/>
  <rosparam command="load" file="$(arg robot_yaml)" ns="/robot_config"/>

  <node pkg="dynamic_kick" type="sim_node" name="sim_node" output="screen" required="true">
    <param name="gui" value="$(arg gui)"/>
    <param name="time_step" value="0.002"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="lockstep_timeout" value="$(arg lockstep_timeout)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="imu_noise" value="$(arg imu_noise)"/>
    <param name="ground_friction" value="$(arg ground_friction)"/>
    <param name="ball_x" value="$(arg ball_x)"/>
    <param name="ball_y" value="$(arg ball_y)"/>
    <param name="ball_ahead" value="$(arg ball_ahead)"/>
    <param name="ball_aside" value="$(arg ball_aside)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="realism" value="$(arg realism)"/>
    <rosparam param="torso_mass_offset" subst_value="true">$(arg torso_mass_offset)</rosparam>
  </node>

  <node if="$(arg robot_state_publisher)" pkg="robot_state_publisher" type="robot_state_publisher"
        name="robot_state_publisher"/>
</launch>
