#include "disparity_truth.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <stdexcept>

namespace tether::stereo {
namespace {

bool host_little_endian() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

std::runtime_error pfm_error(const std::string& path, const std::string& what) {
  return std::runtime_error("PFM '" + path + "': " + what);
}

}  // namespace

cv::Mat read_pfm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw pfm_error(path, "cannot be opened");
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  // Header: "Pf"/"PF", width height, scale, each separated by white space; then one byte of
  // white space before the raster.
  if (!(in >> magic)) throw pfm_error(path, "is empty");
  if (magic != "Pf" && magic != "PF")
    throw pfm_error(path, "does not start with Pf or PF (got '" + magic.substr(0, 8) + "')");
  if (!(in >> w >> h) || w <= 0 || h <= 0 || w > 100000 || h > 100000)
    throw pfm_error(path, "has no valid width and height in its header");
  if (!(in >> scale) || scale == 0 || !std::isfinite(scale))
    throw pfm_error(path, "has no valid scale (its sign gives the byte order; 0 is not one)");
  in.get();
  const int channels = magic == "PF" ? 3 : 1;
  const size_t row_bytes = static_cast<size_t>(w) * channels * sizeof(float);
  // Checked before allocating: a damaged header must not ask for gigabytes.
  const auto data_bytes = static_cast<std::uintmax_t>(row_bytes) * h;
  const auto here = static_cast<std::uintmax_t>(in.tellg());
  if (std::filesystem::file_size(path) < here + data_bytes)
    throw pfm_error(path, "is truncated: " + std::to_string(w) + "x" + std::to_string(h) +
                              " needs " + std::to_string(data_bytes) + " bytes of data");
  cv::Mat out(h, w, CV_32FC(channels));
  const bool swap = (scale < 0) != host_little_endian();
  std::vector<char> row(row_bytes);
  for (int y = h - 1; y >= 0; --y) {  // stored bottom row first
    if (!in.read(row.data(), static_cast<std::streamsize>(row_bytes)))
      throw pfm_error(path, "is truncated: " + std::to_string(w) + "x" + std::to_string(h) +
                                " needs " + std::to_string(row_bytes * h) + " bytes of data");
    if (swap)
      for (size_t i = 0; i < row_bytes; i += 4) {
        std::swap(row[i], row[i + 3]);
        std::swap(row[i + 1], row[i + 2]);
      }
    std::memcpy(out.ptr(y), row.data(), row_bytes);
  }
  return out;
}

void write_pfm(const std::string& path, const cv::Mat& image, bool little_endian) {
  CV_Assert(image.type() == CV_32FC1);
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write PFM '" + path + "'");
  out << "Pf\n"
      << image.cols << " " << image.rows << "\n"
      << (little_endian ? "-1.0" : "1.0") << "\n";
  const bool swap = little_endian != host_little_endian();
  std::vector<char> row(image.cols * sizeof(float));
  for (int y = image.rows - 1; y >= 0; --y) {
    std::memcpy(row.data(), image.ptr(y), row.size());
    if (swap)
      for (size_t i = 0; i < row.size(); i += 4) {
        std::swap(row[i], row[i + 3]);
        std::swap(row[i + 1], row[i + 2]);
      }
    out.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
}

cv::Mat load_disparity_truth(const std::string& path, double scale) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error("truth '" + path + "' does not exist or is not a file");
  const std::string ext = std::filesystem::path(path).extension().string();
  cv::Mat truth;
  if (ext == ".pfm" || ext == ".PFM") {
    cv::Mat raw = read_pfm(path);
    if (raw.channels() != 1)
      throw std::runtime_error("truth '" + path + "' is a colour PFM (PF); a disparity map is Pf");
    truth = raw;
    truth.setTo(std::numeric_limits<float>::quiet_NaN(),
                ~(raw < std::numeric_limits<float>::infinity()));
  } else {
    const cv::Mat raw = cv::imread(path, cv::IMREAD_UNCHANGED);
    if (raw.empty())
      throw std::runtime_error("truth '" + path + "' is not a readable image (PNG or PFM)");
    if (raw.channels() != 1 || (raw.depth() != CV_8U && raw.depth() != CV_16U))
      throw std::runtime_error("truth '" + path +
                               "' must be an 8- or 16-bit single-channel PNG "
                               "(got " +
                               std::to_string(raw.channels()) + " channels, depth " +
                               std::to_string(raw.depth()) + ")");
    const double s = scale > 0 ? scale : (raw.depth() == CV_16U ? 256.0 : 1.0);
    raw.convertTo(truth, CV_32F, 1.0 / s);
    truth.setTo(std::numeric_limits<float>::quiet_NaN(), raw == 0);
  }
  if (cv::countNonZero(truth == truth) == 0)  // NaN != NaN
    throw std::runtime_error("truth '" + path + "' has no pixel with a known disparity");
  return truth;
}

BadPixels bad_pixels(const cv::Mat& disparity, const cv::Mat& truth, double threshold) {
  CV_Assert(disparity.type() == CV_32F && truth.type() == CV_32F);
  if (disparity.size() != truth.size())
    throw std::runtime_error("disparity is " + std::to_string(disparity.cols) + "x" +
                             std::to_string(disparity.rows) + " but truth is " +
                             std::to_string(truth.cols) + "x" + std::to_string(truth.rows));
  BadPixels b;
  for (int y = 0; y < truth.rows; ++y) {
    const float* t = truth.ptr<float>(y);
    const float* d = disparity.ptr<float>(y);
    for (int x = 0; x < truth.cols; ++x) {
      if (!std::isfinite(t[x])) continue;
      ++b.known;
      if (!(d[x] > 0) || !std::isfinite(d[x])) {
        ++b.bad;
        ++b.missing;
      } else if (std::abs(d[x] - t[x]) > threshold) {
        ++b.bad;
      }
    }
  }
  return b;
}

}  // namespace tether::stereo
