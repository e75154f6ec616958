#!/usr/bin/env python3
"""Writes the seed corpora of the ros2_* fuzz targets from tests/ros2/cdr_vectors.json (the
samples @foxglove/rosmsg2-serialization made): each vector as <form byte><sample>, plus its
first half (truncated) and the sample with an XCDR2 encapsulation header.
Usage: tests/fuzz/make_ros2_seeds.py   (commit the result)"""
import json
import pathlib

here = pathlib.Path(__file__).resolve().parent
vectors = json.loads((here.parent / "ros2" / "cdr_vectors.json").read_text())["vectors"]
# Each target's forms in the order of its LLVMFuzzerTestOneInput (the first byte picks one).
families = {
    "ros2_images": [("image", "sensor_msgs/msg/Image"), ("depth", "sensor_msgs/msg/Image"),
                    ("compressed", "sensor_msgs/msg/CompressedImage"),
                    ("camera", "sensor_msgs/msg/CameraInfo")],
    "ros2_motion": [("twist", "geometry_msgs/msg/Twist"),
                    ("twist_stamped", "geometry_msgs/msg/TwistStamped"),
                    ("odometry", "nav_msgs/msg/Odometry"), ("path", "nav_msgs/msg/Path"),
                    ("joint", "sensor_msgs/msg/JointState")],
    "ros2_detection": [("detection", "vision_msgs/msg/Detection2D")],
    "ros2_tether_msgs": [(t.lower(), "tether_msgs/msg/" + t) for t in
                         ["FollowerState", "StateEstimate", "Window", "GroundTruth", "SonarScan"]],
}
for target, forms in families.items():
    out = here / "corpus" / target
    out.mkdir(parents=True, exist_ok=True)
    (here / "regressions" / target).mkdir(parents=True, exist_ok=True)
    for old in out.iterdir():
        old.unlink()
    for v in vectors:
        for index, (prefix, ros_type) in enumerate(forms):
            if v["ros_type"] != ros_type:
                continue
            # Depth vectors go to the DepthImage form, the others to the Image form.
            if ros_type == "sensor_msgs/msg/Image" and (prefix == "depth") != v["name"].startswith("depth"):
                continue
            sample = bytes.fromhex(v["hex"])
            (out / f"{v['name']}.cdr").write_bytes(bytes([index]) + sample)
            (out / f"{v['name']}_truncated.cdr").write_bytes(bytes([index]) + sample[: len(sample) // 2])
            (out / f"{v['name']}_xcdr2.cdr").write_bytes(bytes([index]) + b"\x00\x07" + sample[2:])
    print(target, len(list(out.iterdir())), "seeds")
