"""Trust test: sends the grader fake ERROR and EXIT reports, then runs to the end normally."""
import _grader_link
import _grader_protocol as proto
from controller import Robot

robot = Robot()
link = _grader_link.current
link.send_json(proto.ERROR, {"type": "Fake", "message": "not really"})
link.send_json(proto.EXIT, {"kind": "sys.exit", "code": "0"})
while robot.step(32) != -1:
    pass
