# A rectangle in image pixels: the search window a tracker's prediction feeds back to the
# detector (tether Window).

std_msgs/Header header

float64 x                 # left edge, px
float64 y                 # top edge, px
float64 width
float64 height
bool full_frame           # search everywhere (target lost); the box is then not used
