<launch>
  <!-- The simulated robot ready to kick: pybullet simulation (headless; gui:=true for a window) plus the
       kick, so a client can send goals to `dynamic_kick` right away. The simulation steps in lockstep
       with the controller on sim time. -->
  <arg name="gui" default="false"/>
  <arg name="ball_x" default="" doc="m in base_footprint; empty: ball_ahead in the robot's units"/>
  <arg name="ball_y" default="" doc="m; empty: ball_aside in the robot's units"/>
  <arg name="ball_ahead" default="1.25" doc="reaches ahead (half the sole plus the ball: 1 touches the toes; goal_places.py)"/>
  <arg name="ball_aside" default="-1.125" doc="half stances aside (-1: in front of the right foot)"/>
  <arg name="real_time_factor" default="1.0" doc="pace while no kick runs; 0 = as fast as possible"/>
  <arg name="imu_noise" default="true"/>
  <arg name="ground_friction" default="1.0"/>
  <arg name="torso_mass_offset" default="[]" doc="[kg, x, y, z]: extra mass in the torso at that point (m)"/>
  <arg name="stabilizer" default=""/>
  <arg name="realism" default="ideal" doc="ideal, robot or randomized: a real robot's faults in the simulation"/>
  <arg name="seed" default="0"/>
  <arg name="rviz" default="false" doc="open rviz with launch/dynamic_kick.rviz"/>
  <arg name="rviz_frame" default="base_footprint" doc="rviz's fixed frame: the YAML's frames.base_footprint"/>
  <arg name="planner" default="process" doc="process or thread: where the kick node plans its goals"/>
  <arg name="planner_nice" default="-10" doc="the planner process's niceness against the kick node's"/>
  <arg name="urdf" default="$(find dynamic_kick)/urdf/kid_humanoid.urdf"/>
  <arg name="robot_yaml" default="$(find dynamic_kick)/urdf/kid_humanoid.yaml"/>

  <include file="$(find dynamic_kick)/launch/sim_only.launch">
    <arg name="gui" value="$(arg gui)"/>
    <arg name="ball_x" value="$(arg ball_x)"/>
    <arg name="ball_y" value="$(arg ball_y)"/>
    <arg name="ball_ahead" value="$(arg ball_ahead)"/>
    <arg name="ball_aside" value="$(arg ball_aside)"/>
    <arg name="real_time_factor" value="$(arg real_time_factor)"/>
    <arg name="imu_noise" value="$(arg imu_noise)"/>
    <arg name="ground_friction" value="$(arg ground_friction)"/>
    <arg name="torso_mass_offset" value="$(arg torso_mass_offset)"/>
    <arg name="realism" value="$(arg realism)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="urdf" value="$(arg urdf)"/>
    <arg name="robot_yaml" value="$(arg robot_yaml)"/>
  </include>
  <include file="$(find dynamic_kick)/launch/dynamic_kick.launch">
    <arg name="load_robot" value="false"/>
    <arg name="drive" value="joint_states"/>
    <arg name="stabilizer" value="$(arg stabilizer)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_frame" value="$(arg rviz_frame)"/>
    <arg name="planner" value="$(arg planner)"/>
    <arg name="planner_nice" value="$(arg planner_nice)"/>
  </include>
</launch>
