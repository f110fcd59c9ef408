# The strain-gauge (cleat) loads of both feet, in newtons (positive = load on the ground).
# Cleat order in each foot, in its sole frame (+x forward, +y left):
#   0 front-left, 1 front-right, 2 back-left, 3 back-right
std_msgs/Header header
float64[4] left
float64[4] right
