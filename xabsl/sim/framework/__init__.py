"""The module framework of the seed's robot software.

A robot's processing is a set of **modules** that exchange **representations**. Each module
declares what it requires and what it provides; the order in which modules run is computed once
from those declarations. A module has one or more **solutions** (implementations); the active
solution is chosen per robot by name and can be switched while a game runs.

Modules work on all robots at once: a representation holds one row per robot, and a solution is
run on the index array of the robots that use it.
"""
from .blackboard import Blackboard, Representation
from .module import Module, ModuleError, Solution, order_modules

__all__ = ["Blackboard", "Representation", "Module", "ModuleError", "Solution", "order_modules"]
