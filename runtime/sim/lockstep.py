"""Several robots' control loops on one MuJoCo physics: each robot's `Player` runs in its own thread,
and the threads take turns so that every physics step carries every robot's command of that period.

Why threads: a `Player` plays a table in its own loop, one `backend.step(command)` per control period,
and between tables its robot decides (strategy, rendering, vision), which takes no simulated time.
Two robots play tables of different lengths and decide at different times, so neither loop can drive
the other. Each robot gets a `LockstepSim` as its backend: its `step` sets the robot's motor torques
and waits; when every robot still playing has set its torques, the physics steps once (`mj_step` on
the shared `MjData`) and the robots continue, in index order, one at a time. A robot that decides
between two tables holds the physics (and so the others) until its next `step`: its decision is
instantaneous in simulated time, as in the one-robot episode.

Only one thread runs at any time (a turn passes with a condition variable), so an episode is as
deterministic as a one-robot one: the order of everything (commands, renders, sockets, ball put
back) is fixed by the robot index and the simulated time, never by the OS scheduler.

A robot whose loop ends (it fell, or its time is up) leaves; the physics goes on without waiting for
it, its motors damped (−K_D q̇, as a latched supervisor commands). `stop()` ends every loop: a robot
waiting for its turn gets `EpisodeOverError` out of its `step`.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Generic, TypeVar

import mujoco
import numpy as np

from runtime.backend import CommandMode, JointCommand, RobotState
from runtime.sim.mujoco_backend import MujocoSim

T = TypeVar("T")


class EpisodeOverError(Exception):
    """Raised in a robot's loop when the shared physics was stopped (another robot ended the episode)."""


@dataclass
class LoopOutcome(Generic[T]):
    """What a robot's loop returned, or the error it raised."""

    value: T | None = None
    error: BaseException | None = None


class Lockstep:
    """Turn-taking of `len(sims)` robot loops on the `MjData` they share (module docstring).

    `after_step()`, if given, runs after every physics step (contact logs)."""

    def __init__(self, sims: Sequence[MujocoSim], after_step: Callable[[], None] | None = None):
        self.sims = list(sims)
        self.model, self.data = self.sims[0].model, self.sims[0].data
        self.after_step = after_step
        self._condition = threading.Condition()
        self._active = list(range(len(self.sims)))
        self._resting: list[int] = []
        self._turn: int | None = self._active[0] if self._active else None
        self._stopped = False
        self._damping = JointCommand(0, CommandMode.DAMPING, np.zeros(self.sims[0].robot.nq))

    @property
    def resting(self) -> list[int]:
        """The robots whose loop ended (damped, the physics going on without them)."""
        return list(self._resting)

    def backend(self, index: int) -> LockstepSim:
        """Robot `index`'s backend for its `Player`."""
        return LockstepSim(self, index)

    def stop(self) -> None:
        """End every loop: the robots waiting for their turn get `EpisodeOverError`."""
        with self._condition:
            self._stopped = True
            self._condition.notify_all()

    def run(
        self, loops: Sequence[Callable[[], T]], prepare: Sequence[Callable[[], None]] | None = None
    ) -> list[LoopOutcome[T]]:
        """Run `loops[i]` (robot i's loop, which steps through `backend(i)`) each in its own thread,
        turn by turn, until all have returned; an error in one stops all. `prepare[i]` runs first in
        robot i's thread, one robot after the other (what must live in the thread that uses it: a
        renderer's GL context), and every loop starts when all are prepared."""
        if len(loops) != len(self.sims) or (prepare is not None and len(prepare) != len(loops)):
            raise ValueError(f"expected {len(self.sims)} loops (and preparations), found {len(loops)}")
        outcomes: list[LoopOutcome[T]] = [LoopOutcome() for _ in loops]
        prepared = [0]

        def body(index: int) -> None:
            try:
                with self._condition:
                    self._wait(index, lambda: prepared[0] == index)
                if prepare is not None:
                    prepare[index]()
                with self._condition:
                    prepared[0] += 1
                    self._condition.notify_all()
                    self._wait(index, lambda: prepared[0] == len(loops) and self._turn == index)
                outcomes[index].value = loops[index]()
            except EpisodeOverError:
                pass
            except BaseException as error:  # handed to the caller of run, after the others stopped
                outcomes[index].error = error
                self.stop()
            finally:
                self.leave(index)

        threads = [threading.Thread(target=body, args=(i,), name=f"robot{i}") for i in range(len(loops))]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
        return outcomes

    # -- turn-taking (called with the condition held) -------------------------------------------

    def arrive(self, index: int) -> None:
        """Robot `index` has set its torques: pass the turn on (stepping the physics after the last
        robot) and wait for the next one."""
        with self._condition:
            self._pass(index)
            self._wait(index)

    def leave(self, index: int) -> None:
        """Robot `index`'s loop ended: the physics goes on without it, its motors damped."""
        with self._condition:
            if index not in self._active:
                return
            self._active.remove(index)
            self._resting.append(index)
            if self._turn == index and not self._stopped:
                self._pass(index)

    def _pass(self, index: int) -> None:
        later = [i for i in self._active if i > index]
        if later:
            self._turn = later[0]
        else:
            for resting in self._resting:
                self.sims[resting].apply(self._damping)
            mujoco.mj_step(self.model, self.data)
            if self.after_step is not None:
                self.after_step()
            self._turn = self._active[0] if self._active else None
        self._condition.notify_all()

    def _wait(self, index: int, ready: Callable[[], bool] | None = None) -> None:
        """Until it is robot `index`'s turn (or `ready()`); `EpisodeOverError` if stopped meanwhile."""
        while not (self._turn == index if ready is None else ready()) and not self._stopped:
            self._condition.wait()
        if self._stopped:
            raise EpisodeOverError


class LockstepSim(MujocoSim):
    """One robot of a `Lockstep`: a `MujocoSim` whose `step` waits for the shared physics step."""

    def __init__(self, lockstep: Lockstep, index: int):
        sim = lockstep.sims[index]
        super().__init__(sim.robot, sim.model, sim.prefix, sim.data)
        self.lockstep = lockstep
        self.index = index

    def step(self, command: JointCommand) -> RobotState:
        self.apply(command)
        self.lockstep.arrive(self.index)
        return self.read()
