"""Modeling modules: ball model, self-locator, team ball, team model, pass partners."""
