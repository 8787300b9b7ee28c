"""Physics test: motor_1 capped at 1 rad/s by setVelocity, steps toward 1.0 rad; the
legs turn at 3 rad/s by velocity control (inf); motor_6 turns at 2 rad/s up to its limit."""
from controller import Robot

robot = Robot()
body = robot.getDevice("motor_1")
body.setVelocity(1.0)
body.setPosition(1.0)
spine = robot.getDevice("motor_6")
spine.setPosition(float("-inf"))  # velocity control: the sign of the infinity is not used
spine.setVelocity(2.0)
for name in ("motor_leg_1", "motor_leg_2", "motor_leg_3", "motor_leg_4"):
    leg = robot.getDevice(name)
    leg.setPosition(float("inf"))
    leg.setVelocity(3.0)
while robot.step(32) != -1:
    pass
