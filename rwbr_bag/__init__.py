"""rwbr bag tools: a rosbag2-compatible MCAP recorder; inspect, recover, replay and plot bags.

Modules:
    schema        ``ros2msg`` schema text and RIHS01 type hashes from the installed ``.msg`` files
    metadata      rosbag2 ``metadata.yaml`` records (dataclasses) and their YAML form
    writer        :class:`~rwbr_bag.writer.BagWriter`, the MCAP bag writer (split, flush, close)
    errors        :class:`~rwbr_bag.errors.BagError`, the one error of the readers (one line)
    integrity     scan an MCAP file: chunk, data-section and summary CRCs; what can be kept
    reader        iterate a bag's messages in time order, decode named vectors (no rclpy)
    recorder_node the ``recorder`` ROS 2 node
    recover       repair a killed or damaged bag (directory or .mcap file), keeping good chunks
    info          ``rwbr bag info``
    replay        ``rwbr replay``
    plot          ``rwbr plot``
    cli           registers the subcommands on the ``rwbr`` command
"""
