from setuptools import setup

package_name = "turboshaft_ros"

setup(
    name=package_name,
    version="0.2.0",
    packages=[package_name],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/launch", ["launch/turboshaft.launch.py"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="turboshaft developers",
    description="The turboshaft node graph for a full ROS 2 install",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "engine_plant = turboshaft.ros.host:main",
            "adaptive_model = turboshaft.ros.slave:main",
            "recorder = turboshaft.ros.recorder:main",
        ],
    },
)
