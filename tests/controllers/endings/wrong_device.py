"""Ending test: a device name that the salamander does not have."""
from controller import Robot

robot = Robot()
motor = robot.getDevice("motor_7")
while robot.step(32) != -1:
    motor.setPosition(0.0)
