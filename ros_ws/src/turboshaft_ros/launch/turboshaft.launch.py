"""The node graph on a machine with ROS 2 Jazzy:

    ros2 launch turboshaft_ros turboshaft.launch.py scenario:=fig7 rtf:=0.0 record:=bags/run method:=mrr
    ros2 launch turboshaft_ros turboshaft.launch.py namespace:=/engine1     # /engine1/engine/measurements, ...

(what ``turboshaft launch --install-base build/colcon/install`` runs here, and
tests/ros/test_colcon.py checks: the executables are the package's entry points and every
parameter set below is one its node declares). The slave and the recorder follow the host's
/clock (use_sim_time); in lockstep (rtf 0) the host stays within RECORDER_LAG frames of the
recorder's progress, so the bag loses no frame.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node
from launch_ros.parameter_descriptions import ParameterValue

from turboshaft.ros.launch import NODES, node_parameters


def generate_launch_description():
    record = LaunchConfiguration("record")
    # the same spec as turboshaft launch's (turboshaft.ros.launch.node_parameters), with launch
    # substitutions for values
    params = node_parameters(scenario=LaunchConfiguration("scenario"),
                             rtf=ParameterValue(LaunchConfiguration("rtf"), value_type=float),
                             method=LaunchConfiguration("method"), model_file=LaunchConfiguration("model_file"),
                             sim_time=ParameterValue(LaunchConfiguration("use_sim_time"), value_type=bool))
    return LaunchDescription([
        DeclareLaunchArgument("scenario", default_value="fig7", description="built-in scenario or TOML file"),
        DeclareLaunchArgument("rtf", default_value="0.0", description="real-time factor; 0 = lockstep"),
        DeclareLaunchArgument("record", default_value="bags/turboshaft",
                              description="rosbag2 bag directory (or a .mcap file) to write"),
        DeclareLaunchArgument("method", default_value="mrr", description="the slave's health estimator"),
        DeclareLaunchArgument("model_file", default_value="",
                              description="the slave's model file ('' = the shipped one; a baseline needs one: "
                              "turboshaft train --baselines METHOD prints its path)"),
        DeclareLaunchArgument("use_sim_time", default_value="true",
                              description="slave and recorder follow the host's /clock"),
        DeclareLaunchArgument("namespace", default_value="",
                              description="every node in this namespace ('' = the root; /clock and /diagnostics "
                              "stay global)"),
        *[Node(package="turboshaft_ros", executable=NODES[n][1], name=NODES[n][1], parameters=[params[n]],
               namespace=LaunchConfiguration("namespace"), arguments=[record] if n == "recorder" else None)
          for n in ("slave", "recorder", "host")],
    ])
