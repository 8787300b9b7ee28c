"""The simulated world: a PyBullet port of the Webots salamander sample.

This layer knows nothing of grading. Its public surface is small, in the spirit of
Gymnasium's Env: build a :class:`~grader.world.simulation.Simulation` for a named
world, ``reset()`` it, then ``step(targets)`` once per 32 ms control step; every
step is written into a preallocated :class:`~grader.world.recording.Recording`.
"""
