"""Ending test: None sent to setPosition."""
from controller import Robot

robot = Robot()
motor = robot.getDevice("motor_6")
target = None
while robot.step(32) != -1:
    motor.setPosition(target)
