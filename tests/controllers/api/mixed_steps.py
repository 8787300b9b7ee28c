"""API test: a controller mixing 32 and 64 ms steps; leg_3's target is the step's number."""
from controller import Robot

robot = Robot()
leg = robot.getDevice("motor_leg_3")
k = 0
while robot.step(32 if k % 2 == 0 else 64) != -1:
    k += 1
    leg.setPosition(float(k))
