"""The floor of rwbr: model parameters, settings, loop statistics and ROS node helpers."""
