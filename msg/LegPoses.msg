# Cartesian goal for both legs, as the kick engine and stabilizer command it.
# header.frame_id is the support foot's sole frame (e.g. l_sole); both poses are expressed in it.
std_msgs/Header header
geometry_msgs/Pose trunk         # base_link in the support sole frame
geometry_msgs/Pose flying_foot   # the flying (kicking) foot's sole in the support sole frame
