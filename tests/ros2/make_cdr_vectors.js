// CDR test vectors for tether's ROS 2 codecs, made by implementations no one here wrote:
// @foxglove/rosmsg2-serialization's MessageWriter/MessageReader with the official definitions
// of @foxglove/rosmsg-msgs-common (ROS 2 Jazzy), and @foxglove/rosmsg's parser for the texts
// it has not (vision_msgs, tether_msgs), versions pinned in package.json / package-lock.json.
//
// Usage: node make_cdr_vectors.js DEFINITIONS.json OUT.json [SAMPLES.json]
//   DEFINITIONS.json  {ros_type: ros2msg text} of every ROS 2 form tether registers
//   OUT.json          written: {generator, definitions: {ros_type: {ok, error}}, errors,
//                     vectors: [{name, ros_type, hex, message}], decoded: {name: message}}
//   SAMPLES.json      optional {name: {ros_type, hex}}: tether's samples, each read back by
//                     MessageReader into `decoded`
// Every definition is parsed with @foxglove/rosmsg; each official one must also have exactly
// the fields of the official definition. tests/ros2/cdr_vectors.json is the `vectors` part of
// OUT.json (tests/ros2/ros2_vectors_test.cpp regenerates and compares it when npm is reachable;
// TETHER_UPDATE_VECTORS=1 rewrites it).
"use strict";
const fs = require("fs");
const zlib = require("zlib");
const { parse } = require("@foxglove/rosmsg");
const { MessageWriter, MessageReader } = require("@foxglove/rosmsg2-serialization");
const common = require("@foxglove/rosmsg-msgs-common");

const official = common.ros2jazzy;
const [defsFile, outFile, samplesFile] = process.argv.slice(2);
if (!defsFile || !outFile) {
  console.error("usage: node make_cdr_vectors.js DEFINITIONS.json OUT.json [SAMPLES.json]");
  process.exit(2);
}
const tetherDefs = JSON.parse(fs.readFileSync(defsFile, "utf8"));
const errors = [];

const shortName = (t) => t.replace("/msg/", "/");

// The root definition and every one it uses, from the official set.
function officialDefinitions(rosType) {
  const out = [];
  const seen = new Set();
  const visit = (name) => {
    if (seen.has(name)) return;
    seen.add(name);
    const d = official[name];
    if (!d) throw new Error(`no official definition of ${name}`);
    out.push(d);
    for (const f of d.definitions) if (f.isComplex) visit(f.type);
  };
  visit(shortName(rosType));
  return out;
}

function fieldKey(f) {
  return JSON.stringify([f.name, f.type, !!f.isArray, f.arrayLength ?? null, !!f.isComplex,
    !!f.isConstant, f.isConstant ? String(f.value) : null, f.upperBound ?? null,
    f.arrayUpperBound ?? null]);
}

// Parse each of tether's texts; an official type's fields must equal the official ones.
const parsed = {};
const definitionReport = {};
for (const [rosType, text] of Object.entries(tetherDefs)) {
  try {
    const defs = parse(text, { ros2: true });
    if (!defs.length) throw new Error("no definitions parsed");
    defs[0] = { ...defs[0], name: shortName(rosType) };
    parsed[rosType] = defs;
    if (!rosType.startsWith("vision_msgs/") && !rosType.startsWith("tether_msgs/")) {
      for (const d of defs) {
        const ref = official[d.name];
        if (!ref) throw new Error(`${d.name} is not an official type`);
        const a = d.definitions.map(fieldKey).join("\n");
        const b = ref.definitions.map(fieldKey).join("\n");
        if (a !== b) throw new Error(`${d.name}: fields differ from the official definition:\n${a}\n--- official:\n${b}`);
      }
      const names = new Set(defs.map((d) => d.name));
      for (const d of officialDefinitions(rosType))
        if (!names.has(d.name)) throw new Error(`dependency ${d.name} missing from the text`);
    }
    definitionReport[rosType] = { ok: true, types: defs.length };
  } catch (e) {
    definitionReport[rosType] = { ok: false, error: String(e.message || e) };
    errors.push(`${rosType}: ${e.message || e}`);
  }
}

function definitionsFor(rosType) {
  if (rosType.startsWith("vision_msgs/") || rosType.startsWith("tether_msgs/")) {
    if (!parsed[rosType]) throw new Error(`tether gave no parsable definition of ${rosType}`);
    return parsed[rosType];
  }
  return officialDefinitions(rosType);
}

// ---- the messages -------------------------------------------------------------------------
const stamp = { sec: 1700000000, nanosec: 123456789 };
const header = (frame_id) => ({ stamp, frame_id });
const bytes = (...v) => Uint8Array.from(v);
const range = (n, start = 0) => Uint8Array.from({ length: n }, (_, i) => (start + i) & 0xff);
const floatBytes = (values) => new Uint8Array(Float32Array.from(values).buffer);
const u16le = (values) => new Uint8Array(Uint16Array.from(values).buffer);
const u16be = (values) => Uint8Array.from(values.flatMap((v) => [v >> 8, v & 0xff]));
const zeros = (n) => new Array(n).fill(0);

// A true-colour PNG (colour type 2) of `rgb` rows, written here with node's zlib.
function png(width, height, rgb) {
  const crcTable = Array.from({ length: 256 }, (_, n) => {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    return c >>> 0;
  });
  const crc = (buf) => {
    let c = 0xffffffff;
    for (const b of buf) c = crcTable[(c ^ b) & 0xff] ^ (c >>> 8);
    return (c ^ 0xffffffff) >>> 0;
  };
  const chunk = (type, data) => {
    const len = Buffer.alloc(4);
    len.writeUInt32BE(data.length);
    const body = Buffer.concat([Buffer.from(type, "ascii"), data]);
    const c = Buffer.alloc(4);
    c.writeUInt32BE(crc(body));
    return Buffer.concat([len, body, c]);
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0);
  ihdr.writeUInt32BE(height, 4);
  ihdr[8] = 8;
  ihdr[9] = 2;
  const raw = [];
  for (let y = 0; y < height; y++) raw.push(0, ...rgb.slice(y * width * 3, (y + 1) * width * 3));
  return new Uint8Array(Buffer.concat([
    Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]), chunk("IHDR", ihdr),
    chunk("IDAT", zlib.deflateSync(Buffer.from(raw))), chunk("IEND", Buffer.alloc(0))]));
}

const identity = { x: 0, y: 0, z: 0, w: 1 };
const pose = (x, y, z, orientation = identity) => ({ position: { x, y, z }, orientation });
const theta = 0.5;

const cases = [
  { name: "image_bgr8", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("camera"), height: 2, width: 3, encoding: "bgr8", is_bigendian: 0, step: 9,
    data: range(18) } },
  { name: "image_mono8", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("camera"), height: 1, width: 3, encoding: "mono8", is_bigendian: 0, step: 3,
    data: bytes(10, 20, 30) } },
  { name: "image_rgb8_in", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("camera"), height: 1, width: 2, encoding: "rgb8", is_bigendian: 0, step: 6,
    data: bytes(1, 2, 3, 4, 5, 6) } },
  // A padded row: step 8 for 6 bytes of pixels.
  { name: "image_rgb8_padded_in", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("camera"), height: 2, width: 2, encoding: "rgb8", is_bigendian: 0, step: 8,
    data: bytes(1, 2, 3, 4, 5, 6, 99, 99, 7, 8, 9, 10, 11, 12, 99, 99) } },
  { name: "image_mono16_in", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("camera"), height: 1, width: 2, encoding: "mono16", is_bigendian: 0, step: 4,
    data: u16le([0x1234, 0xff00]) } },
  { name: "image_mono16_be_in", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("camera"), height: 1, width: 2, encoding: "mono16", is_bigendian: 1, step: 4,
    data: u16be([0x1234, 0xff00]) } },
  { name: "depth_32fc1", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("depth"), height: 2, width: 2, encoding: "32FC1", is_bigendian: 0, step: 8,
    data: floatBytes([1.5, 0, 2.25, 10]) } },
  { name: "depth_16uc1_in", ros_type: "sensor_msgs/msg/Image", message: {
    header: header("depth"), height: 1, width: 4, encoding: "16UC1", is_bigendian: 0, step: 8,
    data: u16le([1500, 0, 65535, 1]) } },
  { name: "compressed_png_in", ros_type: "sensor_msgs/msg/CompressedImage", message: {
    header: header("camera"), format: "bgr8; png compressed bgr8",
    data: png(2, 1, [255, 0, 0, 0, 128, 255]) } },
  { name: "camera_info", ros_type: "sensor_msgs/msg/CameraInfo", message: {
    header: header("camera"), height: 480, width: 640, distortion_model: "plumb_bob",
    d: [0.1, -0.2, 0.001, 0.002, 0.05], k: [500, 0, 320, 0, 510, 240, 0, 0, 1],
    r: [1, 0, 0, 0, 1, 0, 0, 0, 1], p: [500, 0, 320, 0, 0, 510, 240, 0, 0, 0, 1, 0],
    binning_x: 0, binning_y: 0,
    roi: { x_offset: 0, y_offset: 0, height: 0, width: 0, do_rectify: false } } },
  { name: "detection_present", ros_type: "vision_msgs/msg/Detection2D", message: {
    header: header("camera"),
    results: [{ hypothesis: { class_id: "person", score: 0.875 },
      pose: { pose: pose(330.5, 120.25, 2.5), covariance: zeros(36) } }],
    bbox: { center: { position: { x: 320, y: 160 }, theta: 0 }, size_x: 40, size_y: 120 },
    id: "person" } },
  { name: "detection_absent", ros_type: "vision_msgs/msg/Detection2D", message: {
    header: header("camera"), results: [],
    bbox: { center: { position: { x: 20, y: 35 }, theta: 0 }, size_x: 10, size_y: 30 },
    id: "person" } },
  // A detector of many classes with no pose: the person's box centre is the face centre.
  { name: "detection_classes_in", ros_type: "vision_msgs/msg/Detection2D", message: {
    header: header("camera"),
    results: [
      { hypothesis: { class_id: "dog", score: 0.25 }, pose: { pose: pose(0, 0, 0), covariance: zeros(36) } },
      { hypothesis: { class_id: "person", score: 0.75 }, pose: { pose: pose(0, 0, 0), covariance: zeros(36) } }],
    bbox: { center: { position: { x: 100, y: 200 }, theta: 0 }, size_x: 50, size_y: 150 },
    id: "7" } },
  { name: "twist", ros_type: "geometry_msgs/msg/Twist", message: {
    linear: { x: 1.25, y: 0, z: 0 }, angular: { x: 0, y: 0, z: -0.5 } } },
  { name: "twist_stamped", ros_type: "geometry_msgs/msg/TwistStamped", message: {
    header: header("base_link"), twist: { linear: { x: 1.25, y: 0, z: 0 }, angular: { x: 0, y: 0, z: -0.5 } } } },
  { name: "odometry", ros_type: "nav_msgs/msg/Odometry", message: {
    header: header("odom"), child_frame_id: "base_link",
    pose: { pose: pose(1.5, -2.25, 0, { x: 0, y: 0, z: Math.sin(theta / 2), w: Math.cos(theta / 2) }),
      covariance: zeros(36) },
    twist: { twist: { linear: { x: 0.75, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0.125 } },
      covariance: zeros(36) } } },
  { name: "path", ros_type: "nav_msgs/msg/Path", message: {
    header: header("map"),
    poses: [[0, 0], [1.5, 0.5], [3, 1.25]].map(([x, y]) => ({ header: header("map"), pose: pose(x, y, 0) })) } },
  { name: "joint_state_angles", ros_type: "sensor_msgs/msg/JointState", message: {
    header: header("head"), name: ["pan", "tilt"], position: [0.25, -0.125], velocity: [], effort: [] } },
  { name: "joint_state_rates", ros_type: "sensor_msgs/msg/JointState", message: {
    header: header("head"), name: ["pan", "tilt"], position: [], velocity: [0.5, -0.25], effort: [] } },
  { name: "follower_state", ros_type: "tether_msgs/msg/FollowerState", message: {
    header: header("odom"), mode: 1, target_visible: false, unseen_s: 1.5, target_known: true,
    target_x: 2.5, target_y: -0.75, path_points: 42, path_index: 7, searched_rad: 0 } },
  { name: "state_estimate", ros_type: "tether_msgs/msg/StateEstimate", message: {
    header: header(""), labels: ["u", "v"], x: [320.5, 240.25], covariance: [4, 0.5, 0.5, 9],
    predicted_only: true } },
  { name: "window", ros_type: "tether_msgs/msg/Window", message: {
    header: header("camera"), x: 100, y: 50.5, width: 64, height: 128, full_frame: false } },
  { name: "ground_truth", ros_type: "tether_msgs/msg/GroundTruth", message: {
    header: header("camera"), present: true, box_x: 10, box_y: 20, box_width: 30, box_height: 90,
    center_x: 25, center_y: 32.5, area: 144, frame: 17 } },
  { name: "sonar_scan", ros_type: "tether_msgs/msg/SonarScan", message: {
    header: header("base_link"), ranges: [1.25, 5, 0.5], x: [0.1, 0.12, 0.1], y: [0.13, 0, -0.13],
    heading: [1.5708, 0, -1.5708], updated: [true, false, true], max_range: 5 } },
];

const hex = (u8) => Buffer.from(u8).toString("hex");
const plain = (v) => JSON.parse(JSON.stringify(v, (_, x) =>
  typeof x === "bigint" ? x.toString() : ArrayBuffer.isView(x) ? Array.from(x) : x));

const vectors = [];
for (const c of cases) {
  try {
    const bytesOut = new MessageWriter(definitionsFor(c.ros_type)).writeMessage(c.message);
    // The reader must give the message back (a check of the writer's input, not of tether).
    new MessageReader(definitionsFor(c.ros_type)).readMessage(bytesOut);
    vectors.push({ name: c.name, ros_type: c.ros_type, hex: hex(bytesOut), message: plain(c.message) });
  } catch (e) {
    errors.push(`vector ${c.name}: ${e.message || e}`);
  }
}

const decoded = {};
if (samplesFile) {
  for (const [name, s] of Object.entries(JSON.parse(fs.readFileSync(samplesFile, "utf8")))) {
    try {
      const reader = new MessageReader(definitionsFor(s.ros_type));
      const msg = reader.readMessage(Buffer.from(s.hex, "hex"));
      decoded[name] = plain(msg);
      if (reader.lastReadHadTrailingBytes())
        errors.push(`sample ${name}: ${s.ros_type} has bytes after its last field`);
    } catch (e) {
      errors.push(`sample ${name}: ${e.message || e}`);
    }
  }
}

const versions = {};
for (const p of ["@foxglove/rosmsg", "@foxglove/rosmsg-msgs-common", "@foxglove/rosmsg2-serialization", "@foxglove/cdr"])
  versions[p] = require(`${p}/package.json`).version;
fs.writeFileSync(outFile, JSON.stringify({ generator: versions, definitions: definitionReport, errors,
  vectors, decoded }, null, 1) + "\n");
console.log(JSON.stringify({ definitions: Object.keys(definitionReport).length, vectors: vectors.length,
  decoded: Object.keys(decoded).length, errors: errors.length }));
