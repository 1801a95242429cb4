# The rwbr graph on a real robot (docs/hardware.md):
#   ros2 launch rwbr rwbr_hw.launch.yaml key_file:=/path/link.key robot_host:=192.168.4.1
#   ros2 launch rwbr rwbr_hw.launch.yaml key_file:=... split:=controller   # TSMC on the board
# (on machines without ros2 launch: rwbr up --plant hw --key-file ... --robot HOST:PORT)
launch:
  - arg: {name: controller, default: rs-tsmc}
  - arg: {name: split, default: plant}
  - arg: {name: key_file}
  - arg: {name: robot_host, default: 127.0.0.1}
  - arg: {name: robot_port, default: "47001"}
  - arg: {name: listen_host, default: 0.0.0.0}
  - arg: {name: listen_port, default: "47000"}
  - node:
      pkg: rwbr
      exec: hil_bridge
      name: hil_bridge
      param:
        - {from: $(find-pkg-share rwbr)/config/hil_bridge.yaml}
        - {name: split, value: $(var split)}
        - {name: key_file, value: $(var key_file)}
        - {name: robot_host, value: $(var robot_host)}
        - {name: robot_port, value: $(var robot_port)}
        - {name: listen_host, value: $(var listen_host)}
        - {name: listen_port, value: $(var listen_port)}
  - node:
      pkg: rwbr
      exec: tsmc_controller
      name: tsmc_controller
      unless: $(eval "'$(var split)' == 'controller'")
      param:
        - {name: mode, value: $(var controller)}
        - {from: $(find-pkg-share rwbr)/config/tsmc_controller.yaml}
  - node:
      pkg: rwbr
      exec: learner
      name: learner
      param:
        - {name: mode, value: $(var controller)}
        - {from: $(find-pkg-share rwbr)/config/learner.yaml}
