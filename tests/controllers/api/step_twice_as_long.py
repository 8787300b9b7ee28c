"""Protocol test: robot.step(64) covers two control steps; targets ramp by 1 per call."""
from controller import Robot

robot = Robot()
motor = robot.getDevice("motor_leg_3")
calls = 0
while robot.step(64) != -1:
    calls += 1
    motor.setPosition(float(calls))
