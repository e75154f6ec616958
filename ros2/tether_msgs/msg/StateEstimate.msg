# A filter's state estimate (tether StateEstimate): the state x, its covariance P and the name
# of each component (e.g. u, v, du, dv for the Kalman filter of a face in the image).

std_msgs/Header header

string[] labels           # one per component of x, or empty
float64[] x
float64[] covariance      # P, row-major, length(x) * length(x)
bool predicted_only       # no measurement was used this step
