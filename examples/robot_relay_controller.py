"""A user's controller, plugged in through the protocol: the timer, plus a relay for blind spots.

The paper's module has its switches on the basal element only. When the pole lies on a module's
upper element, that module's switch may still trip (it is within its 1 mm reach), but its own
hinge cannot turn: the pole holds the upper element. The paper's timer then heats in vain and
the reflex stops (outcome ``wrap_not_closed``; docs/robot.md, "Which poles"). This controller
adds one rule, seen only through the module's own state: if my hinge is held by the support
while it has hardly moved, switch me off and heat the next module on the same side, as if its
switch had been pressed. Nothing in the simulator changes.

On the 300 mm pole of the design example (both with 15 s timers) the relay does pass the reflex
on, but the next module then saturates at its 17 deg stop: there the geometry of the first
contact, not the blind switch, is what stops the wrap.

Usage: python examples/robot_relay_controller.py  (prints a table; writes nothing)
"""

from __future__ import annotations

import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from tendrilsim.behaviour.control import Command, Contact, Heat, Signal, UnitState
from tendrilsim.robot import TimerController, robot_scenario_from_dict, simulate_robot

sys.path.insert(0, str(Path(__file__).resolve().parent))
from robot_pole_design import scenario  # the pole scenes of the design example


@dataclass
class RelayTimer(TimerController):
    """The paper's timer; a module held at its start passes the heating to the next module."""

    held_angle: float = math.radians(0.5)
    sides: dict[int, int] = field(default_factory=dict, repr=False)

    def reset(self, units: int) -> None:
        super().reset(units)
        self.sides = {}

    def on_contact(self, contact: Contact) -> Sequence[Command]:
        if contact.unit not in self.fired:
            self.sides[contact.unit] = contact.side
        return super().on_contact(contact)

    def on_tick(self, time: float, states: Sequence[UnitState]) -> Sequence[Command]:
        out: list[Command] = []
        for u, side in list(self.sides.items()):
            st = states[u]
            nxt = u + 1
            if st.blocked and abs(st.angle) < self.held_angle and nxt < self.units:
                del self.sides[u]
                out.append(Heat(u, side, 0.0))
                if nxt not in self.fired:
                    self.fired.add(nxt)
                    self.sides[nxt] = side
                    out.append(Heat(nxt, side, self.current, time + self.on_time))
                    if nxt + 1 < self.units:
                        out.append(Signal(nxt + 1, time, nxt))
            elif not st.blocked and abs(st.angle) >= self.held_angle:
                del self.sides[u]  # it bends: no relay needed
        return out


def main() -> None:
    timer = {"name": "timer", "on_time": "15 s", "current": "2 A"}
    print(f"{'pole radius':>12} {'controller':>10} {'outcome':>18} {'wrap':>9} {'energy':>8}")
    for radius in (300.0,):
        sc = robot_scenario_from_dict(scenario(radius, timer), f"pole {radius:g} mm")
        for name, ctrl in (("timer", None), ("relay", RelayTimer(on_time=15.0))):
            s = simulate_robot(sc, controller=ctrl).summary
            wrap = "-" if s["wrap_angle"] is None else f"{math.degrees(s['wrap_angle']):.0f} deg"
            print(
                f"{radius:>9.0f} mm {name:>10} {s['outcome']:>18} {wrap:>9} "
                f"{s['totals']['energy']:>6.0f} J  {s['reason']}"
            )


if __name__ == "__main__":
    main()
