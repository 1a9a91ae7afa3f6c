os1_cloud_node-pylon_camera_node:
  q:
    w: -0.5
    x: 0.5
    y: 0.5
    z: -0.5
  t:
    x: -0.1
    y: 0.03
    z: -0.22
