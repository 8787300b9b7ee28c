"""Ending test: a string sent to setPosition (Webots raises TypeError too)."""
from controller import Robot

robot = Robot()
motor = robot.getDevice("motor_2")
while robot.step(32) != -1:
    motor.setPosition("0.5")
