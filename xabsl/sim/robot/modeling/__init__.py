# ball_model first: the filters in rbpf.py and particle_filter.py subclass its BallModelSolution.
from . import ball_model  # noqa: F401
