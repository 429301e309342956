"""The proactive learner's shape curriculum (thesis Figure 5.3): spheres first, then cube, capsule
and prism join at set iterations. Its state travels in every checkpoint."""
from __future__ import annotations

from dataclasses import dataclass

LESSONS = ((0,), (0, 1), (0, 1, 2), (0, 1, 2, 3))


@dataclass
class ShapeCurriculum:
    """Lesson k throws LESSONS[k]; lesson k+1 starts at iteration starts[k]."""

    starts: tuple[int, ...] = (100, 200, 300)
    lesson: int = 0

    def shapes(self) -> tuple[int, ...]:
        return LESSONS[self.lesson]

    def update(self, iteration: int) -> bool:
        """Move to the lesson of this iteration; True when the lesson changed."""
        lesson = sum(iteration >= s for s in self.starts)
        changed = lesson != self.lesson
        self.lesson = lesson
        return changed

    def state_dict(self) -> dict:
        return {"starts": list(self.starts), "lesson": self.lesson}

    @classmethod
    def from_state(cls, state: dict) -> ShapeCurriculum:
        return cls(starts=tuple(state["starts"]), lesson=int(state["lesson"]))
