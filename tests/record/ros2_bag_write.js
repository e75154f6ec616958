// Writes a ROS 2 bag folder as rosbag2 lays one out, with libraries no one here wrote:
// DIR/DIR_0.mcap by @mcap/core (profile ros2, zstd chunks through @foxglove/wasm-zstd, ros2msg
// schemas as @foxglove/rosmsg's stringify writes the official Jazzy definitions of
// @foxglove/rosmsg-msgs-common, cdr messages by @foxglove/rosmsg2-serialization, channel QoS,
// the rosbag2 Metadata record) and DIR/metadata.yaml. Prints what it wrote as one JSON line.
// Usage: node ros2_bag_write.js DIR
"use strict";
const fs = require("fs");
const path = require("path");
const { McapWriter, TempBuffer } = require("@mcap/core");
const { MessageWriter } = require("@foxglove/rosmsg2-serialization");
const { stringify } = require("@foxglove/rosmsg");
const official = require("@foxglove/rosmsg-msgs-common").ros2jazzy;

const short = (t) => t.replace("/msg/", "/");
function closure(type) {
  const out = [], seen = new Set();
  const visit = (t) => {
    if (seen.has(t)) return;
    seen.add(t);
    out.push(official[t]);
    for (const f of official[t].definitions) if (f.isComplex && !f.isConstant) visit(short(f.type));
  };
  visit(short(type));
  return out;
}

const QOS = "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 9223372036\n" +
  "    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n    nsec: 854775807\n  liveliness: 1\n" +
  "  liveliness_lease_duration:\n    sec: 9223372036\n    nsec: 854775807\n  avoid_ros_namespace_conventions: false";

async function main() {
  const dir = process.argv[2];
  const name = path.basename(dir);
  fs.mkdirSync(dir, { recursive: true });
  const zstd = require("@foxglove/wasm-zstd");
  await zstd.isLoaded;
  const buffer = new TempBuffer();
  const writer = new McapWriter({
    writable: buffer,
    chunkSize: 2048,
    compressChunk: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, 3) }),
  });
  await writer.start({ profile: "ros2", library: "rosbag2 npm test" });
  const enc = new TextEncoder();
  const topics = {};
  async function topic(topicName, type) {
    const defs = closure(type);
    const schemaId = await writer.registerSchema({ name: type, encoding: "ros2msg", data: enc.encode(stringify(defs)) });
    const id = await writer.registerChannel({
      topic: topicName, schemaId, messageEncoding: "cdr",
      metadata: new Map([["offered_qos_profiles", QOS], ["topic_type_hash", ""]]),
    });
    topics[topicName] = { id, type, writer: new MessageWriter(defs), count: 0 };
  }
  await topic("/camera/image_raw", "sensor_msgs/msg/Image");
  await topic("/cmd_vel", "geometry_msgs/msg/Twist");
  await topic("/odom", "nav_msgs/msg/Odometry");
  const t0 = 1_700_000_000_000_000_000n, dt = 100_000_000n;
  const written = { images: [], twists: [], odoms: [] };
  let seq = 0;
  async function put(topicName, t, msg) {
    const tp = topics[topicName];
    tp.count++;
    await writer.addMessage({ channelId: tp.id, sequence: seq++, logTime: t, publishTime: t, data: tp.writer.writeMessage(msg) });
  }
  for (let i = 0; i < 10; i++) {
    const t = t0 + BigInt(i) * dt;
    const w = 8, h = 6;
    const data = new Uint8Array(w * h * 3);
    for (let k = 0; k < data.length; k++) data[k] = (k * 7 + i * 13) & 0xff;
    const stamp = { sec: Number((t - 5_000_000n) / 1_000_000_000n), nanosec: Number((t - 5_000_000n) % 1_000_000_000n) };
    await put("/camera/image_raw", t, {
      header: { stamp, frame_id: "camera" }, height: h, width: w, encoding: "bgr8", is_bigendian: 0, step: w * 3, data,
    });
    // header.stamp 5 ms before the log time (a camera's capture before the recorder's receive)
    written.images.push({ t: t.toString(), header_t: (t - 5_000_000n).toString(), first_bytes: Array.from(data.slice(0, 6)) });
    const twist = { linear: { x: 0.1 * i, y: 0, z: 0 }, angular: { x: 0, y: 0, z: -0.05 * i } };
    await put("/cmd_vel", t + 1_000_000n, twist);
    written.twists.push({ t: (t + 1_000_000n).toString(), linear: twist.linear.x, angular: twist.angular.z });
    const yaw = 0.1 * i;
    const cov = new Float64Array(36);
    await put("/odom", t + 2_000_000n, {
      header: { stamp, frame_id: "odom" }, child_frame_id: "base_link",
      pose: { pose: { position: { x: i * 0.5, y: -i * 0.25, z: 0 }, orientation: { x: 0, y: 0, z: Math.sin(yaw / 2), w: Math.cos(yaw / 2) } }, covariance: cov },
      twist: { twist: { linear: { x: 0.5, y: 0, z: 0 }, angular: { x: 0, y: 0, z: 0.1 } }, covariance: cov },
    });
    written.odoms.push({ t: (t + 2_000_000n).toString(), header_t: (t - 5_000_000n).toString(), x: i * 0.5, y: -i * 0.25, yaw });
  }
  const count = seq;
  const start = t0, end = t0 + 9n * dt + 2_000_000n;
  const file = `${name}_0.mcap`;
  const topicYaml = Object.entries(topics).map(([n, tp]) =>
    `    - topic_metadata:\n        name: ${n}\n        type: ${tp.type}\n        serialization_format: cdr\n` +
    `        offered_qos_profiles: ${JSON.stringify(QOS)}\n        type_description_hash: ""\n      message_count: ${tp.count}`).join("\n");
  const body =
    `  version: 8\n  storage_identifier: mcap\n  duration:\n    nanoseconds: ${end - start}\n` +
    `  starting_time:\n    nanoseconds_since_epoch: ${start}\n  message_count: ${count}\n` +
    `  topics_with_message_count:\n${topicYaml}\n  compression_format: ""\n  compression_mode: ""\n` +
    `  relative_file_paths:\n    - ${file}\n  files:\n    - path: ${file}\n      starting_time:\n` +
    `        nanoseconds_since_epoch: ${start}\n      duration:\n        nanoseconds: ${end - start}\n` +
    `      message_count: ${count}\n  custom_data: ~\n  ros_distro: jazzy\n`;
  await writer.addMetadata({ name: "rosbag2", metadata: new Map([["serialized_metadata", body.replace(/^  /gm, "")], ["ROS_DISTRO", "jazzy"]]) });
  await writer.end();
  fs.writeFileSync(path.join(dir, file), buffer.get());
  fs.writeFileSync(path.join(dir, "metadata.yaml"), `rosbag2_bagfile_information:\n${body}`);
  console.log(JSON.stringify(written));
}

main().catch((e) => {
  console.error(e.stack);
  process.exit(1);
});
