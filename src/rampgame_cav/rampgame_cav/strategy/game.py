"""Module 5, merging sequence determination (paper, Tables 1-2, Eq. 9-10).

A two-player game where each player is leader or follower of the other. Both-lead and
both-follow cost infinity, so a solution always gives one leader and one follower.
"""

from __future__ import annotations

import math

from rampgame_wire.enums import Role

INFEASIBLE = math.inf
# an action the geometry rules out (the paper: "infinity or a very large number"); finite so it can be shared
UNREACHABLE_COST = 1e6


def cost_table(ego_cost_lead: float, ego_cost_follow: float, competitor_cost_lead: float = 0.0,
               competitor_cost_follow: float = 0.0) -> dict[tuple[Role, Role], float]:
    """The 2x2 table ``(ego role, competitor role) -> cost``.

    With the competitor's costs at 0 this is Table 1 (non-cooperative: the ego's own cost);
    with them it is Table 2 (cooperative: the pair's summed cost).
    """
    return {
        (Role.LEADER, Role.LEADER): INFEASIBLE,
        (Role.LEADER, Role.FOLLOWER): ego_cost_lead + competitor_cost_follow,
        (Role.FOLLOWER, Role.LEADER): ego_cost_follow + competitor_cost_lead,
        (Role.FOLLOWER, Role.FOLLOWER): INFEASIBLE,
    }


def solve_non_cooperative(ego_cost_lead: float, ego_cost_follow: float) -> Role:
    """Eq. 9: the ego takes the action of minimum own cost; a tie goes to following (safer)."""
    table = cost_table(ego_cost_lead, ego_cost_follow)
    leads, follows = table[Role.LEADER, Role.FOLLOWER], table[Role.FOLLOWER, Role.LEADER]
    return Role.LEADER if leads < follows else Role.FOLLOWER


def solve_cooperative(ego_id: str, competitor_id: str, ego_s: float, competitor_s: float,
                      ego_cost_lead: float, ego_cost_follow: float,
                      competitor_cost_lead: float, competitor_cost_follow: float) -> Role:
    """Eq. 10: the role of the ego in the assignment of minimum summed cost.

    Both CAVs call this with the same numbers seen from their own side (ego and competitor
    swapped) and get complementary roles: exact ties go to the vehicle further downstream,
    then to the lexicographically smaller vehicle id, both of which the two sides agree on.
    """
    table = cost_table(ego_cost_lead, ego_cost_follow, competitor_cost_lead, competitor_cost_follow)
    ego_leads, ego_follows = table[Role.LEADER, Role.FOLLOWER], table[Role.FOLLOWER, Role.LEADER]
    if ego_leads != ego_follows:
        return Role.LEADER if ego_leads < ego_follows else Role.FOLLOWER
    if ego_s != competitor_s:
        return Role.LEADER if ego_s > competitor_s else Role.FOLLOWER
    return Role.LEADER if ego_id < competitor_id else Role.FOLLOWER
