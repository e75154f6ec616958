# What a person follower is doing (tether FollowerState: the stereo follower, follow_supervisor),
# and what it knows of the target, in the odometry frame.

std_msgs/Header header

uint8 MODE_FOLLOWING=0    # target seen: PI control on its depth and image column
uint8 MODE_REPLICATING=1  # target unseen: driving along its stored path
uint8 MODE_SEARCHING=2    # at the path's end: turning on the spot
uint8 MODE_STOPPED=3      # nothing found: following ended
uint8 mode

bool target_visible
float64 unseen_s          # time since the target was last seen, s
bool target_known         # target_x/target_y hold a position
float64 target_x          # last observed target position, m
float64 target_y
int32 path_points         # points of the stored target path
int32 path_index          # replicating: the segment being driven
float64 searched_rad      # searching: angle turned so far, rad
