"""ROS adapters of dynamic_kick: message conversions and rviz markers. The algorithms in the parent
package never import this."""
