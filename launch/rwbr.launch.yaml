# The rwbr graph for a full ROS 2 install:  ros2 launch rwbr rwbr.launch.yaml [case:=2]
# (on machines without ros2 launch, `rwbr up` starts the same processes).
# Node parameters default to config/<node>.yaml (generated from the core dataclasses).
launch:
  - arg: {name: controller, default: rs-tsmc}
  - arg: {name: case, default: "1"}
  - arg: {name: use_sim_time, default: "false"}
  - node:
      pkg: rwbr
      exec: tsmc_controller
      name: tsmc_controller
      param:
        - {name: mode, value: $(var controller)}
        - {name: use_sim_time, value: $(var use_sim_time)}
        - {from: $(find-pkg-share rwbr)/config/tsmc_controller.yaml}
  - node:
      pkg: rwbr
      exec: learner
      name: learner
      param:
        - {name: mode, value: $(var controller)}
        - {name: use_sim_time, value: $(var use_sim_time)}
        - {from: $(find-pkg-share rwbr)/config/learner.yaml}
  - node:
      pkg: rwbr
      exec: plant_sim
      name: plant_sim
      param:
        - {name: disturbance.case, value: $(var case)}
        - {name: publish_clock, value: $(var use_sim_time)}
        - {from: $(find-pkg-share rwbr)/config/plant_sim.yaml}
