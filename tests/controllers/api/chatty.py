"""Log test: prints 2000 numbered lines while running normally."""
from controller import Robot

robot = Robot()
for i in range(2000):
    print(f"line {i:04d}")
while robot.step(32) != -1:
    pass
