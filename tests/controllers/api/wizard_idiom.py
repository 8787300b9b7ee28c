"""API test: the Webots wizard's robot.step(int(robot.getBasicTimeStep())) with the handout's
phase term written for CONTROL_STEP = 32: in Webots it steps 4 ms, so it beats 8x faster."""
import math

from controller import Robot

CONTROL_STEP = 32
FREQUENCY = 1.4
robot = Robot()
motors = [robot.getDevice(f"motor_{i}") for i in range(1, 7)]
phase = 0.0
while robot.step(int(robot.getBasicTimeStep())) != -1:
    phase -= FREQUENCY * 2 * math.pi * CONTROL_STEP / 1000.0
    for i, m in enumerate(motors):
        m.setPosition(0.5 * math.sin(phase + 2 * math.pi * i / 5))
