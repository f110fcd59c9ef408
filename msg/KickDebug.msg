# One control step of the kick, for rqt_plot or a bag.
std_msgs/Header header
string phase
string stabilizer_mode
geometry_msgs/Pose planned_trunk          # engine output, support sole frame
geometry_msgs/Pose stabilized_trunk       # after the stabilizer, support sole frame
geometry_msgs/Pose planned_flying_foot    # support sole frame
geometry_msgs/Point com                   # centre of mass, support sole frame
geometry_msgs/Point cop                   # measured centre of pressure of the support foot, support sole frame
geometry_msgs/Point stabilizer_target     # where the stabilizer wants the CoM / CoP
