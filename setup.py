"""ament_python package ``rwbr``: ``colcon build`` puts every executable in ``lib/rwbr``."""

from glob import glob

from setuptools import find_packages, setup

PACKAGE = "rwbr"

# Dependencies besides ROS 2 (rclpy and the message packages: package.xml, rosdep). The first
# have a rosdep key (package.xml, python3-*); the rest are pip packages only (README, "colcon on
# a full ROS 2 install"). requirements.txt pins all of them for the venv of scripts/setup.sh;
# tests/core/test_packaging.py checks that every third-party import of the code is listed here.
ROSDEP_PYTHON = ["numpy", "PyYAML", "matplotlib", "tqdm"]
PIP_ONLY = [
    "mcap",
    "mcap-ros2-support",
    "backports.zstd",
    "rosbags",
    "zstandard",
    "dask[distributed]",
    "distributed",
    "pymavlink",
    "fastcrc",
    "foxglove-sdk",
    "websockets",
    "protobuf",
    "mcap-protobuf-support",
]
TEST = ["pytest", "pytest-timeout", "hypothesis", "psutil", "import-linter", "ruff"]

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(exclude=["tests", "tests.*", "benchmarks"]),
    # the Fast DDS profile of a graph on one machine (rwbr_common/dds_transport.py) and the
    # sources of the replay and RK4 kernels, built with gcc at first use (replay_native, rk4_native)
    package_data={
        "rwbr_common": ["*.xml"],
        "rwbr_learner": ["rs_tsmc/*.c"],
        "rwbr_sim": ["*.c"],
    },
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
        (f"share/{PACKAGE}/config", glob("config/*.yaml")),
        (f"share/{PACKAGE}/launch", glob("launch/*.yaml")),
        # the board's C library, built by `rwbr board` (rwbr_hw.firmware) from the share folder
        (f"share/{PACKAGE}/firmware", glob("firmware/*.[ch]")),
        (f"share/{PACKAGE}/firmware/mavlink", glob("firmware/mavlink/*.h")),
        (f"share/{PACKAGE}/firmware/mavlink/rwbr", glob("firmware/mavlink/rwbr/*.h")),
        (f"share/{PACKAGE}/firmware/mavlink/minimal", glob("firmware/mavlink/minimal/*.h")),
    ],
    install_requires=["setuptools", *ROSDEP_PYTHON, *PIP_ONLY],
    extras_require={"test": TEST},
    zip_safe=True,
    maintainer="rwbr developers",
    maintainer_email="rwbr@example.org",
    description="RWBR balancing with online robust self-learning TSMC (RS-TSMC) on ROS 2",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "rwbr = rwbr_tools.cli:main",
            "plant_sim = rwbr_sim.sim_node:main",
            "tsmc_controller = rwbr_control.tsmc_node:main",
            "learner = rwbr_learner.learner_node:main",
            "recorder = rwbr_bag.recorder_node:main",
            "hil_bridge = rwbr_hw.bridge_node:main",
            "foxglove_server = rwbr_bag.foxglove_node:main",
        ],
    },
)
