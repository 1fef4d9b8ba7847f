"""The topic names of the node graph, in one place (no rclpy here, so the launcher and the bag
readers can use them). Their types and QoS are in :mod:`.qos`."""

CLOCK = "/clock"
MEASUREMENTS = "/engine/measurements"
STATE = "/engine/state"
HEALTH = "/adaptive/health"
OUTPUT = "/adaptive/output"
DIAGNOSTICS = "/diagnostics"
#: the recorder's progress (frames of which it holds every topic); not recorded
PROGRESS = "/recorder/progress"
#: topics that carry one message per frame
PER_FRAME = (CLOCK, MEASUREMENTS, STATE, HEALTH, OUTPUT)
#: what the host publishes
HOST = (CLOCK, MEASUREMENTS, STATE)
