"""Entry points of the turboshaft nodes for a full ROS 2 install (the code is the turboshaft
Python package, which must be importable: pip install it into the ROS Python environment)."""
