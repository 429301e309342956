"""The proactive learner's shape curriculum (thesis Figure 5.3): spheres first, then cube, capsule
and prism join at set iterations. Its state travels in every checkpoint.

With `by_success` (config `"shape_sampling": "by_success"`, our addition) the lesson's shapes are not thrown
equally often: each shape's share is proportional to 1 - its running success (at least FLOOR), so a shape the
brain is losing (session 9: an all-shape run forgot the spheres it held) comes back more often. The shares are
a table of SLOTS shape ids that the reset kernel draws from uniformly."""
from __future__ import annotations

from dataclasses import dataclass, field

LESSONS = ((0,), (0, 1), (0, 1, 2), (0, 1, 2, 3))
SAMPLING = ("uniform", "by_success")
SLOTS = 24
"""Entries of the by-success sampling table (shares in steps of 1/24)."""
FLOOR = 0.1
"""Least weight of a shape (a shape held every time still gets thrown)."""
MEMORY = 0.8
"""Running success: new = MEMORY * old + (1 - MEMORY) * this iteration's rate."""


@dataclass
class ShapeCurriculum:
    """Lesson k throws LESSONS[k]; lesson k+1 starts at iteration starts[k]."""

    starts: tuple[int, ...] = (100, 200, 300)
    lesson: int = 0
    by_success: bool = False
    success: list = field(default_factory=lambda: [None] * 4)
    """Running success per shape id (held at the episode end / episodes ended); None before its first episode."""

    def shapes(self) -> tuple[int, ...]:
        """The shape ids the resets draw from, uniformly; with by_success a shape appears as often as its share."""
        lesson = LESSONS[self.lesson]
        if not self.by_success or len(lesson) == 1:
            return lesson
        return tuple(s for s, n in zip(lesson, self.counts()) for _ in range(n))

    def weights(self) -> list[float]:
        """By-success weight of each of the lesson's shapes: 1 - running success (1 if unseen), at least FLOOR."""
        return [max(1.0 - (self.success[s] if self.success[s] is not None else 0.0), FLOOR)
                for s in LESSONS[self.lesson]]

    def counts(self) -> list[int]:
        """SLOTS split in proportion to weights() by largest remainders, each shape at least one slot."""
        w = self.weights()
        free = SLOTS - len(w)
        exact = [free * x / sum(w) for x in w]
        n = [int(e) for e in exact]
        for i in sorted(range(len(w)), key=lambda i: n[i] - exact[i])[:free - sum(n)]:
            n[i] += 1
        return [k + 1 for k in n]

    def observe(self, ended, held) -> None:
        """Fold one iteration's episodes per shape id (counts ended, held at the end) into the running success."""
        for s, (e, h) in enumerate(zip(ended, held)):
            if e > 0:
                rate = float(h) / float(e)
                old = self.success[s]
                self.success[s] = rate if old is None else MEMORY * old + (1.0 - MEMORY) * rate

    def update(self, iteration: int) -> bool:
        """Move to the lesson of this iteration; True when the lesson changed."""
        lesson = sum(iteration >= s for s in self.starts)
        changed = lesson != self.lesson
        self.lesson = lesson
        return changed

    def state_dict(self) -> dict:
        return {"starts": list(self.starts), "lesson": self.lesson, "by_success": self.by_success,
                "success": list(self.success)}

    @classmethod
    def from_state(cls, state: dict) -> ShapeCurriculum:
        """Also reads the checkpoints from before by_success (no "by_success" or "success" key)."""
        return cls(starts=tuple(state["starts"]), lesson=int(state["lesson"]),
                   by_success=bool(state.get("by_success", False)),
                   success=list(state.get("success", [None] * 4)))
