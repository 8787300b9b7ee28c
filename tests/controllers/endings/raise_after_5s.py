"""Ending test: an exception in a helper after 5 s of simulated time."""
from controller import Robot


def compute(t):
    if t > 5.0:
        raise ValueError("the wave went wrong")
    return 0.0


robot = Robot()
motor = robot.getDevice("motor_1")
while robot.step(32) != -1:
    motor.setPosition(compute(robot.getTime()))
