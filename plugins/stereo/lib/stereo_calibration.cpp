#include "stereo_calibration.hpp"

#include <filesystem>
#include <stdexcept>

namespace tether::stereo {
namespace {

std::string shape(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

// One matrix key, converted to CV_64F, with the shapes it may have.
cv::Mat read_matrix(const cv::FileStorage& fs, const std::string& path, const char* key,
                    const std::string& want, bool (*ok)(const cv::Mat&)) {
  const cv::FileNode n = fs[key];
  if (n.empty() || n.isNone())
    throw std::runtime_error("calibration '" + path + "': key '" + key + "' is missing (" + want +
                             "; OpenCV stereo format: M1 D1 M2 D2 R T)");
  cv::Mat m;
  try {
    n >> m;
  } catch (const cv::Exception&) {
    m.release();
  }
  if (m.empty() || m.channels() != 1)
    throw std::runtime_error("calibration '" + path + "': key '" + key +
                             "' is not a matrix (expected " + want + ")");
  m.convertTo(m, CV_64F);
  if (!ok(m))
    throw std::runtime_error("calibration '" + path + "': key '" + key + "' is " + shape(m) +
                             ", expected " + want);
  if (!cv::checkRange(m))
    throw std::runtime_error("calibration '" + path + "': key '" + key +
                             "' has a value that is not finite");
  return m;
}

bool is3x3(const cv::Mat& m) { return m.rows == 3 && m.cols == 3; }
bool is_vec3(const cv::Mat& m) { return m.total() == 3 && (m.rows == 1 || m.cols == 1); }
bool is_distortion(const cv::Mat& m) {
  const size_t n = m.total();
  return (m.rows == 1 || m.cols == 1) && (n == 4 || n == 5 || n == 8 || n == 12 || n == 14);
}

}  // namespace

StereoCalibration StereoCalibration::load(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("calibration '" + path + "' does not exist or is not a file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("calibration '" + path + "' is not a readable YAML/XML file (" +
                             e.err + ")");
  }
  if (!fs.isOpened())
    throw std::runtime_error("calibration '" + path + "' is not a readable YAML/XML file");
  StereoCalibration c;
  c.path = path;
  c.M1 = read_matrix(fs, path, "M1", "3x3 left camera matrix", is3x3);
  c.D1 = read_matrix(fs, path, "D1", "1x4, 1x5, 1x8, 1x12 or 1x14 left distortion", is_distortion);
  c.M2 = read_matrix(fs, path, "M2", "3x3 right camera matrix", is3x3);
  c.D2 = read_matrix(fs, path, "D2", "1x4, 1x5, 1x8, 1x12 or 1x14 right distortion", is_distortion);
  c.R = read_matrix(fs, path, "R", "3x3 rotation", is3x3);
  c.T = read_matrix(fs, path, "T", "3x1 translation in metres", is_vec3).reshape(1, 3);
  for (const auto* key : {"M1", "M2"}) {
    const cv::Mat& M = std::string(key) == "M1" ? c.M1 : c.M2;
    if (!(M.at<double>(0, 0) > 0 && M.at<double>(1, 1) > 0))
      throw std::runtime_error("calibration '" + path + "': key '" + key +
                               "' has a focal length that is not positive");
  }
  if (std::abs(cv::determinant(c.R) - 1.0) > 1e-3)
    throw std::runtime_error("calibration '" + path + "': key 'R' is not a rotation (det " +
                             std::to_string(cv::determinant(c.R)) + ")");
  if (cv::norm(c.T) <= 0)
    throw std::runtime_error("calibration '" + path + "': key 'T' is zero (no baseline)");
  const cv::FileNode size = fs["image_size"];
  if (!size.empty() && !size.isNone()) {
    std::vector<int> wh;
    try {
      size >> wh;
    } catch (const cv::Exception&) {
      wh.clear();
    }
    if (wh.size() != 2 || wh[0] <= 0 || wh[1] <= 0)
      throw std::runtime_error("calibration '" + path +
                               "': key 'image_size' must be [width, height], both positive");
    c.image_size = {wh[0], wh[1]};
  } else if (!fs["image_width"].empty() || !fs["image_height"].empty()) {
    const int w = static_cast<int>(fs["image_width"]), h = static_cast<int>(fs["image_height"]);
    if (w <= 0 || h <= 0)
      throw std::runtime_error("calibration '" + path +
                               "': keys 'image_width' and 'image_height' must both be positive");
    c.image_size = {w, h};
  }
  return c;
}

}  // namespace tether::stereo
