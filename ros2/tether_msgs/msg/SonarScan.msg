# The latest range of each sonar of a fixed ring (tether SonarScan: a Pioneer's), with each
# transducer's pose on the base in header.frame_id (x forward, y left, heading > 0 left).
# The sonars fire in turn, so each message holds every one's latest reading and `updated`
# marks the new ones. All arrays have one element per transducer.

std_msgs/Header header

float64[] ranges          # m; NaN: no reading yet, or no transducer at that number
float64[] x               # m
float64[] y               # m
float64[] heading         # rad
bool[] updated
float64 max_range         # m: a reading this long or longer found no echo
