"""The world: field geometry, physics on pymunk, the ball and the kick and grab models."""
from .field import Field
from .world import World

__all__ = ["Field", "World"]
