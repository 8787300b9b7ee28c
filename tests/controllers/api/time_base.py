"""API test: Webots' time base (basicTimeStep 4 in salamander.wbt); one JSON line per fact."""
import json

from controller import Robot

robot = Robot()


def show(name, value):
    print(json.dumps({name: value}))


show("basic", robot.getBasicTimeStep())
for duration in (None, 0, 16, 30, 1, 64, 0, 32):
    before = robot.getTime()
    returned = robot.step() if duration is None else robot.step(duration)
    show("step", [duration, returned, round((robot.getTime() - before) * 1000, 6)])
while robot.step(32) != -1:
    pass
