# The AWS RoboMaker small warehouse (../shared/data/aws-small-warehouse, MIT-0), without its
# roof, for the exploration experiment: a 14 m x 21 m floor explored up to 2.5 m. The path
# is relative to this file: it expects the shared data folder beside the project's folder.
name: aws_small_warehouse
gazebo_world: ../../../shared/data/aws-small-warehouse/worlds/no_roof_small_warehouse.world
explore_box: {min: [-7, -10.5, 0], max: [7, 10.5, 2.5]}
robots:
  - {name: r1, position: [0, 0], yaw_deg: 90}
  - {name: r2, position: [1, -2], yaw_deg: 90}
  - {name: r3, position: [1, 2], yaw_deg: -90}
