# Which feet carry the robot, as the kick engine commands it.
uint8 DOUBLE=0
uint8 LEFT=1
uint8 RIGHT=2
std_msgs/Header header
uint8 support
bool kicking
