"""ros2 launch turboshaft_ros turboshaft.launch.py scenario:=fig7 rtf:=1.0 record:=bags/run.mcap"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description():
    scenario = LaunchConfiguration("scenario")
    rtf = LaunchConfiguration("rtf")
    record = LaunchConfiguration("record")
    return LaunchDescription([
        DeclareLaunchArgument("scenario", default_value="fig7", description="built-in scenario or TOML file"),
        DeclareLaunchArgument("rtf", default_value="1.0", description="real-time factor; 0 = lockstep"),
        DeclareLaunchArgument("record", default_value="bags/turboshaft.mcap", description="MCAP bag to write"),
        Node(package="turboshaft_ros", executable="adaptive_model", name="adaptive_model",
             parameters=[{"wait_subscribers": 2}]),
        Node(package="turboshaft_ros", executable="recorder", name="recorder", arguments=[record]),
        Node(package="turboshaft_ros", executable="engine_plant", name="engine_plant",
             parameters=[{"scenario": scenario, "rtf": rtf, "wait_subscribers": 2}]),
    ])
