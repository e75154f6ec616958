#include "tether/json_messages.hpp"

#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <vector>

#include "tether/base64.hpp"

namespace tether::msgs {

using nlohmann::json;

ImageFormat parse_image_format(const std::string& name) {
  if (name == "jpeg" || name == "jpg") return ImageFormat::Jpeg;
  if (name == "png") return ImageFormat::Png;
  if (name == "raw") return ImageFormat::Raw;
  throw std::invalid_argument("unknown image format '" + name + "' (use jpeg, png or raw)");
}

const char* to_string(ImageFormat f) {
  switch (f) {
    case ImageFormat::Jpeg: return "jpeg";
    case ImageFormat::Png: return "png";
    case ImageFormat::Raw: return "raw";
  }
  return "?";
}

namespace {
int int_option(const CodecOptions& options, const char* key, int fallback, int lo, int hi) {
  auto it = options.find(key);
  if (it == options.end()) return fallback;
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size() || v < lo || v > hi)
    throw CodecError(std::string("codec option '") + key + "' is '" + it->second +
                     "', not an integer from " + std::to_string(lo) + " to " + std::to_string(hi));
  return v;
}
}  // namespace

ImageEncodeOptions image_options(const CodecOptions& options) {
  ImageEncodeOptions o;
  auto it = options.find("image_format");
  if (it != options.end()) {
    try {
      o.format = parse_image_format(it->second);
    } catch (const std::invalid_argument& e) {
      throw CodecError(std::string("codec option 'image_format': ") + e.what());
    }
  }
  o.jpeg_quality = int_option(options, "jpeg_quality", o.jpeg_quality, 1, 100);
  o.png_level = int_option(options, "png_level", o.png_level, 0, 9);
  return o;
}

CodecOptions codec_options(const ImageEncodeOptions& o) {
  return {{"image_format", to_string(o.format)},
          {"jpeg_quality", std::to_string(o.jpeg_quality)},
          {"png_level", std::to_string(o.png_level)}};
}

const char* image_schema_name(ImageFormat f) {
  return f == ImageFormat::Raw ? "foxglove.RawImage" : "foxglove.CompressedImage";
}

namespace {

json camera_json(const CameraInfo& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx},
          {"fy", c.fy},       {"cx", c.cx},         {"cy", c.cy},
          {"distortion", c.distortion}, {"frame_id", c.frame_id}};
}

CameraInfo camera_from(const json& j) {
  CameraInfo c;
  auto it = j.find("tether_camera");
  if (it == j.end() || !it->is_object()) {
    if (j.contains("frame_id") && j["frame_id"].is_string()) c.frame_id = j["frame_id"];
    return c;
  }
  try {
    c.width = it->at("width").get<int>();
    c.height = it->at("height").get<int>();
    c.fx = it->at("fx").get<double>();
    c.fy = it->at("fy").get<double>();
    c.cx = it->at("cx").get<double>();
    c.cy = it->at("cy").get<double>();
    c.distortion = it->at("distortion").get<std::vector<double>>();
    c.frame_id = it->at("frame_id").get<std::string>();
  } catch (const json::exception& e) {
    throw CodecError(std::string("bad 'tether_camera' field: ") + e.what());
  }
  return c;
}

// The foxglove.RawImage encoding of a matrix, given the tether encoding it claims.
std::string raw_encoding(const cv::Mat& m, const std::string& tether_encoding) {
  switch (m.type()) {
    case CV_8UC1: return "mono8";
    case CV_8UC3: return tether_encoding == "rgb8" ? "rgb8" : "bgr8";
    case CV_8UC4: return tether_encoding == "rgba8" ? "rgba8" : "bgra8";
    case CV_16UC1: return "16UC1";
    case CV_32FC1: return "32FC1";
    default:
      throw CodecError("image of OpenCV type " + std::to_string(m.type()) +
                       " has no foxglove.RawImage encoding (use 8UC1/3/4, 16UC1 or 32FC1)");
  }
}

int cv_type_of(const std::string& encoding) {
  if (encoding == "mono8" || encoding == "8UC1") return CV_8UC1;
  if (encoding == "bgr8" || encoding == "rgb8" || encoding == "8UC3") return CV_8UC3;
  if (encoding == "bgra8" || encoding == "rgba8" || encoding == "8UC4") return CV_8UC4;
  if (encoding == "mono16" || encoding == "16UC1") return CV_16UC1;
  if (encoding == "32FC1") return CV_32FC1;
  throw CodecError("foxglove.RawImage encoding '" + encoding +
                   "' is not supported (mono8, bgr8, rgb8, bgra8, rgba8, 16UC1, 32FC1)");
}

json raw_json(const cv::Mat& pixels, const std::string& encoding, int64_t stamp_ns,
              const std::string& frame_id) {
  const cv::Mat m = pixels.isContinuous() ? pixels : pixels.clone();
  const size_t step = static_cast<size_t>(m.cols) * m.elemSize();
  return {{"timestamp", time_to_json(stamp_ns)},
          {"frame_id", frame_id},
          {"width", m.cols},
          {"height", m.rows},
          {"encoding", encoding},
          {"step", step},
          {"data", base64_encode(m.data, step * static_cast<size_t>(m.rows))}};
}

cv::Mat raw_pixels(const json& j) {
  int width = 0, height = 0;
  size_t step = 0;
  std::string encoding, data;
  try {
    width = j.at("width").get<int>();
    height = j.at("height").get<int>();
    step = j.at("step").get<size_t>();
    encoding = j.at("encoding").get<std::string>();
    data = base64_decode(j.at("data").get<std::string>());
  } catch (const std::exception& e) {
    throw CodecError(std::string("bad foxglove.RawImage: ") + e.what());
  }
  const int type = cv_type_of(encoding);
  const size_t row = static_cast<size_t>(width) * CV_ELEM_SIZE(type);
  const size_t rows = static_cast<size_t>(height);
  // Compared by division: a step near 2^64 times the height wraps round to a small size.
  if (width < 0 || height < 0 || step < row || (rows > 0 && step > data.size() / rows))
    throw CodecError("foxglove.RawImage " + std::to_string(width) + "x" + std::to_string(height) +
                     " " + encoding + " with step " + std::to_string(step) + " needs " +
                     std::to_string(height) + " rows of " + std::to_string(step) +
                     " bytes, has " + std::to_string(data.size()) + " bytes");
  cv::Mat m(height, width, type);
  for (int r = 0; r < height; ++r)
    std::memcpy(m.ptr(r), data.data() + static_cast<size_t>(r) * step, row);
  return m;
}

}  // namespace

json image_to_json(const Image& img, int64_t stamp_ns, const ImageEncodeOptions& o) {
  if (img.pixels.empty()) throw CodecError("cannot record an empty image");
  json j;
  if (o.format == ImageFormat::Raw) {
    j = raw_json(img.pixels, raw_encoding(img.pixels, img.encoding), stamp_ns,
                 img.camera.frame_id);
  } else {
    const int depth = img.pixels.depth();
    const int ch = img.pixels.channels();
    const bool jpeg = o.format == ImageFormat::Jpeg;
    if (jpeg ? !(depth == CV_8U && (ch == 1 || ch == 3))
             : !((depth == CV_8U || depth == CV_16U) && (ch == 1 || ch == 3 || ch == 4)))
      throw CodecError(std::string("a ") + img.encoding + " image (OpenCV type " +
                       std::to_string(img.pixels.type()) + ") cannot be stored as " +
                       to_string(o.format) + "; set the recorder's image_format to " +
                       (jpeg ? "png or raw" : "raw"));
    // imencode takes BGR order; RGB sources are swapped (exactly) and swapped back on decode.
    // The swap goes to a new matrix: the message's pixels are shared and must not change.
    cv::Mat bgr;
    if (img.encoding == "rgb8" && ch == 3)
      cv::cvtColor(img.pixels, bgr, cv::COLOR_RGB2BGR);
    else if (img.encoding == "rgba8" && ch == 4)
      cv::cvtColor(img.pixels, bgr, cv::COLOR_RGBA2BGRA);
    else
      bgr = img.pixels;
    std::vector<uchar> buf;
    const std::vector<int> params =
        jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, o.jpeg_quality}
             : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, o.png_level};
    if (!cv::imencode(jpeg ? ".jpg" : ".png", bgr, buf, params))
      throw CodecError(std::string("OpenCV could not encode a ") + img.encoding + " image as " +
                       to_string(o.format));
    j = {{"timestamp", time_to_json(stamp_ns)},
         {"frame_id", img.camera.frame_id},
         {"data", base64_encode(buf.data(), buf.size())},
         {"format", jpeg ? "jpeg" : "png"}};
  }
  j["tether_encoding"] = img.encoding;
  j["tether_camera"] = camera_json(img.camera);
  return j;
}

Image image_from_json(const json& j) {
  if (!j.is_object()) throw CodecError("an image message must be a JSON object");
  Image img;
  img.camera = camera_from(j);
  const std::string tether_encoding = j.value("tether_encoding", "");
  if (j.contains("format")) {
    std::string data;
    try {
      data = base64_decode(j.at("data").get<std::string>());
    } catch (const std::exception& e) {
      throw CodecError(std::string("bad foxglove.CompressedImage data: ") + e.what());
    }
    const cv::Mat buf(1, static_cast<int>(data.size()), CV_8UC1, data.data());
    cv::Mat m = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
    if (m.empty())
      throw CodecError("foxglove.CompressedImage '" + j.value("format", "") +
                       "' data does not decode (" + std::to_string(data.size()) + " bytes)");
    if (tether_encoding == "rgb8" && m.channels() == 3) cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
    if (tether_encoding == "rgba8" && m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2RGBA);
    img.pixels = m;
    img.encoding = !tether_encoding.empty() ? tether_encoding
                   : m.channels() == 1      ? (m.depth() == CV_16U ? "16UC1" : "mono8")
                                            : "bgr8";
  } else if (j.contains("encoding")) {
    img.pixels = raw_pixels(j);
    img.encoding = !tether_encoding.empty() ? tether_encoding : j["encoding"].get<std::string>();
  } else {
    throw CodecError("image message has neither 'format' (CompressedImage) nor 'encoding' "
                     "(RawImage)");
  }
  return img;
}

json depth_to_json(const DepthImage& depth, int64_t stamp_ns) {
  if (depth.depth.empty()) throw CodecError("cannot record an empty depth image");
  if (depth.depth.type() != CV_32FC1)
    throw CodecError("depth image must be 32FC1 metres, got OpenCV type " +
                     std::to_string(depth.depth.type()));
  json j = raw_json(depth.depth, "32FC1", stamp_ns, depth.camera.frame_id);
  j["tether_camera"] = camera_json(depth.camera);
  return j;
}

DepthImage depth_from_json(const json& j) {
  DepthImage d;
  d.camera = camera_from(j);
  d.depth = raw_pixels(j);
  if (d.depth.type() != CV_32FC1)
    throw CodecError("depth image must be a 32FC1 foxglove.RawImage, got '" +
                     j.value("encoding", "") + "'");
  return d;
}

}  // namespace tether::msgs
