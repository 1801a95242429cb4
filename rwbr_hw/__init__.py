"""Hardware in the loop: the signed MAVLink 2 link to the robot's board, the bridge node, the
board emulator (``rwbr board``) and ``rwbr hw keygen``. See docs/hardware.md."""
