"""Build script of the afti_fcs ROS 2 (ament_python) package."""

from glob import glob

from setuptools import find_packages, setup

package_name = "afti_fcs"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test", "test.*"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
        ("share/" + package_name + "/config/aircraft", glob("config/aircraft/*.yaml")),
        ("share/" + package_name + "/config/cases", glob("config/cases/*.yaml")),
        ("share/" + package_name + "/config/multi", glob("config/multi/*.yaml")),
        ("share/" + package_name + "/config/yf16", glob("config/yf16/*.yaml")),
        ("share/" + package_name + "/config/params/cases", glob("config/params/cases/*.yaml")),
        ("share/" + package_name + "/config/params/demo", glob("config/params/demo/*.yaml")),
        ("share/" + package_name + "/config/sweeps", glob("config/sweeps/*.yaml")),
        ("share/" + package_name + "/config/fastdds", glob("config/fastdds/*.xml")),
        ("share/" + package_name + "/config/foxglove", glob("config/foxglove/*.json")),
        ("share/" + package_name + "/launch", glob("launch/*.launch.py")),
    ],
    install_requires=[
        "setuptools",
        "numpy",
        "scipy",
        "pyyaml",
        "matplotlib",
        "tqdm",
        "mcap",
        "mcap-ros2-support",
        "dask[distributed]",
        "pyarrow",
        "foxglove-sdk",
    ],
    python_requires=">=3.11",
    zip_safe=True,
    maintainer="afti_fcs developers",
    maintainer_email="afti-fcs@example.com",
    description="AFTI/F-16 digital flight-control loop with a failed control surface (Eslinger 1984)",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "afti-fcs = afti_fcs.cli.main:main",
            "plant_node = afti_fcs.nodes.plant_node:main",
            "controller_node = afti_fcs.nodes.controller_node:main",
            "command_node = afti_fcs.nodes.command_node:main",
            "failure_injector_node = afti_fcs.nodes.failure_injector_node:main",
            "recorder_node = afti_fcs.nodes.recorder_node:main",
            "stick_node = afti_fcs.nodes.stick_node:main",
            "fdi_node = afti_fcs.nodes.fdi_node:main",
        ],
    },
)
