"""The striker claim's tie-break (`[coordination] striker_claim`): which teammate's claim a robot
made striker defers to, when two robots both believe they are the striker.

Under a bursty radio two robots can each take the striker role without hearing that the
other has (docs/coordination.md, "Third round"). Each robot's messages say whether it claims
striker; a `WorldModel` keeps, per teammate, when that teammate's current run of claims
began, and `claimant` settles it from those runs alone, so every robot decides for itself.
"""

from __future__ import annotations

# A teammate's run of striker claims: (send time of its first claiming message, send time of
# its newest one), as this robot heard them.
Claim = tuple[float, float]


def claimant(claims: dict[int, Claim], player: int, mine: float | None,
             deferred: tuple[int, float] | None, grace: float, deaf_s: float
             ) -> tuple[int | None, tuple[int, float] | None]:
    """The teammate whose striker claim `player` defers to, or None; and the run it now defers to.

    Args:
        claims: each active teammate's current run of striker claims, by player number.
        player: this robot's player number.
        mine: send time of this robot's first message of its own current claim (None: no claim).
        deferred: (player, claim start) of the run it deferred to last time, or None.
        grace: seconds a claim needs to reach a teammate (twice the radio's running delay
            estimate, plus `claim_grace_s`).
        deaf_s: `claim_deaf_s`.

    A teammate claims striker in a message sent at least `grace` after this robot's own claim
    went out: it has not heard this robot's claim, so the two would both play striker until it
    does. The older claim keeps the role (ties: the lower player number); the younger one defers
    for as long as that run of claims lasts, and takes the role the allocation gave the
    claimant. A robot that has not claimed yet defers to a run of claims it already deferred to.
    The older claimant defers too when the younger one still claims `deaf_s` later: that robot
    does not hear it, and only the one that hears can settle it. Two robots that hear each other
    never both defer: the younger one gives up first, and its next message ends the run.
    """
    for q, (since, sent) in sorted(claims.items()):
        if deferred == (q, since):
            return q, deferred  # Still the same run of claims.
        if mine is None or sent <= mine + grace:
            continue  # It may not have heard this robot's claim yet.
        older = (since, q) < (mine, player)
        # A younger claim still made `deaf_s` after it could have heard this one's: its robot
        # does not hear this one (the older claimant would wait for it forever).
        deaf = sent > max(mine, since) + grace + deaf_s
        if older or deaf:
            return q, (q, since)
    return None, None
