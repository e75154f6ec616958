// Images: Image as sensor_msgs/msg/Image and sensor_msgs/msg/CompressedImage, DepthImage as
// sensor_msgs/msg/Image (32FC1 in m; 16UC1 in mm read), and the camera's intrinsics as
// sensor_msgs/msg/CameraInfo (a CameraInfo message both ways; an Image's or DepthImage's own
// camera written). tether pipelines take bgr8 and mono8, so what ROS cameras send in other
// encodings is converted on read the way cv_bridge does it (docs/ros2.md).
#include <climits>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tether/json_messages.hpp>
#include <tether/types.hpp>

#include "ros2_common.hpp"

namespace tether::ros2 {

namespace {

// Above this a sample is refused before any pixel is touched (8192 x 8192, 64 Mpx; the
// bytes of a raw image are in the sample anyway, so this only bounds compressed ones).
constexpr uint64_t kMaxPixels = uint64_t{1} << 26;

// ---- sensor_msgs/msg/Image ----------------------------------------------------------------

struct RawImage {
  uint32_t height = 0, width = 0;
  std::string encoding;
  bool big_endian = false;
  uint32_t step = 0;
  std::string_view data;
};

void write_raw(cdr::Writer& w, const Ros2Header& h, const cv::Mat& pixels,
               const std::string& encoding) {
  write_header(w, h.stamp_ns, h.frame_id);
  w.u32(static_cast<uint32_t>(pixels.rows));
  w.u32(static_cast<uint32_t>(pixels.cols));
  w.string(encoding);
  w.u8(0);  // is_bigendian
  const size_t row = static_cast<size_t>(pixels.cols) * pixels.elemSize();
  w.reserve(row * static_cast<size_t>(pixels.rows));
  w.u32(static_cast<uint32_t>(row));
  w.sequence_length(row * static_cast<size_t>(pixels.rows));
  for (int r = 0; r < pixels.rows; ++r) w.raw(pixels.ptr(r), row);
}

RawImage read_raw(cdr::Reader& r, Ros2Header& h) {
  read_header(r, h);
  RawImage m;
  m.height = r.u32("height");
  m.width = r.u32("width");
  m.encoding = r.string("encoding");
  m.big_endian = r.u8("is_bigendian") != 0;
  m.step = r.u32("step");
  m.data = r.bytes("data");
  return m;
}

// Bytes per pixel of the encodings read; 0: not one of them.
int bytes_per_pixel(const std::string& e) {
  if (e == "mono8" || e == "8UC1") return 1;
  if (e == "bgr8" || e == "rgb8" || e == "8UC3") return 3;
  if (e == "bgra8" || e == "rgba8" || e == "8UC4") return 4;
  if (e == "mono16" || e == "16UC1") return 2;
  if (e == "32FC1") return 4;
  return 0;
}

// The pixels of a raw image whose encoding has `cv_type`, checked against the data's size;
// 16- and 32-bit values are byte-swapped when the image is big-endian.
cv::Mat raw_pixels(const cdr::Reader& r, const RawImage& m, int cv_type) {
  if (m.width == 0 || m.height == 0)
    r.fail(fmt::format("image of {}x{} pixels has no pixels", m.width, m.height));
  if (m.width > INT_MAX / 8 || m.height > INT_MAX / 8 ||
      uint64_t{m.width} * m.height > kMaxPixels)
    r.fail(fmt::format("image of {}x{} pixels is larger than tether takes ({} pixels)", m.width,
                       m.height, kMaxPixels));
  const uint64_t row = uint64_t{m.width} * CV_ELEM_SIZE(cv_type);
  if (m.step < row)
    r.fail(fmt::format("step {} is shorter than a row of {} {} pixels ({} bytes)", m.step,
                       m.width, m.encoding, row));
  const uint64_t need = uint64_t{m.step} * (m.height - 1) + row;
  if (m.data.size() < need)
    r.fail(fmt::format("data of {} bytes is shorter than {} rows of step {} ({} bytes needed)",
                       m.data.size(), m.height, m.step, need));
  cv::Mat px(static_cast<int>(m.height), static_cast<int>(m.width), cv_type);
  for (uint32_t y = 0; y < m.height; ++y)
    std::memcpy(px.ptr(static_cast<int>(y)), m.data.data() + uint64_t{m.step} * y, row);
  const size_t depth_size = CV_ELEM_SIZE1(cv_type);
  if (m.big_endian && depth_size > 1) {
    uint8_t* p = px.data;
    const size_t n = px.total() * px.channels();
    for (size_t i = 0; i < n; ++i, p += depth_size)
      for (size_t b = 0; b < depth_size / 2; ++b) std::swap(p[b], p[depth_size - 1 - b]);
  }
  return px;
}

// The encoding an image's pixels are written with.
std::string encoding_out(const cv::Mat& px, const std::string& tether_encoding) {
  switch (px.type()) {
    case CV_8UC1: return "mono8";
    case CV_8UC3: return tether_encoding == "rgb8" ? "rgb8" : "bgr8";
    case CV_8UC4: return tether_encoding == "rgba8" ? "rgba8" : "bgra8";
    case CV_16UC1: return tether_encoding == "16UC1" ? "16UC1" : "mono16";
    case CV_32FC1: return "32FC1";
    default:
      throw CodecError(fmt::format(
          "sensor_msgs/msg/Image: a {} image of OpenCV type {} has no ROS encoding (8UC1, "
          "8UC3, 8UC4, 16UC1 or 32FC1 pixels)",
          tether_encoding, px.type()));
  }
}

// A sensor_msgs/msg/Image as a tether Image: bgr8 or mono8, the way cv_bridge converts.
Image image_from_raw(const cdr::Reader& r, const RawImage& m) {
  Image img;
  const std::string& e = m.encoding;
  if (e == "bgr8" || e == "8UC3") {
    img.pixels = raw_pixels(r, m, CV_8UC3);
  } else if (e == "rgb8") {
    cv::cvtColor(raw_pixels(r, m, CV_8UC3), img.pixels, cv::COLOR_RGB2BGR);
  } else if (e == "bgra8" || e == "8UC4") {
    cv::cvtColor(raw_pixels(r, m, CV_8UC4), img.pixels, cv::COLOR_BGRA2BGR);
  } else if (e == "rgba8") {
    cv::cvtColor(raw_pixels(r, m, CV_8UC4), img.pixels, cv::COLOR_RGBA2BGR);
  } else if (e == "mono8" || e == "8UC1") {
    img.pixels = raw_pixels(r, m, CV_8UC1);
    img.encoding = "mono8";
  } else if (e == "mono16") {
    // cv_bridge's mono16 -> mono8: the high byte (value / 256).
    raw_pixels(r, m, CV_16UC1).convertTo(img.pixels, CV_8U, 1.0 / 256);
    img.encoding = "mono8";
  } else if (e == "32FC1" || e == "16UC1") {
    // 16UC1 is REP 118's depth in mm: as grey levels it would be silently wrong.
    r.fail("encoding '" + e + "' is a depth image: read it as a DepthImage (a ros2_subscriber "
           "of sensor_msgs/msg/Image whose output is DepthImage)");
  } else {
    r.fail(fmt::format("unknown image encoding '{}': a tether Image is read from bgr8, rgb8, "
                       "bgra8, rgba8, mono8 or mono16 (depth: 32FC1 or 16UC1 as DepthImage)",
                       e));
  }
  if (img.pixels.channels() == 3) img.encoding = "bgr8";
  return img;
}

DepthImage depth_from_raw(const cdr::Reader& r, const RawImage& m) {
  DepthImage d;
  if (m.encoding == "32FC1") {
    d.depth = raw_pixels(r, m, CV_32FC1);
  } else if (m.encoding == "16UC1") {
    // REP 118: millimetres, 0 = no reading; tether's 0 also means unknown.
    raw_pixels(r, m, CV_16UC1).convertTo(d.depth, CV_32F, 0.001);
  } else {
    r.fail(fmt::format("encoding '{}' is not a depth image: a DepthImage is read from 32FC1 "
                       "(m) or 16UC1 (mm)",
                       m.encoding));
  }
  return d;
}

// ---- sensor_msgs/msg/CompressedImage ------------------------------------------------------

// Width and height from a PNG's IHDR or a JPEG's SOF marker, to refuse a huge image before it
// is decoded; false when the data is neither.
bool compressed_size(std::string_view d, uint64_t* w, uint64_t* h, const char** kind) {
  auto u8 = [&](size_t i) { return static_cast<uint64_t>(static_cast<uint8_t>(d[i])); };
  if (d.size() >= 24 && d.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) {
    *kind = "png";
    *w = u8(16) << 24 | u8(17) << 16 | u8(18) << 8 | u8(19);
    *h = u8(20) << 24 | u8(21) << 16 | u8(22) << 8 | u8(23);
    return true;
  }
  if (d.size() >= 4 && u8(0) == 0xff && u8(1) == 0xd8) {
    *kind = "jpeg";
    size_t i = 2;
    while (i + 4 <= d.size()) {
      if (u8(i) != 0xff) return false;
      const uint64_t marker = u8(i + 1);
      if (marker == 0xff) {  // fill byte
        ++i;
        continue;
      }
      const uint64_t len = u8(i + 2) << 8 | u8(i + 3);
      const bool sof = marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 &&
                       marker != 0xcc;
      if (sof) {
        if (i + 9 > d.size()) return false;
        *h = u8(i + 5) << 8 | u8(i + 6);
        *w = u8(i + 7) << 8 | u8(i + 8);
        return true;
      }
      if (len < 2) return false;
      i += 2 + len;
    }
    return false;
  }
  return false;
}

Image image_from_compressed(const cdr::Reader& r, const std::string& format,
                            std::string_view data) {
  if (format.find("compressedDepth") != std::string::npos)
    r.fail(fmt::format("format '{}' is compressed_depth_image_transport's depth image, which "
                       "tether does not read: subscribe to the raw depth topic",
                       format));
  uint64_t w = 0, h = 0;
  const char* kind = "";
  if (!compressed_size(data, &w, &h, &kind))
    r.fail(fmt::format("data of {} bytes (format '{}') is neither a JPEG nor a PNG image",
                       data.size(), format));
  if (w == 0 || h == 0 || w * h > kMaxPixels)
    r.fail(fmt::format("{} image of {}x{} pixels: tether takes 1 to {} pixels", kind, w, h,
                       kMaxPixels));
  const cv::Mat buf(1, static_cast<int>(data.size()), CV_8UC1,
                    const_cast<char*>(data.data()));
  cv::Mat m;
  try {
    m = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    r.fail(fmt::format("{} data of {} bytes does not decode: {}", kind, data.size(), e.what()));
  }
  if (m.empty())
    r.fail(fmt::format("{} data of {} bytes (format '{}') does not decode", kind, data.size(),
                       format));
  // The pixel format the codec was given: after "compressed" in image_transport's format
  // ("bgr8; jpeg compressed bgr8"); OpenCV decodes into BGR order, so RGB data is swapped.
  const auto c = format.find("compressed ");
  const std::string coded = c == std::string::npos ? "" : format.substr(c + 11);
  const bool rgb = coded.rfind("rgb", 0) == 0;
  if (m.depth() == CV_16U) m.convertTo(m, CV_8U, 1.0 / 256);
  Image img;
  if (m.channels() == 1) {
    img.pixels = m;
    img.encoding = "mono8";
  } else if (m.channels() == 3) {
    if (rgb) cv::cvtColor(m, m, cv::COLOR_RGB2BGR);
    img.pixels = m;
  } else if (m.channels() == 4) {
    cv::cvtColor(m, img.pixels, rgb ? cv::COLOR_RGBA2BGR : cv::COLOR_BGRA2BGR);
  } else {
    r.fail(fmt::format("{} image with {} channels", kind, m.channels()));
  }
  if (img.pixels.channels() == 3) img.encoding = "bgr8";
  return img;
}

// ---- sensor_msgs/msg/CameraInfo -----------------------------------------------------------

void write_camera_info(cdr::Writer& w, const Ros2Header& h, const CameraInfo& c, int width,
                       int height) {
  if (width < 0 || height < 0)
    throw CodecError(fmt::format("sensor_msgs/msg/CameraInfo: camera of {}x{} pixels", width,
                                 height));
  write_header(w, h.stamp_ns, h.frame_id);
  w.u32(static_cast<uint32_t>(height));
  w.u32(static_cast<uint32_t>(width));
  // tether's distortion is OpenCV's plumb bob (k1 k2 p1 p2 k3), 8 values the rational model.
  w.string(c.distortion.size() > 5 ? "rational_polynomial" : "plumb_bob");
  w.sequence(c.distortion);
  const double k[9] = {c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  const double rot[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[12] = {c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  w.array(k, 9);
  w.array(rot, 9);
  w.array(p, 12);
  w.u32(0);  // binning_x
  w.u32(0);  // binning_y
  w.u32(0);  // roi.x_offset
  w.u32(0);  // roi.y_offset
  w.u32(0);  // roi.height
  w.u32(0);  // roi.width
  w.boolean(false);  // roi.do_rectify
}

CameraInfo read_camera_info(cdr::Reader& r, Ros2Header& h) {
  read_header(r, h);
  CameraInfo c;
  const uint32_t height = r.u32("height"), width = r.u32("width");
  if (width > INT_MAX || height > INT_MAX)
    r.fail(fmt::format("camera of {}x{} pixels", width, height));
  c.width = static_cast<int>(width);
  c.height = static_cast<int>(height);
  const std::string model = r.string("distortion_model");
  c.distortion = r.sequence<double>("d");
  double k[9], rot[9], p[12];
  r.array("k", k, 9);
  r.array("r", rot, 9);
  r.array("p", p, 12);
  r.u32("binning_x");
  r.u32("binning_y");
  r.u32("roi.x_offset");
  r.u32("roi.y_offset");
  r.u32("roi.height");
  r.u32("roi.width");
  r.boolean("roi.do_rectify");
  bool no_distortion = true;
  for (double v : c.distortion) no_distortion = no_distortion && v == 0;
  if (model != "plumb_bob" && model != "rational_polynomial" && !no_distortion)
    r.fail(fmt::format("distortion_model '{}' is not one tether's camera model holds "
                       "(plumb_bob, rational_polynomial)",
                       model));
  if (no_distortion) c.distortion.clear();  // rectified: tether's empty distortion
  c.fx = k[0];
  c.cx = k[2];
  c.fy = k[4];
  c.cy = k[5];
  c.frame_id = h.frame_id;
  return c;
}

}  // namespace

void register_images(MessageRegistry& registry) {
  registry.add_ros2<Image>(make_codec<Image>(
      "sensor_msgs/msg/Image",
      [](cdr::Writer& w, const Image& m, const Ros2Header& h, const CodecOptions&) {
        if (m.pixels.empty()) throw CodecError("sensor_msgs/msg/Image: the image is empty");
        write_raw(w, h, m.pixels, encoding_out(m.pixels, m.encoding));
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        const RawImage raw = read_raw(r, h);
        Image img = image_from_raw(r, raw);
        img.camera.frame_id = h.frame_id;
        return img;
      }));

  registry.add_ros2<Image>(make_codec<Image>(
      "sensor_msgs/msg/CompressedImage",
      [](cdr::Writer& w, const Image& m, const Ros2Header& h, const CodecOptions& o) {
        msgs::ImageEncodeOptions opt = msgs::image_options(o);
        if (opt.format == msgs::ImageFormat::Raw)
          throw CodecError("sensor_msgs/msg/CompressedImage: image_format 'raw' is not "
                           "compressed (use jpeg or png, or send sensor_msgs/msg/Image)");
        const bool jpeg = opt.format == msgs::ImageFormat::Jpeg;
        const cv::Mat& px = m.pixels;
        if (px.empty()) throw CodecError("sensor_msgs/msg/CompressedImage: the image is empty");
        const int ch = px.channels(), depth = px.depth();
        if (jpeg ? !(depth == CV_8U && (ch == 1 || ch == 3))
                 : !((depth == CV_8U || depth == CV_16U) && (ch == 1 || ch == 3)))
          throw CodecError(fmt::format(
              "sensor_msgs/msg/CompressedImage: a {} image (OpenCV type {}) cannot be sent as "
              "{}; send it as sensor_msgs/msg/Image",
              m.encoding, px.type(), jpeg ? "jpeg" : "png"));
        const std::string original = encoding_out(px, m.encoding);
        cv::Mat bgr = px;
        if (ch == 3 && original == "rgb8") cv::cvtColor(px, bgr, cv::COLOR_RGB2BGR);
        std::vector<uchar> buf;
        const std::vector<int> params =
            jpeg ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, opt.jpeg_quality}
                 : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, opt.png_level};
        if (!cv::imencode(jpeg ? ".jpg" : ".png", bgr, buf, params))
          throw CodecError("sensor_msgs/msg/CompressedImage: OpenCV could not encode the image");
        // compressed_image_transport's format: "<encoding>; <codec> compressed <pixfmt>", the
        // coded pixel format only for colour images.
        w.reserve(buf.size());
        write_header(w, h.stamp_ns, h.frame_id);
        w.string(fmt::format("{}; {} compressed {}", original, jpeg ? "jpeg" : "png",
                             ch == 3 ? "bgr8" : ""));
        w.bytes(buf.data(), buf.size());
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        read_header(r, h);
        const std::string format = r.string("format");
        const std::string_view data = r.bytes("data");
        Image img = image_from_compressed(r, format, data);
        img.camera.frame_id = h.frame_id;
        return img;
      }));

  registry.add_ros2<Image>(make_codec<Image>(
      "sensor_msgs/msg/CameraInfo",
      [](cdr::Writer& w, const Image& m, const Ros2Header& h, const CodecOptions&) {
        write_camera_info(w, h, m.camera, m.camera.width ? m.camera.width : m.pixels.cols,
                          m.camera.height ? m.camera.height : m.pixels.rows);
        return true;
      },
      nullptr));

  registry.add_ros2<DepthImage>(make_codec<DepthImage>(
      "sensor_msgs/msg/Image",
      [](cdr::Writer& w, const DepthImage& m, const Ros2Header& h, const CodecOptions&) {
        if (m.depth.empty()) throw CodecError("sensor_msgs/msg/Image: the depth image is empty");
        if (m.depth.type() != CV_32FC1 && m.depth.type() != CV_16UC1)
          throw CodecError(fmt::format("sensor_msgs/msg/Image: a depth image of OpenCV type {} "
                                       "(32FC1 in m expected)",
                                       m.depth.type()));
        write_raw(w, h, m.depth, m.depth.type() == CV_32FC1 ? "32FC1" : "16UC1");
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) {
        const RawImage raw = read_raw(r, h);
        DepthImage d = depth_from_raw(r, raw);
        d.camera.frame_id = h.frame_id;
        return d;
      }));

  registry.add_ros2<DepthImage>(make_codec<DepthImage>(
      "sensor_msgs/msg/CameraInfo",
      [](cdr::Writer& w, const DepthImage& m, const Ros2Header& h, const CodecOptions&) {
        write_camera_info(w, h, m.camera, m.camera.width ? m.camera.width : m.depth.cols,
                          m.camera.height ? m.camera.height : m.depth.rows);
        return true;
      },
      nullptr));

  registry.add_ros2<CameraInfo>(make_codec<CameraInfo>(
      "sensor_msgs/msg/CameraInfo",
      [](cdr::Writer& w, const CameraInfo& c, const Ros2Header& h, const CodecOptions&) {
        write_camera_info(w, h, c, c.width, c.height);
        return true;
      },
      [](cdr::Reader& r, Ros2Header& h) { return read_camera_info(r, h); }));
}

}  // namespace tether::ros2
