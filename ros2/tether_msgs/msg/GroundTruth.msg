# Where the followed person really is in a frame, for evaluation (tether GroundTruth: a
# labelled sequence or a generator), stamped like the frame it describes.

std_msgs/Header header

bool present              # the frame has a ground-truth box
float64 box_x             # the whole person, px (left, top, width, height)
float64 box_y
float64 box_width
float64 box_height
float64 center_x          # true face centre, or the box centre, px
float64 center_y
float64 area              # true face area, px^2; 0 when unknown
int32 frame               # 1-based frame number in the sequence; 0 when unknown
