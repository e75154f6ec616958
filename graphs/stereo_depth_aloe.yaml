description: depth of the Middlebury aloe pair (../shared/data/stereo) with stereo_depth
# f and B as Middlebury lists them for its 2006 full-size images (3740 px, 160 mm); the
# pair is rectified, so no calibration file. Run: tether run graphs/stereo_depth_aloe.yaml --stats
nodes:
  cam:
    plugin: stereo_image_source
    params:
      left: ${graph_dir}/../../shared/data/stereo/aloeL.jpg
      right: ${graph_dir}/../../shared/data/stereo/aloeR.jpg
      fx: 3740
      baseline_m: 0.16
  depth:
    plugin: stereo_depth
    params: {num_disparities: 224, scale: 1.0}
  depth_sink: {plugin: null_sink}
  disparity_sink: {plugin: null_sink}
edges:
  - cam.pair -> depth.pair
  - depth.depth -> depth_sink.in
  - depth.disparity -> disparity_sink.in
