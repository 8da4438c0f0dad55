"""Tournaments: many seeded games of behavior B against behavior A, with statistics.

Paired seeds with the sides swapped, games in local worker processes or as Ray tasks, B's goal
difference, win rate and possession with 95 % bootstrap intervals, plots and an HTML report, and
a regression gate against an earlier result. `xabsl tournament` is the command line;
`docs/tournaments.md` describes the result document.
"""
from .executors import ExecutorError, run_local, run_ray
from .games import Entrant, GameSpec, play_game, schedule
from .report import write_report
from .statistics import bootstrap_mean, compare, summarize
from .tournament import TournamentConfig, TournamentError, load_result, run_tournament

__all__ = ["Entrant", "ExecutorError", "GameSpec", "TournamentConfig", "TournamentError", "bootstrap_mean",
           "compare", "load_result", "play_game", "run_local", "run_ray", "run_tournament", "schedule",
           "summarize", "write_report"]
